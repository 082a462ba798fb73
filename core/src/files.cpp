// Tabor core — atomic writes of result files (files.hpp).
#include "tabor/core/files.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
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

}  // namespace tabor
