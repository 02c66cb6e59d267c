# Batch runner tests: manifests, shards, completion records, and whole batches over a bundle
# trained on the built-in corpus. exvis_batch_fixture writes such a batch job to disk for the
# command's shell tests (tests/cli), the Slurm test (tests/cluster) and bench/batch.
exvis_add_tests(LIBS exvis_batch exvis_modules exvis_synthetic exvis_bundle exvis_expression exvis_formats)
add_executable(exvis_batch_fixture batch_fixture.cc)
target_link_libraries(exvis_batch_fixture PRIVATE exvis_synthetic exvis_bundle exvis_expression exvis_formats)
set_target_properties(exvis_batch_fixture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
