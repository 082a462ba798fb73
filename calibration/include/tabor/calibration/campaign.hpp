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
    /// The flow regime it probes (e.g. "dynamic flow", "quasi-static compaction, 988 Pa"): the
    /// diagnosis groups residuals by it. Default: the preset's name.
    std::string regime;
};

/// A candidate unmodelled effect (the gap diagnosis, diagnose.hpp): the switches that turn it on
/// in each preset (`--set` switches, key=value), its extra parameters with their prior ranges and
/// key paths, and readouts it replaces (observable name → readout key: an effect of the readout
/// itself, e.g. the peak of the lid force instead of its plateau).
struct Effect {
    std::string name, description;
    std::string category = "physics";   ///< physics, numerics or readout: for the report
    std::map<std::string, std::vector<std::string>> sets;  ///< preset name → key=value switches
    std::vector<Parameter> parameters;
    std::map<std::string, std::string> readouts;
    /// Refocusing waves of its re-calibration and points per wave; -1: those of [diagnosis].
    int waves = -1, points_per_wave = -1;
};

/// A case of the self-check (selfcheck.hpp): synthetic measurements from the presets with one
/// effect switched on ("none": the base model itself) at parameter values the diagnosis is not
/// told (every base parameter and every extra parameter of the effect, physical values).
struct SelfcheckCase {
    std::string effect;
    std::map<std::string, double> truth;
};

struct DesignOptions {
    enum class Kind { sobol, lhs } kind = Kind::sobol;
    int initial_points = 16;
    int waves = 1;                 ///< refocusing waves after the initial design
    int points_per_wave = 8;
    std::uint64_t seed = 1;        ///< LHS optimisation and the first run.seed
    int candidates = 4000;         ///< Sobol sample on which implausibility is evaluated
    JointRule joint_rule = JointRule::max;
    /// Where a wave goes when the joint set is empty: `union` of the observables' sets, or
    /// `least_conflict`: the candidates within one unit of the least joint implausibility (to
    /// refine the conflict where it is least, for the gap diagnosis).
    enum class WhenEmpty { union_of_sets, least_conflict } refocus_when_empty = WhenEmpty::union_of_sets;
};

/// How the diagnosis re-calibrates each effect: the design of an extended model gets
/// initial_points + points_per_extra_parameter × (its extra parameters) Sobol points, then
/// `waves` refocusing waves of points_per_wave points (an effect may set its own), which go,
/// while the joint set is empty, where the conflict is least: where the misfit is measured.
struct DiagnosisSettings {
    int initial_points = 16;
    int points_per_extra_parameter = 8;
    int waves = 0;
    int points_per_wave = 8;
    /// While an effect is needed but unconfirmed (its match rests on the emulators' doubt) after
    /// its planned waves, up to this many more refocusing waves run, one at a time, until it is
    /// confirmed or no longer needed: a wave where the conflict is least tests the match itself.
    int confirm_waves = 0;
    DesignOptions::WhenEmpty refocus_when_empty = DesignOptions::WhenEmpty::least_conflict;
    std::uint64_t noise_seed = 1;  ///< the self-check's measurement noise
    /// An effect helps when its score gain (the log pseudo-Bayes factor against the base model,
    /// nats) exceeds this: 3 is "strong" evidence on Kass & Raftery's scale (JASA 90 (1995) 773:
    /// 2 ln B > 6), a factor e³ ≈ 20 in held-out predictive density (docs/diagnosis.md).
    double min_score_gain = 3.0;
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
    std::vector<Effect> effects;
    DiagnosisSettings diagnosis;
    std::vector<SelfcheckCase> selfcheck;
    const Preset& preset(const std::string& name) const;
    const Effect& effect(const std::string& name) const;
};

/// The campaign of the base model extended by an effect: its switches appended to each preset's
/// overrides, its parameters after the base ones, its readouts in place of the observables', the
/// design of `diagnosis` (named "<campaign>+<effect>").
Campaign extend(const Campaign& base, const Effect& effect);

/// Read and validate a campaign file. Throws tabor::ConfigError (file:line: key: expected, got)
/// for bad input: unknown keys, an empty range, a log scale over a non-positive range, an unknown
/// preset, a measurement without its uncertainty, a parameter that sets nothing in a preset an
/// observable runs. Does not run anything and writes nothing.
Campaign load_campaign(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace tabor::calibration
