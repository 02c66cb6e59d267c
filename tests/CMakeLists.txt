# GoogleTest suite; the tree mirrors the source tree. Each folder's CMakeLists.txt calls
# exvis_add_tests(LIBS ...) to build one executable per *_test.cc file in it.
include(GoogleTest)
file(GLOB EXVIS_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_library(exvis_test_support STATIC ${EXVIS_TEST_SUPPORT})
target_link_libraries(exvis_test_support PUBLIC exvis_base GTest::gtest GTest::gmock)
target_compile_definitions(exvis_test_support PUBLIC
  EXVIS_SHARED_DATA_DIR="${EXVIS_SHARED_DATA}" EXVIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

function(exvis_add_tests)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  foreach(source ${sources})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/tests ${source})
    string(REPLACE "/" "_" name ${rel})
    string(REPLACE ".cc" "" name ${name})
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE exvis_test_support ${ARG_LIBS} GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
  endforeach()
endfunction()

file(GLOB_RECURSE EXVIS_TEST_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT EXVIS_TEST_LISTS)
foreach(list_file ${EXVIS_TEST_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
