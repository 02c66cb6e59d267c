# exvis_synthetic: the built-in synthetic talking face with known truth: a parametric face mesh,
# phone-driven coarticulated speech, expressions that interact with it, time-warped takes.
# Depends on base only (no pipeline, no formats), so tests and `exvis demo` can use it anywhere.
add_library(exvis_synthetic STATIC
  corpus.cc expression.cc face_model.cc phones.cc pose.cc sentences.cc speech.cc time_warp.cc)
target_link_libraries(exvis_synthetic PUBLIC exvis_base TBB::tbb)
