// The JavaScript libraries that exvis pages inline (three.js, Chart.js), found on disk.
//
// exvis writes self-contained HTML pages: every script a page needs is inside it, so a page
// works from file:// with no network and no server. The libraries come from npm
// (web/package.json, installed by ./setup.sh into web/node_modules); exvis looks for them in
//   1. $EXVIS_WEB_DIR (a folder holding node_modules/),
//   2. the source tree's web/ folder (compiled in),
//   3. <install prefix>/share/exvis/web.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "base/status.h"

namespace exvis::web {

// The folder whose node_modules/ holds the libraries; not_found names the places searched and
// the command that installs them.
StatusOr<std::filesystem::path> asset_dir();

// HTML for the page's <head> that makes a library available to the page's scripts:
//   "chart": a classic script defining the global `Chart` (Chart.js UMD build);
//   "three": defines `window.exvisThree`, a Promise of the three.js module namespace (three.js
//            ships only ES modules; the page imports them from in-page blob: URLs).
// Unknown names are invalid_input naming the known ones.
StatusOr<std::string> library_html(std::string_view library);

// Text made safe for HTML element content and attribute values (& < > " ').
std::string escape_html(std::string_view text);
// Text made safe inside a <script> element: "</" is written "<\/" so no "</script>" ends it.
std::string script_safe(std::string_view text);

}  // namespace exvis::web
