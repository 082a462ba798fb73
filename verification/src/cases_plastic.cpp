// Verification cases of the elasto-plastic adhesive laws (Thornton–Ning 1998, EEPA) for
// `tabor verify`: the DEM engine (dem_probe) against closed forms (plastic_references.cpp) and the
// CVODE impact ODE with history. Registered in cases.cpp through plastic_cases().
//
// Common bodies: a PA6 sphere (data/pa6_sls_powder.toml: E = 3.4 GPa, ν = 0.35, ρ = 1140 kg/m³,
// d = 55 µm) on a rigid flat; w = 4 mJ/m² (2 × the data file's Γ). The limiting pressure
// p_y = 100 MPa and the EEPA parameters are illustrative (not calibrated): k1 = (4/3)E*√R*
// (the Hertz stiffness of the same contact) for n = 3/2, f0 = −0.1 µN, k_adh chosen so that the
// adhesive branch matters. Tolerances: 1 % at 10 % of the Rayleigh step for impacts (the laws jump
// at first touch and at separation, as the elastic adhesive laws of cases.cpp), 0.2 % / 0.5 % for
// the displacement-controlled pull-off and cycle energy (as quasi_static_pull_off in cases.cpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"
#include "tabor/verification/dem_probe.hpp"
#include "tabor/verification/harness.hpp"
#include "tabor/verification/plastic.hpp"
#include "tabor/verification/single_contact_ode.hpp"

namespace tabor::verification {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* kOdeSrc = "solver: SUNDIALS CVODE (Adams, rtol 1e-12) impact ODE with a loading/unloading phase switch, plastic_references.cpp";
const char* kTnSrc = "formula: Thornton & Ning 1998 / Thornton 1997 work integrals in closed form (plastic_references.cpp)";
const char* kEepaSrc = "formula: EEPA (Thakur et al. 2014) branch work integrals in closed form (plastic_references.cpp)";

constexpr double kImpactFraction = 0.1;    ///< fraction of the Rayleigh step for the impact checks
constexpr double kQuasiFraction = 0.2;     ///< displacement control (the sphere is held, the wall moves)
constexpr double kImpactTol = 0.01;        ///< 1 %: restitution, peak force/overlap, duration, energy lost, peak tension
constexpr double kPullOffTol = 0.002;      ///< 0.2 %: displacement-controlled pull-off
constexpr double kCycleEnergyTol = 0.005;  ///< 0.5 %: cycle energy (trapezoid over the DEM's samples)
constexpr double kOdeVsFormulaTol = 1e-6;  ///< the ODE against the closed form (both exact but for the integrator)

const std::vector<double> kFractions = {0.05, 0.1, 0.2, 0.4, 1.0};
const std::vector<double> kQuickFractions = {0.1, 0.2, 0.4};

const double kR = 27.5e-6, kRho = 1140.0, kE = 3.4e9, kNu = 0.35, kW = 4e-3, kPy = 1e8;

ContactPair pa6_on_wall() { return make_pair(sphere(kR, kRho), kE, kNu, wall(), kInf, 0.0); }
ProbeBodies pa6_wall_bodies() { return ProbeBodies{{"pa6", kE, kNu, kRho}, {"rigid", kInf, 0.0, 0.0}, kR, kInf}; }

dem::Interaction tn_law(double w) {
    dem::Interaction in;
    in.normal = dem::NormalModel::thornton_ning;
    in.work_of_adhesion_j_m2 = w;
    in.yield_pressure_pa = kPy;
    in.restitution = 1.0;  // no viscous damping: the law dissipates by plasticity
    in.sliding_friction = 0.0;
    in.rolling_friction = 0.0;
    return in;
}

contact::EepaParameters eepa_linear() {
    contact::EepaParameters p;
    p.k1 = 1e4;  // N/m: the Hertz secant stiffness of this contact at δ ≈ 0.1 µm
    p.plasticity_ratio = 0.6;
    p.exponent = 1.0;
    p.constant_pull_off_n = -1e-7;
    p.adhesion_stiffness = 2e3;  // N/m
    p.adhesion_exponent = 1.0;
    return p;
}
contact::EepaParameters eepa_hertzian(const ContactPair& pair) {
    contact::EepaParameters p;
    p.k1 = 4.0 / 3.0 * pair.e_star * std::sqrt(pair.r_star);  // N/m^{3/2}
    p.plasticity_ratio = 0.5;
    p.exponent = 1.5;
    p.constant_pull_off_n = -1e-7;
    p.adhesion_stiffness = 2e3;  // N/m (χ = 1)
    p.adhesion_exponent = 1.0;
    return p;
}
dem::Interaction eepa_law(const contact::EepaParameters& p) {
    dem::Interaction in;
    in.normal = dem::NormalModel::eepa;
    in.eepa = p;
    in.restitution = 1.0;
    in.sliding_friction = 0.0;
    in.rolling_friction = 0.0;
    return in;
}

double rel(double v, double ref) { return ref != 0.0 ? std::abs(v - ref) / std::abs(ref) : std::abs(v); }
double rayleigh_dt() { return contact::rayleigh_time_step(kR, kRho, kE, kNu); }

/// One displacement-controlled cycle through the engine; wall step per time step
/// max(1e-3 |δ_c|, 2e-5 δ_max) (quasi-static: the sphere's mass is ×1e12 in dem_pull_off).
PullOffOutcome quasi_static_cycle(const dem::Interaction& in, double dmax, double dc_scale) {
    const double dt = kQuasiFraction * rayleigh_dt();
    const double step = std::max(1e-3 * dc_scale, 2e-5 * dmax);
    return dem_pull_off(pa6_wall_bodies(), in, dmax, step / dt, kQuasiFraction);
}

// ---------------------------------------------------------------------------------------------
// Impacts: DEM against the ODE over time-step fractions
// ---------------------------------------------------------------------------------------------
CaseResult plastic_impact_sweep(const std::string& name, const dem::Interaction& law, double speed, bool quick) {
    CaseResult r;
    const ContactPair pair = pa6_on_wall();
    OdeSettings o;
    o.record_steps = true;
    const NormalImpactResult ref = plastic_normal_impact(pair, law, speed, o);
    double ref_tension = 0.0;
    for (const Sample& s : ref.samples) ref_tension = std::max(ref_tension, -s.force);
    const double K = 0.5 * pair.m_star * speed * speed;
    const auto& fr = quick ? kQuickFractions : kFractions;
    std::vector<double> e_res, e_force, e_overlap, e_dur, e_energy, e_tension;
    for (double f : fr) {
        ImpactCase c;
        c.bodies = pa6_wall_bodies();
        c.law = law;
        c.normal_speed_m_s = speed;
        c.timestep_fraction = f;
        c.start_overlap_m = 0.0;
        c.end_overlap_m = ref.separated ? plastic_end_overlap(pair, law, ref.peak_overlap) : 0.0;
        const ImpactOutcome d = dem_impact(c);
        if (!ref.separated || !d.separated) {
            r.checks.push_back(make_check(name, "separated", d.separated ? 1.0 : 0.0, ref.separated ? 1.0 : 0.0, 0.0, kOdeSrc, f,
                                          "1 = the bodies separated"));
            continue;
        }
        e_res.push_back(rel(d.normal_restitution, ref.restitution));
        e_force.push_back(rel(d.peak_force_n, ref.peak_force));
        e_overlap.push_back(rel(d.peak_overlap_m, ref.peak_overlap));
        e_dur.push_back(rel(d.contact_duration_s, ref.contact_duration));
        e_energy.push_back(std::abs(d.dissipated_energy_j - ref.dissipated_energy) / ref.dissipated_energy);
        e_tension.push_back(ref_tension > 0.0 ? rel(d.peak_tension_n, ref_tension) : 0.0);
        if (f == kImpactFraction) {
            r.checks.push_back(make_check(name, "normal_restitution", d.normal_restitution, ref.restitution, kImpactTol, kOdeSrc, f));
            r.checks.push_back(make_check(name, "peak_force_n", d.peak_force_n, ref.peak_force, kImpactTol, kOdeSrc, f));
            r.checks.push_back(make_check(name, "peak_overlap_m", d.peak_overlap_m, ref.peak_overlap, kImpactTol, kOdeSrc, f));
            r.checks.push_back(make_check(name, "contact_duration_s", d.contact_duration_s, ref.contact_duration, kImpactTol, kOdeSrc, f));
            r.checks.push_back(make_check(name, "dissipated_energy_j", d.dissipated_energy_j, ref.dissipated_energy, kImpactTol, kOdeSrc, f));
            // The peak tension is NOT checked here: it is the largest of the DEM's force samples, and in these
            // impacts the tension phase is either shorter than a step (Thornton–Ning: the adhesive part of the
            // unloading curve lasts a few % of a Rayleigh step for PA6, see tension_phase_steps) or peaks at a
            // corner of the law (EEPA: where the unloading line meets the adhesive branch), so its error is a
            // sampling error of first order in Δt. It is reported (errors_by_fraction); the pull-off itself is
            // verified under displacement control (the *_loop cases).
        }
        if (f == fr.front()) {
            r.curves.push_back(Curve{name, "force_overlap", "overlap_m", "force_n", {"dem_force_n"}, d.overlap_m, {d.force_n}});
            std::vector<double> od, of;
            for (const Sample& s : ref.samples) { od.push_back(s.overlap); of.push_back(s.force); }
            r.curves.push_back(Curve{name, "force_overlap_reference", "overlap_m", "force_n", {"ode_force_n"}, od, {of}});
        }
    }
    if (e_res.size() == fr.size()) {
        Curve conv{name, "error_vs_timestep", "timestep_fraction_of_rayleigh", "relative error",
                   {"normal_restitution", "peak_force_n", "peak_overlap_m", "contact_duration_s", "dissipated_energy_j", "peak_tension_n"},
                   fr, {e_res, e_force, e_overlap, e_dur, e_energy, e_tension}};
        conv.log_x = conv.log_y = true;
        r.curves.push_back(conv);
        nlohmann::json errs = nlohmann::json::array();
        double ok_up_to = 0.0;
        bool ok = true;
        for (std::size_t k = 0; k < fr.size(); ++k) {
            errs.push_back({{"fraction", fr[k]}, {"normal_restitution", e_res[k]}, {"peak_force_n", e_force[k]}, {"peak_overlap_m", e_overlap[k]},
                            {"contact_duration_s", e_dur[k]}, {"dissipated_energy_j", e_energy[k]}, {"peak_tension_n", e_tension[k]}});
            ok = ok && std::max({e_res[k], e_force[k], e_overlap[k], e_dur[k], e_energy[k]}) <= 0.01;
            if (ok) ok_up_to = fr[k];
        }
        r.extra["errors_by_fraction"] = errs;
        r.extra["largest_fraction_within_1_percent"] = ok_up_to;
        r.extra["largest_fraction_within_1_percent_means"] = "restitution, peak force, peak overlap, contact duration and energy lost all within 1 % (peak tension excluded, see tension_phase_steps)";
    }
    // how long the tension phase of the reference lasts, in DEM steps at the check fraction
    double t_tension = 0.0;
    for (std::size_t k = 1; k < ref.samples.size(); ++k)
        if (ref.samples[k].force < 0.0) t_tension += ref.samples[k].t - ref.samples[k - 1].t;
    r.extra["tension_phase_s"] = t_tension;
    r.extra["tension_phase_steps_at_check_fraction"] = t_tension / (kImpactFraction * rayleigh_dt());
    r.extra["impact_speed_m_s"] = speed;
    r.extra["reference"] = {{"restitution", ref.restitution}, {"peak_force_n", ref.peak_force}, {"peak_overlap_m", ref.peak_overlap},
                            {"contact_duration_s", ref.contact_duration}, {"dissipated_energy_j", ref.dissipated_energy},
                            {"peak_tension_n", ref_tension}, {"ode_max_energy_error", ref.max_energy_error}, {"impact_energy_j", K}};
    return r;
}

// ---------------------------------------------------------------------------------------------
// Thornton–Ning
// ---------------------------------------------------------------------------------------------

/// Displacement-controlled loops at δ_max/δ_y = 0.5 (elastic: plain JKR), 3 and 10, adhesive, and
/// 3 without adhesion: pull-off (3/2)πwR_p, cycle energy, separation overlap δ_p + δ_c(R_p).
CaseResult tn_loop(bool quick) {
    CaseResult r;
    const std::string cname = "plastic_thornton_ning_loop";
    const ContactPair pair = pa6_on_wall();
    nlohmann::json table = nlohmann::json::array();
    struct Point { double w, k; };
    std::vector<Point> pts = {{kW, 0.5}, {kW, 3.0}, {kW, 10.0}, {0.0, 3.0}};
    if (quick) pts = {{kW, 3.0}, {0.0, 3.0}};
    for (const Point& pt : pts) {
        const TnCycleReference y = thornton_ning_cycle(pt.w, pair.e_star, pair.r_star, kPy, 0.0, pair.m_star);
        const double dmax = pt.k * y.yield_overlap;
        const TnCycleReference ref = thornton_ning_cycle(pt.w, pair.e_star, pair.r_star, kPy, dmax, pair.m_star);
        const double dc_p = pt.w > 0 ? std::abs(ref.separation_overlap - ref.plastic_overlap) : 0.0;
        const PullOffOutcome d = quasi_static_cycle(tn_law(pt.w), dmax, dc_p);
        const std::string tag = fmt::format("{}_dmax_{:g}dy", pt.w > 0 ? "adhesive" : "non_adhesive", pt.k);
        if (pt.w > 0) {
            r.checks.push_back(make_check(cname, tag + "_pull_off_force_n", d.pull_off_force_n, ref.pull_off_force, kPullOffTol,
                                          "formula: (3/2)πwR_p, R_p = 4E*a_p³/(3(F_max + √(8πwE*a_p³))) (Thornton & Ning 1998)", kQuasiFraction));
            r.checks.push_back(make_check_on_scale(cname, tag + "_separation_overlap_m", d.separation_overlap_m, ref.separation_overlap, dc_p, 0.05,
                                                   "formula: δ_p + δ_c(R_p) (Thornton & Ning 1998)", kQuasiFraction,
                                                   "error relative to |δ_c(R_p)|; the DEM detects the break within one wall step"));
        } else {
            r.checks.push_back(make_check_on_scale(cname, tag + "_separation_overlap_m", d.separation_overlap_m, ref.plastic_overlap, dmax, 1e-3,
                                                   "formula: δ_p = δ_max − a_p²/R_p (Thornton 1997)", kQuasiFraction,
                                                   "error relative to δ_max; the DEM detects the break within one wall step"));
        }
        r.checks.push_back(make_check(cname, tag + "_cycle_energy_j", d.dissipated_energy_j, ref.dissipated_energy, kCycleEnergyTol, kTnSrc,
                                      kQuasiFraction));
        table.push_back({{"case", tag}, {"max_overlap_m", dmax}, {"yield_overlap_m", y.yield_overlap}, {"plastic_radius_over_rstar", ref.plastic_radius / pair.r_star},
                         {"plastic_overlap_m", ref.plastic_overlap}, {"pull_off_dem_n", d.pull_off_force_n}, {"pull_off_ref_n", ref.pull_off_force},
                         {"cycle_energy_dem_j", d.dissipated_energy_j}, {"cycle_energy_ref_j", ref.dissipated_energy},
                         {"separation_dem_m", d.separation_overlap_m}, {"separation_ref_m", pt.w > 0 ? ref.separation_overlap : ref.plastic_overlap}});
        r.curves.push_back(Curve{cname, tag + "_force_overlap", "overlap_m", "force_n", {"dem_force_n"}, d.overlap_m, {d.force_n}});
    }
    // pull-off after a given maximum load, closed form only (the curve the report shows)
    std::vector<double> fmax, pull;
    for (double k : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
        const TnCycleReference y = thornton_ning_cycle(kW, pair.e_star, pair.r_star, kPy, 0.0, pair.m_star);
        const TnCycleReference c = thornton_ning_cycle(kW, pair.e_star, pair.r_star, kPy, k * y.yield_overlap, pair.m_star);
        fmax.push_back(c.max_force);
        pull.push_back(c.pull_off_force);
    }
    r.curves.push_back(Curve{cname, "pull_off_vs_max_load_reference", "max_force_n", "pull_off_force_n", {"closed_form"}, fmax, {pull}});
    r.extra["loops"] = table;
    r.extra["yield_pressure_pa"] = kPy;
    return r;
}

/// Restitution against impact speed: the non-adhesive law against Thornton's (1997) closed form
/// (and that form against the energy integrals), the adhesive law against the energy integrals;
/// DEM at 10 % of the Rayleigh step.
CaseResult tn_restitution(bool quick) {
    CaseResult r;
    const std::string cname = "plastic_thornton_ning_restitution";
    const ContactPair pair = pa6_on_wall();
    nlohmann::json table = nlohmann::json::array();
    for (double w : {0.0, kW}) {
        const TnCycleReference y = thornton_ning_cycle(w, pair.e_star, pair.r_star, kPy, 0.0, pair.m_star);
        const double vy = y.yield_velocity;
        std::vector<double> xs, e_dem, e_ref, e_t97;
        std::vector<double> ratios = {0.5, 2.0, 5.0, 20.0, 50.0};
        if (quick) ratios = {2.0, 20.0};
        if (w > 0) ratios = quick ? std::vector<double>{3.0} : std::vector<double>{2.0, 5.0, 20.0};
        for (double x : ratios) {
            const double v = x * vy;
            double ref;
            std::string src;
            if (x < 1.0) {
                ref = 1.0;
                src = "formula: elastic below the yield velocity (Hertz, undamped)";
            } else {
                const TnImpactReference tr = thornton_ning_impact(w, pair.e_star, pair.r_star, pair.m_star, kPy, v);
                ref = tr.restitution;
                src = kTnSrc;
                if (w == 0.0) {
                    const double t97 = thornton_1997_restitution(x);
                    r.checks.push_back(make_check(cname, fmt::format("closed_form_vs_thornton_1997_at_{:g}vy", x), ref, t97, 1e-12,
                                                  "paper: Thornton (1997) J. Appl. Mech. 64:383, e(v_y/v_i)", 0.0,
                                                  "checks the reference itself: energy integrals vs the printed formula"));
                    e_t97.push_back(t97);
                }
            }
            ImpactCase c;
            c.bodies = pa6_wall_bodies();
            c.law = tn_law(w);
            c.normal_speed_m_s = v;
            c.timestep_fraction = kImpactFraction;
            const ImpactOutcome d = dem_impact(c);
            const double e = d.separated ? d.normal_restitution : 0.0;
            r.checks.push_back(make_check(cname, fmt::format("{}_restitution_at_{:g}vy", w > 0 ? "adhesive" : "non_adhesive", x), e, ref,
                                          kImpactTol, src, kImpactFraction));
            xs.push_back(x);
            e_dem.push_back(e);
            e_ref.push_back(ref);
            if (w == 0.0 && x < 1.0) e_t97.push_back(1.0);
            table.push_back({{"work_of_adhesion_j_m2", w}, {"speed_m_s", v}, {"speed_over_vy", x}, {"restitution_dem", e}, {"restitution_ref", ref}});
        }
        const std::string tag = w > 0 ? "adhesive" : "non_adhesive";
        Curve cv{cname, tag + "_restitution_vs_speed", "impact speed / v_y", "restitution", {"dem_10pct_rayleigh", "closed_form"}, xs, {e_dem, e_ref}};
        if (w == 0.0) {
            cv.series.push_back("thornton_1997");
            cv.y.push_back(e_t97);
        }
        cv.log_x = true;
        r.curves.push_back(cv);
        r.extra[tag + "_yield_velocity_m_s"] = vy;
    }
    r.extra["points"] = table;
    return r;
}

/// The adhesive law at 3 v_y: ODE vs closed form (checks the ODE), DEM vs ODE over Δt.
CaseResult tn_impact(bool quick) {
    const ContactPair pair = pa6_on_wall();
    const double vy = thornton_ning_cycle(kW, pair.e_star, pair.r_star, kPy, 0.0, pair.m_star).yield_velocity;
    const double v = 3.0 * vy;
    const std::string cname = "plastic_thornton_ning_impact";
    CaseResult r = plastic_impact_sweep(cname, tn_law(kW), v, quick);
    const NormalImpactResult ode = plastic_normal_impact(pair, tn_law(kW), v);
    const TnImpactReference cf = thornton_ning_impact(kW, pair.e_star, pair.r_star, pair.m_star, kPy, v);
    r.checks.push_back(make_check(cname, "ode_restitution_vs_closed_form", ode.restitution, cf.restitution, kOdeVsFormulaTol, kTnSrc, 0.0,
                                  "checks the ODE reference itself"));
    r.checks.push_back(make_check(cname, "ode_peak_overlap_vs_closed_form", ode.peak_overlap, cf.cycle.max_overlap, kOdeVsFormulaTol, kTnSrc, 0.0,
                                  "checks the ODE reference itself"));
    r.extra["yield_velocity_m_s"] = vy;
    return r;
}

// ---------------------------------------------------------------------------------------------
// EEPA
// ---------------------------------------------------------------------------------------------

CaseResult eepa_loop(bool quick) {
    CaseResult r;
    const std::string cname = "plastic_eepa_loop";
    const ContactPair pair = pa6_on_wall();
    nlohmann::json table = nlohmann::json::array();
    struct Set { std::string tag; contact::EepaParameters p; };
    const std::vector<Set> sets = {{"linear", eepa_linear()}, {"hertzian", eepa_hertzian(pair)}};
    for (const Set& s : sets) {
        std::vector<double> dmaxes = {1e-7, 3e-7};
        if (quick) dmaxes = {2e-7};
        for (double dmax : dmaxes) {
            const EepaCycleReference ref = eepa_cycle(s.p, dmax);
            const PullOffOutcome d = quasi_static_cycle(eepa_law(s.p), dmax, 0.0);
            const std::string tag = fmt::format("{}_dmax_{:g}m", s.tag, dmax);
            r.checks.push_back(make_check(cname, tag + "_pull_off_force_n", d.pull_off_force_n, ref.pull_off_force, kPullOffTol,
                                          "formula: −(f0 − k_adh δ_min^χ), δ_min where the unloading line meets the adhesive branch (Thakur et al. 2014)",
                                          kQuasiFraction));
            r.checks.push_back(make_check(cname, tag + "_cycle_energy_j", d.dissipated_energy_j, ref.dissipated_energy, kCycleEnergyTol, kEepaSrc,
                                          kQuasiFraction));
            r.checks.push_back(make_check_on_scale(cname, tag + "_separation_overlap_m", d.separation_overlap_m, 0.0, dmax, 1e-3,
                                                   "formula: EEPA acts for δ > 0 (Thakur et al. 2014)", kQuasiFraction,
                                                   "error relative to δ_max; the DEM detects the break within one wall step"));
            table.push_back({{"case", tag}, {"plastic_overlap_m", ref.plastic_overlap}, {"min_overlap_m", ref.min_overlap},
                             {"pull_off_dem_n", d.pull_off_force_n}, {"pull_off_ref_n", ref.pull_off_force},
                             {"cycle_energy_dem_j", d.dissipated_energy_j}, {"cycle_energy_ref_j", ref.dissipated_energy}});
            r.curves.push_back(Curve{cname, tag + "_force_overlap", "overlap_m", "force_n", {"dem_force_n"}, d.overlap_m, {d.force_n}});
        }
    }
    r.extra["loops"] = table;
    return r;
}

CaseResult eepa_impact_case(bool quick) {
    const ContactPair pair = pa6_on_wall();
    const contact::EepaParameters p = eepa_hertzian(pair);
    const std::string cname = "plastic_eepa_impact";
    const double v = 0.5;
    CaseResult r = plastic_impact_sweep(cname, eepa_law(p), v, quick);
    const NormalImpactResult ode = plastic_normal_impact(pair, eepa_law(p), v);
    const EepaImpactReference cf = eepa_impact(p, pair.m_star, v);
    r.checks.push_back(make_check(cname, "ode_restitution_vs_closed_form", ode.restitution, cf.restitution, kOdeVsFormulaTol, kEepaSrc, 0.0,
                                  "checks the ODE reference itself"));
    r.checks.push_back(make_check(cname, "ode_peak_overlap_vs_closed_form", ode.peak_overlap, cf.max_overlap, kOdeVsFormulaTol, kEepaSrc, 0.0,
                                  "checks the ODE reference itself"));
    // restitution against speed (DEM at 10 %, closed form): adhesion matters at low speed only
    std::vector<double> vs, e_dem, e_ref;
    for (double vv : quick ? std::vector<double>{0.2, 2.0} : std::vector<double>{0.1, 0.2, 0.5, 1.0, 2.0, 5.0}) {
        const EepaImpactReference c = eepa_impact(p, pair.m_star, vv);
        ImpactCase ic;
        ic.bodies = pa6_wall_bodies();
        ic.law = eepa_law(p);
        ic.normal_speed_m_s = vv;
        ic.timestep_fraction = kImpactFraction;
        const ImpactOutcome d = dem_impact(ic);
        const double e = d.separated ? d.normal_restitution : 0.0;
        r.checks.push_back(make_check(cname, fmt::format("restitution_at_{:g}_m_s", vv), e, c.restitution, kImpactTol, kEepaSrc, kImpactFraction));
        vs.push_back(vv);
        e_dem.push_back(e);
        e_ref.push_back(c.restitution);
    }
    Curve cv{cname, "restitution_vs_speed", "impact speed (m/s)", "restitution", {"dem_10pct_rayleigh", "closed_form"}, vs, {e_dem, e_ref}};
    cv.log_x = true;
    r.curves.push_back(cv);
    return r;
}

}  // namespace

std::vector<Case> plastic_cases() {
    return {
        {"plastic_thornton_ning_loop", "Thornton–Ning (1998) displacement-controlled loops: pull-off 1.5πwR_p, cycle energy, separation", true,
         [](bool q) { return tn_loop(q); }},
        {"plastic_thornton_ning_restitution", "Thornton–Ning: restitution vs impact speed (Thornton 1997 closed form; adhesive energy integrals)", true,
         [](bool q) { return tn_restitution(q); }},
        {"plastic_thornton_ning_impact", "Thornton–Ning adhesive impact at 3 v_y: DEM vs CVODE with history, time-step sweep", true,
         [](bool q) { return tn_impact(q); }},
        {"plastic_eepa_loop", "EEPA (Thakur et al. 2014) displacement-controlled loops: pull-off after a given load, cycle energy", true,
         [](bool q) { return eepa_loop(q); }},
        {"plastic_eepa_impact", "EEPA impact: DEM vs CVODE with history, time-step sweep, e(v) vs closed form", true,
         [](bool q) { return eepa_impact_case(q); }},
    };
}

}  // namespace tabor::verification
