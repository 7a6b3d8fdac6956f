// Whole-file reads and all-or-nothing writes: a failed run never leaves a
// half-written output behind.
#pragma once

#include <string>

namespace upright {

// Throws std::runtime_error naming the path.
std::string read_file(const std::string& path);

// Writes `bytes` to a temporary file beside `path`, then renames it over
// `path`. Creates missing parent folders. Throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace upright
