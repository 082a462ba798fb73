// Tabor DEM — a scenario file (TOML) turned into a ready simulation, a staged protocol and output
// settings; and the runner that executes it with outputs, checkpoints and restart.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/dem/factory.hpp"
#include "tabor/dem/protocol.hpp"
#include "tabor/dem/scenario_driver.hpp"
#include "tabor/dem/simulation.hpp"

namespace tabor::dem {

struct OutputSettings {
    double timeseries_interval_s = 0.0;  ///< 0: every 1000 steps
    double vtk_interval_s = 0.0;         ///< 0: first and last state only
    double checkpoint_interval_s = 0.0;  ///< 0: only at the end and on SIGINT/SIGTERM
    double progress_interval_wall_s = 2.0;
    bool vtk = true;
};

/// Everything a `tabor run` needs, validated. Build with `load_scenario`.
struct Scenario {
    std::string file;
    std::string name;
    std::string effective_config;  ///< the input after --set, as TOML text (echoed, and hashed into checkpoints)
    std::uint64_t seed = 1;
    Simulation sim;
    std::vector<std::string> material_names;
    std::vector<Factory> factories;
    std::vector<Stage> stages;
    OutputSettings output;
    std::unique_ptr<ScenarioDriver> driver;  ///< from `[scenario]`; generic when absent
};

/// Read and validate a scenario. Throws ConfigError (file, line, key, expected, got) for bad input;
/// nothing is written and no particle is created. `plugins` supply the scenario kinds and the
/// history stop conditions of the layers above the engine (tabor::scenarios::load passes all of
/// them); without, only the generic kind is known.
std::unique_ptr<Scenario> load_scenario(const std::string& path, const std::vector<std::string>& overrides = {},
                                        const ScenarioPlugins& plugins = {});

/// A scenario's effective input (Scenario::effective_config, TOML text) as JSON, as summary.json
/// records it under `inputs`; text that does not parse is returned as a JSON string.
nlohmann::json config_as_json(const std::string& toml_text);

struct RunOptions {
    std::filesystem::path out_dir = "out";
    int threads = 0;                ///< 0: OpenMP default
    std::string restart_file;       ///< continue from this checkpoint
    std::uint64_t max_steps = 0;    ///< stop (with a checkpoint) after this many steps in this invocation; 0 = no limit
    bool progress = true;           ///< progress line on stderr
    bool quiet = false;
    bool strict = false;            ///< refuse (ConfigError) a run outside the verified range of its laws
};

enum class RunStatus { finished, interrupted, step_limit, failed };

struct RunResult {
    RunStatus status = RunStatus::finished;
    std::string message;
    std::filesystem::path checkpoint;  ///< last checkpoint written, if any
    std::filesystem::path failed_state;  ///< the failed state (OUT/failed_state.tabor), when the state became invalid
    nlohmann::json summary;            ///< what OUT/summary.json holds (finished runs; null otherwise)
    nlohmann::json readout;            ///< the keys the scenario driver added to the summary (an object, maybe empty)
};

/// The `verification` block of summary.json (verified_range.hpp) for every interaction the run can
/// use — the table and each stage's switches — at the run's time-step fraction; one warning line
/// per law outside its verified range.
nlohmann::json scenario_verification(const Scenario& sc, std::vector<std::string>& warnings);

/// Run all stages. Writes OUT/summary.json (at the end), OUT/timeseries.csv, ParaView files
/// (OUT/vtk/*.vtu + OUT/particles.pvd) and checkpoints (OUT/checkpoint.tabor); a finished run
/// also returns its summary and readout in memory.
RunResult run_scenario(Scenario& sc, const RunOptions& opt);

/// Request a graceful stop (what SIGINT/SIGTERM do): checkpoint at the end of the current step.
void request_stop();

/// Bytes of the full simulation state, as written into a checkpoint (for bitwise comparisons).
std::vector<std::byte> state_bytes(const Scenario& sc);

}  // namespace tabor::dem
