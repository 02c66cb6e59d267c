# Source nodes: face sequences from OpenFace CSVs, OBJ sequences and .npy arrays.
exvis_add_node_library(exvis_source_nodes
  SOURCES openface_csv_node.cc obj_sequence_node.cc npy_source_node.cc synthesized_node.cc
  LIBS exvis_formats exvis_viseme)
