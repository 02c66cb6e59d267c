// Expression bundles shared by every item of a batch: each loaded once, then read-only.
//
// A batch builds one graph per item, and transform.expression loads its bundle when the graph is
// built. The batch runner therefore runs such nodes as `batch.expression`: the same ports and
// parameters (plus `intensity`), the same transform, with the bundle taken from a BundleCache.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "base/status.h"
#include "models/bundle/bundle.h"
#include "pipeline/registry.h"

namespace exvis::batch {

inline constexpr std::string_view kSharedExpressionType = "batch.expression";

class BundleCache {
 public:
  struct Entry {
    Status status;                              // of the load
    std::shared_ptr<const bundle::Bundle> bundle;  // set when status is ok
    std::string sha256;                         // of bundle.yaml, which holds every array's sha256
  };

  // The bundle in `folder`, loaded on first use: once, even when several threads ask at once.
  const Entry& get(const std::filesystem::path& folder);
  // How many bundle folders were read from disk.
  int loads() const;

 private:
  struct Slot {
    std::once_flag once;
    Entry entry;
  };
  mutable std::mutex mutex_;
  std::map<std::filesystem::path, std::unique_ptr<Slot>> slots_;
  int loads_ = 0;
};

// Registers `batch.expression` (transform.expression with a shared bundle and `intensity`)
// in `registry`, with `cache` as its bundle source; `cache` must outlive the nodes.
Status add_shared_expression_node(pipeline::Registry& registry, BundleCache& cache);

}  // namespace exvis::batch
