// Tabor FEM reference — input and output of the 3-D patch problem (see patch3d_input.hpp).
#include "tabor/fem/patch3d_input.hpp"

#include <fstream>

#include <fmt/format.h>

#include "tabor/core/config.hpp"

namespace tabor::fem {

std::string fem_problem_kind(const std::string& file, const std::vector<std::string>& overrides) {
    const toml::table root_table = tabor::parse_config_file(file, overrides);
    const TableReader root(root_table, file);
    const auto t = root.optional_table("problem");
    return t ? t->choice("kind", {"axisymmetric_adhesion", "bonded_patch_3d"}, std::string("axisymmetric_adhesion")) : "axisymmetric_adhesion";
}

Patch3dRun load_patch3d_input(const std::string& file, const std::vector<std::string>& overrides) {
    const toml::table root_table = tabor::parse_config_file(file, overrides);
    const TableReader root(root_table, file);
    Patch3dRun run;
    run.file = file;
    {
        const TableReader t = root.table("problem");
        t.choice("kind", {"bonded_patch_3d"});
        t.finish();
    }
    {
        const auto t = root.optional_table("run");
        run.name = t ? t->string("name", std::filesystem::path(file).stem().string()) : std::filesystem::path(file).stem().string();
        if (t) t->finish();
    }
    Patch3dProblem p;
    {
        const TableReader m = root.table("material");
        p.youngs_modulus_pa = m.positive("youngs_modulus_pa");
        if (!(p.youngs_modulus_pa >= 1e3 && p.youngs_modulus_pa <= 1e13))
            m.fail("youngs_modulus_pa", "a modulus in [1e3, 1e13] Pa", fmt::format("{:g} Pa", p.youngs_modulus_pa));
        // ν = 0.5 (incompressible) locks the displacement formulation: not accepted
        p.poisson_ratio = m.in_range("poisson_ratio", -1.0, true, 0.5, true);
        m.finish();
    }
    std::vector<PatchLoad> loads;
    bool partial_slip = false;
    PartialSlipLoading slip;
    {
        const TableReader t = root.table("patch");
        p.radius_m = t.positive("radius_m");
        if (!(p.radius_m >= 1e-9 && p.radius_m <= 1.0)) t.fail("radius_m", "a patch radius in [1e-9, 1] m", fmt::format("{:g} m", p.radius_m));
        const std::string load = t.choice("load", {"normal", "tangential", "both", "hertz", "partial_slip"});
        partial_slip = load == "partial_slip";
        if (load == "normal" || load == "both") loads.push_back(PatchLoad::normal);
        if (load == "tangential" || load == "both") loads.push_back(PatchLoad::tangential);
        if (load == "hertz") loads.push_back(PatchLoad::hertz);
        p.condition = t.choice("condition", {"mixed", "bonded"}, std::string("mixed")) == "bonded" ? PatchCondition::bonded : PatchCondition::mixed;
        if (load == "hertz" && p.condition != PatchCondition::mixed)
            t.fail("condition", "\"mixed\" with load = \"hertz\" (a frictionless sphere)", "\"bonded\"");
        if (partial_slip) {
            // Cattaneo–Mindlin: the patch's u_y, u_z are traction free; the history is in Q, not δ
            if (p.condition != PatchCondition::mixed) t.fail("condition", "\"mixed\" with load = \"partial_slip\"", "\"bonded\"");
            if (t.has("displacement_over_radius"))
                t.fail("displacement_over_radius", "no displacement with load = \"partial_slip\" (the history is in the tangential force)",
                       "a value");
            slip.normal_force_n = t.positive("normal_force_n");
            slip.friction_coefficient = t.in_range("friction_coefficient", 0.0, true, 10.0, false);
            p.load = PatchLoad::tangential;
            p.patch_refinements = 2;
            p.edge_refinements = 0;
        } else {
            for (const char* key : {"normal_force_n", "friction_coefficient"})
                if (t.has(key)) t.fail(key, "only with load = \"partial_slip\"", "a value");
            p.displacement_m = t.in_range("displacement_over_radius", 0.0, true, 0.1, false, 1e-3) * p.radius_m;
        }
        t.finish();
    }
    if (partial_slip) {
        const TableReader t = root.table("partial_slip");
        slip.amplitudes_over_mu_p = t.numbers("cycle_amplitudes_over_mu_p");
        if (slip.amplitudes_over_mu_p.empty()) t.fail("cycle_amplitudes_over_mu_p", "at least one amplitude Q*/(mu P) in (0, 1)", "an empty array");
        for (std::size_t k = 0; k < slip.amplitudes_over_mu_p.size(); ++k) {
            const double x = slip.amplitudes_over_mu_p[k];
            if (!(x > 0.0 && x < 1.0)) t.fail("cycle_amplitudes_over_mu_p", "amplitudes Q*/(mu P) in (0, 1) (1 is gross slip)", fmt::format("{:g}", x));
            if (k > 0 && !(x > slip.amplitudes_over_mu_p[k - 1]))
                t.fail("cycle_amplitudes_over_mu_p", "increasing amplitudes", fmt::format("{:g} after {:g}", x, slip.amplitudes_over_mu_p[k - 1]));
        }
        const auto n = t.integer("steps_per_branch", slip.steps_per_branch);
        if (n < 1 || n > 1000) t.fail("steps_per_branch", "an integer in [1, 1000]", std::to_string(n));
        slip.steps_per_branch = static_cast<int>(n);
        const auto m = t.integer("max_active_set_iterations", slip.max_active_set_iterations);
        if (m < 1 || m > 1000000) t.fail("max_active_set_iterations", "an integer in [1, 1000000]", std::to_string(m));
        slip.max_active_set_iterations = static_cast<int>(m);
        t.finish();
    } else if (root.has("partial_slip")) {
        root.fail("partial_slip", "a [partial_slip] table only with [patch] load = \"partial_slip\"", "a table");
    }
    if (const auto m = root.optional_table("mesh")) {
        p.block_size_over_radius = m->in_range("block_size_over_radius", 2.0, false, 1024.0, false, p.block_size_over_radius);
        const auto g = m->integer("global_refinements", p.global_refinements);
        if (g < 0 || g > 3) m->fail("global_refinements", "an integer in [0, 3]", std::to_string(g));
        p.global_refinements = static_cast<int>(g);
        const auto pr = m->integer("patch_refinements", p.patch_refinements);
        if (pr < 0 || pr > 6) m->fail("patch_refinements", "an integer in [0, 6]", std::to_string(pr));
        p.patch_refinements = static_cast<int>(pr);
        const auto e = m->integer("edge_refinements", p.edge_refinements);
        if (e < 0 || e > 8) m->fail("edge_refinements", "an integer in [0, 8]", std::to_string(e));
        if (partial_slip && e != 0)
            m->fail("edge_refinements", "0 with load = \"partial_slip\" (extra edge levels leave hanging nodes on the patch; use patch_refinements)",
                    std::to_string(e));
        p.edge_refinements = static_cast<int>(e);
        p.edge_band = m->in_range("edge_band", 0.0, true, 8.0, false, p.edge_band);
        if (partial_slip && p.edge_band < 1.0)
            m->fail("edge_band", "at least 1 with load = \"partial_slip\" (every cell touching the patch is refined: no hanging nodes on it)",
                    fmt::format("{:g}", p.edge_band));
        const auto d = m->integer("degree", p.degree);
        if (d != 1 && d != 2) m->fail("degree", "1 or 2", std::to_string(d));
        if (partial_slip && d != 1) m->fail("degree", "1 with load = \"partial_slip\" (the contact nodes are the Q1 vertices)", std::to_string(d));
        p.degree = static_cast<int>(d);
        m->finish();
    }
    if (const auto s = root.optional_table("solver")) {
        p.cg_relative_tolerance = s->in_range("cg_relative_tolerance", 0.0, true, 1e-3, false, p.cg_relative_tolerance);
        const auto n = s->integer("cg_max_iterations", p.cg_max_iterations);
        if (n < 1 || n > 100000) s->fail("cg_max_iterations", "an integer in [1, 100000]", std::to_string(n));
        p.cg_max_iterations = static_cast<int>(n);
        p.solver = s->choice("method", {"cg_amg", "direct"}, std::string("cg_amg")) == "direct" ? PatchSolver::direct : PatchSolver::cg_amg;
        if (partial_slip && p.solver == PatchSolver::direct)
            s->fail("method", "\"cg_amg\" with load = \"partial_slip\" (the condensation solves once per patch node)", "\"direct\"");
        s->finish();
    }
    root.finish();
    if (partial_slip) run.partial_slip = PartialSlipCase{p, slip};
    for (PatchLoad l : loads) {
        p.load = l;
        run.cases.push_back(p);
    }
    return run;
}

nlohmann::json patch3d_summary_json(const Patch3dRun& run, const std::vector<Patch3dResult>& results) {
    nlohmann::json j;
    j["name"] = run.name;
    j["input_file"] = run.file;
    j["problem"] = "bonded_patch_3d";
    nlohmann::json cases = nlohmann::json::array();
    for (std::size_t i = 0; i < run.cases.size() && i < results.size(); ++i) {
        const Patch3dProblem& p = run.cases[i];
        const Patch3dResult& r = results[i];
        const char* load = patch_load_name(p.load);
        const char* closed_form = p.load == PatchLoad::normal       ? "2 a E/(1-nu^2) (Boussinesq rigid flat punch; Johnson 1985 ch. 3)"
                                  : p.load == PatchLoad::tangential ? "8 G a/(2-nu) (Mindlin no-slip tangential; Johnson 1985 sec. 3.6, 7.2)"
                                                                    : "P/delta = (4/3) a E/(1-nu^2) (Hertz, rigid frictionless sphere R = a^2/delta; Johnson 1985 ch. 4)";
        nlohmann::json c = {{"load", load},
                         {"condition", p.condition == PatchCondition::bonded ? "bonded" : "mixed"},
                         {"youngs_modulus_pa", p.youngs_modulus_pa},
                         {"poisson_ratio", p.poisson_ratio},
                         {"radius_m", p.radius_m},
                         {"displacement_m", p.displacement_m},
                         {"stiffness_n_m", r.stiffness_n_m},
                         {"closed_form_n_m", r.closed_form_n_m},
                         {"closed_form", closed_form},
                         {"relative_error", r.relative_error},
                         {"patch_force_n", r.patch_force_n},
                         {"strain_energy_j", r.strain_energy_j},
                         {"mesh",
                          {{"block_size_over_radius", p.block_size_over_radius},
                           {"global_refinements", p.global_refinements},
                           {"patch_refinements", p.patch_refinements},
                           {"edge_refinements", p.edge_refinements},
                           {"edge_band", p.edge_band},
                           {"degree", p.degree},
                           {"cells", r.n_cells},
                           {"dofs", r.n_dofs},
                           {"smallest_cell_m", r.smallest_cell_m}}},
                         {"solver", p.solver == PatchSolver::direct ? "direct (Amesos KLU)" : "cg_amg (CG, ML AMG)"},
                         {"cg_iterations", r.cg_iterations},
                         {"cg_residual", r.cg_residual},
                         {"cg_relative_tolerance", p.cg_relative_tolerance},
                         {"mpi_ranks", r.n_ranks},
                         {"solve_time_s", r.solve_time_s},
                         {"wall_time_s", r.wall_time_s}};
        if (p.load == PatchLoad::hertz) {
            c["sphere_radius_m"] = p.radius_m * p.radius_m / p.displacement_m;
            c["second_moment_over_force_a2"] = r.second_moment_over_force_a2;
            c["second_moment_over_force_a2_hertz"] = kHertzSecondMomentRatio;
            c["min_gap_outside_over_delta"] = r.min_gap_outside_over_delta;
        }
        cases.push_back(c);
    }
    j["cases"] = cases;
    return j;
}

void write_patch3d_outputs(const Patch3dRun& run, const std::vector<Patch3dResult>& results, const std::filesystem::path& out_dir) {
    std::filesystem::create_directories(out_dir);
    const auto js = out_dir / "fem_summary.json", tmp = out_dir / "fem_summary.json.tmp";
    {
        std::ofstream f(tmp);
        f << patch3d_summary_json(run, results).dump(2) << "\n";
        if (!f) throw std::runtime_error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, js);
}

}  // namespace tabor::fem

namespace tabor::fem {

nlohmann::json partial_slip_summary_json(const Patch3dRun& run, const PatchCompliance& M, const PartialSlipResult& R) {
    const Patch3dProblem& p = run.partial_slip->model;
    const PartialSlipLoading& l = run.partial_slip->loading;
    nlohmann::json j;
    j["name"] = run.name;
    j["input_file"] = run.file;
    j["problem"] = "bonded_patch_3d";
    j["load"] = "partial_slip";
    j["youngs_modulus_pa"] = p.youngs_modulus_pa;
    j["poisson_ratio"] = p.poisson_ratio;
    j["radius_m"] = p.radius_m;
    j["normal_force_n"] = l.normal_force_n;
    j["friction_coefficient"] = l.friction_coefficient;
    j["normal_force_discrete_over_p"] = R.normal_force_over_p;
    j["mu_p_discrete_n"] = R.mu_p_n;
    j["one_body_tangential_modulus_pa"] = R.one_body_modulus_pa;
    j["no_slip_stiffness_n_m"] = R.no_slip_stiffness_n_m;
    j["closed_form_no_slip_stiffness_n_m"] = R.closed_form_stiffness_n_m;
    j["no_slip_stiffness_relative_error"] = R.no_slip_stiffness_n_m / R.closed_form_stiffness_n_m - 1.0;
    j["closed_forms"] = {{"stick_radius", "c = a (1 - Q/(mu P))^(1/3) (Cattaneo-Mindlin; Johnson 1985 sec. 7.2)"},
                         {"displacement", "delta = 3 mu P/(16 G1 a) [1 - (1 - Q/(mu P))^(2/3)], G1 = G/(2 - nu) one body (Johnson 1985 sec. 7.2)"},
                         {"dissipation", "W = 9 mu^2 P^2/(10 a G1) [1 - (1 - x)^(5/3) - (5x/6)(1 + (1 - x)^(2/3))], x = Q*/(mu P) "
                                         "(Mindlin-Deresiewicz 1953; Johnson 1985 sec. 7.3)"}};
    j["mesh"] = {{"block_size_over_radius", p.block_size_over_radius},
                 {"global_refinements", p.global_refinements},
                 {"patch_refinements", p.patch_refinements},
                 {"edge_band", p.edge_band},
                 {"degree", p.degree},
                 {"cells", M.n_cells},
                 {"dofs", M.n_dofs},
                 {"patch_nodes", M.size()},
                 {"smallest_cell_m", M.smallest_cell_m}};
    j["compliance"] = {{"cg_iterations_total", M.cg_iterations_total},
                       {"cg_iterations_max", M.cg_iterations_max},
                       {"cg_relative_tolerance", p.cg_relative_tolerance},
                       {"mpi_ranks", M.n_ranks},
                       {"wall_time_s", M.wall_time_s}};
    j["active_set"] = {{"iterations_total", R.active_set_iterations_total},
                       {"iterations_max", R.active_set_iterations_max},
                       {"steps_per_branch", l.steps_per_branch},
                       {"history_time_s", R.history_time_s}};
    const double scale = R.no_slip_stiffness_n_m / R.closed_form_stiffness_n_m;  // FEM δ × this: with the half-space's stiffness
    nlohmann::json cycles = nlohmann::json::array();
    for (const auto& c : R.cycles) {
        cycles.push_back({{"amplitude_over_mu_p", c.amplitude_over_mu_p},
                          {"amplitude_n", c.amplitude_n},
                          {"displacement_at_amplitude_m", c.displacement_at_amplitude_m},
                          {"closed_form_displacement_m", c.closed_form_displacement_m},
                          {"displacement_relative_error", c.displacement_at_amplitude_m / c.closed_form_displacement_m - 1.0},
                          {"displacement_relative_error_own_stiffness", scale * c.displacement_at_amplitude_m / c.closed_form_displacement_m - 1.0},
                          {"stick_radius_at_amplitude_m", c.stick_radius_at_amplitude_m},
                          {"closed_form_stick_radius_m", c.closed_form_stick_radius_m},
                          {"loop_area_j", c.loop_area_j},
                          {"frictional_work_j", c.frictional_work_j},
                          {"closed_form_dissipation_j", c.closed_form_dissipation_j},
                          {"dissipation_relative_error", c.loop_area_j / c.closed_form_dissipation_j - 1.0},
                          {"dissipation_relative_error_own_stiffness", scale * c.loop_area_j / c.closed_form_dissipation_j - 1.0},
                          {"closure_error_m", c.closure_error_m}});
    }
    j["cycles"] = cycles;
    j["own_stiffness_note"] = "*_own_stiffness: the FEM value times k_FEM/k_closed (its no-slip stiffness over 8 G1 a), which takes out the "
                              "finite block's and the mesh's stiffness error and leaves the partial-slip shape";
    return j;
}

void write_partial_slip_outputs(const Patch3dRun& run, const PatchCompliance& model, const PartialSlipResult& result,
                                const std::filesystem::path& out_dir) {
    std::filesystem::create_directories(out_dir);
    const auto js = out_dir / "fem_summary.json", tmp = out_dir / "fem_summary.json.tmp";
    {
        std::ofstream f(tmp);
        f << partial_slip_summary_json(run, model, result).dump(2) << "\n";
        if (!f) throw std::runtime_error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, js);
    const auto csv = out_dir / "partial_slip_curve.csv", ctmp = out_dir / "partial_slip_curve.csv.tmp";
    {
        std::ofstream f(ctmp);
        f << "cycle,branch,tangential_force_n,displacement_m,stick_radius_m,stick_nodes,slip_nodes,active_set_iterations,frictional_work_j\n";
        for (const auto& q : result.points)
            f << fmt::format("{},{},{:.9e},{:.9e},{:.9e},{},{},{},{:.9e}\n", q.cycle, q.branch, q.tangential_force_n, q.displacement_m,
                             q.stick_radius_m, q.stick_nodes, q.slip_nodes, q.active_set_iterations, q.frictional_work_j);
        if (!f) throw std::runtime_error("cannot write " + ctmp.string());
    }
    std::filesystem::rename(ctmp, csv);
}

}  // namespace tabor::fem
