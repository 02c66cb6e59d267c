# exvis_dtw: dynamic time warping (Sakoe-Chiba band, step weights, 2-bit backtrack) and the
# resampling of one take onto another's time line along the path.
add_library(exvis_dtw STATIC dtw.cc)
target_link_libraries(exvis_dtw PUBLIC exvis_base TBB::tbb)
