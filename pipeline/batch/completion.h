// Completion records: a small JSON file beside an item's output saying which input and which
// configuration produced which files, with their checksums, so that a rerun can tell a complete
// output from a stale or damaged one by checking, not assuming.
//
//   out/0001.glb.done.json
//   {"id": "line_0001", "input_sha256": "3f..", "config_sha256": "9a..",
//    "files": [{"path": "out/0001.glb", "bytes": 48213, "sha256": "c1.."}], "exvis_version": "0.1.0"}
//
// The record is written atomically after every output file is in place (each written atomically
// by its sink), so after a kill at any moment an item either has a record that matches its files
// or is redone.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "base/status.h"

namespace exvis::batch {

struct CompletedFile {
  std::filesystem::path path;
  std::uintmax_t bytes = 0;
  std::string sha256;
};

struct Completion {
  std::string id;
  std::string input_sha256;
  std::string config_sha256;
  std::vector<CompletedFile> files;
};

// Where the record of `output` lives: "<output>.done.json".
std::filesystem::path completion_path(const std::filesystem::path& output);

// SHA-256 of an input: a file's bytes, or for a folder (OBJ frames) every regular file in it,
// sorted by name, as name and bytes.
StatusOr<std::string> input_checksum(const std::filesystem::path& input);

// Size and SHA-256 of a file that a run wrote.
StatusOr<CompletedFile> describe_file(const std::filesystem::path& path);

Status write_completion(const std::filesystem::path& record, const Completion& completion);

// Empty when `record` exists and says that `expected` (id, input and config checksums) is done
// and every file it lists is present with its size and checksum; otherwise why not, for the log:
// "no completion record", "the input changed", "out/0001.glb: checksum differs", ...
std::string check_completion(const std::filesystem::path& record, const Completion& expected);

}  // namespace exvis::batch
