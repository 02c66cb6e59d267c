// Completion records beside batch outputs, and the checksums they hold.
#include "pipeline/batch/completion.h"

#include <algorithm>
#include <system_error>

#include <nlohmann/json.hpp>

#include "base/file_util.h"
#include "base/sha256.h"

namespace exvis::batch {

namespace fs = std::filesystem;

fs::path completion_path(const fs::path& output) {
  fs::path record = output;
  record += ".done.json";
  return record;
}

StatusOr<std::string> input_checksum(const fs::path& input) {
  std::error_code ec;
  if (!fs::is_directory(input, ec)) return sha256_file(input);
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(input, ec)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  if (ec) return io_error(input.string() + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  Sha256 hash;
  for (const fs::path& file : files) {
    StatusOr<std::string> bytes = read_file(file);
    if (!bytes.ok()) return bytes.status();
    const std::string name = file.filename().string();
    hash.update(name.data(), name.size() + 1);  // with the terminating NUL: names are delimited
    const std::string size = std::to_string(bytes->size()) + ":";
    hash.update(size);
    hash.update(*bytes);
  }
  return hash.hex_digest();
}

StatusOr<CompletedFile> describe_file(const fs::path& path) {
  StatusOr<std::string> sha = sha256_file(path);  // streamed: outputs can be large
  if (!sha.ok()) return sha.status();
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) return io_error("cannot read the size of " + path.string() + ": " + ec.message());
  return CompletedFile{path, bytes, *sha};
}

namespace {

// Files are recorded relative to the record's folder, so that a rerun from another working
// folder, or of a moved output tree, still finds them.
fs::path absolute_normal(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

}  // namespace

Status write_completion(const fs::path& record, const Completion& completion) {
  const fs::path folder = absolute_normal(record).parent_path();
  nlohmann::json files = nlohmann::json::array();
  for (const CompletedFile& f : completion.files) {
    const fs::path relative = absolute_normal(f.path).lexically_relative(folder);
    files.push_back({{"path", relative.empty() ? f.path.string() : relative.string()},
                     {"bytes", f.bytes},
                     {"sha256", f.sha256}});
  }
  nlohmann::json doc = {{"id", completion.id},
                        {"input_sha256", completion.input_sha256},
                        {"config_sha256", completion.config_sha256},
                        {"files", std::move(files)},
                        {"exvis_version", EXVIS_VERSION}};
  // Atomic (a kill leaves the old record or the new one) but not flushed to the disk: a record
  // is trusted only after its files' checksums are checked, so losing it or its files in a power
  // cut makes a rerun redo the item, never skip a damaged one; and a flush per item would
  // serialise the workers on the file system's journal.
  return write_file_atomically(record, doc.dump() + "\n", Durability::kAtomicOnly);
}

std::string check_completion(const fs::path& record, const Completion& expected) {
  std::error_code ec;
  if (!fs::exists(record, ec)) return "no completion record";
  StatusOr<std::string> text = read_file(record);
  if (!text.ok()) return text.status().message();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(*text);
    if (doc.value("id", std::string()) != expected.id) return record.string() + ": records another item";
    if (doc.value("input_sha256", std::string()) != expected.input_sha256) return "the input changed";
    if (doc.value("config_sha256", std::string()) != expected.config_sha256) {
      return "the configuration changed";
    }
    const nlohmann::json& files = doc.at("files");
    if (!files.is_array() || files.empty()) return record.string() + ": lists no files";
    for (const nlohmann::json& f : files) {
      const fs::path path = record.parent_path() / f.at("path").get<std::string>();
      if (!fs::is_regular_file(path, ec)) return path.string() + ": missing";
      const std::uintmax_t size = fs::file_size(path, ec);
      if (ec || size != f.at("bytes").get<std::uintmax_t>()) return path.string() + ": size differs";
      StatusOr<std::string> sha = sha256_file(path);
      if (!sha.ok()) return sha.status().message();
      if (*sha != f.at("sha256").get<std::string>()) return path.string() + ": checksum differs";
    }
  } catch (const nlohmann::json::exception& e) {
    return record.string() + ": unreadable completion record: " + e.what();
  }
  return {};
}

}  // namespace exvis::batch
