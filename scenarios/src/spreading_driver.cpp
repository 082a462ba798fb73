// Spreading (SLS layer) driver: reads [scenario] kind = "spreading" and measures the final layer
// on the build plate with scenarios::measure_spreading (readouts.hpp). Writes
// OUT/spreading_map.json and the top-view height map OUT/spreading_height_map.png.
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

class SpreadingDriver final : public ScenarioDriver {
public:
    SpreadingDriver(const TableReader& t, const Scenario& sc) {
        r_.x_min_m = t.number("x_min_m");
        r_.x_max_m = t.number("x_max_m");
        if (!(r_.x_max_m > r_.x_min_m)) t.fail("x_max_m", fmt::format("a value > x_min_m = {:g}", r_.x_min_m), fmt::format("{:g}", r_.x_max_m));
        const Domain& d = sc.sim.domain;
        r_.y_min_m = t.number("y_min_m", d.lo.y);
        r_.y_max_m = t.number("y_max_m", d.hi.y);
        if (!(r_.y_max_m > r_.y_min_m)) t.fail("y_max_m", fmt::format("a value > y_min_m = {:g}", r_.y_min_m), fmt::format("{:g}", r_.y_max_m));
        r_.z_plate_m = t.number("z_plate_m");
        r_.layer_thickness_m = t.positive("layer_thickness_m");
        o_.cell_size_m = t.positive("cell_size_m");
        // periodic across the width by default when the region spans the periodic domain exactly
        const bool spans_y = d.periodic[1] && r_.y_min_m == d.lo.y && r_.y_max_m == d.hi.y;
        const bool spans_x = d.periodic[0] && r_.x_min_m == d.lo.x && r_.x_max_m == d.hi.x;
        o_.periodic_x = t.boolean("periodic_x", spans_x);
        o_.periodic_y = t.boolean("periodic_y", spans_y);
        const double rho0 = sc.sim.species.empty() ? 1140.0 : sc.sim.species.front().material.density_kg_m3;
        o_.solid_density_kg_m3 = t.positive("solid_density_kg_m3", rho0);
        o_.reference_packing_fraction = t.in_range("reference_packing_fraction", 0.0, true, 1.0, false, 0.46);
        o_.coverage_min_packing = t.in_range("coverage_min_packing", 0.0, true, 1.0, false, 0.05);
        const std::int64_t q = t.integer("quadrature_points", 12);
        if (q < 1 || q > 16) t.fail("quadrature_points", "an integer in [1, 16]", std::to_string(q));
        o_.quadrature_points = static_cast<int>(q);
        max_centre_z_ = t.number("max_centre_z_m", 1e300);
        figures_ = t.boolean("figures", true);
        t.finish();
    }
    std::string kind() const override { return "spreading"; }

    nlohmann::json readout(const RunData& run) const override {
        const Particles& p = run.scenario.sim.particles;
        std::vector<Vec3> x;
        std::vector<double> r, wv;
        const std::vector<double> weights = solid_volume_weights(run.scenario.sim);  // clump members: overlaps once
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p.x[i].z <= max_centre_z_) {
                x.push_back(p.x[i]);
                r.push_back(p.radius_m[i]);
                wv.push_back(weights[i]);
            }
        const scenarios::SpreadingReadout s = scenarios::measure_spreading(x, r, r_, o_, &wv);
        nlohmann::json j;
        j["spreading_ok"] = s.ok;
        if (!s.ok) j["spreading_failure"] = s.reason;
        j["packing_fraction_mean"] = s.packing_fraction_mean;
        j["packing_fraction_std"] = s.packing_fraction_std;
        j["packing_fraction_mean_covered"] = s.packing_fraction_mean_covered;
        j["surface_height_mean_m"] = s.surface_height_mean_m;
        j["roughness_ra_m"] = s.roughness_ra_m;
        j["roughness_sq_m"] = s.roughness_sq_m;
        j["coverage"] = s.coverage;
        j["empty_patch_count"] = s.empty_patch_count;
        j["empty_patch_largest_area_m2"] = s.empty_patch_largest_area_m2;
        j["empty_patch_mean_area_m2"] = s.empty_patch_mean_area_m2;
        j["deposited_mass_kg"] = s.deposited_mass_kg;
        j["nominal_layer_mass_kg"] = s.nominal_layer_mass_kg;
        j["deposited_mass_ratio"] = s.deposited_mass_ratio;
        j["layer_particles_touching"] = s.particles_touching;
        j["particles"] = p.size();
        j["spreading_cells"] = {s.nx, s.ny};
        nlohmann::json map = {{"x_min_m", r_.x_min_m}, {"x_max_m", r_.x_max_m}, {"y_min_m", r_.y_min_m}, {"y_max_m", r_.y_max_m},
                              {"z_plate_m", r_.z_plate_m}, {"layer_thickness_m", r_.layer_thickness_m},
                              {"nx", s.nx}, {"ny", s.ny}, {"cell_dx_m", s.cell_dx_m}, {"cell_dy_m", s.cell_dy_m},
                              {"index", "cell (ix, iy) is entry ix + nx * iy"},
                              {"surface_height_m", s.cell_surface_height_m}, {"packing_fraction", s.cell_packing_fraction},
                              {"covered", s.cell_covered}, {"coverage", s.coverage}, {"packing_fraction_mean", s.packing_fraction_mean},
                              {"roughness_sq_m", s.roughness_sq_m}, {"deposited_mass_ratio", s.deposited_mass_ratio}};
        detail::write_json(run.out_dir / "spreading_map.json", map);
        j["spreading_files"] = {{"map", "spreading_map.json"}};
        return j;
    }

    std::vector<FigureRequest> figures() const override {
        if (!figures_) return {};
        return {{"spreading_figure", "spreading", "spreading_height_map.png"}};
    }

private:
    scenarios::SpreadingRegion r_;
    scenarios::SpreadingOptions o_;
    double max_centre_z_ = 1e300;
    bool figures_ = true;
};

}  // namespace

std::unique_ptr<ScenarioDriver> make_spreading_driver(const TableReader& t, const Scenario& sc) {
    return std::make_unique<SpreadingDriver>(t, sc);
}

}  // namespace tabor::scenarios
