# The exvis commands over pipelines (run, validate, nodes) and the example configs/, through the
# exvis program itself.
exvis_add_tests(LIBS exvis_modules exvis_formats TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
add_dependencies(modules_pipeline_commands_test exvis exvis_example_plugin)
target_compile_definitions(modules_pipeline_commands_test PRIVATE
  EXVIS_BINARY="$<TARGET_FILE:exvis>"
  EXVIS_EXAMPLE_PLUGIN="$<TARGET_FILE:exvis_example_plugin>")
