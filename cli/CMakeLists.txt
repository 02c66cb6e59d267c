# The exvis command-line front end.
file(GLOB EXVIS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(exvis ${EXVIS_CLI_SOURCES})
target_link_libraries(exvis PRIVATE exvis_modules exvis_pipeline exvis_bundle exvis_formats exvis_expression exvis_synthetic exvis_web CLI11::CLI11
                                    nlohmann_json::nlohmann_json)
target_link_libraries(exvis PRIVATE exvis_batch)
target_link_libraries(exvis PRIVATE exvis_report)
set_target_properties(exvis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(exvis PRIVATE exvis_viseme)
