# exvis_report: the evaluation report (metrics beyond leave_one_out, per-utterance IC statistics,
# a leave-one-out classifier standing in for viewers, exact binomial tests) and its JSON.
file(GLOB EXVIS_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(exvis_report STATIC ${EXVIS_REPORT_SOURCES})
target_link_libraries(exvis_report PUBLIC exvis_expression exvis_dtw exvis_formats exvis_synthetic exvis_base
                                          nlohmann_json::nlohmann_json)
