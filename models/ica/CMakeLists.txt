# exvis_ica: FastICA (paper eq. 2-3) with PCA whitening, parallel over sample blocks (oneTBB).
add_library(exvis_ica STATIC fastica.cc)
target_link_libraries(exvis_ica PUBLIC exvis_base TBB::tbb)
# No fused multiply-adds the source does not ask for: the seeded start must round exactly as
# NumPy's RandomState does (x1 * x1 + x2 * x2 in the polar method). The kernels ask for their
# fused multiply-adds explicitly.
target_compile_options(exvis_ica PRIVATE -ffp-contract=off)
