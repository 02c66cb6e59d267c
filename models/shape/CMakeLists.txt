# exvis_shape: the PCA shape model (paper eq. 1, 4): exact and randomized solvers on implicitly
# centred frames, projection and reconstruction, parallel over blocks (oneTBB).
add_library(exvis_shape STATIC shape_model.cc)
target_link_libraries(exvis_shape PUBLIC exvis_base TBB::tbb)
