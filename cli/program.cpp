// tabor — the one command-line program of the Tabor suite.
//
//   tabor run FILE [--set k=v]... [--out DIR] [--threads N] [--restart FILE] [--max-steps N]
//   tabor contact --law NAME [material and adhesion options] --overlap-range LO HI N [--format csv|json]
//   tabor report DIR
//   tabor verify [--case NAME]... [--quick] [--out DIR] [--list]
//   tabor fem FILE [--set k=v]... [--out DIR] [--quiet]   (built with deal.II: TABOR_WITH_FEM)
//   tabor calibrate CAMPAIGN [--set k=v]... [--out DIR] [--jobs N] [--scheduler local|mpi|slurm] [--resume] [--quiet]
//   tabor diagnose CAMPAIGN [--set k=v]... [--out DIR] [--jobs N] [--cache DIR] [--effect NAME]... [--cached-only] [--quiet]
//   tabor selfcheck [CAMPAIGN] [--quick] [--set k=v]... [--out DIR] [--jobs N] [--quiet]
//
// Exit codes: 0 success; 1 the run failed (non-finite state, particle left the domain: see
// OUT/diagnosis.txt); 2 bad input (nothing written); 3 stopped early with a checkpoint (signal or
// --max-steps), continue with --restart.
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "program.hpp"
#include "report_scripts.hpp"
#include "tabor/core/binary_io.hpp"
#include "tabor/core/config.hpp"
#include "tabor/core/files.hpp"
#include "tabor/core/stderr_log.hpp"
#include "tabor/dem/contact_force.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/scenarios/drivers.hpp"
#include "tabor/scenarios/run.hpp"
#include "tabor/calibration/calibrate.hpp"
#include "tabor/calibration/diagnose.hpp"
#include "tabor/calibration/selfcheck.hpp"
#include "tabor/calibration/mpi_scheduler.hpp"
#include "tabor/calibration/slurm_scheduler.hpp"
#ifdef TABOR_HAVE_VERIFY
#include "tabor/verification/harness.hpp"
#endif
#ifdef TABOR_HAVE_FEM
#include "tabor/fem/input.hpp"
#include "tabor/fem/patch3d_input.hpp"
#endif

using namespace tabor;
using namespace tabor::dem;

namespace {

/// Draw a scenario figure (reports/scenario_figures.py KIND OUT_DIR, its output in
/// OUT_DIR/figures.log). Returns {"file": PNG} or {"error": why}: a missing python, matplotlib or
/// script never fails the run.
nlohmann::json render_figure(const FigureRequest& f, const std::filesystem::path& out_dir) {
    namespace fs = std::filesystem;
    if (tabor::cli::find_report_script("scenario_figures.py").empty()) return {{"error", "reports/scenario_figures.py not found"}};
    std::error_code ec;
    fs::remove(out_dir / f.png_name, ec);
    const int rc = tabor::cli::run_report_script("scenario_figures.py", {f.kind, out_dir.string()}, out_dir / "figures.log");
    if (rc != 0 || !fs::exists(out_dir / f.png_name))
        return {{"error", "scenario_figures.py failed (exit " + std::to_string(rc) + "), see figures.log"}};
    return {{"file", f.png_name}};
}

/// The figures a finished run's driver asks for, each outcome recorded in its summary.json.
void draw_figures(const tabor::scenarios::RunOutcome& o) {
    if (!o.finished() || o.figures.empty()) return;
    nlohmann::json summary = o.result.summary;
    for (const FigureRequest& f : o.figures) summary[f.summary_key] = render_figure(f, o.out_dir);
    write_text_file_atomic(o.out_dir / "summary.json", summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

/// draw_figures, after the run: a failure to record the figures in summary.json (a full disk) is
/// a failure after work started (exit 1), said on stderr. False on failure.
bool draw_figures_or_say(const tabor::scenarios::RunOutcome& o) {
    try {
        draw_figures(o);
        return true;
    } catch (const std::exception& e) {
        eprint("tabor: run finished, but its figures could not be recorded in {}: {}\n", (o.out_dir / "summary.json").string(), e.what());
        return false;
    }
}

/// The exit code of a run (0 finished, 1 failed, 3 stopped), with its message on stderr.
int report_outcome(const tabor::scenarios::RunOutcome& o) {
    const RunResult& r = o.result;
    switch (r.status) {
        case RunStatus::finished:
            eprint("tabor: {}\ntabor: results in {}\n", r.message, o.out_dir.string());
            return 0;
        case RunStatus::failed:
            eprint("tabor: run failed: {}\n", r.message);
            if (!r.failed_state.empty()) eprint("tabor: state written to {}\n", r.failed_state.string());
            if (std::filesystem::exists(o.out_dir / "diagnosis.txt"))
                eprint("tabor: diagnosis in {}; last good checkpoint (if any) {}\n", (o.out_dir / "diagnosis.txt").string(),
                       (o.out_dir / "checkpoint.tabor").string());
            return 1;
        case RunStatus::interrupted:
        case RunStatus::step_limit:
            eprint("tabor: {}\n", r.message);
            return 3;
    }
    return 1;
}

/// Read a command's input with `read`: a ConfigError (it names the file, line and key) is bad
/// input, printed after `prefix`, exit code 2; 0 when the input was read.
template <class Read>
int read_input(Read&& read, const char* prefix = "tabor: bad input") {
    try {
        read();
        return 0;
    } catch (const ConfigError& e) {
        eprint("{}: {}\n", prefix, e.what());
        return 2;
    }
}

int cmd_run(const std::string& file, const std::vector<std::string>& sets, const std::string& out, int threads,
            const std::string& restart, std::uint64_t max_steps, bool quiet, bool strict, int seeds) {
    namespace ts = tabor::scenarios;
    // A closed stderr pipe must not end a run (or a --seeds series) by SIGPIPE: see stderr_log.hpp.
    std::signal(SIGPIPE, SIG_IGN);
    std::unique_ptr<Scenario> sc;
    if (const int rc = read_input([&] { sc = ts::load(file, sets); })) return rc;
    RunOptions opt;
    opt.out_dir = out.empty() ? std::filesystem::path("out") / sc->name : std::filesystem::path(out);
    opt.threads = threads;
    opt.restart_file = restart;
    opt.max_steps = max_steps;
    opt.quiet = quiet;
    opt.strict = strict;
    if (seeds > 1 && (!restart.empty() || max_steps > 0)) {
        eprint("tabor: bad input: --seeds cannot be combined with --restart or --max-steps (restart one seed's run instead)\n");
        return 2;
    }
    try {
        if (seeds <= 1) {
            ts::RunOutcome o;
            o.out_dir = opt.out_dir;
            o.seed = sc->seed;
            o.figures = sc->driver->figures();
            o.result = run_scenario(*sc, opt);
            if (!draw_figures_or_say(o)) return 1;
            return report_outcome(o);
        }
        // --seeds K: the same input with seeds s0, s0+1, …, each in OUT/seed_<s>/
        std::vector<std::uint64_t> list;
        for (int k = 0; k < seeds; ++k) list.push_back(sc->seed + static_cast<std::uint64_t>(k));
        sc.reset();
        const ts::EnsembleOutcome e = ts::run_ensemble(file, sets, list, opt);
        bool figures_ok = true;
        for (const ts::RunOutcome& o : e.runs) figures_ok = draw_figures_or_say(o) && figures_ok;
        if (!figures_ok) return 1;
        if (!e.finished()) {
            const ts::RunOutcome& last = e.runs.back();
            const int rc = report_outcome(last);
            eprint("tabor: the run with seed {} did not finish (exit {}); the runs before it are kept in {}\n", last.seed, rc,
                   opt.out_dir.string());
            return rc;
        }
        for (const ts::RunOutcome& o : e.runs) report_outcome(o);
        eprint("tabor: {} seeds, mean ± standard deviation:\n", seeds);
        for (const auto& [k, v] : e.summary["observables"].items())
            eprint("  {:40s} {:.6g} ± {:.3g}\n", k, v["mean"].get<double>(), v["std"].get<double>());
        eprint("tabor: summary in {}\n", (opt.out_dir / "summary.json").string());
        return 0;
    } catch (const CheckpointError& e) {
        eprint("tabor: cannot restart: {}\n", e.what());
        return 2;
    } catch (const ConfigError& e) {
        eprint("tabor: bad input: {}\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        eprint("tabor: {}\n", e.what());
        return 2;
    }
}

struct ContactOptions {
    std::string law = "hertz";
    double youngs_modulus_pa = 3.4e9, poisson_ratio = 0.35;
    std::optional<double> youngs_modulus2_pa, poisson_ratio2;
    double radius_m = 27.5e-6;
    std::optional<double> radius2_m;
    std::optional<double> work_of_adhesion, edem_interfacial_energy;
    std::vector<double> range;
    std::string format = "csv";
    bool wall = false;
};

/// The most points --overlap-range may ask for (the JSON form holds every row in memory).
constexpr double kMaxContactPoints = 1e6;

int cmd_contact(const ContactOptions& o) {
    auto refuse = [](const std::string& what) {
        fmt::print(stderr, "tabor contact: bad input: {}\n", what);
        return 2;
    };
    Interaction in;
    try {
        in.normal = parse_normal_model(o.law);
    } catch (const std::invalid_argument& e) {
        fmt::print(stderr, "tabor contact: --law: {}\n", e.what());
        return 2;
    }
    if (in.normal == NormalModel::tabulated) {
        fmt::print(stderr, "tabor contact: --law tabulated: needs a table file and z0, which this command has no options for; use it in a "
                           "DEM input ([[interactions]] normal_model = \"tabulated\", tabulated_law_file, equilibrium_distance_m) or see "
                           "tabor verify --case tabulated_pull_off\n");
        return 2;
    }
    if (in.normal == NormalModel::thornton_ning || in.normal == NormalModel::eepa) {
        // their force depends on the contact's history (the largest overlap) and on parameters this
        // command has no options for; their loops are traced by `tabor verify --case plastic_*_loop`
        fmt::print(stderr, "tabor contact: --law {}: history-dependent plastic law, not supported here (see tabor verify --case "
                           "plastic_thornton_ning_loop / plastic_eepa_loop)\n", o.law);
        return 2;
    }
    if (o.work_of_adhesion && o.edem_interfacial_energy) {
        fmt::print(stderr, "tabor contact: give either --work-of-adhesion or --edem-interfacial-energy (Γ = w/2), not both\n");
        return 2;
    }
    // every number finite and in its range: a NaN or an infinity would print nan/null curves
    auto finite = [](double v) { return std::isfinite(v); };
    if (o.work_of_adhesion && !(finite(*o.work_of_adhesion) && *o.work_of_adhesion >= 0))
        return refuse(fmt::format("--work-of-adhesion: expected a finite number >= 0 (J/m^2), got {}", *o.work_of_adhesion));
    if (o.edem_interfacial_energy && !(finite(*o.edem_interfacial_energy) && *o.edem_interfacial_energy >= 0))
        return refuse(fmt::format("--edem-interfacial-energy: expected a finite number >= 0 (J/m^2), got {}", *o.edem_interfacial_energy));
    if (o.wall && (o.radius2_m || o.youngs_modulus2_pa || o.poisson_ratio2))
        return refuse("--wall: body 2 is a rigid flat wall, so --radius-2, --youngs-modulus-2 and --poisson-ratio-2 cannot be given with it");
    in.work_of_adhesion_j_m2 = o.work_of_adhesion ? *o.work_of_adhesion
                               : o.edem_interfacial_energy ? tabor::contact::work_of_adhesion_from_edem_interfacial_energy(*o.edem_interfacial_energy)
                                                           : 0.0;
    in.restitution = 1.0;
    in.sliding_friction = 0.0;
    in.rolling_friction = 0.0;
    const double e2 = o.youngs_modulus2_pa.value_or(o.youngs_modulus_pa);
    const double nu2 = o.poisson_ratio2.value_or(o.poisson_ratio);
    const double r2 = o.wall ? std::numeric_limits<double>::infinity() : o.radius2_m.value_or(o.radius_m);
    if (!(finite(o.youngs_modulus_pa) && finite(e2) && o.youngs_modulus_pa > 0 && e2 > 0) ||
        !(o.poisson_ratio > -1 && o.poisson_ratio < 0.5 && nu2 > -1 && nu2 < 0.5) ||
        !(finite(o.radius_m) && o.radius_m > 0 && (o.wall || (finite(r2) && r2 > 0)))) {
        fmt::print(stderr, "tabor contact: need finite E > 0, -1 < nu < 0.5 and finite R > 0\n");
        return 2;
    }
    Material m1{"1", o.youngs_modulus_pa, o.poisson_ratio, 1.0}, m2{"2", o.wall ? std::numeric_limits<double>::infinity() : e2, nu2, 1.0};
    InteractionTable table({m1}, {m2});
    table.set_wall(0, 0, in);
    table.set_pair(0, 0, in);
    PairCoefficients c = table.pair(0, 0);
    c.e_star_pa = tabor::contact::effective_modulus(o.youngs_modulus_pa, o.poisson_ratio, o.wall ? std::numeric_limits<double>::infinity() : e2, nu2);
    c.g_star_pa = tabor::contact::effective_shear_modulus(o.youngs_modulus_pa, o.poisson_ratio, o.wall ? std::numeric_limits<double>::infinity() : e2, nu2);
    const double rs = tabor::contact::effective_radius(o.radius_m, r2);
    const double lo = o.range[0], hi = o.range[1], n_given = o.range[2];
    if (!(n_given >= 2 && n_given <= kMaxContactPoints && n_given == std::floor(n_given)))
        return refuse(fmt::format("--overlap-range LO HI N: N must be an integer from 2 to {:.0f}, got {}", kMaxContactPoints, n_given));
    const int n = static_cast<int>(n_given);
    // an overlap beyond the smaller radius is no contact of two bodies of these sizes
    const double reach = std::min(o.radius_m, r2);
    if (!(finite(lo) && finite(hi) && hi > lo && std::fabs(lo) <= reach && std::fabs(hi) <= reach))
        return refuse(fmt::format("--overlap-range LO HI N: needs finite LO < HI within ±{:g} m (the smaller radius), got {} {}", reach, lo, hi));
    const bool hysteretic = in.normal == NormalModel::jkr_hysteretic;
    nlohmann::json rows = nlohmann::json::array();
    if (o.format == "csv") fmt::print("overlap_m,force_n,contact_radius_m{}\n", hysteretic ? ",retract_force_n,retract_contact_radius_m" : "");
    for (int k = 0; k < n; ++k) {
        const double d = lo + (hi - lo) * k / (n - 1);
        ContactInput q;
        q.overlap_m = d;
        q.normal = {0, 0, 1};
        q.r_star_m = rs;
        q.m_star_kg = 1.0;
        q.radius_i_m = o.radius_m;
        q.radius_j_m = r2;
        ContactState approach{}, retract{};
        retract.touching = 1;  // an established contact being pulled apart
        const ContactResult a = evaluate_contact(c, q, approach, 1.0);
        const ContactResult b = evaluate_contact(c, q, retract, 1.0);
        if (!std::isfinite(a.normal_force_n) || !std::isfinite(a.contact_radius_m) || !std::isfinite(b.normal_force_n) ||
            !std::isfinite(b.contact_radius_m)) {
            fmt::print(stderr, "tabor contact: the law gives a non-finite force or contact radius at overlap {:g} m; these inputs are "
                               "outside what double precision can represent for it\n", d);
            return 1;
        }
        if (o.format == "csv") {
            if (hysteretic) fmt::print("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", d, a.normal_force_n, a.contact_radius_m, b.normal_force_n, b.contact_radius_m);
            else fmt::print("{:.17g},{:.17g},{:.17g}\n", d, a.normal_force_n, a.contact_radius_m);
        } else {
            nlohmann::json row = {{"overlap_m", d}, {"force_n", a.normal_force_n}, {"contact_radius_m", a.contact_radius_m}};
            if (hysteretic) { row["retract_force_n"] = b.normal_force_n; row["retract_contact_radius_m"] = b.contact_radius_m; }
            rows.push_back(row);
        }
    }
    if (o.format == "json") {
        nlohmann::json j;
        j["law"] = o.law;
        j["effective_modulus_pa"] = c.e_star_pa;
        j["effective_radius_m"] = rs;
        j["work_of_adhesion_j_m2"] = in.work_of_adhesion_j_m2;
        if (in.work_of_adhesion_j_m2 > 0) {
            j["jkr_pull_off_force_n"] = tabor::contact::jkr_pull_off_force(in.work_of_adhesion_j_m2, rs);
            j["jkr_critical_overlap_m"] = tabor::contact::jkr_critical_overlap(in.work_of_adhesion_j_m2, c.e_star_pa, rs);
            j["dmt_pull_off_force_n"] = tabor::contact::dmt_pull_off_force(in.work_of_adhesion_j_m2, rs);
        }
        j["curve"] = rows;
        std::cout << j.dump(2) << "\n";
    }
    return 0;
}

#ifdef TABOR_HAVE_FEM
/// `tabor fem` with `[patch] load = "partial_slip"`: the block condensed onto its patch nodes, then
/// the Cattaneo–Mindlin / Mindlin–Deresiewicz history (fem_reference/.../partial_slip.hpp).
int cmd_fem_partial_slip(const tabor::fem::Patch3dRun& run, const std::string& file, const std::filesystem::path& dir, bool quiet, bool root) {
    namespace tf = tabor::fem;
    tf::PatchCompliance model;
    tf::PartialSlipResult result;
    try {
        const auto& c = *run.partial_slip;
        model = tf::compute_patch_compliance(c.model);
        if (!quiet && root)
            eprint("tabor fem: partial slip: {} patch nodes, {} dofs, {} CG solves ({} iterations each at most), {:.1f} s on {} rank(s)\n",
                   model.size(), model.n_dofs, model.size(), model.cg_iterations_max, model.wall_time_s, model.n_ranks);
        result = tf::run_partial_slip(model, c.loading, c.model.youngs_modulus_pa, c.model.poisson_ratio);
        if (!quiet && root) {
            eprint("tabor fem: no-slip k = {:.6e} N/m, closed form 8Ga/(2-nu) = {:.6e} N/m ({:+.3f} %)\n", result.no_slip_stiffness_n_m,
                   result.closed_form_stiffness_n_m, 100.0 * (result.no_slip_stiffness_n_m / result.closed_form_stiffness_n_m - 1.0));
            for (const auto& y : result.cycles)
                eprint("tabor fem: Q*/muP = {:.3f}: delta = {:.4e} m (CM {:.4e}), c/a = {:.3f} (CM {:.3f}), W = {:.4e} J (MD {:.4e})\n",
                       y.amplitude_over_mu_p, y.displacement_at_amplitude_m, y.closed_form_displacement_m,
                       y.stick_radius_at_amplitude_m / c.model.radius_m, y.closed_form_stick_radius_m / c.model.radius_m, y.loop_area_j,
                       y.closed_form_dissipation_j);
        }
    } catch (const std::invalid_argument& e) {
        eprint("tabor: bad input: {}: {}\n", file, e.what());
        return 2;
    } catch (const std::exception& e) {
        eprint("tabor fem: the FEM solve failed, nothing written: {}\n", e.what());
        return 1;
    }
    if (!root) return 0;
    try {
        tf::write_partial_slip_outputs(run, model, result, dir);
    } catch (const std::exception& e) {
        eprint("tabor fem: the outputs in {} could not be written: {}\n", dir.string(), e.what());
        return 1;
    }
    if (!quiet) eprint("tabor fem: results in {}\n", (dir / "fem_summary.json").string());
    return 0;
}

/// `tabor fem` with `[problem] kind = "bonded_patch_3d"`: the 3-D elastic block under a rigid patch
/// (fem_reference/.../patch3d.hpp). Under mpirun every rank solves its part; rank 0 writes.
int cmd_fem_patch3d(const std::string& file, const std::vector<std::string>& sets, const std::string& out, bool quiet) {
    namespace tf = tabor::fem;
    tf::Patch3dRun run;
    if (const int rc = read_input([&] { run = tf::load_patch3d_input(file, sets); })) return rc;
    const tf::MpiSession mpi;
    const bool root = tf::MpiSession::world_rank() == 0;
    const std::filesystem::path dir = out.empty() ? std::filesystem::path("out") / run.name : std::filesystem::path(out);
    if (run.partial_slip) return cmd_fem_partial_slip(run, file, dir, quiet, root);
    std::vector<tf::Patch3dResult> results;
    try {
        for (const auto& c : run.cases) {
            results.push_back(tf::solve_patch3d(c));
            const auto& r = results.back();
            if (!quiet && root)
            {
                const char* load = tf::patch_load_name(c.load);
                eprint("tabor fem: {} load: k = {:.6e} N/m, closed form {:.6e} N/m ({:+.3f} %), patch force {:.6e} N, {} dofs, {}, {:.1f} s\n", load,
                       r.stiffness_n_m, r.closed_form_n_m, 100.0 * r.relative_error, r.patch_force_n, r.n_dofs,
                       c.solver == tf::PatchSolver::direct ? std::string("direct solve") : fmt::format("{} CG iterations", r.cg_iterations),
                       r.wall_time_s);
                if (c.load == tf::PatchLoad::hertz)
                    eprint("tabor fem: hertz: int p r^2 dA/(P a^2) = {:.4f} (Hertz 0.4), smallest gap outside the patch {:+.4f} delta\n",
                           r.second_moment_over_force_a2, r.min_gap_outside_over_delta);
            }
        }
    } catch (const std::invalid_argument& e) {
        eprint("tabor: bad input: {}: {}\n", file, e.what());
        return 2;
    } catch (const std::exception& e) {
        eprint("tabor fem: the FEM solve failed, nothing written: {}\n", e.what());
        return 1;
    }
    if (!root) return 0;
    try {
        tf::write_patch3d_outputs(run, results, dir);
    } catch (const std::exception& e) {
        eprint("tabor fem: the outputs in {} could not be written: {}\n", dir.string(), e.what());
        return 1;
    }
    if (!quiet) eprint("tabor fem: results in {}\n", (dir / "fem_summary.json").string());
    return 0;
}
#endif

int cmd_fem(const std::string& file, const std::vector<std::string>& sets, const std::string& out, bool quiet) {
#ifdef TABOR_HAVE_FEM
    namespace tf = tabor::fem;
    std::signal(SIGPIPE, SIG_IGN);  // a long FEM path must not die with its stderr reader (stderr_log.hpp)
    std::string kind;
    if (const int rc = read_input([&] { kind = tf::fem_problem_kind(file, sets); })) return rc;
    if (kind == "bonded_patch_3d") return cmd_fem_patch3d(file, sets, out, quiet);
    tf::FemRun run;
    if (const int rc = read_input([&] { run = tf::load_fem_input(file, sets); })) return rc;
    const std::filesystem::path dir = out.empty() ? std::filesystem::path("out") / run.name : std::filesystem::path(out);
    tf::FemResult r;
    try {
        r = tf::solve_fem(run.problem, [&](const tf::FemPoint& p) {
            if (!quiet)
                eprint("tabor fem: {} delta = {:+.6e} m  F = {:+.6e} N  a = {:.4e} m  ({} Newton){}\n", p.branch > 0 ? "load  " : "unload",
                           p.delta_m, p.force_n, p.contact_radius_m, p.newton_iterations, p.after_jump ? "  after a jump" : "");
        });
    } catch (const std::invalid_argument& e) {
        eprint("tabor: bad input: {}: {}\n", file, e.what());
        return 2;
    } catch (const std::exception& e) {
        // deal.II's own exceptions (a singular matrix in UMFPACK, ...): the path could not be
        // completed; nothing was written
        eprint("tabor fem: the FEM solve failed, nothing written: {}\n", e.what());
        return 1;
    }
    try {
        tf::write_fem_outputs(run, r, dir);
    } catch (const std::exception& e) {
        // the curve and summary are written (atomically) before the DEM table: keep them, say what failed
        eprint("tabor fem: {} ({} cells, {} dofs, {:.1f} s), but the outputs in {} are incomplete: {}\n", r.message, r.n_cells, r.n_dofs,
               r.wall_time_s, dir.string(), e.what());
        return 1;
    }
    eprint("tabor fem: {} ({} cells, {} dofs, {:.1f} s); results in {}\n", r.message, r.n_cells, r.n_dofs, r.wall_time_s, dir.string());
    return r.completed ? 0 : 1;
#else
    (void)file; (void)sets; (void)out; (void)quiet;
    eprint("tabor fem: this tabor was built without the FEM reference. Install deal.II (Debian 12: "
                       "apt-get install libdeal.ii-dev, or scripts/install_deps.sh) and reconfigure with -DTABOR_WITH_FEM=ON.\n");
    return 2;
#endif
}

/// Run a campaign command's work and map its exceptions to the exit codes: bad input 2 (with
/// `bad_input_prefix`), interrupted 3, anything else 1 (with `cmd`'s prefix). 0 when it returned.
template <class Work>
int campaign_exit_code(const char* cmd, const char* bad_input_prefix, Work&& work) {
    namespace tc = tabor::calibration;
    try {
        return read_input(work, bad_input_prefix);
    } catch (const tc::InterruptedError& e) {
        eprint("tabor {}: {}\n", cmd, e.what());
        return 3;
    } catch (const tc::NotCachedError& e) {
        eprint("tabor {}: --cached-only: the base model's runs are missing: {}\n", cmd, e.what());
        return 1;
    } catch (const std::exception& e) {
        eprint("tabor {}: {}\n", cmd, e.what());
        return 1;
    }
}

int cmd_calibrate(const std::string& file, const std::vector<std::string>& sets, const std::string& out, int jobs, bool resume, bool quiet,
                  const std::string& scheduler, int& argc, char**& argv) {
    namespace tc = tabor::calibration;
    std::signal(SIGPIPE, SIG_IGN);
    tc::Campaign campaign;
    if (const int rc = read_input([&] { campaign = tc::load_campaign(file, sets); })) return rc;
    tc::CalibrateOptions opt;
    opt.out_dir = out.empty() ? std::filesystem::path("out") / campaign.name : std::filesystem::path(out);
    opt.jobs = jobs;
    opt.progress = !quiet;
    const std::filesystem::path cache = campaign.run.cache_dir.empty() ? opt.out_dir / "cache" : campaign.run.cache_dir;
    if (resume && !std::filesystem::is_directory(cache)) {
        eprint("tabor: bad input: --resume: no run cache in {} (a first run needs no --resume)\n", cache.string());
        return 2;
    }
    // --scheduler mpi: every rank runs this command; rank 0 runs the campaign, the others its runs
    const bool mpi = scheduler == "mpi";
    int ranks = 1;
    if (mpi) {
        const int rank = tc::mpi_start(argc, argv, ranks);
        if (rank != 0) {
            tc::serve_runs(tc::RunCache(cache), tc::run_scenario_request);
            tc::mpi_stop();
            return 0;
        }
        if (ranks < 2) {
            eprint("tabor: bad input: --scheduler mpi needs at least 2 ranks (rank 0 coordinates): mpirun -np N tabor calibrate ... with N >= 2\n");
            tc::mpi_stop();
            return 2;
        }
        opt.executor = tc::execute_on_ranks;
    } else if (scheduler == "slurm") {
        std::error_code ec;
        const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
        opt.executor = [self](const std::vector<tc::RunRequest>& r, const tc::RunCache& c,
                              const std::function<void(std::size_t, std::size_t, const tc::RunRecord&)>& progress, tc::ExecutionStats& stats) {
            return tc::execute_on_slurm(r, c, self, progress, stats);
        };
    }
    struct Ranks {
        bool on;
        ~Ranks() {
            if (on) {
                tc::release_ranks();
                tc::mpi_stop();
            }
        }
    } ranks_guard{mpi};
    nlohmann::json result;
    if (const int rc = campaign_exit_code("calibrate", "tabor: bad input", [&] { result = tc::calibrate(campaign, opt); })) return rc;
    if (mpi) {  // the ranks are done before the renderer is started (no fork inside MPI)
        ranks_guard.on = false;
        tc::release_ranks();
        tc::mpi_stop();
    }
    if (tabor::cli::run_report_script("render_calibration.py", {opt.out_dir.string()}) != 0)
        eprint("tabor calibrate: rendering calibration.html failed (calibration.json is written)\n");
    const auto& j = result["joint"];
    eprint("tabor calibrate: {} design points, {} runs ({} run now, {} from the cache); joint non-implausible fraction {:.3g}{}\n",
           result["design_points"].size(), result["runs"]["distinct"].get<std::size_t>(), result["runs"]["ran_by_this_invocation"].get<std::size_t>(),
           result["runs"]["reused_from_cache"].get<std::size_t>(), j["non_implausible_fraction"].get<double>(),
           j["empty"].get<bool>() ? " (empty: no parameter set matches every observable)" : "");
    for (const auto& o : result["observables"])
        eprint("  {:32s} non-implausible fraction {:.3g}, emulator LOO coverage {:.2f}{}\n", o["name"].get<std::string>(),
               o["non_implausible_fraction"].get<double>(), o["loo"]["coverage_2sigma"].get<double>(), o["loo"]["passed"].get<bool>() ? "" : " (FAILED its validation)");
    eprint("tabor calibrate: results in {}\n", (opt.out_dir / "calibration.json").string());
    return 0;
}



/// "joint implausibility X (the cut-off 3)" of an effect's best run, from diagnosis.json's run_match.
std::string run_match_text(const nlohmann::json& e) {
    const nlohmann::json& r = e.value("run_match", nlohmann::json::object());
    const nlohmann::json& v = r.value("least_joint_implausibility", nlohmann::json(nullptr));
    return v.is_number() ? fmt::format("joint implausibility {:.3g} (cut-off 3)", v.get<double>()) : std::string("no run with every readout");
}

int cmd_diagnose(const std::string& file, const std::vector<std::string>& sets, const std::string& out, int jobs, const std::string& cache,
                 const std::vector<std::string>& effects, bool cached_only, bool quiet) {
    namespace tc = tabor::calibration;
    std::signal(SIGPIPE, SIG_IGN);
    tc::Campaign campaign;
    if (const int rc = read_input([&] { campaign = tc::load_campaign(file, sets); }, "tabor diagnose: bad input")) return rc;
    if (campaign.effects.empty()) {
        eprint("tabor diagnose: bad input: {}: [[effects]]: expected at least one candidate effect (name, sets, parameters), got none\n", file);
        return 2;
    }
    tc::DiagnoseOptions opt;
    opt.out_dir = out.empty() ? std::filesystem::path("out") / (campaign.name + "_diagnosis") : std::filesystem::path(out);
    opt.cache_dir = cache;
    opt.only_effects = effects;
    opt.cached_only = cached_only;
    opt.jobs = jobs;
    opt.progress = !quiet;
    nlohmann::json d;
    if (const int rc = campaign_exit_code("diagnose", "tabor diagnose: bad input", [&] { d = tc::diagnose(campaign, opt); })) return rc;
    if (tabor::cli::run_report_script("render_diagnosis.py", {opt.out_dir.string()}) != 0)
        eprint("tabor diagnose: rendering diagnosis.html failed (diagnosis.json is written)\n");
    const auto& w = d["where"];
    eprint("tabor diagnose: base model: least joint implausibility {:.3g}{}\n", w["misfit"].is_number() ? w["misfit"].get<double>() : NAN,
           w["gap"].get<bool>() ? " (a gap: no parameter set matches every observable)" : " (no gap)");
    for (const auto& p : w["conflicting_pairs"])
        eprint("  conflict: {} & {}: {:.3g}\n", p["observables"][0].get<std::string>(), p["observables"][1].get<std::string>(),
               p["min_implausibility"].is_number() ? p["min_implausibility"].get<double>() : INFINITY);
    for (const auto& e : d["effects"])
        eprint("  {}. {:28s} score gain {:+.3g} ± {:.2g}, misfit {:.3g} -> {:.3g}{}\n", e["rank"].get<int>(), e["name"].get<std::string>(),
               e["score_gain"].is_number() ? e["score_gain"].get<double>() : -INFINITY, e["score_gain_se"].is_number() ? e["score_gain_se"].get<double>() : NAN,
               e["misfit_before"].is_number() ? e["misfit_before"].get<double>() : NAN, e["misfit_after"].is_number() ? e["misfit_after"].get<double>() : NAN,
               !e["needed"].get<bool>() ? std::string()
               : e["needed_confirmed"].get<bool>()
                   ? std::string("  NEEDED")
                   : "  NEEDED, unconfirmed: emulators less sure than the measurement at the match (" + e["unsure_at_argmin"].dump() +
                         "); its best run: " + run_match_text(e) + "; a refocusing wave tests it");
    for (const auto& e : d["effects_failed"]) eprint("  {}: not evaluated: {}\n", e["name"].get<std::string>(), e["reason"].get<std::string>());
    for (const auto& e : d["effects_skipped"]) eprint("  {}: {}\n", e["name"].get<std::string>(), e["reason"].get<std::string>());
    eprint("tabor diagnose: results in {}\n", (opt.out_dir / "diagnosis.json").string());
    return 0;
}

int cmd_selfcheck(std::string file, bool quick, const std::vector<std::string>& sets, const std::string& out, int jobs, bool quiet) {
    namespace tc = tabor::calibration;
    std::signal(SIGPIPE, SIG_IGN);
    if (file.empty()) file = std::string(TABOR_SOURCE_DIR) + (quick ? "/examples/calibration/selfcheck_quick.toml" : "/examples/calibration/pa6_quick.toml");
    tc::Campaign campaign;
    if (const int rc = read_input([&] { campaign = tc::load_campaign(file, sets); }, "tabor selfcheck: bad input")) return rc;
    tc::SelfcheckOptions opt;
    opt.out_dir = out.empty() ? std::filesystem::path("out") / (campaign.name + "_selfcheck") : std::filesystem::path(out);
    opt.jobs = jobs;
    opt.progress = !quiet;
    nlohmann::json r;
    if (const int rc = campaign_exit_code("selfcheck", "tabor selfcheck: bad input", [&] { r = tc::selfcheck(campaign, opt); })) return rc;
    fmt::print("{:4s} {:28s} {:>5s} {:28s} {:>8s} {:>8s} {:>8s}  {}\n", "case", "withheld", "rank", "top", "misfit", "after", "truth I", "verdict");
    for (const auto& c : r["cases"]) {
        auto num = [](const nlohmann::json& j) { return j.is_number() ? fmt::format("{:.3g}", j.get<double>()) : std::string("-"); };
        fmt::print("{:4d} {:28s} {:>5s} {:28s} {:>8s} {:>8s} {:>8s}  {}{}\n", c["case"].get<int>(), c["withheld"].get<std::string>(),
                   c.contains("rank") && c["rank"].is_number() ? std::to_string(c["rank"].get<int>()) : std::string("-"),
                   c.contains("top") && c["top"].is_string() ? c["top"].get<std::string>() : std::string("-"), num(c.value("base_misfit", nlohmann::json())),
                   num(c.value("misfit_after", nlohmann::json())), num(c.value("truth_implausibility", nlohmann::json())),
                   c["verdict"].get<std::string>(), c["passed"].get<bool>() ? "" : "  FAILED");
    }
    fmt::print("identified {} of {} withheld effects; null case {}; {}\n", r["identified"].get<int>(), r["effect_cases"].get<int>(),
               r["null_case_passed"].get<bool>() ? "passed" : "FAILED", (opt.out_dir / "selfcheck.json").string());
    return r["passed"].get<bool>() ? 0 : 1;
}

int cmd_report(const std::string& dir) {
    if (tabor::cli::find_report_script("render_report.py").empty()) {
        fmt::print(stderr, "tabor report: render_report.py not found in {} (set TABOR_REPORTS_DIR to the reports/ folder)\n",
                   tabor::cli::reports_dir().string());
        return 2;
    }
    return tabor::cli::run_report_script("render_report.py", {dir});
}

}  // namespace

int tabor::cli::tabor_main(int argc, char** argv) {
    // A file-size limit (ulimit -f) fails a write with EFBIG, which every command handles like a
    // full disk; its default action would kill the process instead.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{"Tabor: trustworthy DEM for cohesive powders (Hertz–Mindlin, JKR, DMT; staged protocols).\n"
                 "Exit codes: 0 ok, 1 run failed (see OUT/diagnosis.txt), 2 bad input (nothing written), "
                 "3 stopped early with a checkpoint."};
    app.set_version_flag("--version", std::string("tabor ") + TABOR_VERSION);
    app.require_subcommand(1);

    std::string file, out, restart;
    std::vector<std::string> sets;
    int threads = 0;
    std::uint64_t max_steps = 0;
    bool quiet = false;
    auto* run = app.add_subcommand("run", "Run a scenario file (TOML). Writes OUT/summary.json, OUT/timeseries.csv, "
                                          "ParaView files OUT/particles.pvd + OUT/vtk/*.vtu, OUT/checkpoint.tabor.");
    run->add_option("file", file, "scenario file (TOML); every key in docs/input_reference.md")->required()->check(CLI::ExistingFile);
    run->add_option("--set", sets, "override a key: --set stages.0.max_duration_s=0.01 (TOML value syntax; repeatable)");
    run->add_option("--out", out, "output directory (default out/<run.name>)");
    run->add_option("--threads", threads, "OpenMP threads (default: all cores); same seed and thread count give bitwise-identical results")
        ->check(CLI::Range(0, 4096));
    run->add_option("--restart", restart, "continue from a checkpoint written by the same input")->check(CLI::ExistingFile);
    std::string max_steps_text;
    run->add_option("--max-steps", max_steps_text, "stop after N steps of this invocation (an integer >= 1), with a checkpoint (exit code 3)");
    run->add_flag("--quiet", quiet, "no progress lines on stderr");
    bool strict = false;
    int seeds = 1;
    run->add_flag("--strict", strict, "refuse to run (exit 2) outside the time-step range in which the contact laws are verified");
    run->add_option("--seeds", seeds, "repeat with K seeds (run.seed, run.seed+1, ...) into OUT/seed_<s>/ and write mean ± std of "
                                      "every observable to OUT/summary.json")
        ->check(CLI::Range(1, 100000));

    ContactOptions co;
    auto* contact = app.add_subcommand("contact", "Print a contact law's force–overlap curve (and contact radius) as CSV or JSON. "
                                                  "Overlap > 0 in compression; force > 0 repulsive.");
    contact->add_option("--law", co.law, "hertz | jkr_edem_v1 | jkr_hysteretic | dmt")->required();
    contact->add_option("--youngs-modulus", co.youngs_modulus_pa, "Young's modulus of body 1 (Pa; default PA6 3.4e9)");
    contact->add_option("--poisson-ratio", co.poisson_ratio, "Poisson ratio of body 1 (default 0.35)");
    // the optional numbers are read into plain doubles; whether each was given is its option's count
    double e2_value = 0, nu2_value = 0, r2_value = 0, w_value = 0, gamma_value = 0;
    auto* e2_opt = contact->add_option("--youngs-modulus-2", e2_value, "Young's modulus of body 2 (Pa; default = body 1)");
    auto* nu2_opt = contact->add_option("--poisson-ratio-2", nu2_value, "Poisson ratio of body 2 (default = body 1)");
    contact->add_option("--radius", co.radius_m, "radius of body 1 (m; default 27.5e-6)");
    auto* r2_opt = contact->add_option("--radius-2", r2_value, "radius of body 2 (m; default = body 1)");
    contact->add_flag("--wall", co.wall, "body 2 is a rigid flat wall");
    auto* w_opt = contact->add_option("--work-of-adhesion", w_value, "w (J/m^2), Johnson's notation: JKR pull-off 1.5 pi w R*");
    auto* gamma_opt = contact->add_option("--edem-interfacial-energy", gamma_value, "EDEM's Gamma = w/2 (J/m^2): pull-off 3 pi Gamma R*");
    contact->add_option("--overlap-range", co.range, "LO HI N: N overlaps from LO to HI (m)")->expected(3)->required();
    contact->add_option("--format", co.format, "csv (default) or json")->check(CLI::IsMember({"csv", "json"}));

    std::string report_dir;
    auto* report = app.add_subcommand("report", "Render OUT/report.html (figures with matplotlib) from the JSON/CSV a run wrote.");
    report->add_option("dir", report_dir, "output directory of a run")->required()->check(CLI::ExistingDirectory);

    std::string fem_file, fem_out;
    std::vector<std::string> fem_sets;
    bool fem_quiet = false;
    auto* fem = app.add_subcommand("fem", "FEM-resolved (deal.II) axisymmetric adhesive contact of two spheres under displacement "
                                          "control: writes OUT/fem_curve.csv and OUT/fem_summary.json. Presets: examples/fem/*.toml.");
    fem->add_option("file", fem_file, "FEM input file (TOML); see examples/fem/README.md")->required()->check(CLI::ExistingFile);
    fem->add_option("--set", fem_sets, "override a key: --set path.steps_per_branch=40 (TOML value syntax; repeatable)");
    fem->add_option("--out", fem_out, "output directory (default out/<run.name>)");
    fem->add_flag("--quiet", fem_quiet, "no progress lines on stderr");

    std::string cal_file, cal_out;
    std::vector<std::string> cal_sets;
    int cal_jobs = 1;
    bool cal_resume = false, cal_quiet = false;
    std::string cal_scheduler = "local";
    auto* calibrate = app.add_subcommand("calibrate", "Calibrate DEM parameters against measurements: runs a campaign (design, waves of runs "
                                                      "cached by input hash, one Gaussian-process emulator per observable, history matching); "
                                                      "writes OUT/calibration.json and OUT/calibration.html. Resumes from its run cache.");
    calibrate->add_option("file", cal_file, "campaign file (TOML); see docs/calibration.md")->required()->check(CLI::ExistingFile);
    calibrate->add_option("--set", cal_sets, "override a key of the campaign file (TOML value syntax; repeatable)");
    calibrate->add_option("--out", cal_out, "output directory (default out/<campaign.name>)");
    calibrate->add_option("--jobs", cal_jobs, "runs at a time, each in its own process (default 1)")->check(CLI::Range(1, 4096));
    calibrate->add_option("--scheduler", cal_scheduler, "where runs go: local (processes on this machine, --jobs at a time) or mpi "
                                                        "(the ranks of mpirun -np N tabor calibrate ...: rank 0 coordinates) or slurm (each wave a job array "
                                                        "through sbatch; extra sbatch options in $TABOR_SBATCH_OPTIONS)")
        ->check(CLI::IsMember({"local", "mpi", "slurm"}));
    calibrate->add_flag("--resume", cal_resume, "continue a campaign from its run cache (refused when there is none)");
    calibrate->add_flag("--quiet", cal_quiet, "no progress lines on stderr");

    std::string dg_file, dg_out, dg_cache;
    std::vector<std::string> dg_sets, dg_effects;
    int dg_jobs = 1;
    bool dg_quiet = false, dg_cached_only = false;
    auto* diagnose = app.add_subcommand("diagnose", "Diagnose the sim-to-real gap of a campaign: where it lies (conflicting observables, the "
                                                    "discrepancy needed, the regime), which candidate effect of its [[effects]] catalogue "
                                                    "explains it (each re-calibrated and scored by leave-one-observable-out prediction) and "
                                                    "how far the misfit shrinks. Writes OUT/diagnosis.json and OUT/diagnosis.html; resumes "
                                                    "from its run cache.");
    diagnose->add_option("file", dg_file, "campaign file (TOML) with [[effects]]; see docs/diagnosis.md")->required()->check(CLI::ExistingFile);
    diagnose->add_option("--set", dg_sets, "override a key of the campaign file (TOML value syntax; repeatable)");
    diagnose->add_option("--out", dg_out, "output directory (default out/<campaign.name>_diagnosis)");
    diagnose->add_option("--jobs", dg_jobs, "runs at a time, each in its own process (default 1)")->check(CLI::Range(1, 4096));
    diagnose->add_option("--cache", dg_cache, "run cache shared by every model (default: the campaign's run.cache_dir, else OUT/cache)");
    diagnose->add_option("--effect", dg_effects, "evaluate only this effect (repeatable; default: the whole catalogue)");
    diagnose->add_flag("--cached-only", dg_cached_only, "run nothing: evaluate the models whose runs are all in the cache, list the others as "
                                                     "not run yet (regenerates a committed diagnosis in about a minute)");
    diagnose->add_flag("--quiet", dg_quiet, "no progress lines on stderr");

    std::string sc_file, sc_out;
    std::vector<std::string> sc_sets;
    int sc_jobs = 1;
    bool sc_quick = false, sc_quiet = false;
    auto* selfcheck = app.add_subcommand("selfcheck", "Check the gap diagnosis on synthetic data whose effect is withheld: each [[selfcheck]] "
                                                      "case of the campaign makes measurements with one effect on (or none), the diagnosis "
                                                      "must rank it first (or find no gap). Prints the confusion table, writes "
                                                      "OUT/selfcheck.json; exit code 1 if a case fails.");
    selfcheck->add_option("file", sc_file, "campaign file with [[effects]] and [[selfcheck]] (default examples/calibration/pa6_quick.toml, "
                                           "or selfcheck_quick.toml with --quick)")->check(CLI::ExistingFile);
    selfcheck->add_flag("--quick", sc_quick, "the quick check: tiny presets, three withheld effects and the null case (minutes)");
    selfcheck->add_option("--set", sc_sets, "override a key of the campaign file (TOML value syntax; repeatable)");
    selfcheck->add_option("--out", sc_out, "output directory (default out/<campaign.name>_selfcheck)");
    selfcheck->add_option("--jobs", sc_jobs, "runs at a time, each in its own process (default 1)")->check(CLI::Range(1, 4096));
    selfcheck->add_flag("--quiet", sc_quiet, "no progress lines on stderr");

    // one run of a SLURM job array (started by `tabor calibrate --scheduler slurm`, not by users)
    std::string task_file, task_cache;
    std::size_t task_index = 0;
    auto* task = app.add_subcommand("calibrate-run", "one run of a calibration job array")->group("");
    task->add_option("requests", task_file)->required();
    task->add_option("index", task_index)->required();
    task->add_option("--cache", task_cache)->required();

#ifdef TABOR_HAVE_VERIFY
    std::vector<std::string> verify_cases;
    bool verify_quick = false, verify_list = false;
    std::string verify_out = "out/verify";
    auto* verify = app.add_subcommand("verify", "Verify the contact laws: single contacts through the DEM engine against CVODE "
                                                "single-contact ODEs and closed forms. Writes OUT/verification.json and "
                                                "OUT/verification.html; exit code 1 if any check fails.");
    verify->add_option("--case", verify_cases, "run only this case (repeatable; --list shows them)");
    verify->add_flag("--quick", verify_quick, "the quick subset, fewer time-step fractions (a few minutes)");
    verify->add_option("--out", verify_out, "output directory (default out/verify)");
    verify->add_flag("--list", verify_list, "list the cases and exit");
#endif
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    if (*run && !max_steps_text.empty()) {
        // digits only: CLI11 would wrap "-1" and saturate values above 2^64 - 1 into "no limit"
        const char* b = max_steps_text.data();
        const char* e = b + max_steps_text.size();
        const auto [end, ec] = std::from_chars(b, e, max_steps);
        if (max_steps_text.find_first_not_of("0123456789") != std::string::npos || ec != std::errc{} || end != e || max_steps == 0) {
            eprint("tabor: bad input: --max-steps: expected an integer from 1 to {}, got '{}'\n", std::numeric_limits<std::uint64_t>::max(),
                   max_steps_text);
            return 2;
        }
    }
    if (*run) return cmd_run(file, sets, out, threads, restart, max_steps, quiet, strict, seeds);
    if (*contact) {
        if (e2_opt->count()) co.youngs_modulus2_pa = e2_value;
        if (nu2_opt->count()) co.poisson_ratio2 = nu2_value;
        if (r2_opt->count()) co.radius2_m = r2_value;
        if (w_opt->count()) co.work_of_adhesion = w_value;
        if (gamma_opt->count()) co.edem_interfacial_energy = gamma_value;
        return cmd_contact(co);
    }
    if (*report) return cmd_report(report_dir);
    if (*task) {
        try {
            return tabor::calibration::run_slurm_task(task_file, task_index, task_cache, tabor::calibration::run_scenario_request);
        } catch (const std::exception& e) {
            eprint("tabor calibrate-run: {}\n", e.what());
            return 2;
        }
    }
    if (*calibrate) return cmd_calibrate(cal_file, cal_sets, cal_out, cal_jobs, cal_resume, cal_quiet, cal_scheduler, argc, argv);
    if (*diagnose) return cmd_diagnose(dg_file, dg_sets, dg_out, dg_jobs, dg_cache, dg_effects, dg_cached_only, dg_quiet);
    if (*selfcheck) return cmd_selfcheck(sc_file, sc_quick, sc_sets, sc_out, sc_jobs, sc_quiet);
    if (*fem) return cmd_fem(fem_file, fem_sets, fem_out, fem_quiet);
#ifdef TABOR_HAVE_VERIFY
    if (*verify) {
        if (verify_list) {
            for (const auto& c : tabor::verification::all_cases())
                fmt::print("{:32s} {}{}\n", c.name, c.description, c.in_quick ? "" : "  [not in --quick]");
            return 0;
        }
        tabor::verification::VerifyOptions vo;
        vo.cases = verify_cases;
        vo.quick = verify_quick;
        vo.out_dir = verify_out;
        try {
            const int failed = tabor::verification::run_verification(vo);
            if (tabor::cli::run_report_script("render_verification.py", {vo.out_dir.string()}) != 0)
                fmt::print(stderr, "tabor verify: rendering verification.html failed (the JSON is written)\n");
            return failed == 0 ? 0 : 1;
        } catch (const std::invalid_argument& e) {
            fmt::print(stderr, "tabor verify: {}\n", e.what());
            return 2;
        } catch (const tabor::verification::VerifyInterrupted& e) {
            fmt::print(stderr, "tabor verify: {}\n", e.what());
            return 3;
        }
    }
#endif
    return 2;
}
