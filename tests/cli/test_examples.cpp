// Every shipped example runs to exit code 0, in a reduced form: a user who is pointed to an
// example must not see it fail. The reduction keeps the example's tables, laws and stages and
// cuts its cost: DEM scenarios run each stage for a few microseconds with their fills cut to a few
// tens of particles and no VTK or figures; FEM presets run a coarse path (6 nominal steps per
// branch on a mesh 4x coarser). What is reduced is read from the example itself, so a new example
// is covered without editing this test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "support/cli_run.hpp"
#include "support/fixtures.hpp"

namespace fs = std::filesystem;
using Args = std::vector<std::string>;

namespace {

fs::path examples() { return fs::path(TABOR_SOURCE_DIR) / "examples"; }

std::vector<fs::path> example_files(const std::string& folder) {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(examples() / folder))
        if (e.path().extension() == ".toml") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

/// The reduced form of a DEM scenario: every stage 4 µs (particle counts, masses and fractions
/// of static fills cut to about 30 particles), no VTK, no figures.
Args reduced_scenario(const fs::path& file) {
    const toml::table t = toml::parse_file(file.string());
    Args a = {"--threads", "1", "--set", "output.vtk=false"};
    if (t.contains("scenario")) a.insert(a.end(), {"--set", "scenario.figures=false"});
    if (const auto* stages = t["stages"].as_array())
        for (std::size_t k = 0; k < stages->size(); ++k) a.insert(a.end(), {"--set", fmt::format("stages.{}.max_duration_s=4e-6", k)});
    if (const auto* factories = t["factories"].as_array())
        for (std::size_t k = 0; k < factories->size(); ++k) {
            const toml::table& f = *factories->get(k)->as_table();
            if (f["kind"].value_or(std::string()) != "static") continue;
            if (f.contains("count")) a.insert(a.end(), {"--set", fmt::format("factories.{}.count={}", k, std::min<std::int64_t>(30, f["count"].value_or(30)))});
            if (f.contains("mass_kg")) a.insert(a.end(), {"--set", fmt::format("factories.{}.mass_kg={:g}", k, 3e-9)});
            if (f.contains("solid_fraction")) a.insert(a.end(), {"--set", fmt::format("factories.{}.solid_fraction=0.005", k)});
        }
    return a;
}

void expect_runs(const Args& args, const std::string& what) {
    tabor::test::TaborLimits l;
    l.seconds = 300;
    const tabor::test::CommandResult r = tabor::test::run_tabor(args, l);
    EXPECT_EQ(r.signal, 0) << what << ": " << r.output;
    EXPECT_EQ(r.exit_code, 0) << what << ": " << r.output;
}

}  // namespace

TEST(Examples, DemScenarios) {
    const fs::path out = tabor::test::fresh_dir("examples_dem");
    int n = 0;
    for (const char* folder : {"demo", "heap", "uniaxial", "spreading"})
        for (const fs::path& f : example_files(folder)) {
            Args a = {"run", f.string(), "--quiet", "--out", (out / f.parent_path().filename() / f.stem()).string()};
            const Args r = reduced_scenario(f);
            a.insert(a.end(), r.begin(), r.end());
            expect_runs(a, f.string());
            ++n;
        }
    EXPECT_GE(n, 9) << "examples/ lost scenario files";
}

#ifdef TABOR_HAVE_FEM
// Each FEM preset on a coarse path. jkr_limit.toml traces the pull-off from inside the jump-out,
// so it gives no DEM table; its export then failed the whole run (exit 1 after the solve).
TEST(Examples, FemPresets) {
    const fs::path out = tabor::test::fresh_dir("examples_fem");
    int n = 0;
    for (const fs::path& f : example_files("fem")) {
        const bool patch3d = tabor::test::read_text(f).find("bonded_patch_3d") != std::string::npos;
        if (patch3d) {
            // the 3-D patch problem has no path and its own mesh keys: 2 edge levels (~15k dofs);
            // partial slip (no edge levels there): 1 patch level on an L/a = 8 block, 4 steps a branch
            const bool slip = tabor::test::read_text(f).find("partial_slip") != std::string::npos;
            if (slip)
                expect_runs({"fem", f.string(), "--quiet", "--out", (out / f.stem()).string(), "--set", "mesh.patch_refinements=1", "--set",
                             "mesh.block_size_over_radius=8", "--set", "partial_slip.steps_per_branch=4"},
                            f.string());
            else
                expect_runs({"fem", f.string(), "--quiet", "--out", (out / f.stem()).string(), "--set", "mesh.edge_refinements=2"}, f.string());
            EXPECT_TRUE(fs::exists(out / f.stem() / "fem_summary.json")) << f;
            ++n;
            continue;
        }
        Args a = {"fem", f.string(), "--quiet", "--out", (out / f.stem()).string(), "--set", "mesh.refinement_offset=-2"};
        const bool table = f.stem().string().rfind("tabulated_", 0) == 0;
        if (table) {
            // The tabulated_pa6_* presets start 20 z0 apart and go 6 Maugis units deep: on 6 steps
            // a branch their contact branch kept fewer than 2 points for the DEM table. Their own
            // reduced path: from 4 z0 apart to 2 Maugis units deep, 32 steps a branch (~13 s each).
            // Fewer steps (8–16) place μ = 0.75's jump-in up to 0.02 Maugis units below the traced
            // end of its contact branch, which the table refuses.
            for (const char* s : {"path.steps_per_branch=32", "path.delta_start_over_z0=-4", "path.delta_max_maugis=2"}) {
                a.push_back("--set");
                a.push_back(s);
            }
        } else {
            a.push_back("--set");
            a.push_back("path.steps_per_branch=6");
        }
        expect_runs(a, f.string());
        if (table) {
            EXPECT_TRUE(fs::exists(out / f.stem() / "tabulated_law.json")) << f << ": no DEM table written";
        }
        ++n;
    }
    EXPECT_GE(n, 5) << "examples/fem lost presets";
}
#endif
