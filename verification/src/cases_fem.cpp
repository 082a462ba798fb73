// The FEM verification cases of `tabor verify` (built with deal.II, TABOR_HAVE_FEM): the deal.II
// two-sphere contact (fem_reference/) against the half-space theories it must reproduce in its
// limits, and its mesh convergence. Tolerances are the acceptance criteria, stated once in kFem.
//
// Conventions: the LJ surfaces rest at gap z0, so the approach of the half-space theories (where
// the surfaces touch at h = 0) is δ + z0 (rigid bodies at separation z0, δ = −z0, are "just
// touching": same surface displacement u = δ_J − h0 = δ + z0 − h0); every comparison with
// JKR/DMT/Maugis–Dugdale uses that shift. Errors of F(δ) on an adhesive branch are measured on the scale πwR* (F crosses zero).
#ifdef TABOR_HAVE_FEM

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include <fmt/format.h>

#include "tabor/dem/contact_force.hpp"
#include "tabor/fem/partial_slip.hpp"
#include "tabor/fem/patch3d.hpp"
#include "tabor/fem/solver.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"
#include "tabor/verification/harness.hpp"

namespace tabor::verification {

namespace {

namespace tf = tabor::fem;
constexpr double pi = std::numbers::pi;

struct FemTolerances {
    double hertz = 0.01;          ///< F(δ) vs Hertz, 1e-4 ≤ δ/R* ≤ 1e-2
    double jkr_pull_off = 0.03;   ///< μ = 5: pull-off vs 1.5πwR*
    double jkr_curve = 0.05;      ///< μ = 5: F(δ) vs JKR on the stable unloading branch (scale 1.5πwR*)
    double dmt_pull_off = 0.05;   ///< μ = 0.1: pull-off vs 2πwR*
    double maugis = 0.10;         ///< 0.5 ≤ μ ≤ 2: pull-off vs Maugis–Dugdale at λ = 1.157μ
    double mesh = 0.005;          ///< pull-off change on the last refinement
};
constexpr FemTolerances kFem{};

// PA6 pair of the data file (d50 spheres) with w at the top of the study's range (Γ = 0.01 J/m²);
// z0 is set from the Tabor parameter of each case.
constexpr double kRadius = 27.5e-6, kE = 3.4e9, kNu = 0.35, kW = 0.02;

double maugis_delta_scale(double w, double E, double R) {
    const double K = 4.0 * E / 3.0;
    return std::cbrt(pi * pi * w * w * R / (K * K));
}

tf::FemProblem adhesive_problem(double mu, int offset, int steps, bool adaptive = false) {
    tf::FemProblem p;
    p.contact = tf::fem_contact_from_spheres({kRadius, kE, kNu, kRadius, kE, kNu});
    p.law = tf::SurfaceLaw::lennard_jones;
    p.work_of_adhesion_j_m2 = kW;
    const double R = p.contact.effective_radius_m, E = p.contact.effective_modulus_pa;
    const double z0 = tf::equilibrium_distance_for_tabor(R, E, kW, mu);
    p.equilibrium_distance_m = z0;
    const double ds = maugis_delta_scale(kW, E, R);
    // from outside the jump-in range, to Δ̄ = 1, back beyond the JKR / MD separation (Δ̄ ≈ −0.9 … −1)
    p.path.delta_start_m = -(0.5 * ds + 3.0 * z0);
    p.path.delta_max_m = 1.0 * ds + z0;
    p.path.delta_end_m = -(1.5 * ds + 3.0 * z0);
    p.path.steps_per_branch = steps;
    // The force jump test (solver.hpp) is for the μ ≈ 1 jump-in. On the DMT side the path has no
    // jump the displacement test misses (measured: μ = 0.1 passed with it alone, pull-off 1.966
    // πwR*), and the test halved every quick step of the curved μ = 0.1 branch (> 17 min instead of ~1).
    p.path.force_jump_test = mu >= 0.3;
    p.mesh.refinement_offset = offset;
    p.mesh.adaptive = adaptive;
    return p;
}

const tf::FemResult& cached_run(double mu, int offset, int steps, bool adaptive = false) {
    static std::map<std::tuple<double, int, int, bool>, tf::FemResult> cache;
    const auto key = std::make_tuple(mu, offset, steps, adaptive);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, tf::solve_fem(adhesive_problem(mu, offset, steps, adaptive))).first;
    return it->second;
}

/// JKR in Maugis units [PHYSICS_NOTES; M92]: P̄ = Ā³ − √(6Ā³), Δ̄ = Ā² − (2/3)√(6Ā); the stable
/// (displacement-controlled) branch is Ā ≥ 6^{-1/3}, where Δ̄(Ā) increases; solved by bisection.
double jkr_force_maugis(double Delta) {
    double lo = std::pow(6.0, -1.0 / 3.0), hi = 10.0;
    auto D = [](double A) { return A * A - 2.0 / 3.0 * std::sqrt(6.0 * A); };
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (D(mid) < Delta ? lo : hi) = mid;
    }
    const double A = 0.5 * (lo + hi);
    return A * A * A - std::sqrt(6.0 * A * A * A);
}

void add_run_findings(CaseResult& r, const std::string& tag, const tf::FemProblem& p, const tf::FemResult& f) {
    r.extra[tag] = {{"completed", f.completed},
                    {"message", f.message},
                    {"tabor_parameter", f.tabor_parameter},
                    {"pull_off_over_pi_w_rstar", f.pull_off_force_n / (pi * p.work_of_adhesion_j_m2 * p.contact.effective_radius_m)},
                    {"jump_in_delta_over_z0", std::isfinite(f.jump_in_delta_m) ? nlohmann::json(f.jump_in_delta_m / p.equilibrium_distance_m) : nlohmann::json(nullptr)},
                    {"jump_out_delta_over_z0", std::isfinite(f.jump_out_delta_m) ? nlohmann::json(f.jump_out_delta_m / p.equilibrium_distance_m) : nlohmann::json(nullptr)},
                    {"hysteresis_energy_j", f.hysteresis_energy_j},
                    {"jump_energy_j", f.jump_energy_j},
                    {"min_gap_over_z0", f.min_gap_over_z0},
                    {"cells", f.n_cells},
                    {"dofs", f.n_dofs},
                    {"band_cell_m", f.band_cell_m},
                    {"newton_iterations", f.total_newton_iterations},
                    {"wall_time_s", f.wall_time_s}};
}

Curve maugis_curve(const std::string& cname, const std::string& name, const tf::FemProblem& p, const tf::FemResult& f,
                   const std::vector<double>& ref_x = {}, const std::vector<double>& ref_y = {}) {
    Curve c{cname, name, "approach (delta + z0) / Maugis delta scale", "F / (pi w R*)", {"fem"}, {}, {{}}};
    const double ds = maugis_delta_scale(p.work_of_adhesion_j_m2, p.contact.effective_modulus_pa, p.contact.effective_radius_m);
    const double fs = pi * p.work_of_adhesion_j_m2 * p.contact.effective_radius_m;
    for (const auto& pt : f.points) {
        c.x.push_back((pt.delta_m + p.equilibrium_distance_m) / ds);
        c.y[0].push_back(pt.force_n / fs);
    }
    if (!ref_x.empty()) {
        // reference sampled at the same x (interpolated) so that the report can overlay them
        c.series.push_back("reference");
        std::vector<double> y;
        for (double x : c.x) {
            auto itx = std::lower_bound(ref_x.begin(), ref_x.end(), x);
            if (itx == ref_x.begin() || itx == ref_x.end()) { y.push_back(std::nan("")); continue; }
            const std::size_t k = static_cast<std::size_t>(itx - ref_x.begin());
            const double t = (x - ref_x[k - 1]) / (ref_x[k] - ref_x[k - 1]);
            y.push_back(ref_y[k - 1] + t * (ref_y[k] - ref_y[k - 1]));
        }
        c.y.push_back(y);
    }
    return c;
}

/// Two PA6 d50 spheres against each other with the repulsive (Hertz) wall law, loaded in geometric
/// steps from δ/R* = 1e-4 to `delta_max_over_r`.
tf::FemProblem repulsive_hertz_problem(double delta_max_over_r, int steps, double cells_per_radius) {
    tf::FemProblem p;
    p.contact = tf::fem_contact_from_spheres({kRadius, kE, kNu, kRadius, kE, kNu});
    p.law = tf::SurfaceLaw::repulsive;
    const double R = p.contact.effective_radius_m;
    p.path.delta_start_m = 1e-4 * R;
    p.path.delta_max_m = delta_max_over_r * R;
    p.path.delta_end_m = p.path.delta_max_m;
    p.path.log_spacing = true;
    p.path.steps_per_branch = steps;
    p.mesh.cells_per_radius = cells_per_radius;
    return p;
}

CaseResult fem_hertz(bool quick) {
    CaseResult r;
    const tf::FemProblem p = repulsive_hertz_problem(1e-2, quick ? 6 : 20, quick ? 12 : 24);
    const double R = p.contact.effective_radius_m, E = p.contact.effective_modulus_pa;
    const tf::FemResult f = tf::solve_fem(p);
    double worst = 0, at = 0;
    Curve c{"fem_hertz", "force_overlap", "delta / R*", "F / F_Hertz - 1", {"fem"}, {}, {{}}};
    c.log_x = true;
    for (const auto& pt : f.points) {
        const double ref = 4.0 / 3.0 * E * std::sqrt(R) * std::pow(pt.delta_m, 1.5);
        const double e = std::abs(pt.force_n / ref - 1.0);
        c.x.push_back(pt.delta_m / R);
        c.y[0].push_back(pt.force_n / ref - 1.0);
        if (e >= worst) { worst = e; at = pt.delta_m; }
    }
    const double ref_at = 4.0 / 3.0 * E * std::sqrt(R) * std::pow(at, 1.5);
    const auto& last = f.points.back();
    r.checks.push_back(make_check("fem_hertz", "force_worst_point_n", f.completed ? ref_at * (1 + worst) : 0.0, ref_at, kFem.hertz,
                                  "formula: Hertz F = (4/3) E* sqrt(R*) delta^{3/2} (Johnson 1985 §4.2)", 0.0,
                                  fmt::format("largest |F/F_H − 1| over {} points, 1e-4 ≤ δ/R* ≤ 1e-2, at δ/R* = {:.3g}", f.points.size(), at / R)));
    r.checks.push_back(make_check("fem_hertz", "contact_radius_at_max_m", last.contact_radius_m, std::sqrt(R * last.delta_m), 1.0 / p.mesh.cells_per_radius,
                                  "formula: Hertz a = sqrt(R* delta)", 0.0,
                                  "edge = last compressive quadrature point, interpolated: within one surface cell (a/cells_per_radius)"));
    r.curves.push_back(c);
    r.extra["hertz"] = {{"max_rel_force_error", worst}, {"cells", f.n_cells}, {"dofs", f.n_dofs}, {"wall_time_s", f.wall_time_s},
                        {"newton_iterations", f.total_newton_iterations}};
    return r;
}

int adhesive_steps(bool quick) { return quick ? 60 : 120; }
int adhesive_offset(bool quick) { return quick ? -2 : -1; }

CaseResult fem_jkr_limit(bool quick) {
    CaseResult r;
    const double mu = 5.0;
    const tf::FemProblem p = adhesive_problem(mu, adhesive_offset(quick), adhesive_steps(quick));
    const tf::FemResult& f = cached_run(mu, adhesive_offset(quick), adhesive_steps(quick));
    const double R = p.contact.effective_radius_m, E = p.contact.effective_modulus_pa, w = p.work_of_adhesion_j_m2;
    r.checks.push_back(make_check("fem_jkr_limit", "pull_off_force_n", f.completed ? f.pull_off_force_n : 0.0, 1.5 * pi * w * R, kFem.jkr_pull_off,
                                  "formula: JKR pull-off 1.5 pi w R* (Johnson, Kendall, Roberts 1971)", 0.0, "Tabor parameter 5"));
    // F(δ) along the stable unloading branch, Δ̄ from 1 down to 0.1 above the JKR separation point
    const double ds = maugis_delta_scale(w, E, R), fs = pi * w * R;
    const double Dc = -3.0 * std::pow(6.0, -2.0 / 3.0);
    double worst = 0, worst_at = 0;
    int n = 0;
    std::vector<double> rx, ry;
    for (double D = Dc + 1e-9; D < 1.5; D += 0.01) { rx.push_back(D); ry.push_back(jkr_force_maugis(D)); }
    for (const auto& pt : f.points) {
        if (pt.branch > 0) continue;
        const double D = (pt.delta_m + p.equilibrium_distance_m) / ds;
        if (D < Dc + 0.1 || D > 0.95) continue;
        const double e = std::abs(pt.force_n / fs - jkr_force_maugis(D)) / 1.5;
        ++n;
        if (e > worst) { worst = e; worst_at = D; }
    }
    r.checks.push_back(make_check_on_scale("fem_jkr_limit", "force_on_stable_branch_worst_n", f.completed && n > 5 ? worst * 1.5 * fs : 1e300, 0.0, 1.5 * fs,
                                           kFem.jkr_curve, "formula: JKR P̄ = Ā³ − √(6Ā³), Δ̄ = Ā² − (2/3)√(6Ā) (Maugis 1992 units)", 0.0,
                                           fmt::format("largest |F − F_JKR| / (1.5πwR*) over {} unloading points, Δ̄ ∈ [Δ̄c + 0.1, 0.95], at Δ̄ = {:.3f}; approach δ + z0", n, worst_at)));
    r.curves.push_back(maugis_curve("fem_jkr_limit", "force_approach", p, f, rx, ry));
    add_run_findings(r, "mu_5", p, f);
    r.extra["mu_5"]["jkr_separation_delta_over_z0"] = (Dc * ds - p.equilibrium_distance_m) / p.equilibrium_distance_m;
    return r;
}

CaseResult fem_dmt_limit(bool quick) {
    CaseResult r;
    const double mu = 0.1;
    const tf::FemProblem p = adhesive_problem(mu, adhesive_offset(quick), quick ? 40 : 80);
    const tf::FemResult& f = cached_run(mu, adhesive_offset(quick), quick ? 40 : 80);
    r.checks.push_back(make_check("fem_dmt_limit", "pull_off_force_n", f.completed ? f.pull_off_force_n : 0.0,
                                  2.0 * pi * p.work_of_adhesion_j_m2 * p.contact.effective_radius_m, kFem.dmt_pull_off,
                                  "formula: DMT pull-off 2 pi w R* (Derjaguin, Muller, Toporov 1975)", 0.0, "Tabor parameter 0.1"));
    r.curves.push_back(maugis_curve("fem_dmt_limit", "force_approach", p, f));
    add_run_findings(r, "mu_0.1", p, f);
    return r;
}

CaseResult fem_maugis(bool quick) {
    CaseResult r;
    const std::vector<double> mus = {0.1, 0.5, 1.0, 2.0, 5.0};
    std::vector<double> fem_P, md_P;
    nlohmann::json table = nlohmann::json::array();
    bool all_done = true;
    for (double mu : mus) {
        const int steps = mu < 0.3 ? (quick ? 40 : 80) : adhesive_steps(quick);
        const tf::FemProblem p = adhesive_problem(mu, adhesive_offset(quick), steps);
        const tf::FemResult& f = cached_run(mu, adhesive_offset(quick), steps);
        all_done = all_done && f.completed;
        const double fs = pi * p.work_of_adhesion_j_m2 * p.contact.effective_radius_m;
        const double lambda = tf::maugis_lambda_from_tabor(mu);
        const double P_md = maugis_dugdale_pull_off(lambda);
        fem_P.push_back(f.pull_off_force_n / fs);
        md_P.push_back(P_md);
        // MD F(Δ̄) on its curve, for the report (parametric in Ā; the stable unloading part)
        std::vector<double> A;
        for (double a = 0.02; a < 2.0; a += 0.01) A.push_back(a);
        const auto md = maugis_dugdale_curve(lambda, A);
        std::vector<double> rx, ry;
        const auto mn = maugis_dugdale_min_approach(lambda);
        for (const auto& q : md)
            if (q.A >= mn.A && (rx.empty() || q.Delta > rx.back())) { rx.push_back(q.Delta); ry.push_back(q.P); }
        double worst = 0;
        int n = 0;
        const double ds = maugis_delta_scale(p.work_of_adhesion_j_m2, p.contact.effective_modulus_pa, p.contact.effective_radius_m);
        for (const auto& pt : f.points) {
            if (pt.branch > 0) continue;
            const double D = (pt.delta_m + p.equilibrium_distance_m) / ds;
            auto itx = std::lower_bound(rx.begin(), rx.end(), D);
            if (itx == rx.begin() || itx == rx.end() || D > 0.95) continue;
            const std::size_t k = static_cast<std::size_t>(itx - rx.begin());
            const double Pmd = ry[k - 1] + (D - rx[k - 1]) / (rx[k] - rx[k - 1]) * (ry[k] - ry[k - 1]);
            worst = std::max(worst, std::abs(pt.force_n / fs - Pmd));
            ++n;
        }
        table.push_back({{"tabor_parameter", mu}, {"maugis_lambda", lambda}, {"fem_pull_off_over_pi_w_rstar", f.pull_off_force_n / fs},
                         {"md_pull_off_over_pi_w_rstar", P_md}, {"relative_difference", f.pull_off_force_n / fs / P_md - 1.0},
                         {"max_force_difference_over_pi_w_rstar_stable_unloading", worst}, {"points_compared", n}, {"completed", f.completed}});
        if (mu >= 0.5 && mu <= 2.0) {
            r.checks.push_back(make_check("fem_maugis", fmt::format("pull_off_mu_{:g}_over_pi_w_rstar", mu), f.completed ? f.pull_off_force_n / fs : 0.0, P_md,
                                          kFem.maugis, "solver: Maugis–Dugdale pull-off at lambda = 1.157 mu (analytic.cpp, Maugis 1992)", 0.0,
                                          "LJ and Dugdale laws differ most here: the difference is the finding, 10 % the bound"));
            r.curves.push_back(maugis_curve("fem_maugis", fmt::format("force_approach_mu_{:g}", mu), p, f, rx, ry));
        }
    }
    bool monotone = all_done;
    for (std::size_t k = 1; k < fem_P.size(); ++k) monotone = monotone && fem_P[k] <= fem_P[k - 1] * (1 + 1e-3);
    r.checks.push_back(make_check("fem_maugis", "pull_off_monotone_from_dmt_to_jkr", monotone ? 1.0 : 0.0, 1.0, 0.0,
                                  "formula: MD/LJ pull-off falls monotonically from 2 (DMT) to 1.5 (JKR) as mu grows (Maugis 1992; Greenwood 1997)",
                                  0.0, "1 if P̄(μ) is non-increasing over μ = 0.1, 0.5, 1, 2, 5 (0.1 % slack for mesh noise)"));
    r.extra["trend"] = table;
    Curve c{"fem_maugis", "pull_off_vs_tabor", "Tabor parameter", "pull-off / (pi w R*)", {"fem_lj", "maugis_dugdale"}, mus, {fem_P, md_P}};
    c.log_x = true;
    r.curves.push_back(c);
    return r;
}

CaseResult fem_mesh_convergence(bool quick) {
    CaseResult r;
    const double mu = 1.0;
    const std::vector<int> offsets = quick ? std::vector<int>{-3, -2, -1} : std::vector<int>{-2, -1, 0};
    std::vector<double> P, h;
    nlohmann::json table = nlohmann::json::array();
    for (int off : offsets) {
        const tf::FemResult& f = cached_run(mu, off, adhesive_steps(quick));
        P.push_back(f.pull_off_force_n);
        h.push_back(f.band_cell_m);
        table.push_back({{"refinement_offset", off}, {"band_cell_m", f.band_cell_m}, {"dofs", f.n_dofs}, {"pull_off_force_n", f.pull_off_force_n},
                         {"completed", f.completed}, {"wall_time_s", f.wall_time_s}});
    }
    const std::size_t n = P.size();
    r.checks.push_back(make_check("fem_mesh_convergence", "pull_off_last_refinement_n", P[n - 1], P[n - 2], kFem.mesh,
                                  "solver: the same FEM on the mesh one refinement coarser (self-convergence, no independent reference)", 0.0,
                                  fmt::format("μ = 1; band cells {:.3g} → {:.3g} m; previous change {:.3g} %", h[n - 2], h[n - 1],
                                              100 * std::abs(P[n - 2] / P[n - 3] - 1))));
    r.extra["study"] = table;
    Curve c{"fem_mesh_convergence", "pull_off_vs_cell", "band cell size (m)", "pull-off force (N)", {"fem"}, h, {P}};
    c.log_x = true;
    r.curves.push_back(c);
    return r;
}

/// The adaptive mesh (MeshSpec::adaptive, refinement at the contact edge) at μ = 1: its own mesh
/// study, and its pull-off against the a-priori mesh at refinement_offset 0 (the finest of
/// fem_mesh_convergence, which shares that run). Both are within kFem.mesh (0.5 %, the
/// mesh acceptance). Neither is an independent reference: the a-priori mesh's own study
/// (fem_mesh_convergence) says how far that one is converged.
CaseResult fem_adaptive_mesh(bool quick) {
    CaseResult r;
    const double mu = 1.0;
    const int steps = adhesive_steps(quick);
    const std::vector<int> offsets = quick ? std::vector<int>{-3, -2, -1} : std::vector<int>{-2, -1, 0};
    std::vector<double> P, h;
    nlohmann::json table = nlohmann::json::array();
    for (int off : offsets) {
        const tf::FemResult& f = cached_run(mu, off, steps, true);
        P.push_back(f.pull_off_force_n);
        h.push_back(f.edge_cell_final_m);
        table.push_back({{"refinement_offset", off}, {"completed", f.completed}, {"pull_off_force_n", f.pull_off_force_n},
                         {"refinement_events", f.refinement_events}, {"initial_cells", f.initial_cells}, {"max_cells", f.max_cells},
                         {"max_dofs", f.max_dofs}, {"final_cells", f.n_cells}, {"final_dofs", f.n_dofs},
                         {"edge_cell_initial_m", f.edge_cell_initial_m}, {"edge_cell_final_m", f.edge_cell_final_m},
                         {"wall_time_s", f.wall_time_s}});
    }
    const std::size_t n = P.size();
    r.checks.push_back(make_check("fem_adaptive_mesh", "pull_off_last_refinement_n", P[n - 1], P[n - 2], kFem.mesh,
                                  "solver: the same adaptive FEM one refinement coarser (self-convergence, no independent reference)", 0.0,
                                  fmt::format("μ = 1, adaptive; edge cells {:.3g} → {:.3g} m; previous change {:.3g} %", h[n - 2], h[n - 1],
                                              100 * std::abs(P[n - 2] / P[n - 3] - 1))));
    const tf::FemResult& apriori = cached_run(mu, 0, steps);
    r.checks.push_back(make_check("fem_adaptive_mesh", "pull_off_vs_a_priori_n", P[n - 1], apriori.pull_off_force_n, kFem.mesh,
                                  "solver: the a-priori mesh at refinement_offset 0 (fem_mesh_convergence's finest)", 0.0,
                                  fmt::format("adaptive {} dofs at the end ({} at most) vs a priori {} dofs", table.back()["final_dofs"].get<unsigned>(),
                                              table.back()["max_dofs"].get<unsigned>(), apriori.n_dofs)));
    r.extra["study"] = table;
    r.extra["a_priori_offset_0"] = {{"pull_off_force_n", apriori.pull_off_force_n}, {"cells", apriori.n_cells}, {"dofs", apriori.n_dofs},
                                    {"wall_time_s", apriori.wall_time_s}};
    Curve c{"fem_adaptive_mesh", "pull_off_vs_edge_cell", "edge cell size (m)", "pull-off force (N)", {"fem"}, h, {P}};
    c.log_x = true;
    r.curves.push_back(c);
    return r;
}

// ---- Normal Hertz on the 3-D block (fem_reference/.../patch3d.hpp, load = hertz) ---------------

/// The 3-D block under the Hertz displacement of a rigid frictionless sphere (R = a²/δ, the patch
/// r ≤ a its Hertz contact circle), at two block sizes: the finite block's excess is c·a/L (for a
/// fixed approach the same c as the flat punch's: both feel the far field of the same total force),
/// so 2 X(L/a = 32) − X(16) removes it to first order. Beside it, the 2-D axisymmetric solver
/// (repulsive wall, an independent discretisation that finds its contact itself) at δ/R* = 1e-3.
/// Tolerances: the measured errors (docs/fem_reference.md, "Normal Hertz in 3-D";
/// tabor_patch3d_study hertz mixed 16|32 2 2 1|2) plus a margin:
///                                   quick: Q1, 2 edge levels   full: Q2, 2 edge levels
///   P extrapolated / P_Hertz − 1    +4.67 %  (Q1 bulk error)   −0.14 %
///   ∫p r² dA/(P a²), extrapolated   0.4149                     0.4002        (Hertz 0.4)
///   gap outside the patch, min/δ    +0.028, +0.034             +0.027, +0.034 (≥ 0: no penetration)
/// The full tolerance (1 %) is the spread of c between the Q1 and Q2 block-size series of the
/// flat punch (1.07–1.25, i.e. ±0.6 % at L/a = 32), with a margin.
struct Hertz3dTolerances {
    double force = 0.0;        ///< extrapolated P vs Hertz, relative
    double moment = 0.0;       ///< extrapolated second moment vs 2/5, relative
    double penetration = 0.0;  ///< max(0, −min gap)/δ
    double cross = 0.0;        ///< extrapolated 3-D P/P_H vs the 2-D solver's F/F_H, absolute
};
constexpr Hertz3dTolerances kHertz3dQuick{0.06, 0.05, 0.01, 0.07};
constexpr Hertz3dTolerances kHertz3dFull{0.01, 0.01, 0.01, 0.02};

/// The block of the 3-D cases: PA6 (E = 3.4 GPa, ν = 0.35), patch a = 10 µm, mixed conditions,
/// 2 edge levels, Q1 (quick) or Q2 (full), L/a = 16 or 32; δ = 1e-8 m (for the Hertz load R = a²/δ
/// = 10 mm; the problem is linear, only ratios matter). Each solve is kept for the process: the
/// Hertz runs serve fem_hertz_3d and fem_adhesive_patch_3d.
constexpr double kPatchRadius = 1e-5, kPatchDisplacement = 1e-8;
const tf::Patch3dResult& cached_block_run(tf::PatchLoad load, double block_size_over_radius, bool quick) {
    static std::map<std::tuple<int, double, bool>, tf::Patch3dResult> cache;
    const auto key = std::make_tuple(static_cast<int>(load), block_size_over_radius, quick);
    auto it = cache.find(key);
    if (it == cache.end()) {
        tf::Patch3dProblem p;
        p.youngs_modulus_pa = kE;
        p.poisson_ratio = kNu;
        p.radius_m = kPatchRadius;
        p.displacement_m = kPatchDisplacement;
        p.load = load;
        p.edge_refinements = 2;
        p.degree = quick ? 1 : 2;
        p.block_size_over_radius = block_size_over_radius;
        it = cache.emplace(key, tf::solve_patch3d(p, tf::PatchCommunicator::self)).first;
    }
    return it->second;
}

/// A block quantity with its first-order block term c·a/L taken out, from L/a = 16 and 32.
double without_block_term(double at_16, double at_32) { return 2.0 * at_32 - at_16; }

CaseResult fem_hertz_3d(bool quick) {
    // MPI (p4est, Trilinos) is initialised by run_verification (Case::needs_mpi)
    CaseResult r;
    const Hertz3dTolerances& tol = quick ? kHertz3dQuick : kHertz3dFull;
    const int degree = quick ? 1 : 2;
    const double P_h = tf::hertz_rigid_sphere_force(kE, kNu, kPatchRadius, kPatchDisplacement);
    std::vector<tf::Patch3dResult> res;
    std::vector<double> inv_l, err, mom;
    nlohmann::json table = nlohmann::json::array();
    for (const double L : {16.0, 32.0}) {
        res.push_back(cached_block_run(tf::PatchLoad::hertz, L, quick));
        const auto& x = res.back();
        inv_l.push_back(1.0 / L);
        err.push_back(x.patch_force_n / P_h - 1.0);
        mom.push_back(x.second_moment_over_force_a2);
        table.push_back({{"block_size_over_radius", L}, {"force_n", x.patch_force_n}, {"hertz_force_n", P_h}, {"relative_error", err.back()},
                         {"second_moment_over_force_a2", x.second_moment_over_force_a2}, {"min_gap_outside_over_delta", x.min_gap_outside_over_delta},
                         {"dofs", x.n_dofs}, {"cells", x.n_cells}, {"cg_iterations", x.cg_iterations}, {"wall_time_s", x.wall_time_s}});
    }
    const double e_inf = without_block_term(err[0], err[1]), m_inf = without_block_term(mom[0], mom[1]);
    const std::string mesh = fmt::format("Q{}, 2 edge levels, L/a = 16 and 32", degree);
    r.checks.push_back(make_check("fem_hertz_3d", "force_block_extrapolated_n", P_h * (1.0 + e_inf), P_h, tol.force,
                                  "formula: Hertz, rigid sphere R = a^2/delta: P = (4/3) a E/(1-nu^2) delta (Johnson 1985 ch. 4)", 0.0,
                                  fmt::format("2 P(32) − P(16), {}; raw errors {:+.2f} %, {:+.2f} %", mesh, 100 * err[0], 100 * err[1])));
    r.checks.push_back(make_check("fem_hertz_3d", "second_moment_block_extrapolated", m_inf, tf::kHertzSecondMomentRatio, tol.moment,
                                  "formula: Hertz pressure p0 sqrt(1 - r^2/a^2): int p r^2 dA = (2/5) P a^2 (uniform 1/2, flat punch 2/3)", 0.0,
                                  fmt::format("2 M(32) − M(16) of the patch reactions, {}; raw {:.4f}, {:.4f}", mesh, mom[0], mom[1])));
    const double gap = std::min(res[0].min_gap_outside_over_delta, res[1].min_gap_outside_over_delta);
    r.checks.push_back(make_check_on_scale("fem_hertz_3d", "penetration_outside_the_patch_over_delta", std::max(0.0, -gap), 0.0, 1.0, tol.penetration,
                                           "formula: Hertz's surface outside r = a stays clear of the sphere (gap ≈ 1.2 (r/a − 1)^{3/2} δ)", 0.0,
                                           fmt::format("smallest gap at the free top-face vertices {:+.4f} δ (both blocks)", gap)));
    // the 2-D axisymmetric solver on the same law: repulsive wall, δ/R* from 1e-4 to 1e-3
    const tf::FemProblem q = repulsive_hertz_problem(1e-3, 3, quick ? 12 : 24);
    const double R = q.contact.effective_radius_m, Es = q.contact.effective_modulus_pa;
    const tf::FemResult f = tf::solve_fem(q);
    const auto& last = f.points.back();
    const double e2d = f.completed ? last.force_n / tabor::contact::hertz_force(last.delta_m, Es, R) - 1.0 : 1.0;
    r.checks.push_back(make_check_on_scale("fem_hertz_3d", "force_over_hertz_3d_vs_2d", 1.0 + e_inf, 1.0 + e2d, 1.0, tol.cross,
                                           "solver: the 2-D axisymmetric FEM (repulsive wall, finds its own contact), F/F_Hertz at delta/R* = 1e-3", 0.0,
                                           fmt::format("3-D (block term removed) {:+.2f} %, 2-D {:+.2f} % ({} surface cells per contact radius)", 100 * e_inf,
                                                       100 * e2d, q.mesh.cells_per_radius)));
    Curve c{"fem_hertz_3d", "force_error_vs_block", "a/L", "P / P_Hertz - 1", {"fem_3d"}, inv_l, {err}};
    r.curves.push_back(c);
    r.extra["blocks"] = table;
    r.extra["extrapolated"] = {{"force_relative_error", e_inf}, {"second_moment_over_force_a2", m_inf}};
    r.extra["fem_2d"] = {{"force_relative_error", e2d}, {"delta_over_r", last.delta_m / R}, {"cells", f.n_cells}, {"dofs", f.n_dofs}};
    return r;
}

// ---- Adhesion on the 3-D block: the Savkoor–Briggs balance with the FEM's stiffnesses ---------

/// The adhesive contact under a tangential force, as far as the bonded-patch model reaches. The
/// balance G = w at the edge of a contact of radius a (analytic.hpp, adhesive_patch_contact_radius)
/// needs three stiffnesses of a circular contact: the frictionless flat punch k_n/a, the no-slip
/// tangential patch k_t/a (zero normal traction) and the Hertz force P_H R/a³. The block measures
/// all three (the normal, tangential and hertz loads), the block term removed from two sizes
/// (2X(32) − X(16), as fem_hertz_3d). For the pair of identical spheres each is half of one body's
/// (the two compliances add; with equal elastic constants the normal–tangential coupling cancels,
/// Dundurs' β = 0). On a half-space k ∝ a, so the block's ratios hold at any radius.
/// Then, for the PA6 pair of the DEM (d50 spheres, R* = 13.75 µm, w = 0.02 J/m², EDEM Γ = 0.01):
///   - the tangential stiffness at the JKR zero-load radius a0 against the DEM's 8G*a0;
///   - a0 itself from the FEM's balance against JKR's (9πwR*²/(2E*))^{1/3};
///   - the peel force at zero load against Savkoor–Briggs' 6πwR*√(G*/E*);
///   - the contact radius at zero load under the DEM's Coulomb cap μ·2F_c (μ = 0.57, the measured
///     particle friction of data/pa6_sls_powder.toml) against Savkoor–Briggs.
/// Reported, not checked (the findings a DEM user needs): the DEM keeps a = a_JKR(P) under any
/// tangential force up to its cap μ(P + 2F_c), so its k_t overstates the balance's by
/// a_JKR(P)/a_SB(P, T); and where the cap exceeds the peel force (the adhesive contact of the
/// balance peels before the DEM's slides), |P/N| > √(1 − μ² c_n/c_t), N = P + 2F_c.
/// Tolerances from the measured coefficient errors (tabor_patch3d_study normal|tangential|hertz mixed
/// 16|32 2 2 1|2, block term removed): Q1 +8.3 % (k_n), +7.1 % (k_t), +4.7 % (P_H); Q2 +1.0 %,
/// +1.2 %, −0.1 %. Through the balance a0 ∝ (c_n/c_h²)^{1/3} and T_c ∝ (c_t c_n)^{1/2}/c_h: quick
/// −0.4 % and +2.9 %, full +0.5 % and +1.4 %; k_t at a0 carries c_t's error and a0's. The bounds
/// add a margin to those.
struct AdhesivePatchTolerances {
    double stiffness = 0.0;  ///< k_t(a0), relative
    double radius = 0.0;     ///< a0, and a under the DEM's cap, relative
    double peel = 0.0;       ///< T_c at zero load, relative
};
constexpr AdhesivePatchTolerances kAdhesivePatchQuick{0.10, 0.02, 0.05};
constexpr AdhesivePatchTolerances kAdhesivePatchFull{0.025, 0.01, 0.025};
constexpr double kPa6ParticleFriction = 0.57;  // data/pa6_sls_powder.toml, [particle] sliding_friction (measured)

CaseResult fem_adhesive_patch_3d(bool quick) {
    CaseResult r;
    const AdhesivePatchTolerances& tol = quick ? kAdhesivePatchQuick : kAdhesivePatchFull;
    const std::string mesh = fmt::format("Q{}, 2 edge levels, L/a = 16 and 32, block term removed", quick ? 1 : 2);
    // one body's coefficient from the block: its ratio to the closed form, extrapolated in a/L
    auto extrapolated_ratio = [&](tf::PatchLoad load) {
        return 1.0 + without_block_term(cached_block_run(load, 16.0, quick).relative_error, cached_block_run(load, 32.0, quick).relative_error);
    };
    const double rn = extrapolated_ratio(tf::PatchLoad::normal), rt = extrapolated_ratio(tf::PatchLoad::tangential),
                 rh = extrapolated_ratio(tf::PatchLoad::hertz);
    // the pair of identical spheres (contact_laws.hpp): E* = E/(2(1−ν²)), G* = G/(2(2−ν)), R* = R/2
    const double E = tabor::contact::effective_modulus(kE, kNu, kE, kNu), G = tabor::contact::effective_shear_modulus(kE, kNu, kE, kNu);
    const double R = tabor::contact::effective_radius(kRadius, kRadius), w = kW;
    const AdhesivePatchCoefficients sb = savkoor_briggs_coefficients(E, G);
    // one body's closed forms are twice the pair's (2E' = 2·2E*, 8G/(2−ν) = 2·8G*, (4/3)E' = 2·(4/3)E*),
    // so the pair's measured coefficient is the closed pair value times the body's measured ratio
    const AdhesivePatchCoefficients fem{sb.normal * rn, sb.tangential * rt, sb.hertz * rh};
    const double fc = tabor::contact::jkr_pull_off_force(w, R);
    const double a0 = tabor::contact::jkr_zero_load_contact_radius(w, E, R);
    const double a0_fem = adhesive_patch_contact_radius(0.0, 0.0, w, R, fem);
    const double kt_dem = tabor::contact::tangential_contact_stiffness(a0, G);
    const double kt_fem = fem.tangential * a0_fem;
    r.checks.push_back(make_check("fem_adhesive_patch_3d", "tangential_stiffness_at_jkr_zero_load_radius_n_m", kt_fem, kt_dem, tol.stiffness,
                                  "formula: the DEM's Mindlin no-slip 8 G* a at the JKR zero-load radius a0 = (9 pi w R*^2/(2 E*))^{1/3} (Mindlin 1949; JKR 1971)",
                                  0.0,
                                  fmt::format("FEM k_t/a × the FEM's own a0; {}; k_t/a {:+.2f} %, a0 {:+.2f} %", mesh, 100 * (rt - 1), 100 * (a0_fem / a0 - 1))));
    r.checks.push_back(make_check("fem_adhesive_patch_3d", "zero_load_contact_radius_m", a0_fem, a0, tol.radius,
                                  "formula: JKR a0 = (9 pi w R*^2/(2 E*))^{1/3} (Johnson, Kendall, Roberts 1971)", 0.0,
                                  fmt::format("G = w with the FEM's k_n/a ({:+.2f} %) and P_H R/a^3 ({:+.2f} %); {}", 100 * (rn - 1), 100 * (rh - 1), mesh)));
    const double tc_sb = adhesive_patch_peel_force(0.0, w, R, sb), tc_fem = adhesive_patch_peel_force(0.0, w, R, fem);
    r.checks.push_back(make_check("fem_adhesive_patch_3d", "peel_force_at_zero_load_n", tc_fem, 6.0 * pi * w * R * std::sqrt(G / E), tol.peel,
                                  "formula: Savkoor & Briggs 1977 peel force at P = 0, T_c = 6 pi w R* sqrt(G*/E*)", 0.0,
                                  fmt::format("the FEM's balance loses its root; k_t/a {:+.2f} %; {}", 100 * (rt - 1), mesh)));
    const double mu = kPa6ParticleFriction;
    const double t_cap0 = mu * 2.0 * fc;  // the DEM's Coulomb load at P = 0 is 2F_c = 3πwR* (contact_force.hpp)
    const double a_cap_sb = adhesive_patch_contact_radius(0.0, t_cap0, w, R, sb), a_cap_fem = adhesive_patch_contact_radius(0.0, t_cap0, w, R, fem);
    r.checks.push_back(make_check("fem_adhesive_patch_3d", "contact_radius_at_zero_load_under_the_dem_cap_m", a_cap_fem, a_cap_sb, tol.radius,
                                  "formula: Savkoor & Briggs 1977, 4E*a^3/(3R*) = 3 pi w R* + sqrt((3 pi w R*)^2 - T^2 E*/(4 G*)) at T = mu 3 pi w R*",
                                  0.0,
                                  fmt::format("T = {:.3g} N (mu = {}, T/T_c = {:.3f}); the DEM keeps a0 = {:.4g} m: a0/a = {:.4f}", t_cap0, mu,
                                              t_cap0 / tc_sb, a0, a0 / a_cap_sb)));
    // the findings: the DEM's cap against the peel force over the normal load, and its stiffness excess
    nlohmann::json table = nlohmann::json::array();
    std::vector<double> px, ratio_sb, ratio_fem;
    for (double p_over_fc : {-0.95, -0.9, -0.8, -0.5, 0.0, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 20.0}) {
        const double P = p_over_fc * fc;
        const double cap = mu * (P + 2.0 * fc);
        const double tc = adhesive_patch_peel_force(P, w, R, sb), tcf = adhesive_patch_peel_force(P, w, R, fem);
        const double a_jkr = adhesive_patch_contact_radius(P, 0.0, w, R, sb);
        const double a_cap = cap < tc ? adhesive_patch_contact_radius(P, cap, w, R, sb) : std::nan("");
        px.push_back(p_over_fc);
        ratio_sb.push_back(cap / tc);
        ratio_fem.push_back(cap / tcf);
        table.push_back({{"normal_load_over_pull_off", p_over_fc}, {"dem_coulomb_cap_n", cap}, {"peel_force_sb_n", tc}, {"peel_force_fem_n", tcf},
                         {"cap_over_peel_force_sb", cap / tc}, {"cap_over_peel_force_fem", cap / tcf}, {"contact_radius_jkr_m", a_jkr},
                         {"contact_radius_sb_at_cap_m", cap < tc ? nlohmann::json(a_cap) : nlohmann::json(nullptr)},
                         {"dem_tangential_stiffness_excess_at_cap", cap < tc ? nlohmann::json(a_jkr / a_cap - 1.0) : nlohmann::json(nullptr)}});
    }
    // where the cap meets the peel force: (P/N)² = 1 − μ² c_n/c_t, N = P + 2F_c
    auto crossings = [&](const AdhesivePatchCoefficients& c) -> nlohmann::json {
        const double q = 1.0 - mu * mu * c.normal / c.tangential;
        if (q <= 0.0) return {{"cap_exceeds_peel_force_at_every_load", true}};
        const double s = std::sqrt(q);  // P = ±s (P + 2F_c)
        return {{"tensile_over_pull_off", -2.0 * s / (1.0 + s)}, {"compressive_over_pull_off", 2.0 * s / (1.0 - s)}};
    };
    r.extra["pair"] = {{"effective_radius_m", R}, {"work_of_adhesion_j_m2", w}, {"effective_modulus_pa", E}, {"effective_shear_modulus_pa", G},
                       {"particle_friction", mu}, {"pull_off_force_n", fc}, {"zero_load_contact_radius_m", a0}};
    r.extra["fem_over_closed_form"] = {{"normal_punch", rn}, {"tangential_patch", rt}, {"hertz", rh}};
    r.extra["cap_against_peel_force"] = table;
    r.extra["cap_equals_peel_force"] = {{"savkoor_briggs", crossings(sb)}, {"fem", crossings(fem)}};
    Curve c1{"fem_adhesive_patch_3d", "dem_cap_over_peel_force", "P / F_c", "DEM cap mu(P + 2F_c) / peel force T_c", {"savkoor_briggs", "fem_3d"},
             px, {ratio_sb, ratio_fem}};
    r.curves.push_back(c1);
    // the contact radius at zero load under a growing tangential force: the balance (closed form, FEM) and the DEM
    std::vector<double> tx, a_sb, a_fem, a_dem;
    for (int k = 0; k <= 40; ++k) {
        const double T = tc_sb * k / 40.0;
        tx.push_back(T / fc);
        a_sb.push_back(adhesive_patch_contact_radius(0.0, T, w, R, sb) / a0);
        a_fem.push_back(adhesive_patch_contact_radius(0.0, T, w, R, fem) / a0);
        a_dem.push_back(T <= t_cap0 ? 1.0 : std::nan(""));
    }
    Curve c2{"fem_adhesive_patch_3d", "zero_load_contact_radius_under_tangential_force", "T / F_c", "a / a0 (JKR)",
             {"savkoor_briggs", "fem_3d", "dem (to its cap)"}, tx, {a_sb, a_fem, a_dem}};
    r.curves.push_back(c2);
    return r;
}

// ---- Cattaneo–Mindlin partial slip on the 3-D block (fem_reference/.../partial_slip.hpp) -------

/// PA6 (E = 3.4 GPa, ν = 0.35) under a rigid indenter, a = 10 µm, P = 10 mN, μ_f = 0.5; block
/// L/a = 16, Q1, the patch refined `patch_refinements` times; cycles at Q*/μP = 0.2 … 0.95.
struct SlipRun {
    tf::PatchCompliance model;
    tf::PartialSlipResult result;
};
constexpr double kSlipE = 3.4e9, kSlipNu = 0.35, kSlipRadius = 1e-5, kSlipP = 1e-2, kSlipMu = 0.5, kSlipL = 16.0;
const std::vector<double> kSlipAmplitudes = {0.2, 0.4, 0.6, 0.8, 0.95};

const SlipRun& cached_slip_run(int patch_refinements) {
    // MPI (p4est, Trilinos) is initialised by run_verification (Case::needs_mpi)
    static std::map<int, SlipRun> cache;
    auto it = cache.find(patch_refinements);
    if (it == cache.end()) {
        tf::Patch3dProblem p;
        p.youngs_modulus_pa = kSlipE;
        p.poisson_ratio = kSlipNu;
        p.radius_m = kSlipRadius;
        p.load = tf::PatchLoad::tangential;
        p.block_size_over_radius = kSlipL;
        p.patch_refinements = patch_refinements;
        p.edge_refinements = 0;
        SlipRun r;
        r.model = tf::compute_patch_compliance(p, tf::PatchCommunicator::self);
        tf::PartialSlipLoading l;
        l.normal_force_n = kSlipP;
        l.friction_coefficient = kSlipMu;
        l.amplitudes_over_mu_p = kSlipAmplitudes;
        l.steps_per_branch = 16;
        r.result = tf::run_partial_slip(r.model, l, kSlipE, kSlipNu);
        it = cache.emplace(patch_refinements, std::move(r)).first;
    }
    return it->second;
}

/// The Tabor DEM's tangential law (tabor::dem::tangential_slot: Mindlin spring S_t = 8G*a capped
/// at μN, no damping) driven quasi-statically through δ: 0 → δ* → −δ* → δ*; returns ∮Q dδ over
/// the cycle (J). One body on a rigid wall: G* = G/(2 − ν).
double dem_tangential_loop_area(double delta_amplitude_m, double normal_force_n, double mu, double g_star_pa, double a) {
    tabor::dem::PairCoefficients c;
    c.in.sliding_friction = mu;
    c.in.normal = tabor::dem::NormalModel::hertz;
    c.g_star_pa = g_star_pa;
    c.tangential_damping_ratio = 0.0;
    tabor::dem::ContactInput q;
    q.normal = {0.0, 0.0, 1.0};
    tabor::dem::ContactState h;
    const int n = 2000;  // steps per quarter of the path
    double delta = 0.0, area = 0.0, Q_prev = 0.0;
    auto move_to = [&](double target, bool record) {
        const double d0 = delta;
        for (int k = 1; k <= n; ++k) {
            const double next = d0 + (target - d0) * k / n;
            q.v_rel_increment = {next - delta, 0.0, 0.0};  // over dt = 1 s
            const tabor::Vec3 ft = tabor::dem::tangential_slot(c, q, h, a, 0.0, 0.0, normal_force_n, 1.0);
            const double Q = -ft.x;  // the force that holds the contact at δ
            if (record) area += 0.5 * (Q + Q_prev) * (next - delta);
            Q_prev = Q;
            delta = next;
        }
    };
    move_to(delta_amplitude_m, false);
    move_to(-delta_amplitude_m, true);
    move_to(delta_amplitude_m, true);
    return area;
}

/// The checks of one partial-slip run against the closed forms. The tolerances are the measured
/// errors of the mesh study (docs/fem_reference.md, "Partial slip": tabor_partial_slip_study 16 1 3,
/// L/a = 16, 16 steps a branch) plus a margin of about a quarter of what one patch level changes:
///                               level 2 (quick)        level 3 (full)
///   no-slip k / k_closed − 1    +14.35 %               +11.65 %     (block c·a/L ≈ 6.5 %, then Q1)
///   δ(Q*) own stiffness         +1.5 … +6.3 %          +2.1 … +3.9 %
///   c/a − (1 − x)^{1/3}         −0.010 … +0.075        +0.024 … +0.032   (cells a/4, a/8)
///   W own stiffness, x ≥ 0.6    +16.2 … +30.7 %        +9.2 … +11.4 %
///   loop area / Σ f Δs − 1      −4.2e-3 … −6.7e-3      −2.4e-3 … −5.7e-3 (trapezoids)
/// "own stiffness": the FEM value × k_FEM/k_closed, which takes out the block's and Q1's excess
/// stiffness (measured by the no-slip check itself) and leaves the partial-slip shape. W is not
/// checked at x = 0.2, 0.4: the slip annulus (0.07a, 0.16a) is within about one cell there
/// (level 3: +73 %, +23 %; reported in `cycles`).
struct SlipTolerances {
    double no_slip_stiffness = 0.0;  ///< k_FEM vs 8Ga/(2−ν), relative
    double displacement = 0.0;       ///< δ(Q*) × k_FEM/k_closed vs Cattaneo–Mindlin, relative
    double stick_radius = 0.0;       ///< c(Q*)/a vs (1 − x)^{1/3}, absolute in c/a
    double dissipation = 0.0;        ///< loop area × k_FEM/k_closed vs Mindlin–Deresiewicz, relative, x ≥ 0.6
    double work_balance = 0.0;       ///< loop area vs Σ f Δs, relative
};
constexpr int kSlipQuickLevel = 2, kSlipFullLevel = 3;
constexpr SlipTolerances kSlipQuick{0.16, 0.075, 0.10, 0.35, 0.01};
constexpr SlipTolerances kSlipFull{0.13, 0.05, 0.05, 0.13, 0.008};
constexpr double kSlipResolvedAmplitude = 0.6;
/// Convergence: the change of an error on the last refinement over the change on the one before
/// (levels 1 → 2 → 3). First order in the cell size gives 0.5; measured 0.27 (no-slip k), 0.52
/// (δ at 0.95), 0.41 (W at 0.95). Bound 0.75: a series that stops converging fails.
constexpr double kSlipContraction = 0.75;

CaseResult partial_slip_checks(const std::string& name, int level, const SlipTolerances& tol) {
    CaseResult r;
    const SlipRun& run = cached_slip_run(level);
    const tf::PartialSlipResult& R = run.result;
    const double k_fem = R.no_slip_stiffness_n_m, k_cf = R.closed_form_stiffness_n_m, scale = k_fem / k_cf;
    r.checks.push_back(make_check(name, "no_slip_stiffness_n_m", k_fem, k_cf, tol.no_slip_stiffness,
                                  "formula: Mindlin no-slip k_t = 8 G a/(2 - nu) (Johnson 1985 §7.2; one body)", 0.0,
                                  fmt::format("1ᵀC⁻¹1 of the condensed block, L/a = {:g}, Q1, patch_refinements {}; the finite block and Q1 are stiffer",
                                              kSlipL, level)));
    nlohmann::json table = nlohmann::json::array();
    Curve cd{name, "dissipation_per_cycle", "Q*/(mu P)", "W / (mu^2 P^2/(G1* a))", {"fem_own_stiffness", "mindlin_deresiewicz", "dem_same_Q", "dem_same_delta"},
             {}, {{}, {}, {}, {}}};
    const double G1 = R.one_body_modulus_pa, a = kSlipRadius, muP = R.mu_p_n;
    const double wscale = muP * muP / (G1 * a);
    for (const auto& c : R.cycles) {
        const double x = c.amplitude_over_mu_p;
        const std::string tag = fmt::format("{:g}", x);
        r.checks.push_back(make_check(name, "displacement_at_q_" + tag + "_own_stiffness_m", scale * c.displacement_at_amplitude_m,
                                      c.closed_form_displacement_m, tol.displacement,
                                      "formula: Cattaneo-Mindlin delta = 3 mu P/(16 G1 a)[1 - (1 - Q/mu P)^(2/3)], G1 = G/(2 - nu) (Johnson 1985 §7.2)",
                                      0.0, fmt::format("FEM δ × k_FEM/k_closed ({:.4f}); raw δ error {:+.2f} %", scale,
                                                       100 * (c.displacement_at_amplitude_m / c.closed_form_displacement_m - 1))));
        r.checks.push_back(make_check_on_scale(name, "stick_radius_at_q_" + tag + "_over_a", c.stick_radius_at_amplitude_m / a,
                                               c.closed_form_stick_radius_m / a, 1.0, tol.stick_radius,
                                               "formula: Cattaneo-Mindlin c = a (1 - Q/mu P)^(1/3) (Johnson 1985 §7.2)", 0.0,
                                               "c = a sqrt(A_stick/A_patch) from the nodal areas of the stick set; error in c/a"));
        if (x >= kSlipResolvedAmplitude)
            r.checks.push_back(make_check(name, "dissipation_at_q_" + tag + "_own_stiffness_j", scale * c.loop_area_j, c.closed_form_dissipation_j,
                                      tol.dissipation,
                                      "formula: Mindlin-Deresiewicz W = 9 mu^2 P^2/(10 a G1)[1 - (1-x)^(5/3) - (5x/6)(1 + (1-x)^(2/3))] (1953; Johnson 1985 §7.3)",
                                      0.0, fmt::format("loop area ∮Q dδ × k_FEM/k_closed; raw error {:+.2f} %", 100 * (c.loop_area_j / c.closed_form_dissipation_j - 1))));
        r.checks.push_back(make_check(name, "loop_area_vs_frictional_work_at_q_" + tag + "_j", c.loop_area_j, c.frictional_work_j, tol.work_balance,
                                      "solver: the frictional work Σ μ f_i |Δs_i| of the same cycle (energy balance of a closed loop)", 0.0,
                                      "the loop area is trapezoidal in 16 steps per half cycle"));
        // the DEM: the same Q history (amplitude Q*/k_t, elastic) and the same δ amplitude as the FEM's
        const double k_dem = tabor::contact::tangential_contact_stiffness(a, G1);
        const double w_dem_q = dem_tangential_loop_area(c.amplitude_n / k_dem, kSlipP, kSlipMu, G1, a);
        const double w_dem_d = dem_tangential_loop_area(c.closed_form_displacement_m, kSlipP, kSlipMu, G1, a);
        r.checks.push_back(make_check_on_scale(name, "dem_dissipation_same_q_at_q_" + tag + "_j", w_dem_q, 0.0, c.closed_form_dissipation_j, 1e-9,
                                               "formula: a linear spring below its Coulomb cap stores and returns all its work: W = 0", 0.0,
                                               "tabor::dem::tangential_slot driven 0 → Q*/k_t → −Q*/k_t → Q*/k_t; scale: W_MD"));
        table.push_back({{"amplitude_over_mu_p", x},
                         {"fem_delta_m", c.displacement_at_amplitude_m},
                         {"fem_delta_own_stiffness_m", scale * c.displacement_at_amplitude_m},
                         {"cm_delta_m", c.closed_form_displacement_m},
                         {"fem_stick_radius_over_a", c.stick_radius_at_amplitude_m / a},
                         {"cm_stick_radius_over_a", c.closed_form_stick_radius_m / a},
                         {"fem_loop_area_j", c.loop_area_j},
                         {"fem_loop_area_own_stiffness_j", scale * c.loop_area_j},
                         {"fem_frictional_work_j", c.frictional_work_j},
                         {"md_dissipation_j", c.closed_form_dissipation_j},
                         {"dem_dissipation_same_q_j", w_dem_q},
                         {"dem_dissipation_same_delta_j", w_dem_d},
                         {"ratio_dem_same_q_over_md", w_dem_q / c.closed_form_dissipation_j},
                         {"ratio_dem_same_delta_over_md", w_dem_d / c.closed_form_dissipation_j},
                         {"ratio_fem_own_stiffness_over_md", scale * c.loop_area_j / c.closed_form_dissipation_j},
                         {"closure_error_m", c.closure_error_m}});
        cd.x.push_back(x);
        cd.y[0].push_back(scale * c.loop_area_j / wscale);
        cd.y[1].push_back(c.closed_form_dissipation_j / wscale);
        cd.y[2].push_back(w_dem_q / wscale);
        cd.y[3].push_back(w_dem_d / wscale);
    }
    // the Q–δ history of the largest cycle beside Mindlin–Deresiewicz (Q/μP, δ/δ_CM(μP))
    Curve cl{name, "q_delta_loop", "Q/(mu P)", "delta 8 G1* a/(mu P)", {"fem_own_stiffness", "cattaneo_mindlin_md"}, {}, {{}, {}}};
    const int last = static_cast<int>(R.cycles.size()) - 1;
    const double xs = R.cycles.back().amplitude_over_mu_p;
    for (const auto& pt : R.points) {
        if (pt.cycle != last || pt.branch == 0) continue;
        const double x = pt.tangential_force_n / muP;
        const double ref = pt.branch == 1 ? tf::mindlin_deresiewicz_unloading_displacement(muP, G1, a, xs, x)
                                          : -tf::mindlin_deresiewicz_unloading_displacement(muP, G1, a, xs, -x);
        cl.x.push_back(x);
        cl.y[0].push_back(scale * pt.displacement_m * k_cf / muP);
        cl.y[1].push_back(ref * k_cf / muP);
    }
    r.curves.push_back(cd);
    r.curves.push_back(cl);
    r.extra["cycles"] = table;
    r.extra["model"] = {{"patch_refinements", level},
                        {"block_size_over_radius", kSlipL},
                        {"patch_nodes", run.model.size()},
                        {"dofs", run.model.n_dofs},
                        {"cells", run.model.n_cells},
                        {"cg_iterations_total", run.model.cg_iterations_total},
                        {"cg_iterations_max", run.model.cg_iterations_max},
                        {"compliance_wall_time_s", run.model.wall_time_s},
                        {"history_time_s", R.history_time_s},
                        {"active_set_iterations_total", R.active_set_iterations_total},
                        {"normal_force_discrete_over_p", R.normal_force_over_p},
                        {"no_slip_stiffness_relative_error", k_fem / k_cf - 1.0}};
    return r;
}

CaseResult fem_partial_slip(bool quick) { return partial_slip_checks("fem_partial_slip", quick ? kSlipQuickLevel : kSlipFullLevel, quick ? kSlipQuick : kSlipFull); }

/// Mesh convergence of the partial-slip quantities (patch_refinements 1, 2, 3): the change on the
/// last refinement against the previous one.
CaseResult fem_partial_slip_convergence(bool /*quick*/) {
    CaseResult r;
    const std::vector<int> levels = {1, 2, 3};
    nlohmann::json table = nlohmann::json::array();
    std::vector<double> h, k, d95, w95, c60, w20;  // errors per level (relative; c60 absolute in c/a)
    for (int l : levels) {
        const SlipRun& s = cached_slip_run(l);
        const auto& R = s.result;
        const double scale = R.no_slip_stiffness_n_m / R.closed_form_stiffness_n_m;
        auto cyc = [&](double x) -> const tf::PartialSlipCycle& {
            for (const auto& c : R.cycles)
                if (std::abs(c.amplitude_over_mu_p - x) < 1e-12) return c;
            return R.cycles.back();
        };
        h.push_back(s.model.smallest_cell_m);
        k.push_back(R.no_slip_stiffness_n_m / R.closed_form_stiffness_n_m - 1.0);
        d95.push_back(scale * cyc(0.95).displacement_at_amplitude_m / cyc(0.95).closed_form_displacement_m - 1.0);
        w95.push_back(scale * cyc(0.95).loop_area_j / cyc(0.95).closed_form_dissipation_j - 1.0);
        w20.push_back(scale * cyc(0.2).loop_area_j / cyc(0.2).closed_form_dissipation_j - 1.0);
        c60.push_back(cyc(0.6).stick_radius_at_amplitude_m / kSlipRadius - cyc(0.6).closed_form_stick_radius_m / kSlipRadius);
        table.push_back({{"patch_refinements", l}, {"patch_nodes", s.model.size()}, {"dofs", s.model.n_dofs}, {"smallest_cell_m", s.model.smallest_cell_m},
                         {"no_slip_stiffness_error", k.back()}, {"delta_095_error_own_stiffness", d95.back()},
                         {"dissipation_095_error_own_stiffness", w95.back()}, {"dissipation_020_error_own_stiffness", w20.back()},
                         {"stick_radius_060_error_over_a", c60.back()}, {"compliance_wall_time_s", s.model.wall_time_s},
                         {"cg_iterations_max", s.model.cg_iterations_max}});
    }
    // contraction: |e3 − e2| / |e2 − e1| for each series
    auto contraction = [](const std::vector<double>& e) { return std::abs(e[2] - e[1]) / std::abs(e[1] - e[0]); };
    const std::vector<std::pair<std::string, const std::vector<double>*>> series = {
        {"no_slip_stiffness_error", &k}, {"delta_095_own_stiffness_error", &d95}, {"dissipation_095_own_stiffness_error", &w95}};
    for (const auto& [label, e] : series)
        r.checks.push_back(make_check_on_scale("fem_partial_slip_convergence", label + "_contraction", contraction(*e), 0.0, 1.0, kSlipContraction,
                                               "solver: the same FEM on patch_refinements 1, 2, 3 (self-convergence, no independent reference)", 0.0,
                                               fmt::format("|e3 − e2|/|e2 − e1| with e = {:+.4f}, {:+.4f}, {:+.4f}; first order in h gives 0.5",
                                                           (*e)[0], (*e)[1], (*e)[2])));
    // Richardson estimate of the limit (geometric series of the changes), reported only
    for (const auto& [label, e] : series) {
        const double q = contraction(*e);
        r.extra["extrapolated"][label] = q < 1.0 ? (*e)[2] + ((*e)[2] - (*e)[1]) * q / (1.0 - q) : std::nan("");
    }
    r.extra["study"] = table;
    Curve c{"fem_partial_slip_convergence", "errors_vs_cell", "smallest cell (m)", "relative error",
            {"no_slip_stiffness", "delta_095_own_stiffness", "dissipation_095_own_stiffness", "dissipation_020_own_stiffness"}, h, {k, d95, w95, w20}};
    c.log_x = true;
    r.curves.push_back(c);
    return r;
}

}  // namespace

std::vector<Case> fem_cases() {
    return {
        {"fem_hertz", "deal.II FEM, repulsive wall: F(δ) of two PA6 spheres vs Hertz, 1e-4 ≤ δ/R* ≤ 1e-2", true, fem_hertz},
        // μ = 0.1 (no jumps) runs in about a minute on one core at the quick mesh; the cases with jumps
        // (μ ≥ 0.5: step halving to the fold, minimisation across it) take several minutes each: not in --quick
        {"fem_dmt_limit", "deal.II FEM, Lennard-Jones surfaces at μ = 0.1: pull-off vs DMT", true, fem_dmt_limit},
        {"fem_jkr_limit", "deal.II FEM, Lennard-Jones surfaces at μ = 5: pull-off and stable branch vs JKR", false, fem_jkr_limit},
        {"fem_maugis", "deal.II FEM, μ = 0.1 … 5: pull-off vs Maugis–Dugdale at λ = 1.157μ, monotone trend", false, fem_maugis},
        {"fem_mesh_convergence", "deal.II FEM, μ = 1: pull-off under mesh refinement", false, fem_mesh_convergence},
        {"fem_adaptive_mesh", "deal.II FEM, μ = 1, adaptive refinement at the contact edge: its mesh study and the a-priori pull-off", false,
         fem_adaptive_mesh},
        {"fem_hertz_3d", "deal.II 3-D block, normal Hertz (rigid sphere): force, pressure moment and gap vs Hertz, block term removed; vs the 2-D solver",
         true, fem_hertz_3d, nullptr, true},
        {"fem_adhesive_patch_3d",
         "deal.II 3-D block, adhesion under a tangential force: k_t at the JKR radius, a0 and the Savkoor–Briggs peel force from the FEM's stiffnesses; the DEM's cap",
         true, fem_adhesive_patch_3d, nullptr, true},
        {"fem_partial_slip", "deal.II 3-D block, Cattaneo–Mindlin partial slip: δ(Q), c(Q), loss per cycle vs Mindlin–Deresiewicz; the DEM's capped spring",
         true, fem_partial_slip, nullptr, true},
        {"fem_partial_slip_convergence", "deal.II 3-D block, partial slip under patch refinement (1, 2, 3 levels)", false,
         fem_partial_slip_convergence, nullptr, true},
    };
}

}  // namespace tabor::verification

#endif  // TABOR_HAVE_FEM
