# exvis: neutral to expressive visual speech (Shaw & Theobald), C++20.
cmake_minimum_required(VERSION 3.25)
project(exvis VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EXVIS_WERROR "Treat compiler warnings as errors" OFF)
option(EXVIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EXVIS_NATIVE "Tune for the build machine (-march=native)" ON)
option(EXVIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EXVIS_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(EXVIS_CCACHE "Compile through ccache when it is installed" ON)

# Rebuilds of the presets (release, ci, asan) and of other clones share one compiler cache:
# paths under the source tree are hashed relative to it.
if(EXVIS_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(EXVIS_CCACHE_PROGRAM ccache)
  if(EXVIS_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
        CCACHE_NOHASHDIR=1 ${EXVIS_CCACHE_PROGRAM})
  endif()
endif()

# The directory with the real recordings and peer oracles (see tests/README.md).
set(EXVIS_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the RAVDESS takes and peer oracles used by tests and benchmarks")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Compile options shared by every exvis target.
add_library(exvis_options INTERFACE)
target_compile_options(exvis_options INTERFACE -Wall -Wextra -Wpedantic -Wno-maybe-uninitialized)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict / -Warray-bounds positives inside libstdc++ string code at -O3
  # (GCC bug 105329); they are not about exvis code.
  target_compile_options(exvis_options INTERFACE -Wno-restrict -Wno-array-bounds -Wno-stringop-overflow)
endif()
if(EXVIS_WERROR)
  target_compile_options(exvis_options INTERFACE -Werror)
endif()
if(EXVIS_NATIVE AND NOT EXVIS_SANITIZE)
  target_compile_options(exvis_options INTERFACE -march=native)
endif()
if(EXVIS_SANITIZE)
  target_compile_options(exvis_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(exvis_options INTERFACE -fsanitize=address,undefined)
endif()
# Eigen: let Eigen vectorise but keep it single-threaded; exvis parallelises with oneTBB.
target_compile_definitions(exvis_options INTERFACE EIGEN_DONT_PARALLELIZE EXVIS_VERSION="${PROJECT_VERSION}")
target_include_directories(exvis_options INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/exvis>)

add_subdirectory(base)
add_subdirectory(models)
# Folders written in parallel appear as soon as they have a CMakeLists.txt.
foreach(dir formats web pipeline modules)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(cli)

if(EXVIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(EXVIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Installation: the exvis command, and the headers and libraries that node plugins build against
# (find_package(exvis) -> exvis::exvis_pipeline; see examples/smooth_plugin).
include(CMakePackageConfigHelpers)
file(STRINGS ${PROJECT_SOURCE_DIR}/pipeline/plugin.h EXVIS_ABI_LINE REGEX "kAbiVersion = [0-9]+")
string(REGEX MATCH "[0-9]+" EXVIS_ABI_VERSION "${EXVIS_ABI_LINE}")
install(TARGETS exvis RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS exvis_options exvis_base exvis_pipeline EXPORT exvisTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY base pipeline DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/exvis
        FILES_MATCHING PATTERN "*.h" PATTERN "examples" EXCLUDE)
# The page libraries exvis inlines into its HTML pages (installed by ./setup.sh with npm).
foreach(lib three/build/three.core.js three/build/three.module.js three/LICENSE
            chart.js/dist/chart.umd.js chart.js/LICENSE.md)
  if(EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/${lib})
    get_filename_component(lib_dir ${lib} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/web/node_modules/${lib}
            DESTINATION ${CMAKE_INSTALL_DATADIR}/exvis/web/node_modules/${lib_dir})
  endif()
endforeach()
install(EXPORT exvisTargets NAMESPACE exvis:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/exvis)
configure_package_config_file(cmake/exvisConfig.cmake.in
  ${PROJECT_BINARY_DIR}/exvisConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/exvis)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/exvisConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/exvisConfig.cmake ${PROJECT_BINARY_DIR}/exvisConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/exvis)
