// Fuzz support: an input of the file-reading targets is the file's text, optionally followed by a
// NUL byte and `--set` overrides, one per line. The text is written to a private temporary file
// (the readers take paths, as `tabor` does).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace tabor::fuzz {

struct FileInput {
    std::string text;
    std::vector<std::string> overrides;
};

inline FileInput split_input(const std::uint8_t* data, std::size_t size) {
    const std::string all(reinterpret_cast<const char*>(data), size);
    FileInput in;
    const auto nul = all.find('\0');
    in.text = all.substr(0, nul);
    if (nul == std::string::npos) return in;
    std::string cur;
    for (std::size_t k = nul + 1; k < all.size(); ++k) {
        if (all[k] == '\n') { in.overrides.push_back(cur); cur.clear(); }
        else cur += all[k];
    }
    if (!cur.empty()) in.overrides.push_back(cur);
    return in;
}

/// A folder of this process for the fuzz files (in memory where /dev/shm exists).
inline const std::filesystem::path& scratch_dir() {
    static const std::filesystem::path dir = [] {
        const std::filesystem::path shm = "/dev/shm";
        const std::filesystem::path root = std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
        const std::filesystem::path d = root / ("tabor_fuzz_" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

inline std::filesystem::path write_scratch(const std::string& name, const std::string& text) {
    const std::filesystem::path p = scratch_dir() / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
    return p;
}

}  // namespace tabor::fuzz
