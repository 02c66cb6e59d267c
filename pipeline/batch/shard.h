// Shards: which items of a manifest this process runs, so that a scheduler's array of tasks
// covers a manifest exactly once.
//
// Item i (0-based, in manifest order) belongs to shard i mod N. Every task that reads the same
// manifest with the same N therefore takes a disjoint subset, and together they take every item;
// appending items to the manifest keeps the existing items in their shards.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "base/status.h"

namespace exvis::batch {

struct Shard {
  int index = 0;  // K, 0-based
  int count = 1;  // N
  std::string source = "none";  // where it came from: "--shard", "SLURM_ARRAY_TASK_ID", ...

  bool contains(std::size_t item) const {
    return static_cast<int>(item % static_cast<std::size_t>(count)) == index;
  }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "K/N" with 0 <= K < N: "--shard '4/4': expected K/N with 0 <= K < N, e.g. 0/4".
StatusOr<Shard> parse_shard(std::string_view text);

// Reads a variable of the environment; nullptr when unset.
using GetEnv = std::function<const char*(const char*)>;

// The shard from `--shard` when given, else from the scheduler's environment:
//   Slurm job arrays: SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT (and SLURM_ARRAY_TASK_MIN,
//     SLURM_ARRAY_TASK_STEP, so `--array=1-8` and `--array=0-14:2` work as well);
//   Kubernetes indexed jobs: JOB_COMPLETION_INDEX, with the count in JOB_COMPLETIONS (Kubernetes
//     sets the index only: put the Job's `completions` into the pod's environment);
// else the whole manifest (0/1). A malformed or inconsistent variable is an error naming it.
StatusOr<Shard> select_shard(const std::optional<std::string>& flag, const GetEnv& getenv);

}  // namespace exvis::batch
