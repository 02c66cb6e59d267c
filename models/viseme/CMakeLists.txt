# exvis_viseme: neutral visual speech from timed phones. A viseme model learned from annotated
# neutral takes (targets, variability and fitted dominance coarticulation in shape-model space),
# saved as a bundle; phones from text through libespeak-ng when it is installed.
add_library(exvis_viseme STATIC phone_set.cc viseme_model.cc viseme_bundle.cc text_to_phones.cc)
target_link_libraries(exvis_viseme PUBLIC exvis_shape exvis_ica exvis_base yaml-cpp TBB::tbb
  PRIVATE exvis_bundle exvis_expression)
target_compile_definitions(exvis_viseme PRIVATE
  EXVIS_VISEME_SOURCE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  EXVIS_VISEME_INSTALL_DATA="${CMAKE_INSTALL_FULL_DATADIR}/exvis/viseme")
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ESPEAK_NG IMPORTED_TARGET espeak-ng)
endif()
if(ESPEAK_NG_FOUND)
  target_link_libraries(exvis_viseme PUBLIC PkgConfig::ESPEAK_NG)
  target_compile_definitions(exvis_viseme PUBLIC EXVIS_HAVE_ESPEAK)
else()
  message(STATUS "libespeak-ng not found: exvis say needs --phones (install libespeak-ng-dev)")
endif()
install(FILES data/espeak_arpabet.tsv data/phone_visemes.tsv
        DESTINATION ${CMAKE_INSTALL_DATADIR}/exvis/viseme)
