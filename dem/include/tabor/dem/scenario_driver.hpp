// Tabor DEM — the interface through which scenario kinds (heap, uniaxial, spreading: the
// scenarios/ library) plug into the engine's generic staged run. The engine knows only this
// interface: a driver reads its own `[scenario]` options (validated with the rest of the input,
// before any work) and, when the run has finished, computes its readout from what the run
// produced and returns the keys it adds to summary.json. It may write data files into OUT; it
// never starts a renderer (figures are drawn by the program that ran the scenario, see
// ScenarioDriver::figures).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/dem/protocol.hpp"

namespace tabor {
class TableReader;
}

namespace tabor::dem {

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

/// A figure that can be drawn from the files a driver's readout wrote: `reports/scenario_figures.py
/// KIND OUT` draws OUT/PNG; the outcome ({"file": PNG} or {"error": why}) goes into summary.json
/// under `summary_key`.
struct FigureRequest {
    std::string summary_key, kind, png_name;
};

class ScenarioDriver {
public:
    virtual ~ScenarioDriver() = default;
    virtual std::string kind() const = 0;
    /// Keys added to summary.json (observables with units in their names).
    virtual nlohmann::json readout(const RunData& run) const = 0;
    /// Figures to draw once the run has finished (none unless the driver asks).
    virtual std::vector<FigureRequest> figures() const { return {}; }
};

/// A stop rule judged on a stage's history, as read from its `[[stages.stop]]` table: the judge
/// and the label that names the rule in logs and in the stage's end reason.
struct HistoryStop {
    HistoryJudge judge;
    std::string label;
};

/// What a layer above the engine adds to the scenario reader (load_scenario). Empty: only the
/// generic kind (no readout) and the engine's own stop conditions are known.
struct ScenarioPlugins {
    /// The driver named by `[scenario] kind = ...`, built from its table (refusing unknown keys);
    /// `scenario` is the rest of the input, already read. The table is empty when the input has no
    /// `[scenario]`.
    std::function<std::unique_ptr<ScenarioDriver>(const TableReader& table, const Scenario& scenario)> make_driver;
    /// Stop kinds judged on a stage's history of one geometry, by kind name: reads the kind's own
    /// keys from the stop's table (the engine reads kind, geometry, direction and after_s).
    std::map<std::string, std::function<HistoryStop(const TableReader& stop, const std::string& geometry_name)>> history_stops;
};

/// The driver of a run without a scenario kind: no readout.
std::unique_ptr<ScenarioDriver> make_generic_driver();

}  // namespace tabor::dem
