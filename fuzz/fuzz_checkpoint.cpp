// libFuzzer target: the checkpoint reader of `tabor run --restart`. The fuzzer mutates the
// payload; this target wraps it in a valid header and checksum (binary_io.hpp), because a
// checksum is not validation: every size, index and enum the payload holds must be checked
// against the input. The input is tests/fixtures/config_base.toml with 40 particles; an accepted
// checkpoint is run for 3 steps. Refusal is a CheckpointError or ConfigError (exit code 2); a
// failed run (exit code 1) is fine; anything else escaping is a finding.
//
// Seed: with TABOR_FUZZ_CHECKPOINT_SEED=FILE, the target writes the payload of a real checkpoint
// of that input to FILE when it starts (scripts/fuzz.sh puts it into the corpus).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_support.hpp"
#include "tabor/core/binary_io.hpp"
#include "tabor/core/config.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/scenarios/drivers.hpp"

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kOverrides = {"factories.0.count=40", "output.vtk=false"};

std::string input_file() { return std::string(TABOR_SOURCE_DIR) + "/tests/fixtures/config_base.toml"; }

/// The header of a real checkpoint of the input (magic, format name, version), before its
/// payload length.
std::vector<std::byte> g_header;

std::vector<std::byte> read_bytes(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::vector<std::byte> b(raw.size());
    if (!raw.empty()) std::memcpy(b.data(), raw.data(), raw.size());
    return b;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    auto sc = tabor::scenarios::load(input_file(), kOverrides);
    tabor::dem::RunOptions o;
    o.out_dir = tabor::fuzz::scratch_dir() / "seed_run";
    o.threads = 1;
    o.max_steps = 30;
    o.quiet = true;
    tabor::dem::run_scenario(*sc, o);
    const std::vector<std::byte> image = read_bytes(o.out_dir / "checkpoint.tabor");
    std::uint64_t flen = 0;
    std::memcpy(&flen, image.data() + 8, 8);
    const std::size_t header = 8 + 8 + static_cast<std::size_t>(flen) + 8;
    g_header.assign(image.begin(), image.begin() + static_cast<long>(header));
    if (const char* seed = std::getenv("TABOR_FUZZ_CHECKPOINT_SEED")) {
        std::ofstream f(seed, std::ios::binary);
        f.write(reinterpret_cast<const char*>(image.data() + header + 8), static_cast<std::streamsize>(image.size() - header - 16));
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::byte> image = g_header;
    const std::uint64_t plen = size;
    image.resize(g_header.size() + 8 + size + 8);
    std::memcpy(image.data() + g_header.size(), &plen, 8);
    if (size) std::memcpy(image.data() + g_header.size() + 8, data, size);
    const std::uint64_t h = tabor::fnv1a64(std::span<const std::byte>(image.data() + 8, image.size() - 16));
    std::memcpy(image.data() + image.size() - 8, &h, 8);
    const fs::path ckp = tabor::fuzz::scratch_dir() / "fuzz.tabor";
    {
        std::ofstream f(ckp, std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(image.data()), static_cast<std::streamsize>(image.size()));
    }
    auto sc = tabor::scenarios::load(input_file(), kOverrides);
    tabor::dem::RunOptions o;
    o.out_dir = tabor::fuzz::scratch_dir() / "restart";
    o.threads = 1;
    o.restart_file = ckp.string();
    o.max_steps = 3;
    o.quiet = true;
    try {
        tabor::dem::run_scenario(*sc, o);
    } catch (const tabor::CheckpointError&) {
    } catch (const tabor::ConfigError&) {
    }
    return 0;
}
