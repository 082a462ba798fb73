// Reading a campaign file (campaign.hpp). Every key is validated and every unknown key refused.
#include "tabor/calibration/campaign.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "tabor/core/config.hpp"

namespace tabor::calibration {

namespace {

Preset read_preset(const TableReader& t, const std::filesystem::path& dir) {
    Preset p;
    p.name = t.string("name");
    const std::string f = t.string("file");
    p.file = std::filesystem::absolute(dir / f).lexically_normal();
    if (!std::filesystem::is_regular_file(p.file)) t.fail("file", "a scenario file (relative to the campaign file)", "\"" + f + "\" (not found)");
    p.overrides = t.strings("overrides", {});
    t.finish();
    return p;
}

Parameter read_parameter(const TableReader& t, const std::set<std::string>& presets) {
    Parameter p;
    p.name = t.string("name");
    p.scale.lo = t.number("min");
    p.scale.hi = t.number("max");
    p.scale.log = t.choice("scale", {"linear", "log"}, std::string("linear")) == "log";
    if (!(std::isfinite(p.scale.lo) && std::isfinite(p.scale.hi))) t.fail("max", "finite min and max", "a non-finite bound");
    if (!(p.scale.hi > p.scale.lo)) t.fail("max", fmt::format("max > min (a non-empty range; min = {:g})", p.scale.lo), fmt::format("{:g}", p.scale.hi));
    if (p.scale.log && !(p.scale.lo > 0.0))
        t.fail("min", "min > 0 for scale = \"log\"", fmt::format("{:g}", p.scale.lo));
    const TableReader sets = t.table("sets");
    for (const std::string& preset : sets.keys()) {
        if (!presets.count(preset)) sets.fail(preset, "the name of a [[presets]] entry", "\"" + preset + "\"");
        std::vector<std::string> keys = sets.strings(preset, {});
        if (keys.empty()) sets.fail(preset, "a non-empty array of key paths (e.g. [\"interactions.0.rolling_friction\"])", "[]");
        for (const std::string& k : keys)
            if (k.empty() || k.find('=') != std::string::npos) sets.fail(preset, "key paths such as \"interactions.0.rolling_friction\" (no value)", "\"" + k + "\"");
        p.sets[preset] = std::move(keys);
    }
    sets.finish();
    if (p.sets.empty()) t.fail("sets", "at least one preset = [key paths] entry", "none");
    t.finish();
    return p;
}

Observable read_observable(const TableReader& t, const std::set<std::string>& presets) {
    Observable o;
    o.name = t.string("name");
    o.preset = t.string("preset");
    if (!presets.count(o.preset)) t.fail("preset", "the name of a [[presets]] entry", "\"" + o.preset + "\"");
    o.readout = t.string("readout");
    if (o.readout.empty()) t.fail("readout", "a key of the preset's summary (e.g. \"angle_of_repose_deg\")", "\"\"");
    o.transform = t.choice("transform", {"identity", "one_minus"}, std::string("identity")) == "one_minus" ? Observable::Transform::one_minus
                                                                                                        : Observable::Transform::identity;
    Measurement& m = o.measurement;
    const bool has_value = t.has("value"), has_bound = t.has("lower") || t.has("upper");
    if (has_value == has_bound) t.fail(has_value ? "lower" : "value", "either value (with sd) or an interval (lower and/or upper)", has_value ? "both" : "neither");
    if (has_value) {
        m.value = t.number("value");
        m.sd = t.positive("sd");
    } else {
        m.interval = true;
        if (t.has("lower")) m.lower = t.number("lower");
        if (t.has("upper")) m.upper = t.number("upper");
        if (!(m.upper > m.lower)) t.fail("upper", fmt::format("upper > lower (lower = {:g})", m.lower), fmt::format("{:g}", m.upper));
    }
    m.discrepancy_sd = t.non_negative("discrepancy_sd", 0.0);
    const std::int64_t seeds = t.integer("seeds", 1);
    if (seeds < 1 || seeds > 1000) t.fail("seeds", "an integer in [1, 1000]", std::to_string(seeds));
    o.seeds = static_cast<int>(seeds);
    o.overrides = t.strings("overrides", {});
    o.regime = t.string("regime", o.preset);
    t.finish();
    return o;
}

/// An integer key in [lo, hi] (fallback when absent).
int count_in(const TableReader& t, const char* key, int fallback, int lo, int hi) {
    const std::int64_t v = t.integer(key, fallback);
    if (v < lo || v > hi) t.fail(key, fmt::format("an integer in [{}, {}]", lo, hi), std::to_string(v));
    return static_cast<int>(v);
}

Effect read_effect(const TableReader& t, const std::set<std::string>& presets) {
    Effect e;
    e.name = t.string("name");
    if (e.name.empty() || e.name == "none" || e.name.find_first_of("/\\ ") != std::string::npos)
        t.fail("name", "a name that can name a folder (no spaces or slashes) and is not \"none\"", "\"" + e.name + "\"");
    e.description = t.string("description", "");
    e.category = t.choice("category", {"physics", "numerics", "readout"}, std::string("physics"));
    if (auto sets = t.optional_table("sets")) {
        for (const std::string& preset : sets->keys()) {
            if (!presets.count(preset)) sets->fail(preset, "the name of a [[presets]] entry", "\"" + preset + "\"");
            std::vector<std::string> sw = sets->strings(preset, {});
            for (const std::string& k : sw)
                if (k.find('=') == std::string::npos || k.front() == '=')
                    sets->fail(preset, "--set switches key=value (e.g. \"interactions.0.normal_model=\\\"jkr_hysteretic\\\"\")", "\"" + k + "\"");
            e.sets[preset] = std::move(sw);
        }
        sets->finish();
    }
    std::set<std::string> names;
    for (const TableReader& pt : t.tables("parameters")) {
        Parameter p = read_parameter(pt, presets);
        if (!names.insert(p.name).second) pt.fail("name", "a unique parameter name", "\"" + p.name + "\" again");
        e.parameters.push_back(std::move(p));
    }
    if (auto r = t.optional_table("readouts")) {
        for (const std::string& ob : r->keys()) e.readouts[ob] = r->string(ob);
        r->finish();
    }
    if (e.sets.empty() && e.parameters.empty() && e.readouts.empty())
        t.fail("sets", "switches, parameters or readouts: something the effect changes", "none");
    e.waves = count_in(t, "waves", -1, -1, 100);
    e.points_per_wave = count_in(t, "points_per_wave", -1, -1, 100000);
    if (e.points_per_wave == 0) t.fail("points_per_wave", "an integer >= 1 (or -1: the [diagnosis] setting)", "0");
    t.finish();
    return e;
}


/// A seed key: an integer >= 0 (fallback 1).
std::uint64_t seed_in(const TableReader& t, const char* key) {
    const std::int64_t seed = t.integer(key, 1);
    if (seed < 0) t.fail(key, "an integer >= 0", std::to_string(seed));
    return static_cast<std::uint64_t>(seed);
}

DiagnosisSettings read_diagnosis(const TableReader& t, const DesignOptions& design) {
    DiagnosisSettings d;
    const auto count = [&](const char* key, int fallback, int lo, int hi) { return count_in(t, key, fallback, lo, hi); };
    d.initial_points = count("initial_points", design.initial_points, 3, 100000);
    d.points_per_extra_parameter = count("points_per_extra_parameter", d.points_per_extra_parameter, 0, 100000);
    d.waves = count("waves", design.waves, 0, 100);
    d.points_per_wave = count("points_per_wave", design.points_per_wave, 1, 100000);
    d.confirm_waves = count("confirm_waves", d.confirm_waves, 0, 100);
    d.refocus_when_empty = t.choice("refocus_when_empty", {"union", "least_conflict"}, std::string("least_conflict")) == "union"
                               ? DesignOptions::WhenEmpty::union_of_sets
                               : DesignOptions::WhenEmpty::least_conflict;
    d.noise_seed = seed_in(t, "noise_seed");
    d.min_score_gain = t.in_range("min_score_gain_nats", 0.0, false, INFINITY, true, d.min_score_gain);
    t.finish();
    return d;
}

DesignOptions read_design(const TableReader& t) {
    DesignOptions d;
    d.kind = t.choice("kind", {"sobol", "lhs"}, std::string("sobol")) == "lhs" ? DesignOptions::Kind::lhs : DesignOptions::Kind::sobol;
    const auto count = [&](const char* key, int fallback, int lo, int hi) { return count_in(t, key, fallback, lo, hi); };
    d.initial_points = count("initial_points", d.initial_points, 3, 100000);
    d.waves = count("waves", d.waves, 0, 100);
    d.points_per_wave = count("points_per_wave", d.points_per_wave, 1, 100000);
    d.candidates = count("candidates", d.candidates, 100, 10000000);
    d.seed = seed_in(t, "seed");
    d.joint_rule = t.choice("joint_rule", {"max", "second_max"}, std::string("max")) == "max" ? JointRule::max : JointRule::second_max;
    d.refocus_when_empty = t.choice("refocus_when_empty", {"union", "least_conflict"}, std::string("union")) == "union"
                               ? DesignOptions::WhenEmpty::union_of_sets
                               : DesignOptions::WhenEmpty::least_conflict;
    t.finish();
    return d;
}

}  // namespace

const Effect& Campaign::effect(const std::string& n) const {
    for (const Effect& e : effects)
        if (e.name == n) return e;
    throw std::out_of_range("campaign: no effect '" + n + "'");
}

Campaign extend(const Campaign& base, const Effect& effect) {
    Campaign c = base;
    c.name = base.name + "+" + effect.name;
    for (Preset& p : c.presets) {
        const auto it = effect.sets.find(p.name);
        if (it != effect.sets.end()) p.overrides.insert(p.overrides.end(), it->second.begin(), it->second.end());
    }
    c.parameters.insert(c.parameters.end(), effect.parameters.begin(), effect.parameters.end());
    for (Observable& o : c.observables) {
        const auto it = effect.readouts.find(o.name);
        if (it != effect.readouts.end()) o.readout = it->second;
    }
    c.design.initial_points = base.diagnosis.initial_points + base.diagnosis.points_per_extra_parameter * static_cast<int>(effect.parameters.size());
    c.design.waves = effect.waves >= 0 ? effect.waves : base.diagnosis.waves;
    c.design.points_per_wave = effect.points_per_wave >= 1 ? effect.points_per_wave : base.diagnosis.points_per_wave;
    c.design.refocus_when_empty = base.diagnosis.refocus_when_empty;
    c.effects.clear();
    c.selfcheck.clear();
    return c;
}

const Preset& Campaign::preset(const std::string& n) const {
    for (const Preset& p : presets)
        if (p.name == n) return p;
    throw std::out_of_range("campaign: no preset '" + n + "'");
}

Campaign load_campaign(const std::string& path, const std::vector<std::string>& overrides) {
    const toml::table root_table = parse_config_file(path, overrides);
    const TableReader root(root_table, path);
    const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
    Campaign c;
    c.file = path;
    {
        const TableReader t = root.table("campaign");
        c.name = t.string("name", std::filesystem::path(path).stem().string());
        c.notes = t.strings("notes", {});
        t.finish();
    }
    std::set<std::string> preset_names;
    for (const TableReader& t : root.tables("presets")) {
        Preset p = read_preset(t, dir);
        if (!preset_names.insert(p.name).second) t.fail("name", "a unique preset name", "\"" + p.name + "\" again");
        c.presets.push_back(std::move(p));
    }
    if (c.presets.empty()) root.fail("presets", "at least one [[presets]] entry (name, file)", "none");
    std::set<std::string> names;
    for (const TableReader& t : root.tables("parameters")) {
        Parameter p = read_parameter(t, preset_names);
        if (!names.insert(p.name).second) t.fail("name", "a unique parameter name", "\"" + p.name + "\" again");
        c.parameters.push_back(std::move(p));
    }
    if (c.parameters.empty()) root.fail("parameters", "at least one [[parameters]] entry", "none");
    std::set<std::string> obs_names;
    for (const TableReader& t : root.tables("observables")) {
        Observable o = read_observable(t, preset_names);
        if (!obs_names.insert(o.name).second) t.fail("name", "a unique observable name", "\"" + o.name + "\" again");
        c.observables.push_back(std::move(o));
    }
    if (c.observables.empty()) root.fail("observables", "at least one [[observables]] entry", "none");
    // A parameter leaves the presets it has no keys for unchanged (an observable may not depend
    // on it: the pull-off from an aluminium probe does not on the powder's own adhesion), but it
    // must act on some observable, or it would be a dimension of the design that nothing sees.
    auto acts_on_an_observable = [&](const Parameter& p) {
        for (const Observable& o : c.observables)
            if (p.sets.count(o.preset)) return true;
        return false;
    };
    for (const Parameter& p : c.parameters)
        if (!acts_on_an_observable(p))
            root.fail("parameters", fmt::format("parameter '{}' setting a key in a preset some observable runs", p.name),
                      "sets for no such preset");
    if (auto t = root.optional_table("design")) c.design = read_design(*t);
    c.diagnosis.initial_points = c.design.initial_points;
    c.diagnosis.waves = c.design.waves;
    c.diagnosis.points_per_wave = c.design.points_per_wave;
    if (auto t = root.optional_table("diagnosis")) c.diagnosis = read_diagnosis(*t, c.design);
    std::set<std::string> effect_names;
    for (const TableReader& t : root.tables("effects")) {
        Effect e = read_effect(t, preset_names);
        if (!effect_names.insert(e.name).second) t.fail("name", "a unique effect name", "\"" + e.name + "\" again");
        for (const Parameter& p : e.parameters) {
            if (names.count(p.name)) t.fail("parameters", fmt::format("extra parameters named apart from the campaign's (\"{}\" is one of them)", p.name), "\"" + p.name + "\"");
            if (!acts_on_an_observable(p))
                t.fail("parameters", fmt::format("extra parameter '{}' setting a key in a preset some observable runs", p.name),
                       "sets for no such preset");
        }
        for (const auto& [ob, key] : e.readouts)
            if (!obs_names.count(ob)) t.fail("readouts", "observable names of the campaign", "\"" + ob + "\"");
        c.effects.push_back(std::move(e));
    }
    for (const TableReader& t : root.tables("selfcheck")) {
        SelfcheckCase sc;
        sc.effect = t.string("effect");
        if (sc.effect != "none" && !effect_names.count(sc.effect)) t.fail("effect", "the name of an [[effects]] entry, or \"none\" (the base model)", "\"" + sc.effect + "\"");
        std::vector<const Parameter*> wanted;
        for (const Parameter& p : c.parameters) wanted.push_back(&p);
        if (sc.effect != "none")
            for (const Parameter& p : c.effect(sc.effect).parameters) wanted.push_back(&p);
        const TableReader truth = t.table("truth");
        for (const Parameter* p : wanted) {
            if (!truth.has(p->name)) truth.fail(p->name, "the true value of every parameter of the case's model", "none");
            const double v = truth.number(p->name);
            if (!(v >= p->scale.lo && v <= p->scale.hi))
                truth.fail(p->name, fmt::format("a value in the parameter's range [{:g}, {:g}]", p->scale.lo, p->scale.hi), fmt::format("{:g}", v));
            sc.truth[p->name] = v;
        }
        truth.finish();
        t.finish();
        c.selfcheck.push_back(std::move(sc));
    }
    if (auto t = root.optional_table("run")) {
        if (t->has("cache_dir")) c.run.cache_dir = std::filesystem::absolute(dir / t->string("cache_dir")).lexically_normal();
        const std::int64_t th = t->integer("threads_per_run", 1);
        if (th < 1 || th > 1024) t->fail("threads_per_run", "an integer in [1, 1024]", std::to_string(th));
        c.run.threads_per_run = static_cast<int>(th);
        t->finish();
    }
    root.finish();
    return c;
}

}  // namespace tabor::calibration
