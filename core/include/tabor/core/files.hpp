// Tabor core — writing result files so that a reader never sees a half-written one.
#pragma once

#include <filesystem>
#include <string>

namespace tabor {

/// Writes `text` to `path` atomically: a temporary file in the same directory (PATH.tmp.PID), then
/// rename(2). Throws std::runtime_error naming the file and the system error on any failure, and
/// removes the temporary file.
void write_text_file_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace tabor
