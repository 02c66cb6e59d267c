# exvis_bundle: expression bundles on disk (bundle.yaml + .npy arrays, checksummed), and a bundle
# applied to captured sequences (apply.h: rigid fit to the bundle's reference pose and back).
add_library(exvis_bundle STATIC arrays.cc bundle.cc apply.cc)
target_link_libraries(exvis_bundle PUBLIC exvis_expression exvis_base yaml-cpp PRIVATE exvis_formats)
