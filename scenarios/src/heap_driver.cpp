// Heap (static angle of repose) driver: reads [scenario] kind = "heap" and measures the final
// particle state with scenarios::measure_heap (readouts.hpp). Writes OUT/heap_profile.json,
// OUT/heap_particles.csv and the side view OUT/heap_side_view.png (reports/scenario_figures.py).
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "driver_util.hpp"
#include "tabor/core/config.hpp"
#include "tabor/core/files.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/dem/scenario_driver.hpp"
#include "tabor/scenarios/readouts.hpp"
#include "tabor/dem/vtk_output.hpp"

namespace tabor::scenarios {

using namespace tabor;
using namespace tabor::dem;

namespace {

class HeapDriver final : public ScenarioDriver {
public:
    HeapDriver(const TableReader& t) {
        axis_x_ = t.number("axis_x_m");
        axis_y_ = t.number("axis_y_m");
        floor_z_ = t.number("floor_z_m");
        const std::int64_t s = t.integer("sectors", 8);
        if (s < 2 || s > 360) t.fail("sectors", "an integer in [2, 360]", std::to_string(s));
        o_.sectors = static_cast<int>(s);
        o_.sector_offset_rad = t.number("sector_offset_rad", 0.0);
        o_.radial_bin_m = t.non_negative("radial_bin_m", 0.0);
        o_.surface_cell_arc_m = t.number("surface_cell_arc_m", 0.0);
        o_.fit_low_fraction = t.in_range("fit_low_fraction", 0.0, false, 1.0, true, 0.2);
        o_.fit_high_fraction = t.in_range("fit_high_fraction", 0.0, true, 1.0, false, 0.8);
        if (!(o_.fit_high_fraction > o_.fit_low_fraction))
            t.fail("fit_high_fraction", fmt::format("a value > fit_low_fraction = {:g}", o_.fit_low_fraction),
                   fmt::format("{:g}", o_.fit_high_fraction));
        o_.base_level_m = t.optional_number("base_level_m");
        o_.base_outer_fraction = t.in_range("base_outer_fraction", 0.0, true, 1.0, true, 0.85);
        o_.max_centre_z_m = t.number("max_centre_z_m", 1e300);
        o_.max_radius_m = t.positive("max_radius_m", 1e300);
        const std::int64_t mp = t.integer("min_fit_points", 4);
        if (mp < 2) t.fail("min_fit_points", "an integer >= 2", std::to_string(mp));
        o_.min_fit_points = static_cast<int>(mp);
        o_.exclude_detached = t.boolean("exclude_detached", true);  // off: rollers on the floor count in the readout
        o_.touch_tolerance = t.in_range("touch_tolerance", 0.0, false, 0.5, false, 0.02);
        figures_ = t.boolean("figures", true);
        t.finish();
    }
    std::string kind() const override { return "heap"; }

    nlohmann::json readout(const RunData& run) const override {
        const Particles& p = run.scenario.sim.particles;
        const scenarios::HeapReadout r = scenarios::measure_heap(p.x, p.radius_m, axis_x_, axis_y_, floor_z_, o_);
        nlohmann::json j;
        j["heap_ok"] = r.ok;
        if (!r.ok) j["heap_failure"] = r.reason;
        auto num = [&](double v) { return r.ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
        j["angle_of_repose_deg"] = num(r.angle_of_repose_deg);
        j["angle_of_repose_std_deg"] = num(r.angle_of_repose_std_deg);
        j["heap_height_m"] = r.heap_height_m;
        j["heap_base_radius_m"] = num(r.heap_base_radius_m);
        j["heap_base_level_m"] = r.base_level_m;
        j["heap_base_level_estimated"] = r.base_level_estimated;
        j["heap_apex_z_m"] = r.apex_z_m;
        j["heap_fit_rms_residual_m"] = r.fit_rms_residual_m;
        j["heap_radial_bin_m"] = r.radial_bin_m;
        j["heap_valid_sectors"] = r.valid_sectors;
        j["particles"] = r.particles;
        j["heap_detached_particles"] = r.detached_particles;
        nlohmann::json angles = nlohmann::json::array();
        for (const auto& s : r.sectors) angles.push_back(s.valid ? nlohmann::json(s.angle_deg) : nlohmann::json(nullptr));
        j["heap_sector_angles_deg"] = angles;

        // Was the heap at rest when measured? The protocol's closing rest stages (those that stop
        // on kinetic energy or speed, after its last stage that does not) must have ended on their
        // criterion; one that ended at its max_duration_s did not see it met (none of the
        // quick heap's does). Reported, not judged: heap_ok is about the geometry.
        const Simulation& sim = run.scenario.sim;
        j["final_translational_kinetic_energy_j"] = sim.translational_kinetic_energy();
        j["final_max_speed_m_s"] = sim.max_speed();
        // the speed distribution: a few rollers on the floor can hold the energy and the top speed
        // while the heap body is at rest, which the quantiles show
        j["final_speed_quantiles_m_s"] = {{"0.5", sim.speed_quantile(0.5)}, {"0.9", sim.speed_quantile(0.9)},
                                          {"0.99", sim.speed_quantile(0.99)}};
        bool at_rest = true;
        int rest_stages = 0;
        nlohmann::json unmet = nlohmann::json::array();
        for (auto rec = run.stages.rbegin(); rec != run.stages.rend(); ++rec) {
            const auto it = std::find_if(run.scenario.stages.begin(), run.scenario.stages.end(), [&](const Stage& st) { return st.name == rec->name; });
            const bool rest = it != run.scenario.stages.end() && std::any_of(it->stop.begin(), it->stop.end(), [](const StopCondition& c) {
                return c.kind == StopCondition::Kind::kinetic_energy || c.kind == StopCondition::Kind::max_speed ||
                       c.kind == StopCondition::Kind::speed_quantile;
            });
            if (!rest) break;
            ++rest_stages;
            if (rec->end_reason.rfind("max_duration_s", 0) == 0) {
                at_rest = false;
                unmet.insert(unmet.begin(), rec->name);
            }
        }
        j["heap_rest_stages"] = rest_stages;
        j["heap_at_rest"] = rest_stages > 0 ? nlohmann::json(at_rest) : nlohmann::json(nullptr);  // null: no rest stage to judge by
        if (!unmet.empty()) j["heap_rest_unmet_stages"] = unmet;

        // profile file: per sector the plain "highest top per radial bin" points (for plotting;
        // the fit itself uses measure_heap's near-equal-area cells) and the fitted line
        const double w = r.radial_bin_m > 0 ? r.radial_bin_m : 1e-4;
        const int S = o_.sectors;
        std::vector<std::map<long, std::pair<double, double>>> top(static_cast<std::size_t>(S));
        std::string csv = "x_m,y_m,z_m,radius_m\n";
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec3& x = p.x[i];
            csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", x.x, x.y, x.z, p.radius_m[i]);
            if (x.z > o_.max_centre_z_m) continue;
            const double rho = std::hypot(x.x - axis_x_, x.y - axis_y_);
            if (rho > o_.max_radius_m) continue;
            double phi = std::atan2(x.y - axis_y_, x.x - axis_x_) - o_.sector_offset_rad;
            phi = std::fmod(phi, 2 * M_PI);
            if (phi < 0) phi += 2 * M_PI;
            const int s = std::min(S - 1, static_cast<int>(phi / (2 * M_PI / S)));
            const long b = static_cast<long>(std::floor(rho / w));
            auto& cell = top[static_cast<std::size_t>(s)][b];
            const double zt = x.z + p.radius_m[i];
            if (cell.second == 0.0 || zt > cell.second) cell = {rho, zt};
        }
        nlohmann::json sectors = nlohmann::json::array();
        for (int s = 0; s < S; ++s) {
            const auto& sec = r.sectors.empty() ? scenarios::HeapSector{} : r.sectors[static_cast<std::size_t>(s)];
            nlohmann::json pr = nlohmann::json::array(), pz = nlohmann::json::array();
            for (const auto& [b, v] : top[static_cast<std::size_t>(s)]) { pr.push_back(v.first); pz.push_back(v.second); }
            sectors.push_back({{"azimuth_start_rad", sec.azimuth_start_rad}, {"azimuth_end_rad", sec.azimuth_end_rad},
                               {"valid", sec.valid}, {"reason", sec.reason}, {"angle_deg", sec.angle_deg}, {"slope", sec.slope},
                               {"intercept_m", sec.intercept_m}, {"base_radius_m", sec.base_radius_m},
                               {"rms_residual_m", sec.rms_residual_m}, {"fit_points", sec.fit_points},
                               {"fit_rho_min_m", sec.fit_rho_min_m}, {"fit_rho_max_m", sec.fit_rho_max_m},
                               {"surface_rho_m", pr}, {"surface_top_z_m", pz}});
        }
        nlohmann::json prof = {{"axis_x_m", axis_x_}, {"axis_y_m", axis_y_}, {"floor_z_m", floor_z_},
                               {"base_level_m", r.base_level_m}, {"apex_z_m", r.apex_z_m}, {"heap_height_m", r.heap_height_m},
                               {"fit_low_fraction", o_.fit_low_fraction}, {"fit_high_fraction", o_.fit_high_fraction},
                               {"angle_of_repose_deg", r.angle_of_repose_deg}, {"angle_of_repose_std_deg", r.angle_of_repose_std_deg},
                               {"max_centre_z_m", o_.max_centre_z_m < 1e299 ? nlohmann::json(o_.max_centre_z_m) : nlohmann::json(nullptr)},
                               {"surface_points_note", "highest sphere top per radial bin (width heap_radial_bin_m) in each sector"},
                               {"sectors", sectors}};
        detail::write_json(run.out_dir / "heap_profile.json", prof);
        write_text_file_atomic(run.out_dir / "heap_particles.csv", csv);
        j["heap_files"] = {{"profile", "heap_profile.json"}, {"particles", "heap_particles.csv"}};
        return j;
    }

    std::vector<FigureRequest> figures() const override {
        if (!figures_) return {};
        return {{"heap_figure", "heap", "heap_side_view.png"}};
    }

private:
    double axis_x_ = 0, axis_y_ = 0, floor_z_ = 0;
    scenarios::HeapOptions o_;
    bool figures_ = true;
};

}  // namespace

std::unique_ptr<ScenarioDriver> make_heap_driver(const TableReader& t, const Scenario&) { return std::make_unique<HeapDriver>(t); }

}  // namespace tabor::scenarios
