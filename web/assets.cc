#include "web/assets.h"

#include <cstdlib>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>
#include <vector>

#include "base/file_util.h"

namespace exvis::web {
namespace {

namespace fs = std::filesystem;

// Files that must be present for a folder to count as the asset folder.
constexpr const char* kThreeCore = "node_modules/three/build/three.core.js";
constexpr const char* kThreeModule = "node_modules/three/build/three.module.js";
constexpr const char* kChart = "node_modules/chart.js/dist/chart.umd.js";

bool complete(const fs::path& dir) {
  std::error_code ec;
  for (const char* f : {kThreeCore, kThreeModule, kChart}) {
    if (!fs::is_regular_file(dir / f, ec)) return false;
  }
  return true;
}

// A JSON string literal that is also safe inside <script>.
std::string js_string(const std::string& text) {
  return script_safe(nlohmann::json(text).dump(-1, ' ', false,
                                               nlohmann::json::error_handler_t::replace));
}

// The <script> HTML of a library, from the files in `dir`: built by library_html once per folder
// and library, then shared by the pages written from every thread.
StatusOr<std::string> make_library_html(const fs::path& dir, std::string_view library) {
  if (library == "chart") {
    StatusOr<std::string> chart = read_file(dir / kChart);
    if (!chart.ok()) return chart.status();
    return "<script>" + script_safe(*chart) + "</script>\n";
  }
  StatusOr<std::string> core = read_file(dir / kThreeCore);
  if (!core.ok()) return core.status();
  StatusOr<std::string> module = read_file(dir / kThreeModule);
  if (!module.ok()) return module.status();
  // three.js is ES modules only: three.module.js imports './three.core.js'. Both go into the
  // page as strings and are imported from blob: URLs, the core's URL put in place of its
  // relative name, so the page needs no server and no network.
  return "<script>\nwindow.exvisThree = (() => {\n  const core = " + js_string(*core) +
         ";\n  const module = " + js_string(*module) +
         ";\n  const url = (text) => URL.createObjectURL(new Blob([text], "
         "{type: 'text/javascript'}));\n"
         "  const coreUrl = url(core);\n"
         "  return import(url(module.split(\"'./three.core.js'\").join(JSON.stringify(coreUrl))));"
         "\n})();\n</script>\n";
}

}  // namespace

StatusOr<fs::path> asset_dir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("EXVIS_WEB_DIR"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
  candidates.emplace_back(EXVIS_SOURCE_WEB_DIR);
  candidates.emplace_back(EXVIS_INSTALLED_WEB_DIR);
  std::string searched;
  for (const fs::path& dir : candidates) {
    if (complete(dir)) return dir;
    searched += (searched.empty() ? "" : ", ") + dir.string();
  }
  return not_found(
      "the page libraries (three.js, Chart.js from npm) are not installed; looked in " + searched +
      " (set EXVIS_WEB_DIR to a folder with node_modules/, or run ./setup.sh web, which runs "
      "npm install in web/)");
}

StatusOr<std::string> library_html(std::string_view library) {
  if (library != "chart" && library != "three") {
    return invalid_input("unknown page library '" + std::string(library) +
                         "'; expected one of: chart, three");
  }
  StatusOr<fs::path> dir = asset_dir();
  if (!dir.ok()) return dir.status();
  static std::mutex mutex;
  static std::map<std::pair<fs::path, std::string>, std::string> cache;
  std::lock_guard lock(mutex);
  auto key = std::make_pair(*dir, std::string(library));
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  StatusOr<std::string> html = make_library_html(*dir, library);
  if (!html.ok()) return html.status();
  return cache.emplace(std::move(key), *std::move(html)).first->second;
}

std::string escape_html(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string script_safe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

}  // namespace exvis::web
