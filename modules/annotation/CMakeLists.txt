# Annotation nodes: phone segments from Praat TextGrids and HTK/HTS label files.
exvis_add_node_library(exvis_annotation_nodes
  SOURCES textgrid_node.cc htk_lab_node.cc
  LIBS exvis_formats)
