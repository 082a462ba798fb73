// Tabor DEM — scenario drivers: what turns a generic staged run into a heap, a uniaxial test or a
// spreading run. A driver reads its own `[scenario]` options (validated with the rest of the
// input, before any work) and, when the run has finished, computes its readout from what the run
// produced and returns the keys it adds to summary.json (it may also write figures into OUT).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tabor::dem {

class TableReader;
struct Scenario;

/// One finished stage, as the runner records it.
struct StageRecord {
    std::string name, end_reason;
    double start_time_s = 0.0, end_time_s = 0.0;
    std::uint64_t start_step = 0, end_step = 0;
};

/// What a finished run hands to its driver.
struct RunData {
    const Scenario& scenario;
    const std::vector<std::string>& columns;          ///< timeseries.csv header
    const std::vector<std::vector<double>>& rows;     ///< timeseries.csv rows
    const std::vector<StageRecord>& stages;
    std::filesystem::path out_dir;
    /// Index of a timeseries column; throws std::out_of_range naming it.
    std::size_t column(const std::string& name) const;
};

class ScenarioDriver {
public:
    virtual ~ScenarioDriver() = default;
    virtual std::string kind() const = 0;
    /// Keys added to summary.json (observables with units in their names).
    virtual nlohmann::json readout(const RunData& run) const = 0;
};

/// Build the driver named by `[scenario] kind = ...` from its table (refusing unknown keys);
/// `scenario` is the rest of the input, already read (names of geometries, species, stages).
/// Kinds: "generic" (no readout), "heap", "uniaxial", "spreading" (dem/scenarios/*_driver.cpp;
/// their options are listed in README.md, "Scenarios").
std::unique_ptr<ScenarioDriver> make_scenario_driver(const TableReader& table, const Scenario& scenario);

}  // namespace tabor::dem
