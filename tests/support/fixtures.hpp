// Test support: the scenario inputs shared by tests live in tests/fixtures/ (plain TOML files,
// readable and runnable with `tabor run`), not as strings in the test sources.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace tabor::test {

inline std::filesystem::path fixture_path(const std::string& name) {
    return std::filesystem::path(TABOR_SOURCE_DIR) / "tests" / "fixtures" / name;
}

/// The text of tests/fixtures/NAME; throws if it cannot be read (a test must not run on nothing).
inline std::string fixture_text(const std::string& name) {
    std::ifstream f(fixture_path(name), std::ios::binary);
    if (!f) throw std::runtime_error("cannot read test fixture " + fixture_path(name).string());
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// The text of any file ("" if it cannot be read): for messages.
inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace tabor::test
