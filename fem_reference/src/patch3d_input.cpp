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
    {
        const TableReader t = root.table("patch");
        p.radius_m = t.positive("radius_m");
        if (!(p.radius_m >= 1e-9 && p.radius_m <= 1.0)) t.fail("radius_m", "a patch radius in [1e-9, 1] m", fmt::format("{:g} m", p.radius_m));
        const std::string load = t.choice("load", {"normal", "tangential", "both"});
        if (load != "tangential") loads.push_back(PatchLoad::normal);
        if (load != "normal") loads.push_back(PatchLoad::tangential);
        p.condition = t.choice("condition", {"mixed", "bonded"}, std::string("mixed")) == "bonded" ? PatchCondition::bonded : PatchCondition::mixed;
        p.displacement_m = t.in_range("displacement_over_radius", 0.0, true, 0.1, false, 1e-3) * p.radius_m;
        t.finish();
    }
    if (const auto m = root.optional_table("mesh")) {
        p.block_size_over_radius = m->in_range("block_size_over_radius", 2.0, false, 1024.0, false, p.block_size_over_radius);
        const auto g = m->integer("global_refinements", p.global_refinements);
        if (g < 0 || g > 3) m->fail("global_refinements", "an integer in [0, 3]", std::to_string(g));
        p.global_refinements = static_cast<int>(g);
        const auto e = m->integer("edge_refinements", p.edge_refinements);
        if (e < 0 || e > 8) m->fail("edge_refinements", "an integer in [0, 8]", std::to_string(e));
        p.edge_refinements = static_cast<int>(e);
        p.edge_band = m->in_range("edge_band", 0.0, true, 8.0, false, p.edge_band);
        const auto d = m->integer("degree", p.degree);
        if (d != 1 && d != 2) m->fail("degree", "1 or 2", std::to_string(d));
        p.degree = static_cast<int>(d);
        m->finish();
    }
    if (const auto s = root.optional_table("solver")) {
        p.cg_relative_tolerance = s->in_range("cg_relative_tolerance", 0.0, true, 1e-3, false, p.cg_relative_tolerance);
        const auto n = s->integer("cg_max_iterations", p.cg_max_iterations);
        if (n < 1 || n > 100000) s->fail("cg_max_iterations", "an integer in [1, 100000]", std::to_string(n));
        p.cg_max_iterations = static_cast<int>(n);
        s->finish();
    }
    root.finish();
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
        const bool normal = p.load == PatchLoad::normal;
        cases.push_back({{"load", normal ? "normal" : "tangential"},
                         {"condition", p.condition == PatchCondition::bonded ? "bonded" : "mixed"},
                         {"youngs_modulus_pa", p.youngs_modulus_pa},
                         {"poisson_ratio", p.poisson_ratio},
                         {"radius_m", p.radius_m},
                         {"displacement_m", p.displacement_m},
                         {"stiffness_n_m", r.stiffness_n_m},
                         {"closed_form_n_m", r.closed_form_n_m},
                         {"closed_form", normal ? "2 a E/(1-nu^2) (Boussinesq rigid flat punch; Johnson 1985 ch. 3)"
                                                : "8 G a/(2-nu) (Mindlin no-slip tangential; Johnson 1985 sec. 3.6, 7.2)"},
                         {"relative_error", r.relative_error},
                         {"strain_energy_j", r.strain_energy_j},
                         {"mesh",
                          {{"block_size_over_radius", p.block_size_over_radius},
                           {"global_refinements", p.global_refinements},
                           {"edge_refinements", p.edge_refinements},
                           {"edge_band", p.edge_band},
                           {"degree", p.degree},
                           {"cells", r.n_cells},
                           {"dofs", r.n_dofs},
                           {"smallest_cell_m", r.smallest_cell_m}}},
                         {"cg_iterations", r.cg_iterations},
                         {"cg_residual", r.cg_residual},
                         {"cg_relative_tolerance", p.cg_relative_tolerance},
                         {"mpi_ranks", r.n_ranks},
                         {"solve_time_s", r.solve_time_s},
                         {"wall_time_s", r.wall_time_s}});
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
