// Where sinks write: checks an output path and creates its folder.
#include "modules/sink/output_path.h"

#include <system_error>

namespace exvis::sink {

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

}  // namespace exvis::sink
