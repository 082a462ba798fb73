// The speed-quantile stop condition: Simulation::speed_quantile is the order
// statistic it says it is, and a stage that judges rest by it ends while a few particles still
// move, where a max_speed stage does not (the heap's runaway rollers, docs/performance.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "support/fixtures.hpp"
#include "support/run_file.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/dem/simulation.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {

std::filesystem::path temp_dir(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("tabor_test_speed_quantile_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

}  // namespace

// 100 free spheres, far apart, with speeds k mm/s (k = 1..100) in a shuffled order and along
// varied directions. Reference: the definition, the ⌈q n⌉-th smallest speed, so q = 0.98 gives
// 98 mm/s, q = 0.985 gives the 99th (⌈98.5⌉), q = 0.5 the 50th, q = 1 the largest (= max_speed)
// and q = 0.005 the smallest (⌈0.5⌉ = 1).
TEST(SpeedQuantile, IsTheOrderStatistic) {
    dem::Simulation sim;
    dem::Material pa6{"pa6", 3.4e9, 0.35, 1140.0};
    sim.species.push_back({"p", pa6, dem::SizeDistribution::mono(50e-6)});
    sim.domain.lo = {0.0, 0.0, 0.0};
    sim.domain.hi = {1e-2, 1e-2, 1e-2};
    sim.table = dem::InteractionTable({pa6}, {});
    sim.table.set_pair(0, 0, dem::Interaction{});
    std::vector<int> k(100);
    std::iota(k.begin(), k.end(), 1);
    std::shuffle(k.begin(), k.end(), std::mt19937(7));
    for (int i = 0; i < 100; ++i) {
        const double s = 1e-3 * k[static_cast<std::size_t>(i)];
        const double phi = 0.37 * i, c = std::cos(0.11 * i);
        const Vec3 dir{c * std::cos(phi), c * std::sin(phi), std::sin(0.11 * i)};
        sim.add_particle(0, 25e-6, {1e-3 + 8e-4 * (i % 10), 1e-3 + 8e-4 * (i / 10), 5e-3}, s * dir);
    }
    auto mm = [&](double q) { return sim.speed_quantile(q) * 1e3; };
    EXPECT_NEAR(mm(0.98), 98.0, 1e-12);
    EXPECT_NEAR(mm(0.985), 99.0, 1e-12);
    EXPECT_NEAR(mm(0.5), 50.0, 1e-12);
    EXPECT_NEAR(mm(0.005), 1.0, 1e-12);
    EXPECT_EQ(sim.speed_quantile(1.0), sim.max_speed());
    EXPECT_NEAR(mm(1.0), 100.0, 1e-12);
    EXPECT_THROW(sim.speed_quantile(0.0), std::invalid_argument);
    EXPECT_THROW(sim.speed_quantile(1.5), std::invalid_argument);
    dem::Simulation empty;
    EXPECT_EQ(empty.speed_quantile(0.5), 0.0);
}

// 19 spheres at rest and one moving at 0.1 m/s in a layer of its own (periodic in x, zero gravity,
// Hertz without adhesion: nothing ever touches). Stage 1 stops on max_speed below 5 mm/s and
// must run to its max_duration_s; stage 2 stops on the 0.9-quantile below 5 mm/s (the 18th of
// 20 speeds, 0) and must end on its first step. The records say which criterion ended each.
TEST(SpeedQuantile, StageEndsWhileAFewParticlesStillMove) {
    const auto dir = temp_dir("stage");
    const auto file = dir / "s.toml";
    std::ofstream(file) << tabor::test::fixture_text("speed_quantile.toml");
    const dem::RunResult r = test::run_file(file, dir / "out", 1);
    ASSERT_EQ(r.status, dem::RunStatus::finished) << r.message;
    nlohmann::json s;
    std::ifstream(dir / "out" / "summary.json") >> s;
    const auto& st = s.at("stages");
    ASSERT_EQ(st.size(), 2u);
    EXPECT_EQ(st[0].at("end_reason").get<std::string>().rfind("max_duration_s", 0), 0u) << st[0].dump();
    EXPECT_GT(st[0].at("steps").get<int>(), 1);
    EXPECT_EQ(st[1].at("end_reason").get<std::string>(), "speed quantile 0.9 <= 0.005 m/s");
    EXPECT_EQ(st[1].at("steps").get<int>(), 1);
    EXPECT_NEAR(s.at("final").at("max_speed_m_s").get<double>(), 0.1, 1e-12);  // the roller flew on untouched
    std::filesystem::remove_all(dir);
}
