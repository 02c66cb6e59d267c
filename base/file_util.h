// Whole-file reads and atomic writes: a failed or killed writer never leaves a half-written file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "base/status.h"

namespace exvis {

StatusOr<std::string> read_file(const std::filesystem::path& path);

// Checks an output file's path before it is written: creates the folders leading to it (a run
// may write into a fresh folder) and refuses a path that names an existing folder. The file
// itself is written atomically by the caller.
Status prepare_output(const std::filesystem::path& path);

// Whether a commit waits for the data to reach the disk (fsync) before the rename. kAtomicOnly
// still never shows a half-written file under the final name, but after a power cut the file
// may be missing or empty: for files that are checked before they are trusted (checksummed
// records), where a flush per file would serialise writers on the file system's journal.
enum class Durability { kSynced, kAtomicOnly };

// Writes `bytes` to a temporary file beside `path`, flushes it and renames it over `path`.
Status write_file_atomically(const std::filesystem::path& path, std::string_view bytes,
                             Durability durability = Durability::kSynced);

// A file that appears under its final name only when `commit()` succeeds. Until then the data go
// to "<name>.tmp.<pid>.<n>" in the same folder; the destructor removes an uncommitted temporary.
class AtomicFile {
 public:
  static StatusOr<AtomicFile> create(const std::filesystem::path& path);
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  ~AtomicFile();

  Status write(const void* data, size_t size);
  Status write(std::string_view text) { return write(text.data(), text.size()); }
  Status commit(Durability durability = Durability::kSynced);  // flush, fsync, rename

  const std::filesystem::path& path() const { return path_; }

 private:
  AtomicFile(std::filesystem::path path, std::filesystem::path temp, std::FILE* file)
      : path_(std::move(path)), temp_(std::move(temp)), file_(file) {}
  void discard();

  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
};

// A folder that appears under its final name only when `commit()` succeeds. Until then its files
// go to "<name>.tmp.<pid>" beside it; commit() moves an existing folder of that name aside,
// renames the staging folder into place and only then removes the old one (restoring it if the
// rename fails). The destructor removes an uncommitted staging folder.
class StagedFolder {
 public:
  static StatusOr<StagedFolder> create(const std::filesystem::path& folder);
  StagedFolder(StagedFolder&& other) noexcept;
  StagedFolder& operator=(StagedFolder&&) = delete;
  StagedFolder(const StagedFolder&) = delete;
  ~StagedFolder();

  const std::filesystem::path& path() const { return staging_; }  // where to write
  Status commit();

 private:
  StagedFolder(std::filesystem::path folder, std::filesystem::path staging)
      : folder_(std::move(folder)), staging_(std::move(staging)) {}
  std::filesystem::path folder_;
  std::filesystem::path staging_;  // empty once committed or moved from
};

}  // namespace exvis
