# exvis_pipeline: the plugin-graph engine. Nodes, contracts, registry, graph files with
# file:line:column errors, whole-graph validation, the executor and dlopen plugins.
add_library(exvis_pipeline STATIC
  contract.cc
  describe.cc
  executor.cc
  graph.cc
  graph_config.cc
  node.cc
  params.cc
  plugin.cc
  registry.cc)
# yaml-cpp and Boost.Graph stay out of the public headers.
target_link_libraries(exvis_pipeline
  PUBLIC exvis_base
  PRIVATE yaml-cpp Boost::headers ${CMAKE_DL_LIBS})

# exvis_add_node_library(<name> SOURCES <file>... [LIBS <target>...])
#
# A library of node classes that register themselves with EXVIS_REGISTER_NODE. Nothing calls
# into such an object file, so from a plain static library the linker would drop it, and the
# registration with it. <name> is an INTERFACE target: whatever links it (directly or through
# another library) links the archive <name>_archive whole, so every node in it is registered.
# Put node classes in node libraries only: the whole archive lands in every program using it.
function(exvis_add_node_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name}_archive STATIC ${ARG_SOURCES})
  target_link_libraries(${name}_archive PUBLIC exvis_pipeline ${ARG_LIBS})
  add_library(${name} INTERFACE)
  target_link_libraries(${name} INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${name}_archive>")
endfunction()

# A plugin as users would write one: a shared library with one node (see plugin.h).
add_library(exvis_example_plugin MODULE examples/example_plugin.cc)
target_link_libraries(exvis_example_plugin PRIVATE exvis_pipeline)

# Batch dubbing: manifests, shards, completion records and the parallel runner.
add_subdirectory(batch)
