# Sink nodes: sequences written as glTF binaries, .npy arrays and viewer pages, atomically.
exvis_add_node_library(exvis_sink_nodes
  SOURCES gltf_sink_node.cc morph_basis.cc npy_sink_node.cc viewer_sink_node.cc
  LIBS exvis_formats exvis_shape exvis_bundle exvis_web)
