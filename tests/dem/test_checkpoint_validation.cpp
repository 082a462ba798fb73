// A checksum says a checkpoint is as it was written, not that what was written makes sense: a
// crafted file with its checksum recomputed must be refused (CheckpointError, `tabor run
// --restart` exit 2) when any size, index or enum in it disagrees with the input or with the
// rest of the file. Before these checks, such files were read out of bounds (a neighbour index
// 0xFFFFFFF0: SIGSEGV in the force loop; a huge last CSR offset: a heap-buffer-overflow; short
// radius or velocity arrays: reads past their end), and `stage = 5` of a 1-stage input "finished
// 0 stages" with exit 0.
//
// Layout of the file and of its sections: core/include/tabor/core/binary_io.hpp; the order of
// the fields: write_checkpoint (dem/src/runner.cpp) and Simulation::save_state
// (dem/src/simulation_state.cpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/fixtures.hpp"
#include "support/run_file.hpp"
#include "tabor/core/binary_io.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/scenarios/drivers.hpp"

namespace fs = std::filesystem;
using namespace tabor;

namespace {

/// 200 particles (so that the neighbour list has pairs), stopped after 30 steps.
const std::vector<std::string> kOverrides = {"factories.0.count=200"};

fs::path make_checkpoint() {
    static const fs::path dir = [] {
        const fs::path d = fs::temp_directory_path() / ("tabor_test_ckp_validation_" + std::to_string(::getpid()));
        fs::remove_all(d);
        auto sc = scenarios::load(test::fixture_path("config_base.toml").string(), kOverrides);
        dem::RunOptions o;
        o.out_dir = d;
        o.threads = 1;
        o.max_steps = 30;
        o.quiet = true;
        const dem::RunResult r = dem::run_scenario(*sc, o);
        EXPECT_EQ(r.status, dem::RunStatus::step_limit) << r.message;
        return d;
    }();
    return dir / "checkpoint.tabor";
}

/// A checkpoint's bytes, with the means to find a section's fields, change them and make the
/// checksum and the lengths agree again.
struct Image {
    std::vector<std::byte> b;

    explicit Image(const fs::path& p) {
        std::ifstream f(p, std::ios::binary);
        std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        b.resize(raw.size());
        std::memcpy(b.data(), raw.data(), raw.size());
    }
    std::uint64_t u64(std::size_t at) const {
        std::uint64_t v;
        std::memcpy(&v, b.data() + at, 8);
        return v;
    }
    void set_u64(std::size_t at, std::uint64_t v) { std::memcpy(b.data() + at, &v, 8); }
    template <class T>
    void set(std::size_t at, T v) { std::memcpy(b.data() + at, &v, sizeof v); }

    std::size_t payload_length_at() const { return 8 + 8 + static_cast<std::size_t>(u64(8)) + 8; }

    /// Offset of the u64 body length of section `tag` (the body follows it).
    std::size_t section(const std::string& tag) const {
        std::vector<std::byte> needle(4 + 8 + tag.size());
        const char sect[4] = {'S', 'E', 'C', 'T'};
        std::memcpy(needle.data(), sect, 4);
        const std::uint64_t n = tag.size();
        std::memcpy(needle.data() + 4, &n, 8);
        std::memcpy(needle.data() + 12, tag.data(), tag.size());
        for (std::size_t k = 0; k + needle.size() <= b.size(); ++k)
            if (std::memcmp(b.data() + k, needle.data(), needle.size()) == 0) return k + needle.size();
        ADD_FAILURE() << "no section " << tag;
        return 0;
    }

    /// Offset of the count of the k-th vector (0-based) in a section body made of `skip` leading
    /// bytes and then vectors only.
    std::size_t vector_at(const std::string& tag, std::size_t skip, int k) const {
        std::size_t at = section(tag) + 8 + skip;
        for (int i = 0; i < k; ++i) at += 16 + static_cast<std::size_t>(u64(at) * u64(at + 8));
        return at;
    }

    /// Drops the last element of the vector whose count is at `at`, inside the nested sections
    /// `enclosing` (outermost first), keeping every length consistent.
    void shrink_vector(std::size_t at, const std::vector<std::string>& enclosing) {
        const std::uint64_t n = u64(at), elem = u64(at + 8);
        const std::size_t end = at + 16 + static_cast<std::size_t>(n * elem);
        std::vector<std::size_t> lengths;
        for (const auto& tag : enclosing) lengths.push_back(section(tag));
        b.erase(b.begin() + static_cast<long>(end - elem), b.begin() + static_cast<long>(end));
        set_u64(at, n - 1);
        for (std::size_t l : lengths) set_u64(l, u64(l) - elem);
        set_u64(payload_length_at(), u64(payload_length_at()) - elem);
    }

    /// Recomputes the checksum (binary_io.hpp: FNV-1a over every byte after the magic).
    void save(const fs::path& p) {
        const std::uint64_t h = fnv1a64(std::span<const std::byte>(b.data() + 8, b.size() - 16));
        set_u64(b.size() - 8, h);
        std::ofstream f(p, std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    }
};

/// Restarting the input from `ckp`: the refusal's message (empty when it was accepted).
std::string restart_refusal(const fs::path& ckp) {
    auto sc = scenarios::load(test::fixture_path("config_base.toml").string(), kOverrides);
    dem::RunOptions o;
    o.out_dir = ckp.parent_path() / "restarted";
    o.threads = 1;
    o.restart_file = ckp.string();
    o.max_steps = 5;
    o.quiet = true;
    try {
        dem::run_scenario(*sc, o);
    } catch (const CheckpointError& e) {
        return e.what();
    }
    return {};
}

fs::path crafted(const std::string& name) { return make_checkpoint().parent_path() / (name + ".tabor"); }

// Field offsets inside the sections (Simulation::save_state): "particles" is vectors only:
// id, species, radius, mass, inertia, inv_mass, inv_inertia, x, v, omega, force, torque.
// "neighbors" starts with skin and build count (16 bytes), then pi, pj, id_i, id_j, history,
// offsets, entries, x_ref, ids_ref.
constexpr int kSpecies = 1, kRadius = 2, kMass = 3, kVelocity = 8;
constexpr int kPi = 0, kOffsets = 5;

}  // namespace

TEST(CheckpointValidation, UntouchedCheckpointIsAccepted) {
    Image im(make_checkpoint());
    im.save(crafted("untouched"));
    EXPECT_EQ(restart_refusal(crafted("untouched")), "");
}

TEST(CheckpointValidation, NeighbourIndexOutOfRange) {
    Image im(make_checkpoint());
    const std::size_t at = im.vector_at("neighbors", 16, kPi);
    ASSERT_GT(im.u64(at), 0u) << "the bed must have neighbour pairs";
    im.set<std::uint32_t>(at + 16, 0xFFFFFFF0u);
    im.save(crafted("pi"));
    EXPECT_NE(restart_refusal(crafted("pi")).find("neighbour pair"), std::string::npos);
}

TEST(CheckpointValidation, HugeLastNeighbourOffset) {
    Image im(make_checkpoint());
    const std::size_t at = im.vector_at("neighbors", 16, kOffsets);
    const std::uint64_t n = im.u64(at);
    ASSERT_GT(n, 1u);
    im.set<std::uint32_t>(at + 16 + 4 * (n - 1), 0x7FFFFFFFu);
    im.save(crafted("offsets"));
    EXPECT_NE(restart_refusal(crafted("offsets")).find("offsets"), std::string::npos);
}

TEST(CheckpointValidation, ShortParticleArrays) {
    for (int k : {kRadius, kMass, kVelocity}) {
        Image im(make_checkpoint());
        im.shrink_vector(im.vector_at("particles", 0, k), {"simulation", "particles"});
        const fs::path p = crafted("short_" + std::to_string(k));
        im.save(p);
        EXPECT_NE(restart_refusal(p).find("inconsistent array sizes"), std::string::npos) << "vector " << k;
    }
}

TEST(CheckpointValidation, SpeciesIndexNotInTheInput) {
    for (std::int32_t s : {1000, -1}) {
        Image im(make_checkpoint());
        im.set<std::int32_t>(im.vector_at("particles", 0, kSpecies) + 16, s);
        const fs::path p = crafted("species_" + std::to_string(s));
        im.save(p);
        EXPECT_NE(restart_refusal(p).find("species index"), std::string::npos) << s;
    }
}

TEST(CheckpointValidation, StageBeyondTheInput) {
    Image im(make_checkpoint());
    im.set_u64(im.section("runner") + 8, 5);  // the first field of the runner section: the stage
    im.save(crafted("stage"));
    EXPECT_NE(restart_refusal(crafted("stage")).find("stage 5"), std::string::npos);
}
