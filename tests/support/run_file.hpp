// Test support: run a scenario file through the runner, and read a file back whole (for
// byte-for-byte comparisons of checkpoints, series and ParaView files).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tabor/dem/scenario.hpp"
#include "tabor/scenarios/drivers.hpp"

namespace tabor::test {

inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// `tabor run FILE --out OUT --threads N [--max-steps M] [--restart CKP] --quiet`, in process.
inline dem::RunResult run_file(const std::filesystem::path& file, const std::filesystem::path& out, int threads,
                               std::uint64_t max_steps = 0, const std::string& restart = "") {
    auto sc = scenarios::load(file.string());
    dem::RunOptions o;
    o.out_dir = out;
    o.threads = threads;
    o.max_steps = max_steps;
    o.restart_file = restart;
    o.quiet = true;
    return dem::run_scenario(*sc, o);
}

}  // namespace tabor::test
