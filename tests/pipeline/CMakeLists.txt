# Pipeline engine tests. linked_nodes.cc is a node library: its nodes are only reachable through
# EXVIS_REGISTER_NODE, which proves that registration survives static linking.
exvis_add_node_library(exvis_pipeline_test_nodes SOURCES linked_nodes.cc)
exvis_add_tests(LIBS exvis_pipeline exvis_pipeline_test_nodes)

# Broken plugins, next to the good example in pipeline/examples/.
add_library(exvis_test_wrong_abi_plugin MODULE wrong_abi_plugin.cc)
target_link_libraries(exvis_test_wrong_abi_plugin PRIVATE exvis_pipeline)
add_library(exvis_test_no_register_plugin MODULE no_register_plugin.cc)
target_link_libraries(exvis_test_no_register_plugin PRIVATE exvis_pipeline)
add_library(exvis_test_failing_plugin MODULE failing_plugin.cc)
target_link_libraries(exvis_test_failing_plugin PRIVATE exvis_pipeline)
add_dependencies(pipeline_plugin_test exvis_example_plugin exvis_test_wrong_abi_plugin
  exvis_test_no_register_plugin exvis_test_failing_plugin)
target_compile_definitions(pipeline_plugin_test PRIVATE
  EXVIS_EXAMPLE_PLUGIN="$<TARGET_FILE:exvis_example_plugin>"
  EXVIS_WRONG_ABI_PLUGIN="$<TARGET_FILE:exvis_test_wrong_abi_plugin>"
  EXVIS_NO_REGISTER_PLUGIN="$<TARGET_FILE:exvis_test_no_register_plugin>"
  EXVIS_FAILING_PLUGIN="$<TARGET_FILE:exvis_test_failing_plugin>")
