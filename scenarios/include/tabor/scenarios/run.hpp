// Tabor scenarios — the run API: run a scenario file and get its summary and readout in memory,
// one seed or an ensemble over seeds. `tabor run` and the calibration campaigns both run through
// it, so a campaign never reads a run's results back from disk.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/dem/scenario.hpp"

namespace tabor::scenarios {

/// One scenario run.
struct RunOutcome {
    dem::RunResult result;                    ///< status, message, checkpoint; summary and readout when finished
    std::filesystem::path out_dir;
    std::uint64_t seed = 0;
    std::vector<dem::FigureRequest> figures;  ///< figures its driver asks for (drawn by the caller, if at all)
    bool finished() const { return result.status == dem::RunStatus::finished; }
};

/// Load `path` with `overrides` (every scenario kind known) and run it into opt.out_dir.
/// Throws ConfigError for bad input (nothing written) and CheckpointError for a refused restart.
RunOutcome run(const std::string& path, const std::vector<std::string>& overrides, const dem::RunOptions& opt);

/// Runs of one input over several seeds.
struct EnsembleOutcome {
    std::vector<RunOutcome> runs;  ///< in seed order; the last one is the first that did not finish, if any
    nlohmann::json summary;        ///< the aggregate written to OUT/summary.json; null unless every run finished
    bool finished() const { return !runs.empty() && runs.back().finished() && !summary.is_null(); }
};

/// The same input with run.seed = each of `seeds` (non-empty), each into OUT/seed_<s>/, then
/// OUT/summary.json = aggregate_seed_summaries of their summaries plus provenance (version,
/// scenario, input file, overrides, the runs, the first run's verification block). Stops at the
/// first run that does not finish; the runs before it are kept. Throws as `run` does.
EnsembleOutcome run_ensemble(const std::string& path, const std::vector<std::string>& overrides, const std::vector<std::uint64_t>& seeds,
                             const dem::RunOptions& opt);

/// Mean ± standard deviation over seeds: every numeric value of the summaries' top level and of
/// their `final` block, flattened with dots (`final.particles`), except bookkeeping (seed, steps,
/// wall time, …). Sample standard deviation (K − 1); a key missing or non-finite in some
/// summaries is aggregated over the others, with its count.
nlohmann::json aggregate_seed_summaries(const std::vector<nlohmann::json>& summaries);

}  // namespace tabor::scenarios
