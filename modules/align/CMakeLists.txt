# Alignment nodes: one take warped onto another's time line by DTW.
exvis_add_node_library(exvis_align_nodes
  SOURCES dtw_align_node.cc
  LIBS exvis_dtw)
