# exvis_batch: batch dubbing. Manifests (CSV, JSON Lines), shards (--shard K/N, Slurm arrays,
# Kubernetes indexed jobs), completion records, the results file, and the runner: per-item
# graphs in parallel on oneTBB over bundles loaded once and shared.
add_library(exvis_batch STATIC
  completion.cc
  manifest.cc
  results.cc
  runner.cc
  shard.cc
  shared_bundles.cc)
target_link_libraries(exvis_batch
  PUBLIC exvis_pipeline exvis_bundle
  PRIVATE exvis_formats exvis_expression TBB::tbb nlohmann_json::nlohmann_json)
