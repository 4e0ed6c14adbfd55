#pragma once
// File output that never leaves a half-written file, shared by every library and the tools.
#include <string>

namespace cubeswarm {

/// Writes `content` to `path` via a temporary file in the same folder and a rename. Throws
/// std::runtime_error naming the path on failure (the temporary file is removed).
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace cubeswarm
