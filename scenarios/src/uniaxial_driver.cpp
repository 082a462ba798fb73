// Uniaxial (unconfined compression) driver: reads [scenario] kind = "uniaxial"; the readout uses
// the timeseries rows (lid force and position) of the named stages and scenarios::measure_uniaxial
// (readouts.hpp). Writes OUT/uniaxial_curve.json and OUT/uniaxial_force_displacement.png.
#include <cmath>

#include <fmt/format.h>

#include "driver_util.hpp"
#include "tabor/core/config.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/dem/scenario_driver.hpp"
#include "tabor/scenarios/readouts.hpp"

namespace tabor::scenarios {

using namespace tabor;
using namespace tabor::dem;

namespace {

class UniaxialDriver final : public ScenarioDriver {
public:
    UniaxialDriver(const TableReader& t, const Scenario& sc) {
        lid_ = detail::geometry_index(t, sc, "lid", "lid");
        const auto* disk = dynamic_cast<const Disk*>(sc.sim.geometries[static_cast<std::size_t>(lid_)].get());
        if (!disk) t.fail("lid", "a geometry of kind \"disk\"", "\"" + sc.sim.geometries[static_cast<std::size_t>(lid_)]->name() + "\"");
        n_ = disk->normal();  // points into the bed; compressive force = -F.n
        base_ = detail::geometry_index(t, sc, "base", "base");
        compact_ = detail::stage_index(t, sc, "compaction_stage", "compact");
        unconfined_ = detail::stage_index(t, sc, "unconfined_stage", "unconfined");
        if (t.has("area_m2")) {
            area_ = t.positive("area_m2");
        } else {
            std::string mould_name;
            if (t.has("mould")) mould_name = t.string("mould");
            const HalfCylinder* h = nullptr;
            for (const auto& g : sc.sim.geometries)
                if (auto* c = dynamic_cast<const HalfCylinder*>(g.get()); c && (mould_name.empty() || g->name() == mould_name)) { h = c; break; }
            if (!h) t.fail(t.has("mould") ? "mould" : "area_m2", "a half_cylinder geometry (the mould: its radius gives the bed cross-section) or area_m2",
                           t.has("mould") ? "\"" + mould_name + "\"" : "nothing");
            area_ = M_PI * h->radius() * h->radius();
        }
        o_.median_window = static_cast<int>(t.integer("median_window", 0));
        o_.band_rel = t.positive("band_rel", o_.band_rel);
        o_.min_length_fraction = t.in_range("min_length_fraction", 0.0, true, 1.0, false, o_.min_length_fraction);
        o_.max_relative_change = t.positive("max_relative_change", o_.max_relative_change);
        o_.peak_margin_rel = t.positive("peak_margin_rel", o_.peak_margin_rel);
        figures_ = t.boolean("figures", true);
        t.finish();
    }
    std::string kind() const override { return "uniaxial"; }

    nlohmann::json readout(const RunData& run) const override {
        const std::string lid = run.scenario.sim.geometries[static_cast<std::size_t>(lid_)]->name();
        const std::string base = run.scenario.sim.geometries[static_cast<std::size_t>(base_)]->name();
        const std::size_t cs = run.column("stage");
        const std::size_t fx = run.column(lid + "_force_x_n"), px = run.column(lid + "_position_x_m");
        const std::size_t bx = run.column(base + "_position_x_m");
        auto vec = [](const std::vector<double>& r, std::size_t k) { return Vec3{r[k], r[k + 1], r[k + 2]}; };
        nlohmann::json j;
        j["bed_cross_section_m2"] = area_;
        const Particles& p = run.scenario.sim.particles;
        const double vs = solid_volume_m3(run.scenario.sim);  // a clump's union volume counted once
        const std::size_t clumps = run.scenario.sim.clumps.size();
        std::size_t members = 0;
        for (const Clump& c : run.scenario.sim.clumps) members += c.count;
        j["particles"] = p.size() - members + clumps;  // bodies: free spheres + clumps
        if (clumps) j["member_spheres"] = p.size();
        j["solid_volume_m3"] = vs;

        // consolidation: the last row of the compaction stage
        const std::vector<double>* last = nullptr;
        for (const auto& r : run.rows)
            if (r[cs] == compact_) last = &r;
        if (last) {
            const double stress = -dot(vec(*last, fx), n_) / area_;
            const double h = dot(vec(*last, px) - vec(*last, bx), -n_);
            j["consolidation_stress_pa"] = stress;
            j["bed_height_at_consolidation_m"] = h;
            j["porosity_at_consolidation"] = h > 0 ? nlohmann::json(1.0 - vs / (area_ * h)) : nlohmann::json(nullptr);
        } else {
            j["consolidation_stress_pa"] = nullptr;
            j["porosity_at_consolidation"] = nullptr;
        }

        // unconfined compression curve
        std::vector<double> x, f;
        Vec3 p0{};
        for (const auto& r : run.rows) {
            if (r[cs] != unconfined_) continue;
            if (x.empty()) p0 = vec(r, px);
            x.push_back(dot(vec(r, px) - p0, n_));
            f.push_back(-dot(vec(r, fx), n_));
        }
        for (std::size_t k = 1; k < x.size(); ++k) x[k] = std::max(x[k], x[k - 1]);  // guard rounding
        const scenarios::UniaxialReadout u = scenarios::measure_uniaxial(x, f, area_, o_);
        j["plateau_found"] = u.plateau_found;
        if (!u.plateau_found) j["plateau_failure"] = u.reason;
        j["unconfined_yield_strength_pa"] = u.plateau_found ? nlohmann::json(u.unconfined_yield_strength_pa) : nlohmann::json(nullptr);
        j["peak_strength_pa"] = u.peak_strength_pa ? nlohmann::json(*u.peak_strength_pa) : nlohmann::json(nullptr);
        j["plateau_force_mean_n"] = u.plateau_force_mean_n;
        j["plateau_force_std_n"] = u.plateau_force_std_n;
        j["plateau_start_m"] = u.plateau_start_m;
        j["plateau_end_m"] = u.plateau_end_m;
        j["plateau_end_cause"] = u.plateau_end_cause;
        j["unconfined_points"] = u.points;
        j["unconfined_lid_travel_m"] = x.empty() ? 0.0 : x.back();
        if (last && j["consolidation_stress_pa"].is_number() && u.plateau_found && u.unconfined_yield_strength_pa > 0)
            j["flow_function_ffc"] = j["consolidation_stress_pa"].get<double>() / u.unconfined_yield_strength_pa;

        const std::vector<double> fs = x.empty() ? std::vector<double>{} : scenarios::moving_median(f, std::max(1, u.median_window));
        nlohmann::json curve = {{"lid", lid}, {"area_m2", area_}, {"displacement_m", x}, {"force_n", f}, {"smoothed_force_n", fs},
                                {"median_window", u.median_window}, {"plateau_found", u.plateau_found},
                                {"plateau_first_index", u.plateau_first_index}, {"plateau_last_index", u.plateau_last_index},
                                {"plateau_start_m", u.plateau_start_m}, {"plateau_end_m", u.plateau_end_m},
                                {"plateau_force_mean_n", u.plateau_force_mean_n}, {"band_rel", o_.band_rel},
                                {"peak_force_n", u.peak_force_n ? nlohmann::json(*u.peak_force_n) : nlohmann::json(nullptr)},
                                {"peak_displacement_m", u.peak_displacement_m ? nlohmann::json(*u.peak_displacement_m) : nlohmann::json(nullptr)},
                                {"unconfined_yield_strength_pa", j["unconfined_yield_strength_pa"]},
                                {"consolidation_stress_pa", j["consolidation_stress_pa"]}};
        detail::write_json(run.out_dir / "uniaxial_curve.json", curve);
        j["uniaxial_files"] = {{"curve", "uniaxial_curve.json"}};
        return j;
    }

    std::vector<FigureRequest> figures() const override {
        if (!figures_) return {};
        return {{"uniaxial_figure", "uniaxial", "uniaxial_force_displacement.png"}};
    }

private:
    int lid_ = 0, base_ = 0, compact_ = 0, unconfined_ = 0;
    Vec3 n_{0, 0, -1};
    double area_ = 0.0;
    scenarios::UniaxialOptions o_;
    bool figures_ = true;
};

}  // namespace

std::unique_ptr<ScenarioDriver> make_uniaxial_driver(const TableReader& t, const Scenario& sc) {
    return std::make_unique<UniaxialDriver>(t, sc);
}

}  // namespace tabor::scenarios
