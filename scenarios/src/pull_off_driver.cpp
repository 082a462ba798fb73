// Pull-off (colloidal-probe) driver: reads [scenario] kind = "pull_off"; the readout uses the
// timeseries rows (probe force and position) of the load and pull stages and
// scenarios::measure_pull_off (readouts.hpp). Writes OUT/pull_off_curve.json.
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

class PullOffDriver final : public ScenarioDriver {
public:
    PullOffDriver(const TableReader& t, const Scenario& sc) {
        probe_ = detail::geometry_index(t, sc, "probe", "probe");
        const std::string probe = sc.sim.geometries[static_cast<std::size_t>(probe_)]->name();
        const auto* disk = dynamic_cast<const Disk*>(sc.sim.geometries[static_cast<std::size_t>(probe_)].get());
        if (!disk) t.fail("probe", "a geometry of kind \"disk\" (the probe flat)", "\"" + probe + "\"");
        n_ = disk->normal();  // points towards the particle; compressive force = -F.n
        load_ = detail::stage_index(t, sc, "load_stage", "load");
        pull_ = detail::stage_index(t, sc, "pull_stage", "pull");
        if (pull_ == load_) t.fail("pull_stage", "a stage other than the load stage", "\"" + sc.stages[static_cast<std::size_t>(pull_)].name + "\"");
        t.finish();
    }
    std::string kind() const override { return "pull_off"; }

    nlohmann::json readout(const RunData& run) const override {
        const std::string probe = run.scenario.sim.geometries[static_cast<std::size_t>(probe_)]->name();
        const std::size_t cs = run.column("stage");
        const std::size_t fx = run.column(probe + "_force_x_n"), px = run.column(probe + "_position_x_m");
        auto vec = [](const std::vector<double>& r, std::size_t k) { return Vec3{r[k], r[k + 1], r[k + 2]}; };
        std::vector<double> load, pull, travel;
        Vec3 p0{};
        for (const auto& r : run.rows) {
            const double f = -dot(vec(r, fx), n_);
            if (r[cs] == load_) load.push_back(f);
            if (r[cs] != pull_) continue;
            if (pull.empty()) p0 = vec(r, px);
            pull.push_back(f);
            travel.push_back(dot(vec(r, px) - p0, -n_));  // away from the particle
        }
        const PullOffReadout u = measure_pull_off(load, pull);
        nlohmann::json j;
        j["particles"] = run.scenario.sim.particles.size();
        j["preload_force_n"] = u.preload_force_n;
        j["pull_off_separated"] = u.separated;
        j["pull_off_force_n"] = u.separated ? nlohmann::json(u.pull_off_force_n) : nlohmann::json(nullptr);
        if (!u.separated) j["pull_off_failure"] = u.reason;
        j["pull_off_probe_travel_m"] = u.separated && !travel.empty() ? nlohmann::json(travel[u.pull_off_index]) : nlohmann::json(nullptr);
        detail::write_json(run.out_dir / "pull_off_curve.json",
                           {{"probe", probe}, {"probe_travel_m", travel}, {"force_n", pull}, {"compressive", "positive"},
                            {"preload_force_n", u.preload_force_n}, {"pull_off_force_n", j["pull_off_force_n"]}});
        j["pull_off_files"] = {{"curve", "pull_off_curve.json"}};
        return j;
    }

private:
    int probe_ = 0, load_ = 0, pull_ = 0;
    Vec3 n_{0, 0, -1};
};

}  // namespace

std::unique_ptr<ScenarioDriver> make_pull_off_driver(const TableReader& t, const Scenario& sc) {
    return std::make_unique<PullOffDriver>(t, sc);
}

}  // namespace tabor::scenarios
