// The results file of a batch: one JSON line per item and run, appended as items finish.
//
//   {"id":"line_0001","status":"done","output":"out/0001.glb","error":"","seconds":0.084,"shard":"0/4"}
//   {"id":"line_0002","status":"failed","output":"out/0002.glb","error":"takes/0002.npy: ...", ...}
//   {"id":"line_0003","status":"skipped","output":"out/0003.glb","error":"","seconds":0.002,...}
//
// Each line reaches the file in one append (O_APPEND, one write), so the shards of an array job
// may share one results file and a killed run leaves whole lines only. A rerun appends; the
// last line of an id is its current state.
#pragma once

#include <filesystem>
#include <mutex>
#include <string>

#include "base/status.h"
#include "pipeline/batch/shard.h"

namespace exvis::batch {

enum class ItemStatus { kDone, kSkipped, kFailed };

std::string_view status_name(ItemStatus status);  // "done", "skipped", "failed"

struct ItemResult {
  std::string id;
  int line = 0;  // in the manifest
  ItemStatus status = ItemStatus::kFailed;
  std::string output;   // the item's output file (the manifest's `output`)
  std::string error;    // kFailed: why
  double seconds = 0;   // wall-clock time of the item
};

std::string result_json_line(const ItemResult& result, const Shard& shard);

class ResultsLog {
 public:
  // Opens (creating, with its folder) `path` for appending.
  static StatusOr<ResultsLog> open(const std::filesystem::path& path);
  ResultsLog(ResultsLog&& other) noexcept;
  ResultsLog& operator=(ResultsLog&&) = delete;
  ResultsLog(const ResultsLog&) = delete;
  ~ResultsLog();

  // Thread-safe.
  Status append(const ItemResult& result, const Shard& shard);
  const std::filesystem::path& path() const { return path_; }

 private:
  ResultsLog(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::filesystem::path path_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace exvis::batch
