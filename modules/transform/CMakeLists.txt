# Transform nodes: the expression transform of a trained bundle (paper eq. 8 and its variants).
exvis_add_node_library(exvis_transform_nodes
  SOURCES expression_node.cc
  LIBS exvis_bundle exvis_expression exvis_formats)
