# End-to-end tests of the exvis command.
add_test(NAME cli.train_eval_inspect
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_eval_test.sh $<TARGET_FILE:exvis> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.train_eval_inspect PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
