// Tabor calibration — runs of a campaign: one request per design point, observable group and
// seed; a cache keyed by the hash of the fully resolved input and the Tabor version, so an
// interrupted campaign (kill -9 included) resumes where it stopped; local parallel processes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tabor::calibration {

/// One scenario run of a campaign.
struct RunRequest {
    std::string preset;
    std::filesystem::path file;
    std::vector<std::string> overrides;       ///< all of them: preset's, the parameters', the observable's, run.seed
    std::map<std::string, double> parameters; ///< the design point, by parameter name (for the record)
    std::uint64_t seed = 1;
    int threads = 1;
    std::string key;                          ///< cache key (hex), from the resolved input (see resolve_key)
};

/// Its outcome, as kept in the cache (CACHE/<key>.json): status "finished" (the readout keys
/// are in `readout`), or "failed" with the reason (the run failed, or threw). A finished run can
/// still lack a readout (the heap built a column, the bed fell apart): the observable says so.
struct RunRecord {
    std::string key, status, reason;
    nlohmann::json readout = nlohmann::json::object();
    double wall_time_s = 0.0, cpu_time_s = 0.0;
    nlohmann::json to_json(const RunRequest& r) const;
    static RunRecord from_json(const nlohmann::json& j);
};

/// A request as JSON (how the MPI and SLURM schedulers hand it to another process) and back.
nlohmann::json request_to_json(const RunRequest& r);
RunRequest request_from_json(const nlohmann::json& j);

/// The cache key of a request: FNV-1a 64 of the input as resolved by the scenario reader (after
/// every override, as TOML text) and the Tabor version. Validates the input: throws ConfigError.
std::string resolve_key(const RunRequest& r);

/// What runs one request (in a child process when jobs > 1). The scenario runner below is the
/// campaign's; tests substitute analytic functions.
using RunFunction = std::function<RunRecord(const RunRequest&, const std::filesystem::path& work_dir)>;

/// A scenario run through the library's run API (tabor::scenarios::run), its driver's readout
/// kept; its output folder removed afterwards (the record holds what calibration needs).
RunRecord run_scenario_request(const RunRequest& r, const std::filesystem::path& work_dir);

/// The cache folder: CACHE/<key>.json per finished or failed run (written atomically, so a kill
/// leaves either a complete record or none) and CACHE/work/<key>/ while a run is going.
class RunCache {
public:
    explicit RunCache(std::filesystem::path dir);
    bool has(const std::string& key) const;
    RunRecord get(const std::string& key) const;
    void put(const RunRequest& r, const RunRecord& rec) const;
    std::filesystem::path work_dir(const std::string& key) const;
    /// remove work folders left by interrupted runs
    void clean_work() const;
    const std::filesystem::path& dir() const { return dir_; }

private:
    std::filesystem::path dir_;
};

/// Run one request with `run` in this process: its exceptions become a failed record; the record's
/// key, wall time and CPU time (of this process, during the run) are set.
RunRecord run_recorded(const RunRequest& r, const RunCache& cache, const RunFunction& run);

/// The records of `requests` from the cache, in order; a request without one gets a failed record
/// with `missing_reason` (not cached).
std::vector<RunRecord> collect_records(const std::vector<RunRequest>& requests, const RunCache& cache, const std::string& missing_reason);

/// The campaign was stopped by SIGINT/SIGTERM (the runs done are cached; rerunning resumes).
class InterruptedError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Run every request not in the cache, `jobs` at a time (each in its own process, forked), and
/// return the records of all of them (cached ones included) in request order. `progress` is
/// called after each finished run with (done, total, record). Requests with the same key run once.
struct ExecutionStats {
    std::size_t cached = 0, ran = 0;
    double wall_time_s = 0.0, cpu_time_s = 0.0;  ///< of the runs done now
};
std::vector<RunRecord> execute(const std::vector<RunRequest>& requests, const RunCache& cache, int jobs, const RunFunction& run,
                               const std::function<void(std::size_t, std::size_t, const RunRecord&)>& progress, ExecutionStats& stats);

}  // namespace tabor::calibration
