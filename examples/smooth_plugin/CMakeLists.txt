# An exvis node plugin built outside the exvis tree, against the installed package:
#   cmake -S examples/smooth_plugin -B build/smooth -DCMAKE_PREFIX_PATH=<exvis prefix>
#   cmake --build build/smooth
#   exvis run examples/smooth_plugin/smooth.yaml --plugin build/smooth/libexvis_smooth_plugin.so
cmake_minimum_required(VERSION 3.25)
project(exvis_smooth_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(exvis 0.1 REQUIRED)
add_library(exvis_smooth_plugin MODULE smooth_node.cc)
target_link_libraries(exvis_smooth_plugin PRIVATE exvis::exvis_pipeline)
