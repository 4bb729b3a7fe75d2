#include "app/html_page.h"

#include "core/error.h"
#include "core/file_io.h"

namespace interceptor {

void WritePage(const std::string& path, std::string_view tmpl, const kainjow::mustache::data& data,
               const std::string& what) {
  kainjow::mustache::mustache page{std::string(tmpl)};
  if (!page.is_valid()) throw IoError(what + " template: " + page.error_message());
  const std::string html = page.render(data);
  if (!page.is_valid()) throw IoError(what + " template: " + page.error_message());
  ReplaceFile(path, html);
}

}  // namespace interceptor
