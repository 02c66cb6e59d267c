# End-to-end tests of the exvis command.
add_test(NAME cli.train_eval_inspect
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_eval_test.sh $<TARGET_FILE:exvis> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.train_eval_inspect PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME cli.corpus_make COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/corpus_make_test.sh $<TARGET_FILE:exvis>)
set_tests_properties(cli.corpus_make PROPERTIES TIMEOUT 300)
add_test(NAME cli.batch_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch_resume_test.sh $<TARGET_FILE:exvis> $<TARGET_FILE:exvis_batch_fixture> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.batch_resume PROPERTIES TIMEOUT 600)
add_test(NAME cli.report_builtin COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_builtin_test.sh $<TARGET_FILE:exvis>)
add_test(NAME cli.report_ravdess COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_ravdess_test.sh $<TARGET_FILE:exvis> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.report_abtest_score COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_abtest_score_test.sh $<TARGET_FILE:exvis>)
set_tests_properties(cli.report_builtin cli.report_ravdess cli.report_abtest_score PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME cli.say COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/say_test.sh $<TARGET_FILE:exvis> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.say PROPERTIES TIMEOUT 600)
if(NOT EXVIS_SANITIZE)  # headless Chromium
  add_test(NAME cli.say_page COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/say_page_test.sh $<TARGET_FILE:exvis> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.say_page PROPERTIES TIMEOUT 600)
endif()
