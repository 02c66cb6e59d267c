# The pipeline nodes exvis ships, one node library per stage (annotation, source, align,
# transform, sink): thin adapters over formats/ and models/. exvis_modules links them all, so a
# program that links it can call pipeline::add_linked_nodes() and get every node.
add_subdirectory(annotation)
add_subdirectory(source)
add_subdirectory(align)
add_subdirectory(transform)
add_subdirectory(sink)

add_library(exvis_modules INTERFACE)
target_link_libraries(exvis_modules INTERFACE
  exvis_annotation_nodes
  exvis_source_nodes
  exvis_align_nodes
  exvis_transform_nodes
  exvis_sink_nodes)
