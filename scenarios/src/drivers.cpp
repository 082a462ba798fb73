// Registration of the scenario kinds and history stop conditions (drivers.hpp).
#include "tabor/scenarios/drivers.hpp"

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "tabor/core/config.hpp"
#include "tabor/scenarios/readouts.hpp"

namespace tabor::scenarios {

// the drivers (heap_driver.cpp, uniaxial_driver.cpp, spreading_driver.cpp, pull_off_driver.cpp); each reads and
// finishes its own table
std::unique_ptr<dem::ScenarioDriver> make_heap_driver(const TableReader& t, const dem::Scenario& sc);
std::unique_ptr<dem::ScenarioDriver> make_uniaxial_driver(const TableReader& t, const dem::Scenario& sc);
std::unique_ptr<dem::ScenarioDriver> make_spreading_driver(const TableReader& t, const dem::Scenario& sc);
std::unique_ptr<dem::ScenarioDriver> make_pull_off_driver(const TableReader& t, const dem::Scenario& sc);

namespace {

std::unique_ptr<dem::ScenarioDriver> make_driver(const TableReader& t, const dem::Scenario& sc) {
    const std::string kind = t.choice("kind", {"generic", "heap", "uniaxial", "spreading", "pull_off"}, std::string("generic"));
    if (kind == "heap") return make_heap_driver(t, sc);
    if (kind == "uniaxial") return make_uniaxial_driver(t, sc);
    if (kind == "spreading") return make_spreading_driver(t, sc);
    if (kind == "pull_off") return make_pull_off_driver(t, sc);
    t.finish();
    return dem::make_generic_driver();
}

/// `kind = "force_rise_after_plateau"`: its keys (the engine reads geometry, direction, after_s).
dem::HistoryStop read_plateau_rise(const TableReader& t, const std::string& geometry) {
    PlateauRiseRule rule;
    rule.rise_rel = t.positive("rise_rel", 0.2);
    rule.min_plateau_m = t.positive("min_plateau_m");
    rule.band_rel = t.positive("band_rel", rule.band_rel);
    rule.max_relative_change = t.positive("max_relative_change", rule.max_relative_change);
    const std::int64_t w = t.integer("median_window", 0);
    if (w < 0 || w > 100001) t.fail("median_window", "an integer in [0, 100001] (0: automatic)", std::to_string(w));
    rule.median_window = static_cast<int>(w);
    return {[rule](const std::vector<double>& travel, const std::vector<double>& force) { return force_rose_after_plateau(rule, travel, force); },
            fmt::format("{} force rose {:g} % above its plateau", geometry, 100.0 * rule.rise_rel)};
}

}  // namespace

const dem::ScenarioPlugins& plugins() {
    static const dem::ScenarioPlugins p{make_driver, {{"force_rise_after_plateau", read_plateau_rise}}};
    return p;
}

std::unique_ptr<dem::Scenario> load(const std::string& path, const std::vector<std::string>& overrides) {
    return dem::load_scenario(path, overrides, plugins());
}

bool force_rose_after_plateau(const PlateauRiseRule& rule, const std::vector<double>& travel_m, const std::vector<double>& force_n) {
    const std::size_t n = travel_m.size();
    if (n < 10 || force_n.size() != n) return false;
    UniaxialOptions o;
    o.median_window = rule.median_window;
    o.band_rel = rule.band_rel;
    o.max_relative_change = rule.max_relative_change;
    o.min_length_m = rule.min_plateau_m;
    const UniaxialReadout r = measure_uniaxial(travel_m, force_n, 1.0, o);
    if (!r.plateau_found || r.plateau_end_cause != "rise") return false;
    const std::vector<double> fs = moving_median(force_n, r.median_window);
    return fs.back() >= (1.0 + rule.rise_rel) * r.plateau_force_mean_n;
}

}  // namespace tabor::scenarios
