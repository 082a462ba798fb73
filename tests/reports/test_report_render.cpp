// Tests of reports/render_report.py (the renderer behind `tabor report DIR`): a synthetic run
// directory (summary.json, timeseries.csv, a particle snapshot written by the real VTU writer)
// is rendered with Debian's /usr/bin/python3 and the report is checked for its key content.
// The tests are skipped (not failed) where /usr/bin/python3 with numpy and matplotlib is absent.
#include "tabor/dem/vtk_output.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace tabor;
using namespace tabor::dem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void spit(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << "cannot write " << p;
}

/// Exit status of a shell command (-1 if it did not exit normally).
int run(const std::string& cmd) {
    const int rc = std::system(cmd.c_str());
    return (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
}

bool have_python_stack() {
    static const int rc = run("/usr/bin/python3 -c 'import numpy, matplotlib' >/dev/null 2>&1");
    return rc == 0;
}

std::string render_cmd(const fs::path& dir, const fs::path& log) {
    return "/usr/bin/python3 '" + (fs::path(TABOR_SOURCE_DIR) / "reports" / "render_report.py").string() + "' '" +
           dir.string() + "' >'" + log.string() + "' 2>&1";
}

class ReportRender : public ::testing::Test {
protected:
    void SetUp() override {
        // scripts/install_deps.sh installs python3-numpy and python3-matplotlib: their absence is a set-up error
        ASSERT_TRUE(have_python_stack()) << "/usr/bin/python3 with numpy and matplotlib not available (run scripts/install_deps.sh)";
        dir_ = fs::temp_directory_path() /
               ("tabor_report_test_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        // Kept on failure, or always with TABOR_KEEP_TEST_DIRS=1 (to look at the report).
        if (!dir_.empty() && !HasFailure() && !std::getenv("TABOR_KEEP_TEST_DIRS")) fs::remove_all(dir_);
    }
    fs::path dir_;
};

// Two stages, a plate that carries force, a lid that moves but carries none, particles added
// mid-run, and a summary key the renderer does not know about.
const char* kSummary = R"({
  "tabor_version": "0.1.0",
  "status": "finished",
  "scenario": "synthetic_heap_xyz",
  "input_file": "synthetic.toml",
  "inputs": {"run": {"name": "synthetic_heap_xyz", "seed": 3},
             "domain": {"min_m": [0.0, 0.0, 0.0], "max_m": [1e-3, 1e-3, 2e-3], "periodic": [false, false, false]}},
  "restarted_from": "",
  "threads": 1,
  "seed": 3,
  "time_step_s": 1e-8,
  "rayleigh_time_step_s": 4e-8,
  "time_step_fraction_of_rayleigh": 0.25,
  "steps": 400,
  "simulated_time_s": 4e-6,
  "wall_time_s": 0.5,
  "particle_steps_per_second": 2400.0,
  "neighbour_list_builds": 2,
  "angle_of_repose_deg": 31.25,
  "stages": [
    {"name": "fill_stage_abc", "end_reason": "max_duration_s = 2e-06 s reached", "start_time_s": 0.0, "end_time_s": 2e-6, "steps": 200},
    {"name": "settle_stage_def", "end_reason": "kinetic energy below 1e-14 J", "start_time_s": 2e-6, "end_time_s": 4e-6, "steps": 200}
  ],
  "final": {"particles": 3, "total_mass_kg": 1e-9, "kinetic_energy_j": 1e-15, "max_speed_m_s": 1e-4,
            "pair_contacts": 2, "wall_contacts": 1, "contacts_per_particle": 1.3333, "bed_top_z_m": 3e-4,
            "geometries": {"plate": {"force_n": [0.0, 0.0, -1e-8], "position_m": [0.0, 0.0, 0.0]},
                           "lid": {"force_n": [0.0, 0.0, 0.0], "position_m": [0.0, 0.0, 1.5e-3]}}},
  "factories": {"fill": {"created": 3, "created_mass_kg": 1e-9}},
  "files": {"timeseries": "timeseries.csv", "paraview": "particles.pvd", "checkpoint": "checkpoint.tabor"}
}
)";

std::string synthetic_timeseries() {
    std::string s =
        "time_s,step,stage,particles,kinetic_energy_j,max_speed_m_s,pair_contacts,wall_contacts,"
        "plate_force_x_n,plate_force_y_n,plate_force_z_n,plate_position_x_m,plate_position_y_m,plate_position_z_m,"
        "lid_force_x_n,lid_force_y_n,lid_force_z_n,lid_position_x_m,lid_position_y_m,lid_position_z_m\n";
    for (int k = 0; k <= 40; ++k) {
        const double t = k * 1e-7;
        const int stage = k <= 20 ? 0 : 1;
        const int particles = k < 10 ? 2 : 3;
        const double ke = 1e-10 / (1.0 + k * k);
        std::ostringstream row;
        row.precision(17);
        row << t << "," << 10 * k << "," << stage << "," << particles << "," << ke << "," << 0.01 / (1 + k) << ","
            << (k > 15 ? 2 : 0) << "," << (k > 10 ? 1 : 0) << ","
            << 0.0 << "," << 0.0 << "," << (k > 10 ? -1e-8 : 0.0) << ",0,0,0,"
            << "0,0,0,0,0," << 2e-3 - k * 1.25e-5 << "\n";
        s += row.str();
    }
    return s;
}

void write_snapshot(const fs::path& dir) {
    fs::create_directories(dir / "vtk");
    const std::vector<Vec3> x = {{2e-4, 5e-4, 1e-4}, {4e-4, 5e-4, 1e-4}, {3e-4, 5e-4, 2.5e-4}};
    const std::vector<double> r = {1e-4, 1e-4, 5e-5};
    const std::vector<Vec3> v = {{0, 0, 0}, {0, 0, -1e-4}, {1e-5, 0, 0}};
    VtkPointData pd;
    pd.scalars.push_back({"radius_m", r});
    pd.vectors.push_back({"velocity_m_s", v});
    write_particles_vtu(dir / "vtk" / "particles_000000.vtu", x, pd);
    PvdSeries pvd(dir / "particles.pvd");
    pvd.add(4e-6, dir / "vtk" / "particles_000000.vtu");
}

}  // namespace

TEST_F(ReportRender, RendersSyntheticRun) {
    spit(dir_ / "summary.json", kSummary);
    spit(dir_ / "timeseries.csv", synthetic_timeseries());
    write_snapshot(dir_);
    const fs::path log = dir_ / "render.log";
    ASSERT_EQ(run(render_cmd(dir_, log)), 0) << slurp(log);

    ASSERT_TRUE(fs::exists(dir_ / "report.html")) << slurp(log);
    const std::string html = slurp(dir_ / "report.html");
    EXPECT_NE(html.find("synthetic_heap_xyz"), std::string::npos);
    EXPECT_NE(html.find("fill_stage_abc"), std::string::npos);
    EXPECT_NE(html.find("settle_stage_def"), std::string::npos);
    EXPECT_NE(html.find("angle_of_repose_deg"), std::string::npos) << "unknown scalar keys go to the observables table";
    EXPECT_NE(html.find("31.25"), std::string::npos);
    EXPECT_EQ(html.find("Report warnings"), std::string::npos) << "the renderer hit a problem:\n" << slurp(log);

    int pngs = 0;
    for (const auto& e : fs::directory_iterator(dir_ / "figures"))
        if (e.path().extension() == ".png" && fs::file_size(e.path()) > 1000) ++pngs;
    EXPECT_GE(pngs, 1);
    EXPECT_TRUE(fs::exists(dir_ / "figures" / "kinetic_energy.png"));
    EXPECT_TRUE(fs::exists(dir_ / "figures" / "contacts.png"));
    EXPECT_TRUE(fs::exists(dir_ / "figures" / "particles.png")) << "the particle count changes";
    EXPECT_TRUE(fs::exists(dir_ / "figures" / "geometry_plate.png"));
    EXPECT_FALSE(fs::exists(dir_ / "figures" / "geometry_lid.png")) << "the lid carries no force";
    EXPECT_TRUE(fs::exists(dir_ / "figures" / "side_view.png")) << slurp(log);
}

TEST_F(ReportRender, RendersWithoutTimeseriesOrSnapshots) {
    spit(dir_ / "summary.json", kSummary);
    const fs::path log = dir_ / "render.log";
    ASSERT_EQ(run(render_cmd(dir_, log)), 0) << slurp(log);
    const std::string html = slurp(dir_ / "report.html");
    EXPECT_NE(html.find("synthetic_heap_xyz"), std::string::npos);
    EXPECT_NE(html.find("settle_stage_def"), std::string::npos);
}

TEST_F(ReportRender, MissingSummaryExitsNonZero) {
    spit(dir_ / "timeseries.csv", synthetic_timeseries());
    const fs::path log = dir_ / "render.log";
    EXPECT_NE(run(render_cmd(dir_, log)), 0);
    EXPECT_NE(slurp(log).find("summary.json"), std::string::npos) << "the message names the missing file";
    EXPECT_FALSE(fs::exists(dir_ / "report.html"));
}
