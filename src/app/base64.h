// Base64 (RFC 4648, with padding) through OpenSSL's encoder: the JPEGs in run.mcap's
// CompressedImage messages and the data URIs inlined into report.html.
#pragma once

#include <string>
#include <string_view>

namespace interceptor {

std::string Base64(std::string_view bytes);

}  // namespace interceptor
