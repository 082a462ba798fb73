// Tabor calibration — a campaign file: which presets are run, which parameters vary and which
// key paths each sets in each preset, what was measured, the design and the run options.
// Validated like scenario files: unknown keys refused, errors name file, line and key.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tabor/calibration/design.hpp"
#include "tabor/calibration/history_matching.hpp"

namespace tabor::calibration {

/// A scenario file the campaign runs, with overrides applied to every run of it.
struct Preset {
    std::string name;
    std::filesystem::path file;          ///< absolute (given relative to the campaign file)
    std::vector<std::string> overrides;  ///< `--set` switches, TOML value syntax
};

/// A calibrated parameter: its range and scale, and the key paths it sets in each preset (one
/// parameter may set several keys, e.g. the particle–particle rolling friction in two presets).
struct Parameter {
    std::string name;
    ParameterScale scale;
    std::map<std::string, std::vector<std::string>> sets;  ///< preset name → key paths
};

/// A measured observable: the readout key of its preset's summary, the measurement, the seeds per
/// design point and overrides of its own (e.g. a consolidation stress).
struct Observable {
    std::string name;
    std::string preset;
    std::string readout;                 ///< key of the run's summary (the driver's readout)
    enum class Transform { identity, one_minus } transform = Transform::identity;  ///< one_minus: 1 − readout (solid fraction from porosity)
    Measurement measurement;
    int seeds = 1;
    std::vector<std::string> overrides;
};

struct DesignOptions {
    enum class Kind { sobol, lhs } kind = Kind::sobol;
    int initial_points = 16;
    int waves = 1;                 ///< refocusing waves after the initial design
    int points_per_wave = 8;
    std::uint64_t seed = 1;        ///< LHS optimisation and the first run.seed
    int candidates = 4000;         ///< Sobol sample on which implausibility is evaluated
    JointRule joint_rule = JointRule::max;
};

struct RunSettings {
    std::filesystem::path cache_dir;  ///< empty: OUT/cache
    int threads_per_run = 1;
};

struct Campaign {
    std::string file, name;
    /// What a reader of the report must know beside the numbers (e.g. how the presets differ from
    /// the measured system); calibration.json and calibration.html carry them as written.
    std::vector<std::string> notes;
    std::vector<Preset> presets;
    std::vector<Parameter> parameters;
    std::vector<Observable> observables;
    DesignOptions design;
    RunSettings run;
    const Preset& preset(const std::string& name) const;
};

/// Read and validate a campaign file. Throws tabor::ConfigError (file:line: key: expected, got)
/// for bad input: unknown keys, an empty range, a log scale over a non-positive range, an unknown
/// preset, a measurement without its uncertainty, a parameter that sets nothing in a preset an
/// observable runs. Does not run anything and writes nothing.
Campaign load_campaign(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace tabor::calibration
