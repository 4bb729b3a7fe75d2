// The pages the project writes for people (report.html, campaign.html): an embedded mustache
// template (kainjow's, which escapes every {{value}}) rendered with its data into PATH, whole or
// not at all.
#pragma once

#include <string>
#include <string_view>

#include <kainjow/mustache.hpp>

namespace interceptor {

// Throws IoError naming `what` when the template does not parse or render, or PATH cannot be
// written.
void WritePage(const std::string& path, std::string_view tmpl, const kainjow::mustache::data& data,
               const std::string& what);

}  // namespace interceptor
