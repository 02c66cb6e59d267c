// Where tests find the shared real recordings and peer oracles, and small helpers to load them.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace exvis::testing {

// The shared data folder (RAVDESS takes, oracles, mesh), or nullopt when it is absent; tests
// that need it call GTEST_SKIP() with the message from missing_data_message().
std::optional<std::filesystem::path> shared_data_dir();
std::string missing_data_message();

// A fresh empty temporary folder for one test, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace exvis::testing
