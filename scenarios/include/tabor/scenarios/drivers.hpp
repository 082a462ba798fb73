// Tabor scenarios — the scenario kinds (heap, uniaxial, spreading, pull-off) and the history stop
// conditions that this library adds to the engine's scenario reader.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tabor/dem/scenario.hpp"

namespace tabor::scenarios {

/// Every scenario kind ("generic", "heap", "uniaxial", "spreading", "pull_off"; options in
/// docs/input_reference.md) and every history stop ("force_rise_after_plateau").
const dem::ScenarioPlugins& plugins();

/// Read and validate a scenario file with all of them known (dem::load_scenario with plugins()).
std::unique_ptr<dem::Scenario> load(const std::string& path, const std::vector<std::string>& overrides = {});

/// The `force_rise_after_plateau` stop rule: the compressive lid force rose again after a plateau.
struct PlateauRiseRule {
    double rise_rel = 0.2;             ///< the smoothed force must exceed (1 + rise_rel) × plateau mean
    double min_plateau_m = 0.0;        ///< shortest plateau (lid travel, m) that counts
    double band_rel = 0.20;            ///< plateau band (UniaxialOptions::band_rel)
    double max_relative_change = 0.10; ///< UniaxialOptions::max_relative_change
    int median_window = 0;             ///< UniaxialOptions::median_window (0: automatic)
};

/// The rule on a stage's history so far: travel_m = lid travel along the stop's direction since
/// the stage start, force_n = −F·direction at the same rows. Holds when measure_uniaxial (options
/// from the rule, min_length_m = min_plateau_m) finds a plateau whose end
/// cause is "rise" and the last smoothed force is ≥ (1 + rise_rel) × the plateau mean. Fewer than
/// 10 rows: false. A pure function of the rows, so a restarted run decides identically.
bool force_rose_after_plateau(const PlateauRiseRule& rule, const std::vector<double>& travel_m, const std::vector<double>& force_n);

}  // namespace tabor::scenarios
