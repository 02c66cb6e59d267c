# exvis_ica: FastICA (paper eq. 2-3) with PCA whitening, parallel over sample blocks (oneTBB).
add_library(exvis_ica STATIC fastica.cc)
target_link_libraries(exvis_ica PUBLIC exvis_base TBB::tbb)
