#include "web/page.h"

#include "base/file_util.h"
#include "web/assets.h"

namespace exvis::web {

StatusOr<std::string> render_page(const Page& page) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                     "<meta name=\"generator\" content=\"exvis " EXVIS_VERSION "\">\n<title>" +
                     escape_html(page.title) + "</title>\n<style>\n" + page.css + "\n</style>\n";
  for (const std::string& library : page.libraries) {
    StatusOr<std::string> tag = library_html(library);
    if (!tag.ok()) return tag.status();
    html += *tag;
  }
  html += "</head>\n<body>\n" + page.body_html + "\n<script>\nwindow.EXVIS_DATA = " +
          script_safe(page.data_json.empty() ? "null" : page.data_json) + ";\n</script>\n<script>\n" +
          script_safe(page.script) + "\n</script>\n</body>\n</html>\n";
  return html;
}

Status write_page(const std::filesystem::path& file, const Page& page) {
  StatusOr<std::string> html = render_page(page);
  if (!html.ok()) return html.status().with_context(file.string());
  return write_file_atomically(file, *html);
}

}  // namespace exvis::web
