// Tabor calibration — a campaign from design to calibration.json: waves of runs, one emulator
// per observable, history matching per observable and jointly, refocusing inside the current
// non-implausible set.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "tabor/calibration/campaign.hpp"
#include "tabor/calibration/runner.hpp"

namespace tabor::calibration {

/// Thrown by an executor that cannot give a wave's runs (a reader that runs nothing, e.g. the
/// diagnosis regenerated from a cache). In the first wave it ends the campaign; in a later
/// wave the campaign ends with the waves before it, and calibration.json says so
/// (`waves_not_run`): a refocusing wave that has not run yet leaves the earlier result standing.
class RunsUnavailableError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct CalibrateOptions {
    std::filesystem::path out_dir = "out/calibration";
    int jobs = 1;
    RunFunction run = run_scenario_request;  ///< what runs one request (tests: analytic functions)
    /// where the runs go: empty for local processes (`jobs` at a time), else e.g. execute_on_ranks
    std::function<std::vector<RunRecord>(const std::vector<RunRequest>&, const RunCache&,
                                         const std::function<void(std::size_t, std::size_t, const RunRecord&)>&, ExecutionStats&)>
        executor;
    bool progress = true;                    ///< a progress line with ETA on stderr
    /// remove the work folders that interrupted runs left in the cache before starting; off for a
    /// reader that runs nothing (another campaign may be running in the same cache)
    bool clean_work = true;
};

/// A point of the unit cube as the parameters' physical values, by name (a map, or a JSON object
/// for reports); the parameters' scales in their order.
std::map<std::string, double> parameter_values(const Campaign& c, const std::vector<double>& unit);
nlohmann::json parameter_values_json(const Campaign& c, const std::vector<double>& unit);
std::vector<ParameterScale> parameter_scales(const Campaign& c);

/// A measurement for the reports: value and sd, or lower and upper (null where infinite), and
/// the discrepancy sd.
nlohmann::json measurement_json(const Measurement& m);

/// The runs of one parameter set: for each observable, its seeds (run.seed = first_seed, +1, …):
/// the observable's preset with its overrides, each parameter's key paths set to its value
/// (`values`, by parameter name: every parameter of the campaign), the observable's own overrides.
/// Throws ConfigError for an input the scenario reader refuses.
std::vector<std::vector<RunRequest>> observable_requests(const Campaign& c, const std::map<std::string, double>& values, std::uint64_t first_seed);

/// The observable's value in a run's record (its transform applied), or nullopt with the reason
/// in `why` (the run failed, the heap built no heap, the readout is missing or not finite).
std::optional<double> observed(const Observable& ob, const RunRecord& rec, std::string& why);

/// Run (or resume) the campaign and write OUT/calibration.json (atomically, at the end of each
/// wave). Returns what it wrote. Throws ConfigError for a request that the scenario reader
/// refuses (before any run), std::runtime_error if an emulator cannot be built (fewer than 3 design
/// points with a readout for some observable: it says which and why).
nlohmann::json calibrate(const Campaign& campaign, const CalibrateOptions& options);

}  // namespace tabor::calibration
