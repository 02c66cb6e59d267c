# Sink nodes: sequences written as glTF binaries and .npy arrays, atomically.
exvis_add_node_library(exvis_sink_nodes
  SOURCES gltf_sink_node.cc morph_basis.cc npy_sink_node.cc output_path.cc
  LIBS exvis_formats exvis_shape)
