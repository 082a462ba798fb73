// Reading a scenario file. The schema is documented in docs/input_reference.md; every key read
// here is validated and every unknown key refused.
#include "tabor/dem/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "tabor/core/config.hpp"
#include "tabor/laws/contact_laws.hpp"

namespace tabor::dem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Names {
    std::map<std::string, int> materials, species, geometries, factories;
    std::vector<Material> material_list;
    std::vector<double> geometry_area;     // natural area for stress (0 = none)
    std::vector<Vec3> geometry_normal;     // natural direction for stress/position (0 = none)
};

Material read_material(const TableReader& t) {
    Material m;
    m.name = t.string("name");
    m.youngs_modulus_pa = t.positive("youngs_modulus_pa");
    m.poisson_ratio = t.in_range("poisson_ratio", -1.0, true, 0.5, true);
    m.density_kg_m3 = t.has("density_kg_m3") ? t.positive("density_kg_m3") : (t.non_negative("density_kg_m3", 0.0));
    t.finish();
    return m;
}

SizeDistribution read_size_distribution(const TableReader& t) {
    const std::string kind = t.choice("kind", {"truncated_gaussian", "lognormal", "bins", "mono"});
    const std::string key = t.path();
    try {
        if (kind == "truncated_gaussian") {
            auto d = SizeDistribution::truncated_gaussian(t.positive("mean_m"), t.positive("sigma_m"), t.positive("min_m"),
                                                          t.positive("max_m"), key);
            t.finish();
            return d;
        }
        if (kind == "lognormal") {
            const double mn = t.non_negative("min_m", 0.0);
            if (!t.has("max_m"))
                t.fail("max_m", "a maximum diameter (the neighbour search is sized on the largest particle; an "
                                "untruncated upper tail has no largest particle)", "nothing");
            const double mx = t.positive("max_m");
            SizeDistribution d = t.has("d50_m")
                                     ? SizeDistribution::lognormal_from_quantiles(t.positive("d10_m"), t.positive("d50_m"),
                                                                                  t.positive("d90_m"), mn, mx, key)
                                     : SizeDistribution::lognormal(std::log(t.positive("median_m")), t.positive("sigma_ln"), mn, mx, key);
            if (mn <= 0.0)
                t.fail("min_m", "a stated minimum diameter > 0 (an untruncated log-normal has arbitrarily small particles, "
                                "whose Rayleigh time step would be 0)", "nothing");
            t.finish();
            return d;
        }
        if (kind == "bins") {
            const std::string basis = t.choice("basis", {"number", "volume", "mass"});
            std::vector<SizeBin> bins;
            for (const TableReader& b : t.tables("bins")) {
                SizeBin s;
                s.lower_m = b.positive("lower_m");
                s.upper_m = b.positive("upper_m");
                s.fraction = b.non_negative("fraction");
                b.finish();
                bins.push_back(s);
            }
            if (bins.empty()) t.fail("bins", "a non-empty array of {lower_m, upper_m, fraction}", "nothing");
            auto d = SizeDistribution::bins(bins, basis == "number" ? BinBasis::number : BinBasis::volume, key);
            t.finish();
            return d;
        }
        auto d = SizeDistribution::mono(t.positive("diameter_m"), key);
        t.finish();
        return d;
    } catch (const std::invalid_argument& e) {
        throw ConfigError(t.file(), t.line_of("kind"), key, "a valid size distribution", e.what());
    }
}

/// `shape = {kind = "sphere" | "pair" | "triplet" | "spheres", ...}` of a species. Pair and
/// triplet take `aspect_ratio` (union length / width); "spheres" takes `spheres = [{offset, radius},
/// ...]` in any one length unit (the shape is rescaled to the volume-equivalent diameter drawn
/// from the size distribution). `resolution` is the column count per side of the mass-property
/// integration (clump.hpp; default 800).
ClumpShape read_shape(const TableReader& t) {
    const std::string kind = t.choice("kind", {"sphere", "pair", "triplet", "spheres"});
    if (kind == "sphere") {
        t.finish();
        return {};
    }
    const int n = static_cast<int>(t.integer("resolution", 800));
    if (n < 8 || n > 20000) t.fail("resolution", "an integer in [8, 20000]", std::to_string(n));
    std::vector<ClumpSphere> spheres;
    try {
        if (kind == "pair") spheres = pair_template(t.number("aspect_ratio"));
        else if (kind == "triplet") spheres = triplet_template(t.number("aspect_ratio"));
    } catch (const std::invalid_argument& e) {
        throw ConfigError(t.file(), t.line_of("aspect_ratio"), t.key_path("aspect_ratio"), "a valid aspect ratio", e.what());
    }
    if (kind == "spheres") {
        for (const TableReader& m : t.tables("spheres")) {
            spheres.push_back({m.vec3("offset"), m.positive("radius")});
            m.finish();
        }
        if (spheres.size() < 2) t.fail("spheres", "an array of at least two {offset = [x, y, z], radius} tables", fmt::format("{}", spheres.size()));
    }
    t.finish();
    try {
        return make_clump_shape(kind, spheres, n);
    } catch (const std::invalid_argument& e) {
        throw ConfigError(t.file(), t.line_of("kind"), t.key_path("kind"), "one connected body of overlapping spheres", e.what());
    }
}

std::unique_ptr<Geometry> read_geometry(const TableReader& t, int material, Names& names) {
    const std::string name = t.string("name");
    const std::string kind = t.choice("kind", {"plane", "disk", "cylinder", "half_cylinder", "truncated_cone", "box", "mesh"});
    std::unique_ptr<Geometry> g;
    double area = 0.0;
    Vec3 normal{};
    try {
        if (kind == "plane") {
            normal = normalized(t.vec3("normal"));
            g = std::make_unique<Plane>(t.vec3("point_m"), normal, name, material);
        } else if (kind == "disk") {
            const double r = t.positive("radius_m");
            normal = normalized(t.vec3("normal"));
            g = std::make_unique<Disk>(t.vec3("centre_m"), normal, r, name, material);
            area = M_PI * r * r;
        } else if (kind == "cylinder") {
            g = std::make_unique<Cylinder>(t.vec3("axis_point_m"), t.vec3("axis"), t.positive("radius_m"), t.positive("height_m"), name, material);
        } else if (kind == "half_cylinder") {
            normal = normalized(t.vec3("outward"));
            g = std::make_unique<HalfCylinder>(t.vec3("axis_point_m"), t.vec3("axis"), t.positive("radius_m"), t.positive("height_m"),
                                               normal, name, material);
        } else if (kind == "truncated_cone") {
            const double h = t.positive("height_m");
            g = std::make_unique<TruncatedCone>(t.vec3("axis_point_m"), t.vec3("axis"), 0.0, h, t.non_negative("bottom_radius_m"),
                                                t.non_negative("top_radius_m"), name, material);
        } else if (kind == "box") {
            g = std::make_unique<Box>(t.vec3("min_m"), t.vec3("max_m"), name, material);
        } else {
            std::filesystem::path file = t.string("file");
            if (file.is_relative()) file = std::filesystem::path(t.file()).parent_path() / file;
            g = std::make_unique<TriangleMesh>(TriangleMesh::from_stl(file.string(), t.positive("scale", 1.0),
                                                                      t.vec3("translation_m", {}), name, material));
        }
    } catch (const ConfigError&) {
        throw;
    } catch (const std::exception& e) {
        throw ConfigError(t.file(), t.line_of("kind"), t.path(), "a valid " + kind + " geometry", e.what());
    }
    if (t.has("area_m2")) area = t.positive("area_m2");
    t.string("material");
    t.finish();
    names.geometry_area.push_back(area);
    names.geometry_normal.push_back(normal);
    return g;
}

/// Interaction fields shared by [[interactions]] and stage changes.
void read_interaction_fields(const TableReader& t, InteractionChange& c) {
    if (t.has("restitution")) c.restitution = t.in_range("restitution", 0.0, true, 1.0, false);
    if (t.has("sliding_friction")) c.sliding_friction = t.non_negative("sliding_friction");
    if (t.has("rolling_friction")) c.rolling_friction = t.non_negative("rolling_friction");
    if (t.has("rolling_damping_ratio")) c.rolling_damping_ratio = t.non_negative("rolling_damping_ratio");
    if (t.has("work_of_adhesion_j_m2") && t.has("edem_interfacial_energy_j_m2"))
        t.fail("edem_interfacial_energy_j_m2", "either work_of_adhesion_j_m2 (w) or edem_interfacial_energy_j_m2 (Γ = w/2), not both",
               "both");
    if (t.has("work_of_adhesion_j_m2")) c.work_of_adhesion_j_m2 = t.non_negative("work_of_adhesion_j_m2");
    if (t.has("edem_interfacial_energy_j_m2"))
        c.work_of_adhesion_j_m2 = contact::work_of_adhesion_from_edem_interfacial_energy(t.non_negative("edem_interfacial_energy_j_m2"));
    if (t.has("normal_model"))
        c.normal = parse_normal_model(
            t.choice("normal_model", {"hertz", "jkr_edem_v1", "jkr_hysteretic", "dmt", "thornton_ning", "eepa", "tabulated"}));
    // tabulated (laws/tabulated_law.hpp): the FEM table (path relative to this input file), the
    // LJ range z0 of the pair, and the allowed relative difference of a contact's μ from the table's
    if (t.has("tabulated_law_file")) {
        std::filesystem::path file = t.string("tabulated_law_file");
        if (file.is_relative()) file = std::filesystem::path(t.file()).parent_path() / file;
        try {
            c.tabulated = std::make_shared<const contact::TabulatedLaw>(contact::read_tabulated_law(file));
        } catch (const contact::TableError& e) {
            throw ConfigError(t.file(), t.line_of("tabulated_law_file"), t.key_path("tabulated_law_file"),
                              "a readable tabulated law (CSV written by `tabor fem`)", e.what());
        }
        c.tabulated_law_file = file.string();
    }
    if (t.has("equilibrium_distance_m")) c.equilibrium_distance_m = t.in_range("equilibrium_distance_m", 0.0, false, INFINITY, true);
    if (t.has("tabulated_tabor_tolerance")) c.tabulated_tabor_tolerance = t.in_range("tabulated_tabor_tolerance", 0.0, false, INFINITY, true);
    if (t.has("rolling_model")) c.rolling = parse_rolling_model(t.choice("rolling_model", {"none", "type_a", "type_c"}));
    if (t.has("slip_rule")) c.slip_rule = parse_slip_rule(t.choice("slip_rule", {"spring_carries_cap", "spring_capped"}));
    // Thornton–Ning: the limiting contact pressure (Pa)
    if (t.has("yield_pressure_pa")) c.yield_pressure_pa = t.in_range("yield_pressure_pa", 0.0, true, INFINITY, true);
    // EEPA (Thakur et al. 2014): k1 in N/m^n, λ_p, n, f0 in N (≤ 0), k_adh in N/m^χ, χ
    if (t.has("eepa_k1_n_per_m_pow_n")) c.eepa_k1 = t.in_range("eepa_k1_n_per_m_pow_n", 0.0, true, INFINITY, true);
    if (t.has("eepa_plasticity_ratio")) c.eepa_plasticity_ratio = t.in_range("eepa_plasticity_ratio", 0.0, false, 1.0, true);
    if (t.has("eepa_exponent")) c.eepa_exponent = t.in_range("eepa_exponent", 1.0, false, INFINITY, true);
    if (t.has("eepa_constant_pull_off_n")) c.eepa_constant_pull_off_n = t.in_range("eepa_constant_pull_off_n", -INFINITY, true, 0.0, false);
    if (t.has("eepa_adhesion_stiffness_n_per_m_pow_chi"))
        c.eepa_adhesion_stiffness = t.non_negative("eepa_adhesion_stiffness_n_per_m_pow_chi");
    if (t.has("eepa_adhesion_exponent")) c.eepa_adhesion_exponent = t.in_range("eepa_adhesion_exponent", 0.0, true, INFINITY, true);
    for (const char* k : {"restitution", "sliding_friction", "rolling_friction", "rolling_damping_ratio", "work_of_adhesion_j_m2",
                          "edem_interfacial_energy_j_m2", "normal_model", "rolling_model", "slip_rule", "yield_pressure_pa", "eepa_k1_n_per_m_pow_n",
                          "eepa_plasticity_ratio", "eepa_exponent", "eepa_constant_pull_off_n", "eepa_adhesion_stiffness_n_per_m_pow_chi",
                          "eepa_adhesion_exponent", "tabulated_law_file", "equilibrium_distance_m", "tabulated_tabor_tolerance"})
        (void)t.has(k);
}

/// The keys each plastic law needs, and the keys of one law given with another (refused: a
/// parameter that would be silently ignored).
void check_law_keys(const TableReader& t, NormalModel law) {
    const bool tn = law == NormalModel::thornton_ning, eepa = law == NormalModel::eepa;
    if (tn && !t.has("yield_pressure_pa"))
        t.fail("yield_pressure_pa", "the limiting contact pressure p_y in Pa (required by normal_model = \"thornton_ning\")", "nothing");
    if (!tn && t.has("yield_pressure_pa"))
        t.fail("yield_pressure_pa", "no yield pressure: it is used by normal_model = \"thornton_ning\" only",
               std::string("normal_model = \"") + std::string(to_string(law)) + "\"");
    if (eepa && !t.has("eepa_k1_n_per_m_pow_n"))
        t.fail("eepa_k1_n_per_m_pow_n", "the EEPA loading stiffness k1 in N/m^n (required by normal_model = \"eepa\")", "nothing");
    for (const char* k : {"eepa_k1_n_per_m_pow_n", "eepa_plasticity_ratio", "eepa_exponent", "eepa_constant_pull_off_n",
                          "eepa_adhesion_stiffness_n_per_m_pow_chi", "eepa_adhesion_exponent"})
        if (!eepa && t.has(k))
            t.fail(k, "no EEPA parameter: it is used by normal_model = \"eepa\" only",
                   std::string("normal_model = \"") + std::string(to_string(law)) + "\"");
    const bool tab = law == NormalModel::tabulated;
    if (tab) {
        if (!t.has("tabulated_law_file"))
            t.fail("tabulated_law_file", "the path of a tabulated law CSV (required by normal_model = \"tabulated\"; `tabor fem` writes "
                   "tabulated_law.csv, data/fem_tables/ has some)", "nothing");
        if (!t.has("equilibrium_distance_m"))
            t.fail("equilibrium_distance_m", "the Lennard-Jones range z0 in m (required by normal_model = \"tabulated\": with w, R*, E* it "
                   "gives each contact's Tabor parameter)", "nothing");
        if (!t.has("work_of_adhesion_j_m2") && !t.has("edem_interfacial_energy_j_m2"))
            t.fail("work_of_adhesion_j_m2", "a work of adhesion > 0 (required by normal_model = \"tabulated\": the table is in units of "
                   "pi w R*)", "nothing");
    }
    for (const char* k : {"tabulated_law_file", "equilibrium_distance_m", "tabulated_tabor_tolerance"})
        if (!tab && t.has(k))
            t.fail(k, "no tabulated-law parameter: it is used by normal_model = \"tabulated\" only",
                   std::string("normal_model = \"") + std::string(to_string(law)) + "\"");
    if (eepa && (t.has("work_of_adhesion_j_m2") || t.has("edem_interfacial_energy_j_m2")))
        t.fail(t.has("work_of_adhesion_j_m2") ? "work_of_adhesion_j_m2" : "edem_interfacial_energy_j_m2",
               "no work of adhesion with normal_model = \"eepa\" (its adhesion is eepa_constant_pull_off_n and "
               "eepa_adhesion_stiffness_n_per_m_pow_chi)",
               "a work of adhesion");
}

/// Resolve `between = [a, b]` into entries: species × species, species × geometry, or species × all
/// geometries ("*").
std::vector<InteractionChange> resolve_between(const TableReader& t, const Names& names) {
    const auto between = t.strings("between", {});
    if (between.size() != 2) t.fail("between", "an array of two names: [species, species or geometry or \"*\"]",
                                     fmt::format("{} names", between.size()));
    auto sp = names.species.find(between[0]);
    if (sp == names.species.end()) t.fail("between", "the first name to be a species", "\"" + between[0] + "\"");
    std::vector<InteractionChange> out;
    InteractionChange c;
    c.a = sp->second;
    if (between[1] == "*") {
        for (const auto& [n, g] : names.geometries) {
            c.wall = true;
            c.b = g;
            out.push_back(c);
        }
        return out;
    }
    if (auto s2 = names.species.find(between[1]); s2 != names.species.end()) {
        c.wall = false;
        c.b = s2->second;
    } else if (auto g = names.geometries.find(between[1]); g != names.geometries.end()) {
        c.wall = true;
        c.b = g->second;
    } else {
        t.fail("between", "the second name to be a species, a geometry or \"*\"", "\"" + between[1] + "\"");
    }
    out.push_back(c);
    return out;
}

Region read_region(const TableReader& t) {
    Region r;
    const std::string kind = t.choice("kind", {"box", "cylinder"});
    if (kind == "box") {
        r.kind = Region::Kind::box;
        r.lo = t.vec3("min_m");
        r.hi = t.vec3("max_m");
        for (int k = 0; k < 3; ++k)
            if (!(r.hi[k] > r.lo[k])) t.fail("max_m", "max_m > min_m in every component", fmt::format("component {}", k));
    } else {
        r.kind = Region::Kind::cylinder;
        r.base_centre = t.vec3("base_centre_m");
        r.radius_m = t.positive("radius_m");
        r.height_m = t.positive("height_m");
    }
    t.finish();
    return r;
}

StopCondition read_stop(const TableReader& t, const Names& names, const ScenarioPlugins& plugins) {
    StopCondition s;
    std::vector<std::string> kinds = {"elapsed", "geometry_stress", "geometry_force", "geometry_position", "kinetic_energy",
                                      "max_speed", "speed_quantile", "particle_count"};
    for (const auto& [name, reader] : plugins.history_stops) kinds.push_back(name);
    const std::string kind = t.choice("kind", kinds);
    s.after_s = t.non_negative("after_s", 0.0);
    auto threshold = [&](const std::string& unit) {
        const std::string which = t.one_of({"above_" + unit, "below_" + unit});
        s.above = which.rfind("above_", 0) == 0;
        s.value = t.number(which);
        return which;
    };
    auto geometry = [&]() {
        const std::string g = t.string("geometry");
        auto it = names.geometries.find(g);
        if (it == names.geometries.end()) t.fail("geometry", "the name of a geometry", "\"" + g + "\"");
        s.geometry = it->second;
        const Vec3 natural = names.geometry_normal[static_cast<std::size_t>(s.geometry)];
        s.direction = t.has("direction") ? normalized(t.vec3("direction")) : (norm(natural) > 0 ? natural : Vec3{0, 0, 1});
        if (t.has("direction") && norm(t.vec3("direction")) == 0.0) t.fail("direction", "a non-zero vector", "[0, 0, 0]");
        return g;
    };
    std::string label;
    if (kind == "elapsed") {
        s.kind = StopCondition::Kind::elapsed;
        s.above = true;
        s.value = t.positive("value_s");
        label = fmt::format("elapsed >= {:g} s", s.value);
    } else if (kind == "geometry_stress") {
        s.kind = StopCondition::Kind::geometry_stress;
        const std::string g = geometry();
        threshold("pa");
        s.area_m2 = t.has("area_m2") ? t.positive("area_m2") : names.geometry_area[static_cast<std::size_t>(s.geometry)];
        if (s.area_m2 <= 0.0) t.fail("area_m2", "an area (this geometry has no natural area)", "nothing");
        label = fmt::format("{} stress {} {:g} Pa", g, s.above ? ">=" : "<=", s.value);
    } else if (kind == "geometry_force") {
        s.kind = StopCondition::Kind::geometry_force;
        const std::string g = geometry();
        threshold("n");
        label = fmt::format("{} force {} {:g} N", g, s.above ? ">=" : "<=", s.value);
    } else if (kind == "geometry_position") {
        s.kind = StopCondition::Kind::geometry_position;
        const std::string g = geometry();
        threshold("m");
        label = fmt::format("{} position {} {:g} m", g, s.above ? ">=" : "<=", s.value);
    } else if (kind == "kinetic_energy") {
        s.kind = StopCondition::Kind::kinetic_energy;
        threshold("j");
        const std::string part = t.choice("part", {"total", "translational", "rotational"}, std::string("total"));
        s.energy_part = part == "total" ? StopCondition::EnergyPart::total
                        : part == "translational" ? StopCondition::EnergyPart::translational
                                                  : StopCondition::EnergyPart::rotational;
        label = fmt::format("{}kinetic energy {} {:g} J", part == "total" ? "" : part + " ", s.above ? ">=" : "<=", s.value);
    } else if (kind == "max_speed") {
        s.kind = StopCondition::Kind::max_speed;
        threshold("m_s");
        label = fmt::format("max speed {} {:g} m/s", s.above ? ">=" : "<=", s.value);
    } else if (kind == "speed_quantile") {
        s.kind = StopCondition::Kind::speed_quantile;
        s.quantile = t.in_range("quantile", 0.0, true, 1.0, false);
        threshold("m_s");
        label = fmt::format("speed quantile {:g} {} {:g} m/s", s.quantile, s.above ? ">=" : "<=", s.value);
    } else if (plugins.history_stops.count(kind)) {
        s.kind = StopCondition::Kind::history;
        const std::string g = geometry();
        HistoryStop h = plugins.history_stops.at(kind)(t, g);
        s.judge = std::move(h.judge);
        label = std::move(h.label);
    } else if (kind == "particle_count") {
        s.kind = StopCondition::Kind::particle_count;
        s.above = true;
        s.value = static_cast<double>(t.integer("at_least"));
        label = fmt::format("particles >= {:g}", s.value);
    }
    if (s.after_s > 0) label += fmt::format(" (after {:g} s)", s.after_s);
    s.label = label;
    t.finish();
    return s;
}

std::string toml_text(const toml::table& t) {
    std::ostringstream os;
    os << t;
    return os.str();
}

/// The reader behind load_scenario: one member per table of the input, in the order they are read
/// (a later table refers to names an earlier one defined).
class ScenarioReader {
public:
    ScenarioReader(const std::string& file, const std::vector<std::string>& overrides, const ScenarioPlugins& extensions)
        : path(file), plugins(extensions), root_table(parse_config_file(file, overrides)), root(root_table, file), sc(std::make_unique<Scenario>()),
          sim(sc->sim) {
        sc->file = file;
        sc->effective_config = toml_text(root_table);
    }

    std::unique_ptr<Scenario> read() {
        read_run();
        read_domain();
        read_output();
        read_materials();
        read_species();
        read_geometries();
        read_interactions();
        read_factories();
        read_stages();
        read_driver();
        check_consistency();
        return std::move(sc);
    }

private:
    /// `[run]`: name, seed, time step, neighbour skin, type A rolling rule, spatial sort, stiffness check, sleeping.
    void read_run() {
        const TableReader run = root.table("run");
        sc->name = run.string("name", std::filesystem::path(path).stem().string());
        // the name is the default output folder out/<name>: one plain path component
        if (sc->name.empty() || sc->name == "." || sc->name == ".." || sc->name.find('/') != std::string::npos ||
            sc->name.find('\0') != std::string::npos)
            run.fail("name", "a non-empty name without '/' that is not '.' or '..' (it names the folder out/<name>)", "\"" + sc->name + "\"");
        const std::int64_t seed = run.integer("seed", 1);
        if (seed < 0) run.fail("seed", "an integer >= 0", std::to_string(seed));
        sc->seed = static_cast<std::uint64_t>(seed);
        if (run.has("timestep_s") && run.has("timestep_fraction_of_rayleigh"))
            run.fail("timestep_s", "either timestep_s or timestep_fraction_of_rayleigh", "both");
        if (run.has("timestep_s")) sim.dt = run.positive("timestep_s");
        sim.timestep_fraction = run.in_range("timestep_fraction_of_rayleigh", 0.0, true, 1.0, false, 0.2);
        sim.skin_m = run.non_negative("neighbour_skin_m", 0.0);
        // type A rolling resistance: the per-contact cap (default) or static/kinetic friction of each
        // body's spin (Simulation::TypeARolling; docs/contact_physics.md)
        sim.type_a_rolling = run.choice("type_a_rolling", {"static_kinetic", "per_contact_cap"}, std::string("static_kinetic")) == "per_contact_cap"
                                 ? Simulation::TypeARolling::per_contact_cap
                                 : Simulation::TypeARolling::static_kinetic;
        // memory locality only (Simulation::spatial_sort: on unless turned off; results differ from
        // an unsorted run in the last bits, tests/dem/test_spatial_sort.cpp)
        sim.spatial_sort = run.boolean("spatial_sort", true);
        const std::int64_t every = run.integer("stiffness_check_interval_steps", 50);
        if (every < 0) run.fail("stiffness_check_interval_steps", "an integer >= 0 (0: no stiffness check)", std::to_string(every));
        sim.stiffness_check.interval_steps = static_cast<std::uint64_t>(every);
        // an accelerator, off by default (Simulation::Sleep; validation: docs/performance.md)
        if (auto sl = run.optional_table("sleep")) {
            sim.sleep.enabled = sl->boolean("enabled", false);
            sim.sleep.speed_m_s = sl->positive("speed_m_s", sim.sleep.speed_m_s);
            sim.sleep.after_s = sl->positive("after_s", sim.sleep.after_s);
            sl->finish();
        }
        run.finish();
    }

    /// `[domain]`: box and periodic axes.
    void read_domain() {
        const TableReader d = root.table("domain");
        sim.domain.lo = d.vec3("min_m");
        sim.domain.hi = d.vec3("max_m");
        for (int k = 0; k < 3; ++k)
            if (!(sim.domain.hi[k] > sim.domain.lo[k])) d.fail("max_m", "max_m > min_m in every component", fmt::format("component {} not", k));
        const auto per = d.booleans("periodic", {false, false, false});
        periodic_line = d.line_of("periodic");
        if (per.size() != 3) d.fail("periodic", "an array of 3 booleans", fmt::format("{} values", per.size()));
        for (int k = 0; k < 3; ++k) sim.domain.periodic[k] = per[static_cast<std::size_t>(k)];
        d.finish();
    }

    /// `[output]`: intervals of the time series, snapshots, checkpoints and progress lines.
    void read_output() {
        if (auto o = root.optional_table("output")) {
            sc->output.timeseries_interval_s = o->non_negative("timeseries_interval_s", 0.0);
            sc->output.vtk_interval_s = o->non_negative("vtk_interval_s", 0.0);
            sc->output.checkpoint_interval_s = o->non_negative("checkpoint_interval_s", 0.0);
            sc->output.progress_interval_wall_s = o->non_negative("progress_interval_s", 2.0);
            sc->output.vtk = o->boolean("vtk", true);
            o->finish();
        }
    }

    /// `[[materials]]`: unique names, elastic constants, density.
    void read_materials() {
        for (const TableReader& t : root.tables("materials")) {
            Material m = read_material(t);
            if (names.materials.count(m.name)) t.fail("name", "a unique material name", "\"" + m.name + "\" again");
            names.materials[m.name] = static_cast<int>(names.material_list.size());
            names.material_list.push_back(m);
            sc->material_names.push_back(m.name);
        }
        if (names.material_list.empty()) root.fail("materials", "at least one [[materials]] entry", "none");
    }

    /// `[[species]]`: material, size distribution, shape.
    void read_species() {
        for (const TableReader& t : root.tables("species")) {
            Species s;
            s.name = t.string("name");
            s.material = material_of(t);
            if (s.material.density_kg_m3 <= 0.0)
                t.fail("material", "a material with density_kg_m3 > 0 (particles need a density)", "\"" + s.material.name + "\"");
            s.size = read_size_distribution(t.table("size_distribution"));
            if (auto shape = t.optional_table("shape")) s.shape = read_shape(*shape);
            t.finish();
            if (names.species.count(s.name)) t.fail("name", "a unique species name", "\"" + s.name + "\" again");
            names.species[s.name] = static_cast<int>(sim.species.size());
            sim.species.push_back(std::move(s));
        }
        if (sim.species.empty()) root.fail("species", "at least one [[species]] entry", "none");
    }

    /// `[[geometries]]`: walls and meshes, each with its material.
    void read_geometries() {
        for (const TableReader& t : root.tables("geometries")) {
            const std::string gname = t.string("name");
            if (names.geometries.count(gname) || names.species.count(gname))
                t.fail("name", "a name not used by another geometry or species", "\"" + gname + "\"");
            const Material& m = material_of(t);
            const int gi = static_cast<int>(sim.geometries.size());
            sim.geometries.push_back(read_geometry(t, names.materials.at(m.name), names));
            names.geometries[gname] = gi;
            geometry_materials.push_back(m);
        }
    }

    /// `[[interactions]]`: the laws of every species pair and species–geometry pair (all must be given).
    void read_interactions() {
        std::vector<Material> species_materials;
        for (const Species& s : sim.species) species_materials.push_back(s.material);
        sim.table = InteractionTable(species_materials, geometry_materials);
        const std::size_t ns = sim.species.size(), ng = sim.geometries.size();
        std::vector<char> given_pp(ns * ns, 0), given_pw(ns * ng, 0);
        for (const TableReader& t : root.tables("interactions")) {
            InteractionChange fields;
            read_interaction_fields(t, fields);
            for (const char* k : {"normal_model", "restitution", "sliding_friction"})
                if (!t.has(k)) t.fail(k, "a value (required in [[interactions]])", "nothing");
            check_law_keys(t, *fields.normal);
            for (InteractionChange c : resolve_between(t, names)) {
                InteractionChange f = fields;
                f.wall = c.wall;
                f.a = c.a;
                f.b = c.b;
                const Interaction in = f.apply(Interaction{});
                if (c.wall) {
                    sim.table.set_wall(static_cast<std::size_t>(c.a), static_cast<std::size_t>(c.b), in);
                    given_pw[static_cast<std::size_t>(c.a) * ng + static_cast<std::size_t>(c.b)] = 1;
                } else {
                    sim.table.set_pair(static_cast<std::size_t>(c.a), static_cast<std::size_t>(c.b), in);
                    given_pp[static_cast<std::size_t>(c.a) * ns + static_cast<std::size_t>(c.b)] = 1;
                    given_pp[static_cast<std::size_t>(c.b) * ns + static_cast<std::size_t>(c.a)] = 1;
                }
            }
            t.finish();
        }
        for (std::size_t a = 0; a < ns; ++a) {
            for (std::size_t b = 0; b < ns; ++b)
                if (!given_pp[a * ns + b])
                    root.fail("interactions", fmt::format("an [[interactions]] entry with between = [\"{}\", \"{}\"]", sim.species[a].name,
                                                          sim.species[b].name),
                              "none");
            for (std::size_t g = 0; g < ng; ++g)
                if (!given_pw[a * ng + g])
                    root.fail("interactions",
                              fmt::format("an [[interactions]] entry with between = [\"{}\", \"{}\"] (or \"*\" for all geometries)",
                                          sim.species[a].name, sim.geometries[g]->name()),
                              "none");
        }
    }

    /// `[[factories]]`: static and dynamic particle sources, their regions and targets.
    void read_factories() {
        for (const TableReader& t : root.tables("factories")) {
            Factory f;
            f.name = t.string("name");
            f.dynamic = t.choice("kind", {"static", "dynamic"}) == "dynamic";
            const std::string sp = t.string("species");
            auto it = names.species.find(sp);
            if (it == names.species.end()) t.fail("species", "the name of a species", "\"" + sp + "\"");
            f.species = it->second;
            f.region = read_region(t.table("region"));
            for (int k = 0; k < 3; ++k)
                f.region.wraps[k] = f.region.kind == Region::Kind::box && sim.domain.periodic[k] &&
                                    f.region.lo[k] <= sim.domain.lo[k] && f.region.hi[k] >= sim.domain.hi[k];
            const std::string target = t.one_of({"count", "mass_kg", "solid_fraction"});
            if (target == "count") {
                const auto c = t.integer("count");
                if (c <= 0) t.fail("count", "an integer > 0", std::to_string(c));
                f.target_count = static_cast<std::uint64_t>(c);
            } else if (target == "mass_kg") {
                f.target_mass_kg = t.positive("mass_kg");
            } else {
                f.target_solid_fraction = t.in_range("solid_fraction", 0.0, true, 0.74, false);
            }
            if (f.dynamic) {
                const std::string rate = t.one_of({"rate_per_s", "mass_rate_kg_s"});
                (rate == "rate_per_s" ? f.rate_per_s : f.mass_rate_kg_s) = t.positive(rate);
            }
            f.initial_velocity_m_s = t.vec3("initial_velocity_m_s", {});
            const std::int64_t attempts = t.integer("max_attempts", 2000);
            if (attempts <= 0 || attempts > std::numeric_limits<int>::max())
                t.fail("max_attempts", fmt::format("an integer in [1, {}]", std::numeric_limits<int>::max()), std::to_string(attempts));
            f.max_attempts = static_cast<int>(attempts);
            const Species& fs = sim.species[static_cast<std::size_t>(f.species)];
            const double dmax = fs.size.max_diameter();
            // a clump is placed by the sphere about its centre of mass that holds all its members
            const double reach = fs.shape.is_clump() ? dmax * fs.shape.extent_ratio() : 0.5 * dmax;
            Vec3 probe;
            std::mt19937_64 rng(1);
            if (!f.region.sample_centre(rng, reach, probe))
                t.fail("region", fmt::format("a region that can hold the largest particle of '{}' (diameter {:g} m{})", sp, dmax,
                                             fs.shape.is_clump() ? fmt::format(", clump reach {:g} m from its centre", reach) : ""),
                       "a region too small for it");
            Vec3 rlo, rhi;
            f.region.bounds(rlo, rhi);
            if (!sim.domain.contains(rlo) || !sim.domain.contains(rhi))
                t.fail("region", "a region inside the domain", "a region reaching outside [domain]");
            t.finish();
            if (names.factories.count(f.name)) t.fail("name", "a unique factory name", "\"" + f.name + "\" again");
            names.factories[f.name] = static_cast<int>(sc->factories.size());
            sc->factories.push_back(std::move(f));
        }
    }

    /// `[[stages]]`: the staged protocol (motions, switches, factories, stop conditions).
    void read_stages() {
        for (const TableReader& t : root.tables("stages")) {
            Stage s;
            s.name = t.string("name");
            s.max_duration_s = t.positive("max_duration_s");
            if (t.has("gravity_m_s2")) s.gravity_m_s2 = t.vec3("gravity_m_s2");
            for (const std::string& fn : t.strings("factories", {})) {
                auto it = names.factories.find(fn);
                if (it == names.factories.end()) t.fail("factories", "names of [[factories]] entries", "\"" + fn + "\"");
                s.factories.push_back(it->second);
            }
            for (const TableReader& m : t.tables("motions")) {
                Motion mo;
                const std::string g = m.string("geometry");
                auto it = names.geometries.find(g);
                if (it == names.geometries.end()) m.fail("geometry", "the name of a geometry", "\"" + g + "\"");
                mo.geometry = it->second;
                mo.velocity_m_s = m.vec3("velocity_m_s", {});
                mo.angular_velocity_rad_s = m.vec3("angular_velocity_rad_s", {});
                if (m.has("rotation_centre_m")) mo.rotation_centre_m = m.vec3("rotation_centre_m");
                m.finish();
                s.motions.push_back(mo);
            }
            for (const TableReader& c : t.tables("interactions")) {
                InteractionChange fields;
                read_interaction_fields(c, fields);
                if (fields.normal && *fields.normal == NormalModel::tabulated && !(fields.tabulated && fields.equilibrium_distance_m))
                    c.fail(fields.tabulated ? "equilibrium_distance_m" : "tabulated_law_file",
                           "tabulated_law_file and equilibrium_distance_m with a stage's switch to normal_model = \"tabulated\"", "not both");
                for (InteractionChange e : resolve_between(c, names)) {
                    InteractionChange f = fields;
                    f.wall = e.wall;
                    f.a = e.a;
                    f.b = e.b;
                    s.interactions.push_back(f);
                }
                c.finish();
            }
            for (const TableReader& c : t.tables("stop")) s.stop.push_back(read_stop(c, names, plugins));
            t.finish();
            sc->stages.push_back(std::move(s));
        }
        if (sc->stages.empty()) root.fail("stages", "at least one [[stages]] entry", "none");
    }

    /// `[scenario]`: the driver (heap, uniaxial, spreading, ... from the plugins) reads its own options.
    void read_driver() {
        toml::table empty;
        const std::optional<TableReader> d = root.optional_table("scenario");
        const TableReader table = d ? *d : TableReader(empty, path, "scenario", 0);
        if (plugins.make_driver) {
            sc->driver = plugins.make_driver(table, *sc);
        } else {
            table.choice("kind", {"generic"}, std::string("generic"));
            table.finish();
            sc->driver = make_generic_driver();
        }
        root.finish();
    }

    /// Physical consistency that needs everything above: the time step, periodic lengths.
    void check_consistency() {
        if (sim.dt <= 0.0) sim.dt = sim.timestep_fraction * sim.rayleigh_time_step();
        const double rmax = sim.max_radius();
        for (int k = 0; k < 3; ++k)
            if (sim.domain.periodic[k] && sim.domain.length(k) < 6.0 * rmax)
                throw ConfigError(path, periodic_line, "domain.periodic",
                                  fmt::format("a periodic length of at least 3 largest diameters ({:g} m) along axis {}", 6.0 * rmax, k),
                                  fmt::format("{:g} m", sim.domain.length(k)));
    }

    /// The material named by `t`'s `material` key.
    const Material& material_of(const TableReader& t) const {
        const std::string m = t.string("material");
        auto it = names.materials.find(m);
        if (it == names.materials.end()) t.fail("material", "the name of a [[materials]] entry", "\"" + m + "\"");
        return names.material_list[static_cast<std::size_t>(it->second)];
    }

    const std::string& path;
    const ScenarioPlugins& plugins;
    const toml::table root_table;
    const TableReader root;
    std::unique_ptr<Scenario> sc;
    Simulation& sim;
    Names names;
    int periodic_line = 0;
    std::vector<Material> geometry_materials;
};

}  // namespace

std::unique_ptr<Scenario> load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                                        const ScenarioPlugins& plugins) {
    return ScenarioReader(path, overrides, plugins).read();
}

Interaction InteractionChange::apply(Interaction in) const {
    if (restitution) in.restitution = *restitution;
    if (sliding_friction) in.sliding_friction = *sliding_friction;
    if (rolling_friction) in.rolling_friction = *rolling_friction;
    if (work_of_adhesion_j_m2) in.work_of_adhesion_j_m2 = *work_of_adhesion_j_m2;
    if (rolling_damping_ratio) in.rolling_damping_ratio = *rolling_damping_ratio;
    if (normal) in.normal = *normal;
    if (rolling) in.rolling = *rolling;
    if (slip_rule) in.slip_rule = *slip_rule;
    if (yield_pressure_pa) in.yield_pressure_pa = *yield_pressure_pa;
    if (eepa_k1) in.eepa.k1 = *eepa_k1;
    if (eepa_plasticity_ratio) in.eepa.plasticity_ratio = *eepa_plasticity_ratio;
    if (eepa_exponent) in.eepa.exponent = *eepa_exponent;
    if (eepa_constant_pull_off_n) in.eepa.constant_pull_off_n = *eepa_constant_pull_off_n;
    if (eepa_adhesion_stiffness) in.eepa.adhesion_stiffness = *eepa_adhesion_stiffness;
    if (eepa_adhesion_exponent) in.eepa.adhesion_exponent = *eepa_adhesion_exponent;
    if (tabulated) in.tabulated = tabulated;
    if (tabulated_law_file) in.tabulated_law_file = *tabulated_law_file;
    if (equilibrium_distance_m) in.equilibrium_distance_m = *equilibrium_distance_m;
    if (tabulated_tabor_tolerance) in.tabulated_tabor_tolerance = *tabulated_tabor_tolerance;
    return in;
}

double StopCondition::measure(const Simulation& sim) const {
    switch (kind) {
        case Kind::elapsed: return 0.0;  // handled by the runner (stage time)
        case Kind::geometry_stress: return -dot(sim.geometries[static_cast<std::size_t>(geometry)]->force(), direction) / area_m2;
        case Kind::geometry_force: return -dot(sim.geometries[static_cast<std::size_t>(geometry)]->force(), direction);
        case Kind::geometry_position: return dot(sim.geometries[static_cast<std::size_t>(geometry)]->position(), direction);
        case Kind::kinetic_energy:
            return energy_part == EnergyPart::total           ? sim.kinetic_energy()
                   : energy_part == EnergyPart::translational ? sim.translational_kinetic_energy()
                                                              : sim.rotational_kinetic_energy();
        case Kind::max_speed: return sim.max_speed();
        case Kind::speed_quantile: return sim.speed_quantile(quantile);
        case Kind::particle_count: {  // bodies, as the factories count them: a clump once
            std::size_t members = 0;
            for (const Clump& c : sim.clumps) members += c.count;
            return static_cast<double>(sim.particles.size() - members + sim.clumps.size());
        }
        case Kind::history: return 0.0;  // judged on the stage's rows (StopCondition::judge)
    }
    return 0.0;
}

std::unique_ptr<ScenarioDriver> make_generic_driver() {
    class GenericDriver final : public ScenarioDriver {
    public:
        std::string kind() const override { return "generic"; }
        nlohmann::json readout(const RunData&) const override { return nlohmann::json::object(); }
    };
    return std::make_unique<GenericDriver>();
}

}  // namespace tabor::dem
