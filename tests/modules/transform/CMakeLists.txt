# The bundle these tests use is trained by the exvis program itself (`exvis train`).
exvis_add_tests(LIBS exvis_modules exvis_formats exvis_bundle)
add_dependencies(modules_transform_expression_node_test exvis)
target_compile_definitions(modules_transform_expression_node_test PRIVATE
  EXVIS_BINARY="$<TARGET_FILE:exvis>")
