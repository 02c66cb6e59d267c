// The results file of a batch: whole JSON lines appended with one write each.
#include "pipeline/batch/results.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <system_error>

#include <nlohmann/json.hpp>

namespace exvis::batch {

namespace fs = std::filesystem;

std::string_view status_name(ItemStatus status) {
  switch (status) {
    case ItemStatus::kDone: return "done";
    case ItemStatus::kSkipped: return "skipped";
    case ItemStatus::kFailed: return "failed";
  }
  return "failed";
}

std::string result_json_line(const ItemResult& r, const Shard& shard) {
  nlohmann::json line = {{"id", r.id},
                         {"status", status_name(r.status)},
                         {"output", r.output},
                         {"error", r.error},
                         {"seconds", std::round(r.seconds * 1e4) / 1e4},
                         {"line", r.line},
                         {"shard", shard.text()}};
  // Replace rather than throw on bytes that are not UTF-8 (a file name in an error message).
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

StatusOr<ResultsLog> ResultsLog::open(const fs::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return io_error(path.string() + ": cannot open the results file: " + std::strerror(errno));
  return ResultsLog(path, fd);
}

ResultsLog::ResultsLog(ResultsLog&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

ResultsLog::~ResultsLog() {
  if (fd_ >= 0) ::close(fd_);
}

Status ResultsLog::append(const ItemResult& result, const Shard& shard) {
  const std::string line = result_json_line(result, shard);
  std::lock_guard<std::mutex> lock(mutex_);
  const ssize_t written = ::write(fd_, line.data(), line.size());
  if (written != static_cast<ssize_t>(line.size())) {
    return io_error(path_.string() + ": cannot append to the results file: " +
                    (written < 0 ? std::strerror(errno) : "short write"));
  }
  return ok_status();
}

}  // namespace exvis::batch
