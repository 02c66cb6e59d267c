# exvis_web: self-contained HTML pages (the viewer, reports) with three.js and Chart.js inlined.
# The libraries come from npm (web/package.json; ./setup.sh installs them) and are read when a
# page is written, from $EXVIS_WEB_DIR, this source folder, or the installed share/exvis/web.
find_package(nlohmann_json 3.10 REQUIRED)
add_library(exvis_web STATIC assets.cc page.cc viewer.cc report_page.cc abtest_page.cc)
target_link_libraries(exvis_web PUBLIC exvis_base exvis_expression PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(exvis_web PRIVATE
  EXVIS_SOURCE_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  EXVIS_INSTALLED_WEB_DIR="${CMAKE_INSTALL_FULL_DATADIR}/exvis/web")
