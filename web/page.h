// One self-contained HTML page: title, style, body, inlined libraries, data and the page's script.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/status.h"

namespace exvis::web {

struct Page {
  std::string title;                   // escaped on output
  std::string css;                     // inside <style>
  std::string body_html;               // trusted HTML, written as is
  std::vector<std::string> libraries;  // names for library_html: "three", "chart"
  std::string data_json;               // JSON text, available to the script as `window.EXVIS_DATA`
  std::string script;                  // the page's own JavaScript, run after the body is parsed
};

// The page's HTML text; fails when a library cannot be found (asset_dir).
StatusOr<std::string> render_page(const Page& page);
// render_page, written atomically (a failed write leaves no file behind).
Status write_page(const std::filesystem::path& file, const Page& page);

}  // namespace exvis::web
