# exvis_formats: readers and writers of the files users bring and expect (OpenFace CSV, TextGrid,
# HTK .lab, OBJ, .npy sequences, glTF binary), and rigid alignment of landmark frames.
find_package(TinyGLTF REQUIRED GLOBAL)
find_package(nlohmann_json 3.10 REQUIRED GLOBAL)

add_library(exvis_formats STATIC
  openface_csv.cc
  rigid_align.cc
  text_encoding.cc
  textgrid.cc
  htk_lab.cc
  obj.cc
  npy_sequence.cc
  corpus.cc
  gltf.cc
)
target_link_libraries(exvis_formats
  PUBLIC exvis_base Eigen3::Eigen
  PRIVATE TinyGLTF::TinyGLTF TBB::tbb)
