# exvis_bundle: expression bundles on disk (bundle.yaml + .npy arrays, checksummed).
add_library(exvis_bundle STATIC bundle.cc)
target_link_libraries(exvis_bundle PUBLIC exvis_expression exvis_base yaml-cpp)
