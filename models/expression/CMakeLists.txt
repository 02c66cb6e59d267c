# exvis_expression: energy signatures, the paper's transform and its variants, expression-model
# training, leave-one-out evaluation (paper sec. 3.1-6).
file(GLOB EXVIS_EXPRESSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(exvis_expression STATIC ${EXVIS_EXPRESSION_SOURCES})
target_link_libraries(exvis_expression PUBLIC exvis_shape exvis_ica exvis_dtw exvis_base TBB::tbb)
