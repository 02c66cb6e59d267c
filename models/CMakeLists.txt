# The numerical core, free of pipeline code. One sub-folder = one namespace = one library:
#   shape/ (PCA shape model), ica/ (FastICA), dtw/ (time warping), expression/ (energy
#   signatures, the paper's transform, training, leave-one-out evaluation).
file(GLOB EXVIS_MODEL_DIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${EXVIS_MODEL_DIRS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
