# A real single-node Slurm cluster (munged, slurmctld, slurmd, set up by the script in a
# temporary folder) running `exvis batch` as a job array. Not under the sanitizers: the daemons
# and the scheduling make it slow, and it adds nothing the other batch tests do not check there.
if(NOT EXVIS_SANITIZE)
  add_test(NAME cluster.slurm_array
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:exvis>
                   $<TARGET_FILE:exvis_batch_fixture> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cluster.slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
endif()
