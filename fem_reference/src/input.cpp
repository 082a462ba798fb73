// Tabor FEM reference — input reading and output writing (see input.hpp).
#include "tabor/fem/input.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "tabor/laws/parameter_map.hpp"
#include "tabor/core/config.hpp"
#include "tabor/laws/contact_laws.hpp"

namespace tabor::fem {

namespace {

using tabor::TableReader;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// δ scale of Maugis units: (π²w²R*/K²)^{1/3}, K = 4E*/3.
double maugis_delta_scale(double w, double E, double R) {
    const double K = 4.0 * E / 3.0;
    return std::cbrt(std::numbers::pi * std::numbers::pi * w * w * R / (K * K));
}

}  // namespace

FemRun load_fem_input(const std::string& file, const std::vector<std::string>& overrides) {
    const toml::table root_table = tabor::parse_config_file(file, overrides);
    TableReader root(root_table, file);
    FemRun run;
    run.file = file;
    FemProblem& p = run.problem;
    if (const auto t = root.optional_table("problem")) {  // the 3-D patch problem has its own reader (patch3d_input.hpp)
        t->choice("kind", {"axisymmetric_adhesion"});
        t->finish();
    }
    {
        const auto t = root.optional_table("run");
        run.name = t ? t->string("name", std::filesystem::path(file).stem().string()) : std::filesystem::path(file).stem().string();
        if (t) t->finish();
    }
    {
        const TableReader c = root.table("contact");
        if (c.has("effective_radius_m") || c.has("effective_modulus_pa")) {
            p.contact.effective_radius_m = c.positive("effective_radius_m");
            p.contact.effective_modulus_pa = c.positive("effective_modulus_pa");
            p.contact.radius1_m = p.contact.effective_radius_m;
            p.contact.radius2_m = kInf;
            run.survey_youngs_modulus_pa = 0;
        } else {
            TwoSpheres s;
            s.radius1_m = c.positive("radius_m");
            const bool wall = c.boolean("wall", false);
            if (wall && c.has("radius2_m")) c.fail("radius2_m", "no radius2_m with wall = true", "both");
            s.radius2_m = wall ? kInf : c.positive("radius2_m", s.radius1_m);
            s.youngs_modulus1_pa = c.positive("youngs_modulus_pa");
            s.poisson_ratio1 = c.in_range("poisson_ratio", -1.0, true, 0.5, true);
            const bool rigid = c.boolean("rigid2", false);
            if (rigid && c.has("youngs_modulus2_pa")) c.fail("youngs_modulus2_pa", "no youngs_modulus2_pa with rigid2 = true", "both");
            s.youngs_modulus2_pa = rigid ? kInf : c.positive("youngs_modulus2_pa", s.youngs_modulus1_pa);
            s.poisson_ratio2 = c.in_range("poisson_ratio2", -1.0, true, 0.5, true, s.poisson_ratio1);
            p.contact = fem_contact_from_spheres(s);
            run.survey_youngs_modulus_pa = s.youngs_modulus1_pa;
            run.survey_poisson_ratio = s.poisson_ratio1;
        }
        c.finish();
    }
    const double R = p.contact.effective_radius_m, E = p.contact.effective_modulus_pa;
    // The FEM reference resolves a micro-contact: sizes from 1 nm to 1 m, moduli from 1 kPa to
    // 10 TPa (beyond either end, the scaled equations leave double precision).
    if (!(R >= 1e-9 && R <= 1.0))
        throw ConfigError(file, root.line_of("contact"), "contact", "an effective radius R* in [1e-9, 1] m", fmt::format("{:g} m", R));
    if (!(E >= 1e3 && E <= 1e13))
        throw ConfigError(file, root.line_of("contact"), "contact", "an effective modulus E* in [1e3, 1e13] Pa", fmt::format("{:g} Pa", E));
    {
        const TableReader s = root.table("surface");
        const std::string law = s.choice("law", {"lennard_jones", "repulsive"});
        p.law = law == "repulsive" ? SurfaceLaw::repulsive : SurfaceLaw::lennard_jones;
        p.profile = s.choice("profile", {"spheres", "paraboloid"}, std::string("spheres")) == "paraboloid" ? ProfileShape::paraboloid
                                                                                                          : ProfileShape::spheres;
        if (p.law == SurfaceLaw::lennard_jones) {
            const std::string wk = s.one_of({"work_of_adhesion_j_m2", "edem_interfacial_energy_j_m2"});
            p.work_of_adhesion_j_m2 = wk == "work_of_adhesion_j_m2" ? s.positive(wk)
                                                                    : contact::work_of_adhesion_from_edem_interfacial_energy(s.positive(wk));
            if (!(p.work_of_adhesion_j_m2 <= 100.0)) s.fail(wk, "a work of adhesion of at most 100 J/m^2 (surfaces have < 10)", fmt::format("{:g} J/m^2", p.work_of_adhesion_j_m2));
            const std::string zk = s.one_of({"equilibrium_distance_m", "tabor_parameter"});
            p.equilibrium_distance_m = zk == "equilibrium_distance_m" ? s.positive(zk)
                                                                      : equilibrium_distance_for_tabor(R, E, p.work_of_adhesion_j_m2, s.positive(zk));
            // from the DMT side (0.01) to deep JKR (100): the mesh is sized by μ², so beyond these
            // ends the contact edge cannot be resolved by any mesh that fits in memory
            const double mu = tabor_parameter(R, E, p.work_of_adhesion_j_m2, p.equilibrium_distance_m);
            if (!(mu >= 0.01 && mu <= 100.0))
                s.fail(zk, "a Tabor parameter in [0.01, 100]", fmt::format("mu = {:g}", mu));
        }
        s.finish();
    }
    {
        const TableReader t = root.table("path");
        const double w = p.work_of_adhesion_j_m2, z0 = p.equilibrium_distance_m;
        auto delta = [&](const std::string& base, std::optional<double> fallback) -> double {
            std::vector<std::string> keys = {base + "_m", base + "_over_radius"};
            if (w > 0) { keys.push_back(base + "_maugis"); keys.push_back(base + "_over_z0"); }
            int n = 0;
            for (const auto& k : keys) n += t.has(k);
            if (n == 0 && fallback) return *fallback;
            const std::string k = t.one_of(keys);
            const double v = t.number(k);
            if (k == base + "_m") return v;
            if (k == base + "_over_radius") return v * R;
            if (k == base + "_maugis") return v * maugis_delta_scale(w, E, R);
            return v * z0;
        };
        // an approach of more than the radius is no contact of spheres
        auto within_radius = [&](const char* base, double v) {
            if (!(std::fabs(v) <= R)) t.fail(std::string(base) + "_*", "an approach within +-R* (the effective radius)", fmt::format("{:g} m", v));
            return v;
        };
        p.path.delta_start_m = within_radius("delta_start", delta("delta_start", std::nullopt));
        p.path.delta_max_m = within_radius("delta_max", delta("delta_max", std::nullopt));
        if (!(p.path.delta_max_m > p.path.delta_start_m)) t.fail("delta_max_*", "an approach larger than delta_start", fmt::format("{:g} m <= {:g} m", p.path.delta_max_m, p.path.delta_start_m));
        p.path.delta_end_m = within_radius("delta_end", delta("delta_end", p.path.delta_max_m));
        if (p.path.delta_end_m > p.path.delta_max_m) t.fail("delta_end_*", "an approach <= delta_max", fmt::format("{:g} m", p.path.delta_end_m));
        const auto steps = t.integer("steps_per_branch", 100);
        if (steps < 2 || steps > 100000) t.fail("steps_per_branch", "an integer in [2, 100000]", std::to_string(steps));
        p.path.steps_per_branch = static_cast<int>(steps);
        p.path.log_spacing = t.boolean("log_spacing", false);
        if (p.path.log_spacing && !(p.path.delta_start_m > 0)) t.fail("log_spacing", "delta_start > 0 for geometric steps", fmt::format("delta_start = {:g} m", p.path.delta_start_m));
        if (p.law == SurfaceLaw::repulsive && !(p.path.delta_start_m > 0))
            t.fail("delta_start_*", "delta_start > 0 for the repulsive (Hertz) law: it sets the smallest contact the mesh resolves",
                   fmt::format("{:g} m", p.path.delta_start_m));
        p.path.min_step_fraction = t.in_range("min_step_fraction", 0.0, true, 1.0, false, 1.0 / 32.0);
        // The secant force test (solver.hpp, PathSpec::force_jump_test) catches the μ ≈ 1 jump-in
        // but halves every coarse step of a curved, jump-free DMT-side path: by default it is on
        // from μ = 0.3 up (the rule of the verification cases), and the key overrides it.
        const bool transition_side = p.law == SurfaceLaw::lennard_jones && tabor_parameter(R, E, w, z0) >= 0.3;
        p.path.force_jump_test = t.boolean("force_jump_test", transition_side);
        t.finish();
    }
    if (const auto m = root.optional_table("mesh")) {
        const auto off = m->integer("refinement_offset", 0);
        if (off < -4 || off > 6) m->fail("refinement_offset", "an integer in [-4, 6]", std::to_string(off));
        p.mesh.refinement_offset = static_cast<int>(off);
        p.mesh.far_field_factor = m->in_range("far_field_factor", 10.0, false, 1e6, false, 1000.0);
        p.mesh.cells_per_radius = m->in_range("cells_per_radius", 2.0, false, 1000.0, false, 24.0);
        p.mesh.grading = m->in_range("grading", 0.05, false, 0.9, false, 0.5);
        auto optional_size = [&](const char* key) {
            const auto v = m->optional_number(key);
            if (v && !(*v > 0)) m->fail(key, "a length > 0 (m), or leave the key out for the automatic size", fmt::format("{:g}", *v));
            return v.value_or(0.0);
        };
        p.mesh.band_cell_m = optional_size("band_cell_m");
        p.mesh.band_radius_m = optional_size("band_radius_m");
        p.mesh.zone_radius_m = optional_size("zone_radius_m");
        const auto deg = m->integer("degree", 2), mdeg = m->integer("mapping_degree", 2), fq = m->integer("face_quadrature", 5);
        if (deg < 1 || deg > 4) m->fail("degree", "an integer in [1, 4]", std::to_string(deg));
        if (mdeg < 1 || mdeg > 4) m->fail("mapping_degree", "an integer in [1, 4]", std::to_string(mdeg));
        if (fq < 2 || fq > 12) m->fail("face_quadrature", "an integer in [2, 12]", std::to_string(fq));
        p.mesh.degree = static_cast<unsigned>(deg);
        p.mesh.mapping_degree = static_cast<unsigned>(mdeg);
        p.mesh.face_quadrature = static_cast<unsigned>(fq);
        // adaptive refinement at the contact edge (solver.hpp, MeshSpec::adaptive): opt-in, LJ only
        p.mesh.adaptive = m->boolean("adaptive", false);
        p.mesh.adaptive_start_factor = m->in_range("adaptive_start_factor", 1.0, false, 64.0, false, 4.0);
        p.mesh.adaptive_coarsen = m->boolean("adaptive_coarsen", true);
        if (p.mesh.adaptive && p.law != SurfaceLaw::lennard_jones)
            m->fail("adaptive", "false for the repulsive law (adaptive refinement follows the Lennard-Jones contact edge)", "true");
        m->finish();
    }
    if (const auto s = root.optional_table("solver")) {
        p.poisson_ratio = s->in_range("poisson_ratio", -1.0, true, 0.5, true, 0.3);
        p.newton_tolerance = s->in_range("newton_tolerance", 0.0, true, 1e-3, false, 1e-10);
        const auto it = s->integer("newton_max_iterations", 25);
        if (it < 2 || it > 500) s->fail("newton_max_iterations", "an integer in [2, 500]", std::to_string(it));
        p.newton_max_iterations = static_cast<int>(it);
        p.penalty_stiffness_factor = s->in_range("penalty_stiffness_factor", 1.0, false, 1e9, false, 1e5);
        s->finish();
    }
    if (const auto s = root.optional_table("survey")) {
        run.survey_radii_m = s->numbers("radii_m");
        run.survey_edem_gamma_j_m2 = s->numbers("edem_interfacial_energy_j_m2");
        for (double r : run.survey_radii_m)
            if (!(r > 0)) s->fail("radii_m", "radii > 0", fmt::format("{:g}", r));
        for (double g : run.survey_edem_gamma_j_m2)
            if (!(g > 0)) s->fail("edem_interfacial_energy_j_m2", "energies > 0", fmt::format("{:g}", g));
        if (run.survey_youngs_modulus_pa <= 0) s->fail("radii_m", "a [contact] given by radius_m and youngs_modulus_pa (the survey uses its material)", "effective_* keys");
        s->finish();
    }
    root.finish();
    return run;
}

nlohmann::json fem_summary_json(const FemRun& run, const FemResult& r) {
    const FemProblem& p = run.problem;
    const double R = p.contact.effective_radius_m, E = p.contact.effective_modulus_pa, w = p.work_of_adhesion_j_m2, z0 = p.equilibrium_distance_m;
    nlohmann::json j;
    j["name"] = run.name;
    j["input_file"] = run.file;
    j["completed"] = r.completed;
    j["message"] = r.message;
    j["law"] = p.law == SurfaceLaw::lennard_jones ? "lennard_jones" : "repulsive";
    j["profile"] = p.profile == ProfileShape::spheres ? "spheres" : "paraboloid";
    j["effective_radius_m"] = R;
    j["effective_modulus_pa"] = E;
    j["work_of_adhesion_j_m2"] = w;
    j["edem_interfacial_energy_j_m2"] = contact::edem_interfacial_energy_from_work_of_adhesion(w);
    j["equilibrium_distance_m"] = z0;
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    if (p.law == SurfaceLaw::lennard_jones) {
        j["tabor_parameter"] = r.tabor_parameter;
        j["maugis_lambda"] = maugis_lambda_from_tabor(r.tabor_parameter);
        j["regime"] = tabor_regime(r.tabor_parameter);
        j["pull_off_force_n"] = r.pull_off_force_n;
        j["pull_off_over_pi_w_rstar"] = r.pull_off_force_n / (std::numbers::pi * w * R);
        j["pull_off_delta_m"] = r.pull_off_delta_m;
        j["jkr_pull_off_force_n"] = contact::jkr_pull_off_force(w, R);
        j["dmt_pull_off_force_n"] = contact::dmt_pull_off_force(w, R);
        j["jkr_critical_overlap_m"] = contact::jkr_critical_overlap(w, E, R);
        j["min_gap_over_z0"] = num(r.min_gap_over_z0);
    }
    j["jump_in_delta_m"] = num(r.jump_in_delta_m);
    j["jump_out_delta_m"] = num(r.jump_out_delta_m);
    nlohmann::json jumps = nlohmann::json::array();
    for (const auto& k : r.jumps)
        jumps.push_back({{"kind", k.branch > 0 ? "jump_in" : "jump_out"}, {"delta_before_m", k.delta_before_m}, {"delta_after_m", k.delta_after_m},
                         {"force_before_n", k.force_before_n}, {"force_after_n", k.force_after_n}, {"energy_drop_j", k.energy_drop_j}});
    j["jumps"] = jumps;
    j["hysteresis_energy_j"] = r.hysteresis_energy_j;
    j["hysteresis_energy_note"] = "closed path: the cycle integral of F d(delta) (trapezoid, jumps vertical); loading only: the loading work";
    j["jump_energy_j"] = r.jump_energy_j;
    if (p.law == SurfaceLaw::lennard_jones) j["jkr_cycle_energy_j"] = contact::jkr_hysteresis_energy(w, E, R);
    j["mesh"] = {{"cells", r.n_cells},
                 {"dofs", r.n_dofs},
                 {"smallest_cell_m", r.smallest_cell_m},
                 {"band_cell_m", r.band_cell_m},
                 {"band_radius_m", r.band_radius_m},
                 {"zone_radius_m", r.zone_radius_m},
                 {"far_field_m", r.far_field_m},
                 {"refinement_offset", p.mesh.refinement_offset},
                 {"degree", p.mesh.degree},
                 {"mapping_degree", p.mesh.mapping_degree},
                 {"adaptive", p.mesh.adaptive}};
    if (p.mesh.adaptive)
        j["mesh"]["adaptive_refinement"] = {{"start_factor", p.mesh.adaptive_start_factor},
                                            {"coarsen", p.mesh.adaptive_coarsen},
                                            {"refinement_events", r.refinement_events},
                                            {"initial_cells", r.initial_cells},
                                            {"initial_dofs", r.initial_dofs},
                                            {"max_cells", r.max_cells},
                                            {"max_dofs", r.max_dofs},
                                            {"final_cells", r.n_cells},
                                            {"final_dofs", r.n_dofs},
                                            {"final_edge_radius_m", r.final_edge_radius_m},
                                            {"edge_cell_initial_m", r.edge_cell_initial_m},
                                            {"edge_cell_final_m", r.edge_cell_final_m}};
    if (p.law == SurfaceLaw::repulsive) j["penalty_stiffness_pa_m"] = r.penalty_stiffness_pa_m;
    j["newton_iterations"] = r.total_newton_iterations;
    j["factorizations"] = r.factorizations;
    j["points"] = r.points.size();
    j["wall_time_s"] = r.wall_time_s;
    if (!run.survey_radii_m.empty()) {
        nlohmann::json s = nlohmann::json::array();
        const double Es = contact::effective_modulus(run.survey_youngs_modulus_pa, run.survey_poisson_ratio, run.survey_youngs_modulus_pa,
                                                     run.survey_poisson_ratio);
        for (double rad : run.survey_radii_m)
            for (double g : run.survey_edem_gamma_j_m2) {
                const double Rs = contact::effective_radius(rad, rad);
                const double ww = contact::work_of_adhesion_from_edem_interfacial_energy(g);
                const double mu = tabor_parameter(Rs, Es, ww, z0);
                s.push_back({{"radius_m", rad}, {"effective_radius_m", Rs}, {"edem_interfacial_energy_j_m2", g}, {"work_of_adhesion_j_m2", ww},
                             {"tabor_parameter", mu}, {"maugis_lambda", maugis_lambda_from_tabor(mu)}, {"regime", tabor_regime(mu)}});
            }
        j["tabor_survey"] = {{"equal_spheres", true}, {"effective_modulus_pa", Es}, {"equilibrium_distance_m", z0}, {"cases", s}};
    }
    return j;
}

contact::TabulatedLaw tabulated_law_from_fem(const FemProblem& p, const FemResult& r, const std::string& source) {
    if (p.law != SurfaceLaw::lennard_jones) throw std::invalid_argument("tabulated law: needs the Lennard-Jones surface law");
    if (!r.completed) throw std::invalid_argument("tabulated law: the FEM path did not complete (" + r.message + ")");
    const contact::MaugisScales sc = contact::maugis_scales(
        {p.contact.effective_radius_m, p.contact.effective_modulus_pa, p.work_of_adhesion_j_m2, p.equilibrium_distance_m});
    const double as = std::sqrt(sc.approach_m * p.contact.effective_radius_m);
    std::vector<contact::PathPoint> path;
    for (const auto& pt : r.points)
        path.push_back({pt.delta_m / sc.approach_m, pt.force_n / sc.force_n, pt.contact_radius_m / as, pt.branch, pt.after_jump});
    std::map<std::string, std::string> meta;
    auto num = [](double v) { return fmt::format("{:.10g}", v); };
    meta["units"] = "delta_bar = overlap/(pi^2 w^2 R*/K^2)^(1/3), force_bar = F/(pi w R*), contact_radius_bar = a/(pi w R*^2/K)^(1/3), K = 4E*/3 (Maugis 1992)";
    meta["approach_offset"] = "the LJ surfaces rest at gap z0: the half-space theories' approach is delta_bar + z0_over_delta_scale";
    meta["z0_over_delta_scale"] = num(sc.z0_over_approach);
    meta["fem_work_of_adhesion_j_m2"] = num(p.work_of_adhesion_j_m2);
    meta["fem_equilibrium_distance_m"] = num(p.equilibrium_distance_m);
    meta["fem_effective_radius_m"] = num(p.contact.effective_radius_m);
    meta["fem_effective_modulus_pa"] = num(p.contact.effective_modulus_pa);
    meta["fem_dofs"] = std::to_string(r.n_dofs);
    meta["fem_band_cell_m"] = num(r.band_cell_m);
    if (!source.empty()) meta["source"] = source;
    contact::TabulatedLaw law = contact::tabulated_law_from_path(sc.tabor_parameter, path, meta);
    return law;
}

void write_fem_outputs(const FemRun& run, const FemResult& r, const std::filesystem::path& out_dir) {
    std::filesystem::create_directories(out_dir);
    const auto csv = out_dir / "fem_curve.csv", js = out_dir / "fem_summary.json";
    const auto csv_tmp = out_dir / "fem_curve.csv.tmp", js_tmp = out_dir / "fem_summary.json.tmp";
    {
        std::ofstream f(csv_tmp);
        f << "delta_m,force_n,contact_radius_m,elastic_energy_j,surface_energy_j,branch,newton_iterations,after_jump\n";
        for (const auto& pt : r.points)
            f << fmt::format("{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{},{},{}\n", pt.delta_m, pt.force_n, pt.contact_radius_m, pt.elastic_energy_j,
                             pt.surface_energy_j, pt.branch > 0 ? "loading" : "unloading", pt.newton_iterations, pt.after_jump ? 1 : 0);
        if (!f) throw std::runtime_error("cannot write " + csv_tmp.string());
    }
    // The DEM table needs an approach branch that starts at or below the jump-out: a contact that
    // jumps out must land on it (TabulatedLaw). A path that starts closer (jkr_limit.toml: it
    // traces the pull-off, not a table) gives no table, and its summary says why.
    const FemProblem& p = run.problem;
    const bool load_unload = p.law == SurfaceLaw::lennard_jones && r.completed && p.path.delta_end_m < p.path.delta_max_m;
    const double contact_branch_start = std::isfinite(r.jump_out_delta_m) ? r.jump_out_delta_m : p.path.delta_end_m;
    const bool table = load_unload && p.path.delta_start_m <= contact_branch_start;
    nlohmann::json summary = fem_summary_json(run, r);
    if (load_unload)
        summary["tabulated_law"] =
            table ? nlohmann::json{{"written", true}, {"file", "tabulated_law.csv"}}
                  : nlohmann::json{{"written", false},
                                   {"reason", fmt::format("the approach branch starts at delta = {:.6g} m, above the jump-out at {:.6g} m: a "
                                                          "contact that jumps out would have no force; start the path below the jump-out "
                                                          "for a DEM table", p.path.delta_start_m, contact_branch_start)}};
    {
        std::ofstream f(js_tmp);
        f << summary.dump(2) << "\n";
        if (!f) throw std::runtime_error("cannot write " + js_tmp.string());
    }
    std::filesystem::rename(csv_tmp, csv);
    std::filesystem::rename(js_tmp, js);
    if (table) {
        const contact::TabulatedLaw law = tabulated_law_from_fem(p, r, "tabor fem " + run.file + " (run " + run.name + ")");
        contact::write_tabulated_law(out_dir / "tabulated_law.csv", law);
        const contact::MaugisScales sc = contact::maugis_scales(
            {p.contact.effective_radius_m, p.contact.effective_modulus_pa, p.work_of_adhesion_j_m2, p.equilibrium_distance_m});
        nlohmann::json j;
        j["format"] = "tabor tabulated normal law v1 (laws/include/tabor/laws/tabulated_law.hpp)";
        j["table"] = "tabulated_law.csv";
        j["source_input"] = run.file;
        j["run_name"] = run.name;
        j["tabor_parameter"] = law.tabor_parameter();
        j["work_of_adhesion_j_m2"] = p.work_of_adhesion_j_m2;
        j["equilibrium_distance_m"] = p.equilibrium_distance_m;
        j["effective_radius_m"] = p.contact.effective_radius_m;
        j["effective_modulus_pa"] = p.contact.effective_modulus_pa;
        j["force_scale_n"] = sc.force_n;
        j["delta_scale_m"] = sc.approach_m;
        j["contact_radius_scale_m"] = sc.contact_radius_m;
        j["z0_over_delta_scale"] = sc.z0_over_approach;
        j["delta_min_bar"] = law.delta_min();
        j["jump_in_delta_bar"] = law.jump_in_delta();
        j["jump_out_delta_bar"] = law.jump_out_delta();
        j["delta_max_bar"] = law.delta_max();
        j["pull_off_force_bar"] = law.pull_off_force_bar();
        j["force_bar_at_delta_min"] = law.approach_force().y().front();
        j["rows"] = {{"approach", law.approach_force().x().size()}, {"contact", law.contact_force().x().size()}};
        j["fem"] = {{"dofs", r.n_dofs}, {"cells", r.n_cells}, {"band_cell_m", r.band_cell_m}, {"wall_time_s", r.wall_time_s}};
        std::ofstream f(out_dir / "tabulated_law.json.tmp");
        f << j.dump(2) << "\n";
        if (!f) throw std::runtime_error("cannot write tabulated_law.json");
        f.close();
        std::filesystem::rename(out_dir / "tabulated_law.json.tmp", out_dir / "tabulated_law.json");
    }
}

}  // namespace tabor::fem
