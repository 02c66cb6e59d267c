// Whole-file reads and atomic writes.
#include "base/file_util.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

namespace exvis {
namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temp = path;
  temp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return temp;
}

}  // namespace

StatusOr<std::string> read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return not_found("no such file " + quoted(path));
  if (std::filesystem::is_directory(path, ec)) {
    return invalid_input(quoted(path) + " is a folder, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return io_error("cannot open " + quoted(path) + ": " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return io_error("cannot read " + quoted(path));
  return buffer.str();
}

Status prepare_output(const std::filesystem::path& path) {
  std::error_code ec;
  if (path.empty()) return invalid_input("the output path is empty");
  if (std::filesystem::is_directory(path, ec)) {
    return invalid_input(path.string() + ": is a folder, expected a file name");
  }
  const std::filesystem::path folder = path.parent_path();
  if (folder.empty()) return ok_status();
  std::filesystem::create_directories(folder, ec);
  if (ec) return io_error(folder.string() + ": cannot create the output folder: " + ec.message());
  return ok_status();
}

Status write_file_atomically(const std::filesystem::path& path, std::string_view bytes,
                             Durability durability) {
  StatusOr<AtomicFile> file = AtomicFile::create(path);
  if (!file.ok()) return file.status();
  if (Status s = file->write(bytes); !s.ok()) return s;
  return file->commit(durability);
}

StatusOr<AtomicFile> AtomicFile::create(const std::filesystem::path& path) {
  std::filesystem::path temp = temporary_name(path);
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) {
    return io_error("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
  return AtomicFile(path, std::move(temp), file);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)), temp_(std::move(other.temp_)), file_(other.file_) {
  other.file_ = nullptr;
  other.temp_.clear();
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
  if (!temp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    temp_.clear();
  }
}

Status AtomicFile::write(const void* data, size_t size) {
  if (file_ == nullptr) return internal_error("write to a closed file " + quoted(path_));
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) {
    Status s = io_error("cannot write " + quoted(path_) + ": " + std::strerror(errno));
    discard();
    return s;
  }
  return ok_status();
}

Status AtomicFile::commit(Durability durability) {
  if (file_ == nullptr) return internal_error("commit of a closed file " + quoted(path_));
  bool good = std::fflush(file_) == 0 &&
              (durability == Durability::kAtomicOnly || ::fsync(::fileno(file_)) == 0);
  good = (std::fclose(file_) == 0) && good;
  file_ = nullptr;
  if (!good) {
    Status s = io_error("cannot write " + quoted(path_) + ": " + std::strerror(errno));
    discard();
    return s;
  }
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec) {
    Status s = io_error("cannot rename " + quoted(temp_) + " to " + quoted(path_) + ": " +
                        ec.message());
    discard();
    return s;
  }
  temp_.clear();
  return ok_status();
}

StatusOr<StagedFolder> StagedFolder::create(const std::filesystem::path& folder) {
  std::filesystem::path staging = folder;
  staging += ".tmp." + std::to_string(::getpid());
  std::error_code ec;
  std::filesystem::remove_all(staging, ec);
  if (!std::filesystem::create_directories(staging, ec) || ec) {
    return io_error("cannot create '" + staging.string() + "': " +
                    (ec ? ec.message() : std::string("it exists")));
  }
  return StagedFolder(folder, std::move(staging));
}

StagedFolder::StagedFolder(StagedFolder&& other) noexcept
    : folder_(std::move(other.folder_)), staging_(std::move(other.staging_)) {
  other.staging_.clear();
}

StagedFolder::~StagedFolder() {
  if (staging_.empty()) return;
  std::error_code ignored;
  std::filesystem::remove_all(staging_, ignored);
}

Status StagedFolder::commit() {
  std::error_code ec;
  std::filesystem::path old;
  if (std::filesystem::exists(folder_, ec)) {
    old = staging_;
    old += ".old";
    std::filesystem::remove_all(old, ec);
    std::filesystem::rename(folder_, old, ec);
    if (ec) return io_error("cannot move the old '" + folder_.string() + "' aside: " + ec.message());
  }
  std::filesystem::rename(staging_, folder_, ec);
  if (ec) {
    std::error_code ignored;
    if (!old.empty()) std::filesystem::rename(old, folder_, ignored);
    return io_error("cannot move '" + staging_.string() + "' into place as '" + folder_.string() +
                    "': " + ec.message());
  }
  staging_.clear();
  if (!old.empty()) std::filesystem::remove_all(old, ec);
  return ok_status();
}

}  // namespace exvis
