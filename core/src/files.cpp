// Tabor core — atomic writes of result files (files.hpp).
#include "tabor/core/files.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <csignal>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tabor {

void write_text_file_atomic(const std::filesystem::path& path, const std::string& text) {
    const std::string final_name = path.string();
    const std::string tmp = final_name + ".tmp." + std::to_string(::getpid());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot create " + tmp + ": " + std::strerror(errno));
    const char* p = text.data();
    std::size_t n = text.size();
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            const std::string e = std::strerror(errno);
            ::close(fd);
            ::unlink(tmp.c_str());
            throw std::runtime_error("writing " + tmp + " failed: " + e);
        }
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    if (::close(fd) != 0) {
        const std::string e = std::strerror(errno);
        ::unlink(tmp.c_str());
        throw std::runtime_error("closing " + tmp + " failed: " + e);
    }
    if (::rename(tmp.c_str(), final_name.c_str()) != 0) {
        const std::string e = std::strerror(errno);
        ::unlink(tmp.c_str());
        throw std::runtime_error("renaming " + tmp + " to " + final_name + " failed: " + e);
    }
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
    std::error_code ec;
    std::size_t removed = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        const auto at = name.rfind(".tmp.");
        if (at == std::string::npos || at == 0 || at + 5 == name.size()) continue;
        const std::string pid_text = name.substr(at + 5);
        if (pid_text.size() > 9 || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
        const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
        // another live process may be writing it; a dead one (ESRCH) left it behind
        if (pid != ::getpid() && !(::kill(pid, 0) != 0 && errno == ESRCH)) continue;
        std::error_code rm;
        if (e.is_regular_file(rm) && std::filesystem::remove(e.path(), rm)) ++removed;
    }
    return removed;
}

void AppendFile::open(const std::filesystem::path& path) {
    close();
    path_ = path.string();
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("cannot open " + path_ + " for appending: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
        const std::string e = std::strerror(errno);
        close();
        throw std::runtime_error("cannot stat " + path_ + ": " + e);
    }
    size_ = static_cast<long long>(st.st_size);
}

void AppendFile::append(const std::string& record) {
    if (fd_ < 0) throw std::runtime_error("appending to " + path_ + ": the file is not open");
    const char* p = record.data();
    std::size_t n = record.size();
    while (n > 0) {
        const ssize_t w = ::write(fd_, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            const std::string e = w < 0 ? std::strerror(errno) : "nothing written";
            // back to the last complete record (allowed on a full disk: it frees blocks)
            if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) { /* the error below is what matters */ }
            throw std::runtime_error("appending to " + path_ + " failed: " + e);
        }
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    size_ += static_cast<long long>(record.size());
}

void AppendFile::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

}  // namespace tabor
