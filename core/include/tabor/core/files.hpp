// Tabor core — writing result files so that a reader never sees a half-written one.
#pragma once

#include <filesystem>
#include <string>

namespace tabor {

/// Writes `text` to `path` atomically: a temporary file in the same directory (PATH.tmp.PID), then
/// rename(2). Throws std::runtime_error naming the file and the system error on any failure, and
/// removes the temporary file.
void write_text_file_atomic(const std::filesystem::path& path, const std::string& text);

/// Removes the temporary files `NAME.tmp.PID` in `dir` (not below it) that a killed process left:
/// those whose PID is no running process. Returns how many were removed. A missing dir is no error.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

/// A text file that grows by whole records (the rows of timeseries.csv). Each append is one
/// record; a failed or short write (a full disk) truncates the file back to its last complete
/// record and throws std::runtime_error naming the file and the system error, so a reader never
/// sees a partial line.
class AppendFile {
public:
    AppendFile() = default;
    AppendFile(const AppendFile&) = delete;
    AppendFile& operator=(const AppendFile&) = delete;
    ~AppendFile() { close(); }
    /// Opens an existing file for appending (throws if it cannot).
    void open(const std::filesystem::path& path);
    void append(const std::string& record);
    bool is_open() const { return fd_ >= 0; }
    void close();

private:
    int fd_ = -1;
    long long size_ = 0;
    std::string path_;
};

}  // namespace tabor
