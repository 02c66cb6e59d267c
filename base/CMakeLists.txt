# exvis_base: status values, files, checksums, .npy arrays, located YAML reading.
add_library(exvis_base STATIC status.cc file_util.cc npy.cc sha256.cc yaml_reader.cc)
target_link_libraries(exvis_base PUBLIC exvis_options Eigen3::Eigen yaml-cpp)
