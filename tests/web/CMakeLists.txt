# The HTML pages: content checks here; in headless Chromium (web/check_page.js) in the shell tests.
exvis_add_tests(LIBS exvis_web exvis_synthetic exvis_expression nlohmann_json::nlohmann_json)
if(NOT EXVIS_SANITIZE)
  add_test(NAME web.demo_viewer_in_chromium
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer_page_test.sh $<TARGET_FILE:exvis>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/screenshots)
  set_tests_properties(web.demo_viewer_in_chromium PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  foreach(page report abtest)
    add_test(NAME web.${page}_page_in_chromium
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${page}_page_test.sh $<TARGET_FILE:exvis>
                     ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/screenshots)
    set_tests_properties(web.${page}_page_in_chromium PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endif()
