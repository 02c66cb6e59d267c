// Shared-data lookup and temporary folders for tests.
#include "tests/support/test_data.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <system_error>

namespace exvis::testing {

std::optional<std::filesystem::path> shared_data_dir() {
  std::filesystem::path dir = EXVIS_SHARED_DATA_DIR;
  if (const char* env = std::getenv("EXVIS_SHARED_DATA")) dir = env;
  std::error_code ec;
  if (std::filesystem::is_directory(dir / "oracles", ec)) return dir;
  return std::nullopt;
}

std::string missing_data_message() {
  return std::string("shared data folder not found at '") + EXVIS_SHARED_DATA_DIR +
         "' (set EXVIS_SHARED_DATA to the folder with ravdess/ and oracles/)";
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("exvis_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace exvis::testing
