// The coupling cases of `tabor verify`: the `tabulated` DEM normal law (laws/), built from the
// deal.II FEM curve shipped in data/fem_tables/pa6_mu1/ (its provenance in the README there), run
// through the real DEM engine:
//   tabulated_pull_off — a quasi-static, displacement-controlled pull-off (heavy sphere, moving
//     rigid wall) against the FEM's own F(δ) points, both branches and the pull-off force, 1 %;
//     the DEM contact (sphere on a rigid flat, another w) has other R*, E*, w than the FEM run and
//     the same μ (z0 from contact::equilibrium_distance_for_tabor): the Maugis scaling is tested.
//   tabulated_impact — a damped impact of two PA6 spheres against the CVODE single-contact ODE with
//     the same table (verification::tabulated_normal_impact), over time-step fractions.
// The table file is found under $TABOR_DATA_DIR or the source tree's data/ (TABOR_SOURCE_DIR).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "tabor/laws/parameter_map.hpp"
#include "tabor/laws/tabulated_law.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"
#include "tabor/verification/dem_probe.hpp"
#include "tabor/verification/harness.hpp"
#include "tabor/verification/single_contact_ode.hpp"

namespace tabor::verification {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct CouplingTolerances {
    /// 1 %: the acceptance criterion for the DEM with the tabulated law against the FEM curve
    /// (pull-off force and F(δ) on both branches, on the scale of the pull-off force).
    double fem_curve = 0.01;
    /// Impact vs the ODE: the same 1 % statements as for the other adhesive laws (cases.cpp kTol:
    /// restitution, peak overlap, contact duration, energy lost, peak tension), at the same
    /// check fraction, 10 % of the Rayleigh step.
    double impact = 0.01;
    double fraction = 0.1;
};
constexpr CouplingTolerances kCpl{};

const char* kOdeTab = "solver: SUNDIALS CVODE single-contact ODE with the same table (single_contact_ode.cpp, tabulated_normal_impact)";
const char* kFemSrc = "solver: deal.II FEM, data/fem_tables/pa6_mu1/fem_curve.csv (tabor fem examples/fem/tabulated_pa6_mu1.toml)";

/// A shipped table's folder (data/fem_tables/<name>, or $TABOR_DATA_DIR/fem_tables/<name>).
std::filesystem::path table_dir(const std::string& name = "pa6_mu1") {
    if (const char* d = std::getenv("TABOR_DATA_DIR")) return std::filesystem::path(d) / "fem_tables" / name;
    return std::filesystem::path(TABOR_SOURCE_DIR) / "data" / "fem_tables" / name;
}

/// The FEM run behind the table: its points (SI) and its scales.
struct FemCurve {
    std::vector<double> delta_m, force_n;
    std::vector<int> branch;
    std::vector<bool> after_jump;
    contact::MaugisScales scales;
    double effective_radius_m = 0.0;
};

FemCurve read_fem_curve(const std::filesystem::path& dir, const contact::TabulatedLaw& law) {
    FemCurve c;
    auto meta = [&](const std::string& k) {
        auto it = law.metadata().find(k);
        if (it == law.metadata().end()) throw std::runtime_error(fmt::format("{}: no '{}' in the table header", law.source_file, k));
        return std::stod(it->second);
    };
    c.effective_radius_m = meta("fem_effective_radius_m");
    c.scales = contact::maugis_scales({meta("fem_effective_radius_m"), meta("fem_effective_modulus_pa"), meta("fem_work_of_adhesion_j_m2"),
                                        meta("fem_equilibrium_distance_m")});
    const auto file = dir / "fem_curve.csv";
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot open " + file.string());
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string f[8];
        for (auto& x : f) std::getline(ss, x, ',');
        c.delta_m.push_back(std::stod(f[0]));
        c.force_n.push_back(std::stod(f[1]));
        c.branch.push_back(f[5] == "loading" ? +1 : -1);
        c.after_jump.push_back(f[7] == "1");
    }
    return c;
}

std::shared_ptr<const contact::TabulatedLaw> load_table(const std::string& name = "pa6_mu1") {
    return std::make_shared<const contact::TabulatedLaw>(contact::read_tabulated_law(table_dir(name) / "tabulated_law.csv"));
}

/// Linear interpolation of (x, y) samples at xi; NaN outside.
double interp(const std::vector<double>& x, const std::vector<double>& y, double xi) {
    auto it = std::lower_bound(x.begin(), x.end(), xi);
    if (it == x.end() || (it == x.begin() && *it != xi)) return std::nan("");
    const std::size_t k = static_cast<std::size_t>(it - x.begin());
    if (k == 0) return y[0];
    const double t = (xi - x[k - 1]) / (x[k] - x[k - 1]);
    return y[k - 1] + t * (y[k] - y[k - 1]);
}

CaseResult tabulated_pull_off(bool quick) {
    (void)quick;  // cheap: the same in both sets
    CaseResult r;
    const auto law = load_table();
    const FemCurve fem = read_fem_curve(table_dir(), *law);
    const double mu = law->tabor_parameter();
    // DEM contact: a PA6 sphere (data/pa6_sls_powder.toml, R = 27.5 µm) on a rigid flat, w = 2 × 1e-2 J/m²
    // (EDEM Γ = 1e-2): R* = R, E* = E/(1 − ν²) — other scales than the FEM's equal-sphere pair at Γ = 2e-3
    const double R = 27.5e-6, rho = 1140.0, E = 3.4e9, nu = 0.35, w = contact::work_of_adhesion_from_edem_gamma(1e-2);
    const double es = contact::effective_modulus(E, nu, kInf, 0.0);
    dem::Interaction in;
    in.normal = dem::NormalModel::tabulated;
    in.restitution = 1.0;
    in.sliding_friction = 0.0;
    in.rolling_friction = 0.0;
    in.work_of_adhesion_j_m2 = w;
    in.tabulated = law;
    in.tabulated_law_file = law->source_file;
    in.equilibrium_distance_m = contact::equilibrium_distance_for_tabor(R, es, w, mu);
    const contact::MaugisScales sc = contact::maugis_scales({R, es, w, in.equilibrium_distance_m});
    ProbeBodies b{{"pa6", E, nu, rho}, {"rigid", kInf, 0.0, 0.0}, R, kInf};
    const double fraction = 0.2;
    const double dt = fraction * contact::rayleigh_time_step(R, rho, E, nu);
    // 2e-4 δ_s per step: the jumps are located to 2e-4 of the approach scale
    const double step_bar = 2e-4;
    const PullOffOutcome d = dem_pull_off(b, in, law->delta_max() * sc.approach_m * 0.999, step_bar * sc.approach_m / dt, fraction);
    // split the DEM samples into approach (wall advancing) and withdrawal, in table units
    const std::size_t kmax = static_cast<std::size_t>(std::max_element(d.overlap_m.begin(), d.overlap_m.end()) - d.overlap_m.begin());
    std::vector<double> ax, af, wx, wf;  // withdrawal reversed to increasing x
    for (std::size_t k = 0; k <= kmax; ++k) { ax.push_back(d.overlap_m[k] / sc.approach_m); af.push_back(d.force_n[k] / sc.force_n); }
    for (std::size_t k = d.overlap_m.size(); k-- > kmax + 1;) { wx.push_back(d.overlap_m[k] / sc.approach_m); wf.push_back(d.force_n[k] / sc.force_n); }
    // the DEM's jumps: the last sample before each force discontinuity on the tabulated branches
    // FEM reference points in table units, by branch (loading before the jump-in; unloading before the jump-out)
    const double fem_pull_off = -*std::min_element(fem.force_n.begin(), fem.force_n.end()) / fem.scales.force_n;
    double worst_app = 0, worst_app_at = 0, worst_con = 0, worst_con_at = 0;
    int n_app = 0, n_con = 0;
    const double margin = 3 * step_bar;  // FEM points this close to a jump are not compared (the DEM sample straddles it)
    bool jumped_in = false, jumped_out = false;  // past the FEM's first jump on loading / on unloading
    std::vector<double> cx, cy_fem, cy_dem;
    // DEM samples on each branch (approach: wall advancing, below the jump-in; contact: withdrawing, above the jump-out)
    std::vector<double> sax, saf, scx, scf;
    for (std::size_t s = 0; s < ax.size(); ++s)
        if (ax[s] < law->jump_in_delta()) { sax.push_back(ax[s]); saf.push_back(af[s]); }
    for (std::size_t s = 0; s < wx.size(); ++s)
        if (wx[s] >= law->jump_out_delta()) { scx.push_back(wx[s]); scf.push_back(wf[s]); }
    for (std::size_t k = 0; k < fem.delta_m.size(); ++k) {
        const double x = fem.delta_m[k] / fem.scales.approach_m, F = fem.force_n[k] / fem.scales.force_n;
        const bool loading = fem.branch[k] > 0;
        if (fem.after_jump[k]) (loading ? jumped_in : jumped_out) = true;
        if (loading && !jumped_in) {  // approach branch
            if (x < law->delta_min() + margin || x > law->jump_in_delta() - margin) continue;
            const double Fd = interp(sax, saf, x);
            if (std::isnan(Fd)) continue;
            const double e = std::abs(Fd - F) / fem_pull_off;
            ++n_app;
            if (e > worst_app) { worst_app = e; worst_app_at = x; }
            cx.push_back(x); cy_fem.push_back(F); cy_dem.push_back(Fd);
        }
        if (!loading && !jumped_out) {  // contact branch while unloading
            if (x < law->jump_out_delta() + margin || x > law->delta_max() - margin) continue;
            const double Fd = interp(scx, scf, x);
            if (std::isnan(Fd)) continue;
            const double e = std::abs(Fd - F) / fem_pull_off;
            ++n_con;
            if (e > worst_con) { worst_con = e; worst_con_at = x; }
        }
    }
    const double dem_pull_off_bar = d.pull_off_force_n / sc.force_n;
    r.checks.push_back(make_check("tabulated_pull_off", "pull_off_force_over_pi_w_rstar", dem_pull_off_bar, fem_pull_off, kCpl.fem_curve, kFemSrc, fraction,
                                  fmt::format("DEM sphere on a rigid flat, R* = {:.3g} m, E* = {:.3g} Pa, w = {:g} J/m², μ = {:.3g} (table's); "
                                              "FEM pair R* = {:.3g} m",
                                              R, es, w, sc.tabor_parameter, fem.effective_radius_m)));
    r.checks.push_back(make_check_on_scale("tabulated_pull_off", "force_approach_branch_worst", n_app > 5 ? worst_app * fem_pull_off : 1e300, 0.0,
                                           fem_pull_off, kCpl.fem_curve, kFemSrc, fraction,
                                           fmt::format("largest |F_DEM − F_FEM| / pull-off over {} FEM loading points before the jump-in, at Δ̄ = {:.3f}",
                                                       n_app, worst_app_at)));
    r.checks.push_back(make_check_on_scale("tabulated_pull_off", "force_contact_branch_worst", n_con > 5 ? worst_con * fem_pull_off : 1e300, 0.0,
                                           fem_pull_off, kCpl.fem_curve, kFemSrc, fraction,
                                           fmt::format("largest |F_DEM − F_FEM| / pull-off over {} FEM unloading points before the jump-out, at Δ̄ = {:.3f}",
                                                       n_con, worst_con_at)));
    // where the DEM jumped: its first approach sample at or past Δ̄_in, and its last withdrawal sample on the contact branch
    double dem_jump_in = std::nan(""), dem_jump_out = std::nan("");
    for (std::size_t k = 1; k < ax.size(); ++k)
        if (std::isnan(dem_jump_in) && ax[k] >= law->jump_in_delta()) dem_jump_in = ax[k];
    for (std::size_t k = wx.size(); k-- > 1;)
        if (std::isnan(dem_jump_out) && wx[k - 1] < law->jump_out_delta()) dem_jump_out = wx[k];
    r.extra["table"] = {{"file", law->source_file}, {"tabor_parameter", mu}, {"delta_min_bar", law->delta_min()},
                        {"jump_in_delta_bar", law->jump_in_delta()}, {"jump_out_delta_bar", law->jump_out_delta()},
                        {"delta_max_bar", law->delta_max()}, {"pull_off_force_bar", law->pull_off_force_bar()}};
    r.extra["dem"] = {{"pull_off_force_bar", dem_pull_off_bar}, {"jump_in_delta_bar", dem_jump_in}, {"jump_out_last_contact_delta_bar", dem_jump_out},
                      {"steps", d.overlap_m.size()}, {"step_delta_bar", step_bar}, {"cycle_energy_over_fs_ds", d.dissipated_energy_j / sc.energy_j},
                      {"points_compared_approach", n_app}, {"points_compared_contact", n_con}};
    r.curves.push_back(Curve{"tabulated_pull_off", "approach_branch", "delta_bar", "force_bar", {"fem", "dem"}, cx, {cy_fem, cy_dem}});
    std::vector<double> dx, dy;
    for (std::size_t k = 0; k < d.overlap_m.size(); k += 20) { dx.push_back(d.overlap_m[k] / sc.approach_m); dy.push_back(d.force_n[k] / sc.force_n); }
    r.curves.push_back(Curve{"tabulated_pull_off", "dem_cycle", "delta_bar", "force_bar", {"dem"}, dx, {dy}});
    return r;
}

/// One table's impact sweep: the DEM at each fraction against the CVODE reference with the same
/// table. With `checks`, the 1 % checks at kCpl.fraction go into r (and the curves); every table's
/// relative errors go into `errs` (one JSON object per fraction).
void tabulated_impact_sweep(const std::string& table, const std::vector<double>& fr, bool checks, CaseResult& r, nlohmann::json& errs,
                            nlohmann::json& references) {
    constexpr double kRestitution = 0.9;
    const auto law = load_table(table);
    const double mu = law->tabor_parameter();
    // PA6 pair (data/pa6_sls_powder.toml), d = 55 µm, w = 2 × Γ_Rumpf = 4e-3 J/m², z0 for the table's μ, EDEM damping
    // of e = 0.9 (with the study's e = 0.5 both DEM and ODE stay captured, at 10 and at 25 πwR*δ_s). Impact energy
    // ½m*v² = 25 πwR*δ_s: undamped it would reach Δ̄ = 5.4 with the μ = 1 table, inside every shipped table
    // (Δ̄_max = 6); a faster impact leaves the table and the law refuses, by design.
    const double r0 = 27.5e-6, rho = 1140.0, E = 3.4e9, nu = 0.35, w = 4e-3;
    const ContactPair pair = make_pair(sphere(r0, rho), E, nu, sphere(r0, rho), E, nu);
    const double z0 = contact::equilibrium_distance_for_tabor(pair.r_star, pair.e_star, w, mu);
    const contact::MaugisScales sc0 = contact::maugis_scales({pair.r_star, pair.e_star, w, z0});
    const double v = std::sqrt(2.0 * 25.0 * sc0.energy_j / pair.m_star);
    TabulatedImpactSpec spec{law, w, z0, true, kRestitution};
    OdeSettings o;
    o.record_steps = true;
    NormalImpactResult ref;
    try {
        ref = tabulated_normal_impact(pair, spec, v, o);
    } catch (const std::exception& e) {  // e.g. deeper than the table: a failed check, not a crash
        r.checks.push_back(make_check("tabulated_impact", "reference_completed_" + table, 0.0, 1.0, 0.0, kOdeTab, 0.0, e.what()));
        return;
    }
    double ref_tension = 0.0;
    for (const Sample& s : ref.samples) ref_tension = std::max(ref_tension, -s.force);
    dem::Interaction in;
    in.normal = dem::NormalModel::tabulated;
    in.restitution = kRestitution;
    in.sliding_friction = 0.0;
    in.work_of_adhesion_j_m2 = w;
    in.tabulated = law;
    in.tabulated_law_file = law->source_file;
    in.equilibrium_distance_m = z0;
    const contact::MaugisScales sc = contact::maugis_scales({pair.r_star, pair.e_star, w, z0});
    ProbeBodies b{{"pa6", E, nu, rho}, {"pa6", E, nu, rho}, r0, r0};
    for (double f : fr) {
        ImpactCase c;
        c.bodies = b;
        c.law = in;
        c.normal_speed_m_s = v;
        c.timestep_fraction = f;
        c.start_overlap_m = law->delta_min() * sc.approach_m;
        c.end_overlap_m = law->delta_min() * sc.approach_m;
        ImpactOutcome d;
        try {
            d = dem_impact(c);
        } catch (const std::exception& e) {
            r.checks.push_back(make_check("tabulated_impact", "dem_completed_" + table, 0.0, 1.0, 0.0, kOdeTab, f, e.what()));
            continue;
        }
        if (!ref.separated || !d.separated) {
            r.checks.push_back(
                make_check("tabulated_impact", "separated_" + table, d.separated ? 1.0 : 0.0, ref.separated ? 1.0 : 0.0, 0.0, kOdeTab, f));
            continue;
        }
        auto rel = [](double value, double reference) { return std::abs(value - reference) / std::abs(reference); };
        errs.push_back({{"table", table},
                        {"fraction", f},
                        {"normal_restitution", rel(d.normal_restitution, ref.restitution)},
                        {"peak_overlap_m", rel(d.peak_overlap_m, ref.peak_overlap)},
                        {"contact_duration_s", rel(d.contact_duration_s, ref.contact_duration)},
                        {"dissipated_energy_j", rel(d.dissipated_energy_j, ref.dissipated_energy)},
                        {"peak_tension_n", rel(d.peak_tension_n, ref_tension)}});
        if (checks && f == kCpl.fraction) {
            r.checks.push_back(make_check("tabulated_impact", "normal_restitution", d.normal_restitution, ref.restitution, kCpl.impact, kOdeTab, f));
            r.checks.push_back(make_check("tabulated_impact", "peak_overlap_m", d.peak_overlap_m, ref.peak_overlap, kCpl.impact, kOdeTab, f));
            r.checks.push_back(make_check("tabulated_impact", "contact_duration_s", d.contact_duration_s, ref.contact_duration, kCpl.impact, kOdeTab, f,
                                          "from the table's far end Δ̄_min back to it"));
            r.checks.push_back(make_check("tabulated_impact", "dissipated_energy_j", d.dissipated_energy_j, ref.dissipated_energy, kCpl.impact, kOdeTab, f));
            r.checks.push_back(make_check("tabulated_impact", "peak_tension_n", d.peak_tension_n, ref_tension, kCpl.impact, kOdeTab, f));
            r.curves.push_back(Curve{"tabulated_impact", "force_overlap", "overlap_m", "force_n", {"dem_force_n"}, d.overlap_m, {d.force_n}});
        }
    }
    if (checks) {
        std::vector<double> od, of;
        for (const Sample& s : ref.samples) { od.push_back(s.overlap); of.push_back(s.force); }
        r.curves.push_back(Curve{"tabulated_impact", "force_overlap_reference", "overlap_m", "force_n", {"ode_force_n"}, od, {of}});
        r.extra["impact_speed_m_s"] = v;
    }
    references[table] = {{"restitution", ref.restitution}, {"peak_overlap_m", ref.peak_overlap}, {"contact_duration_s", ref.contact_duration},
                        {"dissipated_energy_j", ref.dissipated_energy}, {"peak_tension_n", ref_tension}, {"cvode_steps", ref.steps},
                        {"tabor_parameter", sc.tabor_parameter}, {"z0_m", z0}, {"impact_speed_m_s", v}};
}

/// The damped PA6 impact with the tabulated law against CVODE. The checks (1 % at 10 % of the
/// Rayleigh step) use the μ = 1 table. The full set also sweeps the fractions with all three
/// shipped tables (μ = 0.75, 1, 1.2): `errors_by_fraction` is the worst over the tables for each
/// quantity and fraction (what the verified-range record, dem/src/verified_range.cpp, holds), and
/// `errors_by_fraction_per_table` keeps each table's.
CaseResult tabulated_impact(bool quick) {
    CaseResult r;
    // full: the fractions of dem::kVerifiedFractions (the verified-range record, dem/verified_range.hpp) and 0.02
    const std::vector<double> fr = quick ? std::vector<double>{0.1} : std::vector<double>{0.02, 0.05, 0.1, 0.2, 0.4, 1.0};
    nlohmann::json per_table = nlohmann::json::array(), reference = nlohmann::json::object();
    tabulated_impact_sweep("pa6_mu1", fr, true, r, per_table, reference);
    if (!quick)
        for (const char* t : {"pa6_mu0.75", "pa6_mu1.2"}) tabulated_impact_sweep(t, fr, false, r, per_table, reference);
    nlohmann::json errs = nlohmann::json::array();
    for (double f : fr) {
        nlohmann::json worst = {{"fraction", f}};
        for (const auto& e : per_table) {
            if (e["fraction"].get<double>() != f) continue;
            for (const auto& [k, val] : e.items())
                if (k != "fraction" && k != "table") worst[k] = std::max(worst.value(k, 0.0), val.get<double>());
        }
        if (worst.size() > 1) errs.push_back(worst);
    }
    r.extra["errors_by_fraction"] = errs;
    r.extra["errors_by_fraction_per_table"] = per_table;
    r.extra["reference"] = reference;
    return r;
}

}  // namespace

std::vector<Case> coupling_cases() {
    return {
        {"tabulated_pull_off", "Tabulated (FEM, μ = 1) law: DEM quasi-static pull-off vs the deal.II F(δ), both branches", true, tabulated_pull_off},
        {"tabulated_impact", "Tabulated (FEM) law: damped PA6 impact, DEM vs CVODE with the same table (checks: μ = 1; full set: the verified range over the μ = 0.75, 1, 1.2 tables)", true, tabulated_impact},
    };
}

}  // namespace tabor::verification
