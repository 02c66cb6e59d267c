# Builds the example plugin against the installed package; not under the sanitizers (the
# installed libraries would carry them into an external build).
if(NOT EXVIS_SANITIZE)
  add_test(NAME install.plugin_against_installed_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(install.plugin_against_installed_package PROPERTIES TIMEOUT 600)
endif()
