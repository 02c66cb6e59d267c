# exvis_base: status values, files, .npy arrays. Depends on Eigen only.
add_library(exvis_base STATIC status.cc file_util.cc npy.cc)
target_link_libraries(exvis_base PUBLIC exvis_options Eigen3::Eigen)
