// Where sinks write: checks an output path and creates its folder.
#pragma once

#include <filesystem>

#include "base/status.h"

namespace exvis::sink {

// Creates the folders leading to `path` (a run may write into a fresh folder) and refuses a path
// that names an existing folder. The file itself is written atomically by the caller.
Status prepare_output(const std::filesystem::path& path);

}  // namespace exvis::sink
