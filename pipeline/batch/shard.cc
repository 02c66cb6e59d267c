// Shards from --shard K/N or from the scheduler's environment (Slurm arrays, Kubernetes jobs).
#include "pipeline/batch/shard.h"

#include <charconv>
#include <string>

namespace exvis::batch {
namespace {

std::optional<long> parse_long(std::string_view text) {
  long value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

// An environment variable that must hold an integer >= `min` when set.
StatusOr<std::optional<long>> env_integer(const GetEnv& getenv, const char* name, long min) {
  const char* value = getenv(name);
  if (value == nullptr) return std::optional<long>();
  std::optional<long> parsed = parse_long(value);
  if (!parsed || *parsed < min) {
    return invalid_input(std::string(name) + "='" + value + "': expected an integer >= " +
                         std::to_string(min));
  }
  return parsed;
}

}  // namespace

StatusOr<Shard> parse_shard(std::string_view text) {
  const auto fail = [&] {
    return invalid_input("--shard '" + std::string(text) +
                         "': expected K/N with 0 <= K < N, e.g. 0/4");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return fail();
  std::optional<long> k = parse_long(text.substr(0, slash));
  std::optional<long> n = parse_long(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *k < 0 || *k >= *n || *n > 1'000'000) return fail();
  return Shard{static_cast<int>(*k), static_cast<int>(*n), "--shard"};
}

StatusOr<Shard> select_shard(const std::optional<std::string>& flag, const GetEnv& getenv) {
  if (flag) return parse_shard(*flag);

  StatusOr<std::optional<long>> task = env_integer(getenv, "SLURM_ARRAY_TASK_ID", 0);
  if (!task.ok()) return task.status();
  if (*task) {
    StatusOr<std::optional<long>> count = env_integer(getenv, "SLURM_ARRAY_TASK_COUNT", 1);
    StatusOr<std::optional<long>> min = env_integer(getenv, "SLURM_ARRAY_TASK_MIN", 0);
    StatusOr<std::optional<long>> step = env_integer(getenv, "SLURM_ARRAY_TASK_STEP", 1);
    for (const auto* s : {&count, &min, &step}) {
      if (!s->ok()) return s->status();
    }
    if (!*count) {
      return invalid_input("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; give --shard K/N");
    }
    const long first = min->value_or(0);
    const long stride = step->value_or(1);
    const long offset = **task - first;
    if (offset < 0 || offset % stride != 0 || offset / stride >= **count) {
      return invalid_input("SLURM_ARRAY_TASK_ID=" + std::to_string(**task) +
                           " is not one of " + std::to_string(**count) + " tasks from " +
                           std::to_string(first) + " in steps of " + std::to_string(stride) +
                           " (an --array with gaps, e.g. 1,5,9, cannot be mapped to shards: "
                           "give --shard K/N)");
    }
    return Shard{static_cast<int>(offset / stride), static_cast<int>(**count),
                 "SLURM_ARRAY_TASK_ID"};
  }

  StatusOr<std::optional<long>> index = env_integer(getenv, "JOB_COMPLETION_INDEX", 0);
  if (!index.ok()) return index.status();
  if (*index) {
    StatusOr<std::optional<long>> count = env_integer(getenv, "JOB_COMPLETIONS", 1);
    if (!count.ok()) return count.status();
    if (!*count) {
      return invalid_input(
          "JOB_COMPLETION_INDEX is set but JOB_COMPLETIONS is not: add the Job's completions to "
          "the pod's environment (env: [{name: JOB_COMPLETIONS, value: \"N\"}]) or give --shard K/N");
    }
    if (**index >= **count) {
      return invalid_input("JOB_COMPLETION_INDEX=" + std::to_string(**index) +
                           " is not below JOB_COMPLETIONS=" + std::to_string(**count));
    }
    return Shard{static_cast<int>(**index), static_cast<int>(**count), "JOB_COMPLETION_INDEX"};
  }
  return Shard{};
}

}  // namespace exvis::batch
