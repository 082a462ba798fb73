// Unit tests of the CVODE single-contact references against closed forms. Every reference number
// says where it comes from. Measured accuracies are printed (RecordProperty) for the report.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"
#include "tabor/verification/benchmarks.hpp"
#include "tabor/verification/single_contact_ode.hpp"

using namespace tabor::verification;
namespace ct = tabor::contact;
constexpr double pi = std::numbers::pi;

namespace {
ContactPair glass_pair() {  // Chung–Ooi test 1, glass (impact_benchmarks.md)
    const Body b = sphere(0.010, 2800);
    return make_pair(b, 48e9, 0.2, b, 48e9, 0.2);
}
ContactPair al_on_rigid() {  // Chung–Ooi test 2, Al alloy on a rigid plane
    return make_pair(sphere(0.10, 2699), 70e9, 0.3, wall(), INFINITY, 0.0);
}
ContactPair pa6_pair() {  // a 10 µm PA6-like pair (benchmarks.cpp thornton_ning_case)
    const Body b = sphere(10e-6, 1140);
    return make_pair(b, 2e9, 0.4, b, 2e9, 0.4);
}
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
}  // namespace

TEST(NormalImpactOde, HertzReproducesTheAnalyticImpact) {
    // Reference: hertz_impact (Johnson 1985 §11.4; exact duration 2.9432 α/v via the Beta function).
    for (const auto& [p, v] : {std::pair{glass_pair(), 20.0}, std::pair{al_on_rigid(), 0.2}}) {
        const NormalImpactResult r = normal_impact(p, {}, v);
        const HertzImpact h = hertz_impact(v, p.e_star, p.r_star, p.m_star);
        ASSERT_TRUE(r.separated);
        std::printf("hertz: duration rel err %.2e, peak overlap %.2e, peak force %.2e, |e-1| %.2e, energy %.2e, steps %ld\n",
                    rel(r.contact_duration, h.duration), rel(r.peak_overlap, h.peak_overlap), rel(r.peak_force, h.peak_force),
                    std::abs(r.restitution - 1.0), r.max_energy_error, r.steps);
        EXPECT_LT(rel(r.contact_duration, h.duration), 1e-8);
        EXPECT_LT(rel(r.peak_overlap, h.peak_overlap), 1e-8);
        EXPECT_LT(rel(r.peak_force, h.peak_force), 1e-8);
        EXPECT_LT(rel(r.peak_elastic_force, h.peak_force), 1e-8);
        EXPECT_NEAR(r.restitution, 1.0, 1e-9);
        EXPECT_LT(r.max_energy_error, 1e-9);
    }
}

TEST(NormalImpactOde, UndampedAdhesiveLawsConserveEnergy) {
    // jkr_edem_v1 and dmt have the same curve on approach and separation: e = 1 exactly (energy
    // conservation), whatever the speed.
    const ContactPair p = pa6_pair();
    for (auto law : {NormalLaw::jkr_edem_v1, NormalLaw::dmt}) {
        NormalModelSpec s{law, 0.05, false, 1.0};
        const NormalImpactResult r = normal_impact(p, s, 0.05);
        ASSERT_TRUE(r.separated);
        std::printf("%s: |e-1| %.2e energy %.2e\n", law == NormalLaw::dmt ? "dmt" : "jkr_v1", std::abs(r.restitution - 1.0), r.max_energy_error);
        EXPECT_NEAR(r.restitution, 1.0, 1e-9);
        EXPECT_LT(r.max_energy_error, 1e-9);
    }
}

TEST(NormalImpactOde, EdemDampedHertzRestitution) {
    // (1) The EDEM-damped Hertz equation is self-similar: e does not depend on v or the material
    //     (scaled form in analytic.hpp). (2) First order in β: e = √(1 − 2π|β|) (derived in
    //     analytic.cpp). (3) An independent fixed-step RK4 of the scaled equation
    //     x'' = −(5/4)x^{3/2} − (5/2)|β|x^{1/4}x' (written here) for e_in = 0.5.
    const ContactPair p = glass_pair();
    NormalModelSpec s{NormalLaw::hertz, 0.0, true, 0.5};
    const double e1 = normal_impact(p, s, 1.0).restitution;
    const double e2 = normal_impact(al_on_rigid(), s, 3.9).restitution;
    EXPECT_NEAR(e1, e2, 1e-9);
    const double beta = std::abs(ct::edem_damping_beta(0.5));
    double x = 0.0, u = 1.0, h = 2e-6, tau = 0.0;
    auto acc = [&](double xx, double uu) { const double xp = std::max(xx, 0.0); return -1.25 * std::pow(xp, 1.5) - 2.5 * beta * std::pow(xp, 0.25) * uu; };
    double xo = 0, uo = 1;
    while (true) {
        xo = x; uo = u;
        const double k1x = u, k1u = acc(x, u);
        const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
        const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
        const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        u += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
        tau += h;
        if (x < 0.0 && tau > h) break;
    }
    const double e_rk4 = -(uo + (u - uo) * (xo / (xo - x)));  // linear interpolation to x = 0
    std::printf("EDEM Hertz e_in = 0.5: e_ode = %.10f, e_rk4 = %.10f, first-order %.6f\n", e1, e_rk4, edem_hertz_restitution_first_order(0.5));
    EXPECT_NEAR(e1, e_rk4, 2e-5);
    for (double ein : {0.2, 0.8}) EXPECT_NEAR(normal_impact(p, {NormalLaw::hertz, 0.0, true, ein}, 1.0).restitution, ein, 1e-8) << ein;
    // first order: residual O(β²)
    for (double ein : {0.99, 0.999}) {
        const double e = normal_impact(p, {NormalLaw::hertz, 0.0, true, ein}, 1.0).restitution;
        const double b = std::abs(ct::edem_damping_beta(ein));
        // √(1 − 2πb) ≈ 1 − πb − π²b²/2 and the measured e ≈ 1 − πb + π²b²/2: the residual is ≈ π²b²
        EXPECT_LT(std::abs(e - edem_hertz_restitution_first_order(ein)), 12.0 * b * b) << ein;
        EXPECT_NEAR(e, ein, 1e-8) << ein;  // observed: EDEM's β(e) reproduces e_in for Hertz (see report)
    }
}

TEST(NormalImpactOde, HysteresisJkrSticksBelowAndFollowsThorntonNingAbove) {
    // Thornton & Ning 1998: W = 7.09(w⁵R*⁴/E*²)^{1/3}, ½m*v_s² = W, e = √(1 − (v_s/v)²) — exact for
    // the undamped hysteretic cycle (energy balance), approximate with damping (extra loss).
    const ContactPair p = pa6_pair();
    const double w = 0.05;
    const double vs = jkr_sticking_velocity(w, p.e_star, p.r_star, p.m_star);
    NormalModelSpec s{NormalLaw::jkr_hysteretic, w, false, 1.0};
    for (double r : {1.01, 1.5, 3.0}) {
        const NormalImpactResult res = normal_impact(p, s, r * vs);
        ASSERT_TRUE(res.separated);
        std::printf("jkr_hyst v/vs=%.2f: e rel err %.2e, W rel err %.2e, energy %.2e\n", r, rel(res.restitution, thornton_ning_restitution(r * vs, vs)),
                    rel(res.dissipated_energy, jkr_cycle_energy(w, p.e_star, p.r_star)), res.max_energy_error);
        EXPECT_LT(rel(res.restitution, thornton_ning_restitution(r * vs, vs)), 1e-7);
        EXPECT_LT(rel(res.dissipated_energy, jkr_cycle_energy(w, p.e_star, p.r_star)), 1e-8);
        EXPECT_LT(res.max_energy_error, 1e-9);
    }
    // just below: no separation within 100 oscillation-time scales (energy capture switched off)
    OdeSettings o;
    o.stop_on_energy_capture = false;
    o.t_max = 30.0 * hertz_impact(vs, p.e_star, p.r_star, p.m_star).duration;
    const NormalImpactResult stuck = normal_impact(p, s, 0.99 * vs, o);
    EXPECT_FALSE(stuck.separated);
    EXPECT_TRUE(normal_impact(p, s, 0.99 * vs).captured);
    // with damping (e = 0.9) the formula is only approximate: more loss, so capture just above v_s
    NormalModelSpec sd{NormalLaw::jkr_hysteretic, w, true, 0.9};
    EXPECT_TRUE(normal_impact(p, sd, 1.01 * vs).captured);
    const NormalImpactResult d3 = normal_impact(p, sd, 3.0 * vs);
    ASSERT_TRUE(d3.separated);
    EXPECT_LT(d3.restitution, thornton_ning_restitution(3.0 * vs, vs));
}

TEST(NormalImpactOde, SamplesFollowTheLaw) {
    const ContactPair p = glass_pair();
    OdeSettings o;
    const double tc = hertz_impact(20.0, p.e_star, p.r_star, p.m_star).duration;
    o.sample_dt = tc / 50;
    const NormalImpactResult r = normal_impact(p, {}, 20.0, o);
    ASSERT_GE(r.samples.size(), 50u);
    for (const Sample& s : r.samples) EXPECT_NEAR(s.force, ct::hertz_force(s.overlap, p.e_star, p.r_star), 1e-12 * r.peak_force);
}

TEST(ObliqueImpactOde, GrossSlidingMatchesChungOoi) {
    // Chung & Ooi 2011 (after Maw et al.): tan θ ≥ 3.5μ(1+e) ⇒ v_t' = v_t − μ(1+e)v_n, ω' = 5μ(1+e)v_n/(2R).
    // Exact for the model when the lever is the radius (the normal impulse is m*(1+e)v_n whatever
    // the damping); with the DEM lever R − δ the spin differs by O(δ_max/R).
    const Body b = sphere(0.0025, 4000);
    const ContactPair p = make_pair(b, 380e9, 0.23, wall(), 380e9, 0.23);  // Chung–Ooi test 4 alumina
    for (bool damped : {false, true}) {
        ObliqueSpec s;
        s.normal = {NormalLaw::hertz, 0.0, damped, 0.98};
        s.friction = 0.092;
        s.lever_from_overlap = false;
        const double th = 70.0 * pi / 180.0;
        const ObliqueInitial in{3.9 * std::cos(th), 3.9 * std::sin(th), 0.0, 0.0};
        const ObliqueImpactResult r = oblique_impact(p, s, in);
        ASSERT_TRUE(r.separated);
        const GrossSliding g = chung_ooi_gross_sliding(in.tangential_velocity, in.normal_speed, s.friction, r.normal_restitution, 0.0025);
        std::printf("gross sliding damped=%d: e=%.6f vt rel err %.2e, omega rel err %.2e, transitions %d, singular start %d\n", damped,
                    r.normal_restitution, rel(r.vt_out, g.vt_out), rel(r.omega_i_out, g.omega_out), r.stick_slip_transitions, r.singular_start);
        // undamped: exact. Damped: N = max(F_n, 0) clips the tensile damping force at the end of the
        // contact, so ∫N dt exceeds m*(1+e)v_n slightly (measured 3e-6 in v_t', 4e-5 in ω').
        const double tol = damped ? 1e-4 : 1e-8;
        EXPECT_LT(rel(r.vt_out, g.vt_out), tol);
        EXPECT_LT(rel(r.omega_i_out, g.omega_out), tol);
        s.lever_from_overlap = true;
        const ObliqueImpactResult r2 = oblique_impact(p, s, in);
        EXPECT_LT(rel(r2.omega_i_out, g.omega_out), 1e-2);
        EXPECT_LT(rel(r2.vt_out, g.vt_out), tol);
    }
}

TEST(ObliqueImpactOde, SmallAnglesAreBoundedAndDissipative) {
    // Small incidence (tan θ < μE*/(6G*) = 0.0705 here: starts in stick). Undamped normal law.
    const Body b = sphere(0.0025, 4000);
    const ContactPair p = make_pair(b, 380e9, 0.23, wall(), 380e9, 0.23);
    ObliqueSpec s;
    s.normal = {NormalLaw::hertz, 0.0, false, 1.0};
    s.friction = 0.092;
    for (double deg : {1.0, 3.0, 5.0, 10.0}) {
        const double th = deg * pi / 180.0;
        const ObliqueImpactResult r = oblique_impact(p, s, {3.9 * std::cos(th), 3.9 * std::sin(th), 0.0, 0.0});
        ASSERT_TRUE(r.separated);
        std::printf("%4.1f deg: e_t = %.6f, transitions %d, tangential loss %.3e J (of %.3e)\n", deg, r.tangential_restitution,
                    r.stick_slip_transitions, r.tangential_dissipated_energy, 0.5 * p.m_star * std::pow(3.9 * std::sin(th), 2));
        EXPECT_NEAR(r.normal_restitution, 1.0, 1e-9);
        // The model's spring is in total form, F_t = −S_t(a)ξ (as the DEM, contact_force.hpp): with S_t
        // varying along the impact it is not a potential force, so near-stick impacts can return
        // slightly more tangential energy than they received (measured e_t = 1.009 at 3°). Bounds only.
        EXPECT_LT(r.tangential_restitution, 1.05);
        EXPECT_GT(r.tangential_restitution, -1.0);
        EXPECT_GE(r.tangential_dissipated_energy, -0.02 * 0.5 * p.m_star * std::pow(3.9 * std::sin(th), 2));
    }
}

TEST(ObliqueImpactOde, OppositeSpinsDoNotSlip) {
    // Chung–Ooi test 7: equal and opposite spins, no relative slip: spins preserved.
    for (const BenchmarkCase& c : chung_ooi_cases()) {
        if (c.chung_ooi_test != 7) continue;
        const ContactPair p = benchmark_pair(c);
        for (const ObliqueInitial& in : c.impacts) {
            const ObliqueImpactResult r = oblique_impact(p, c.model, in);
            EXPECT_NEAR(r.omega_i_out, in.omega_i, 1e-9 * std::abs(in.omega_i));
            EXPECT_NEAR(r.vt_out, 0.0, 1e-12);
        }
    }
}

TEST(RollingOde, TypeASpinDecayWithoutFriction) {
    // impact_benchmarks.md: ω(t) = ω0 − 5μ_r g t/(2R) (μ = 0), so it stops at 2Rω0/(5μ_r g).
    RollingAInput in{0.01, 2500, 0.0, 0.05, 0.0, 9.81, 0.0, 10.0, 1.0};
    const RollingAResult r = rolling_type_a(in);
    const double ts = 2.0 * 0.01 * 10.0 / (5.0 * 0.05 * 9.81);
    EXPECT_NEAR(r.t_spin_stop / ts, 1.0, 1e-10);
    EXPECT_EQ(r.omega_end, 0.0);
    in.t_end = 0.5 * ts;
    EXPECT_NEAR(rolling_type_a(in).omega_end, 10.0 - 5.0 * 0.05 * 9.81 * 0.5 * ts / (2.0 * 0.01), 1e-10);
}

TEST(RollingOde, TypeASlideThenRoll) {
    // Sliding phase: v̇_c = −(3.5μ − 2.5μ_r)g; rolling: ω̇ = −5μ_r g/(7R) (brief; rigid-body mechanics).
    const double mu = 0.3, mur = 0.01, g = 9.81, R = 0.01, u0 = 1.0;
    const RollingAResult r = rolling_type_a({R, 2500, mu, mur, 0.0, g, u0, 0.0, 100.0});
    const double t1 = u0 / ((3.5 * mu - 2.5 * mur) * g);
    const double w1 = 2.5 * (mu - mur) * g / R * t1;
    const double t2 = t1 + w1 * 7.0 * R / (5.0 * mur * g);
    EXPECT_NEAR(r.t_rolling_start / t1, 1.0, 1e-10);
    EXPECT_NEAR(r.t_rest / t2, 1.0, 1e-10);
    EXPECT_TRUE(r.at_rest);
}

TEST(RollingOde, TypeAInclineThreshold) {
    // At rest iff μ_r ≥ tan θ (impact_benchmarks.md); otherwise u̇ = (5/7)g(sin θ − μ_r cos θ).
    const double mur = 0.05, g = 9.81;
    const RollingAResult rest = rolling_type_a({0.01, 2500, 0.5, mur, std::atan(0.99 * mur), g, 0.0, 0.0, 1.0});
    EXPECT_TRUE(rest.at_rest);
    EXPECT_EQ(rest.u_end, 0.0);
    const double th = std::atan(1.01 * mur);
    const RollingAResult roll = rolling_type_a({0.01, 2500, 0.5, mur, th, g, 0.0, 0.0, 1.0});
    EXPECT_FALSE(roll.at_rest);
    EXPECT_NEAR(roll.u_end / (5.0 / 7.0 * g * (std::sin(th) - mur * std::cos(th))), 1.0, 1e-9);
}

TEST(RollingOde, TypeCElasticOscillationAndPlasticStop) {
    // Elastic: θ(t) = (ω0/ω_d)e^{−ηω_n t} sin ω_d t (damped oscillator, Ai et al. 2011 parameters).
    OdeSettings o;
    RollingCInput in{0.005, 2500, 1e9, 1e-3, 0.1, 0.3, 1e-3, 0.0};
    RollingCResult probe = rolling_type_c(in);
    o.sample_dt = 2.0 * pi / probe.omega_n / 40.0;
    const RollingCResult r = rolling_type_c(in, o);
    ASSERT_EQ(r.cap_events, 0);
    const double wn = r.omega_n, wd = wn * std::sqrt(1 - 0.09), amp = 1e-3 / wd;
    double err = 0.0;
    for (const Sample& s : r.samples) err = std::max(err, std::abs(s.overlap - amp * std::exp(-0.3 * wn * s.t) * std::sin(wd * s.t)));
    std::printf("type C elastic: max |θ − θ_exact|/amplitude = %.2e\n", err / amp);
    EXPECT_LT(err / amp, 1e-9);
    // Plastic, undamped: ½I_rω0² = ½M_max θ_y + M_max θ_p ⇒ θ_stop = θ_y/2 + I_rω0²/(2M_max), θ_y = M_max/k_r.
    in.damping_ratio = 0.0;
    in.omega0 = 20.0 * r.moment_cap / std::sqrt(r.k_r * r.I_r);
    const RollingCResult pl = rolling_type_c(in);
    EXPECT_GE(pl.cap_events, 1);
    const double th_y = pl.moment_cap / pl.k_r;
    EXPECT_NEAR(pl.theta_at_first_stop / (0.5 * th_y + pl.I_r * in.omega0 * in.omega0 / (2.0 * pl.moment_cap)), 1.0, 1e-9);
}

TEST(PullOff, DisplacementControlledCycles) {
    // Hysteretic JKR: W per cycle = 7.0922(w⁵R*⁴/E*²)^{1/3} (TN98; exact constant contact_laws),
    // pull-off 1.5πwR* at a0/4^{1/3}, break at δ_c with −(5/9)F_c. v1 and DMT: no hysteresis.
    const ContactPair p = pa6_pair();
    const double w = 0.05, R = p.r_star, E = p.e_star;
    const double dmax = 5.0 * std::abs(ct::jkr_critical_overlap(w, E, R));
    const PullOffResult h = pull_off_displacement_control(p, {NormalLaw::jkr_hysteretic, w, false, 1.0}, dmax);
    std::printf("pull-off hysteretic: W rel err %.2e\n", rel(h.dissipated_energy, ct::jkr_hysteresis_energy(w, E, R)));
    EXPECT_LT(rel(h.dissipated_energy, ct::jkr_hysteresis_energy(w, E, R)), 1e-12);
    EXPECT_LT(rel(h.pull_off_force, 1.5 * pi * w * R), 1e-13);
    EXPECT_EQ(h.separation_overlap, ct::jkr_critical_overlap(w, E, R));
    EXPECT_LT(rel(h.force_before_break, -5.0 / 9.0 * 1.5 * pi * w * R), 1e-12);
    const PullOffResult v1 = pull_off_displacement_control(p, {NormalLaw::jkr_edem_v1, w, false, 1.0}, dmax);
    EXPECT_LT(std::abs(v1.dissipated_energy), 1e-13 * std::abs(v1.loading_work));
    EXPECT_LT(rel(v1.pull_off_force, 1.5 * pi * w * R), 1e-13);
    const PullOffResult d = pull_off_displacement_control(p, {NormalLaw::dmt, w, false, 1.0}, dmax);
    EXPECT_LT(rel(d.pull_off_force, 2.0 * pi * w * R), 1e-14);
    EXPECT_LT(std::abs(d.dissipated_energy), 1e-13 * std::abs(d.loading_work) + 1e-30);
    EXPECT_EQ(d.separation_overlap, 0.0);
}

TEST(Benchmarks, CasesAreCompleteAndRun) {
    const auto cases = chung_ooi_cases();
    bool seen[9] = {};
    for (const BenchmarkCase& c : cases) {
        seen[c.chung_ooi_test] = true;
        EXPECT_FALSE(c.impacts.empty()) << c.name;
        EXPECT_FALSE(c.source.empty());
    }
    for (int k = 1; k <= 8; ++k) EXPECT_TRUE(seen[k]) << k;
    // test 1 through the reference
    const BenchmarkCase& c1 = cases.front();
    const ContactPair p = benchmark_pair(c1);
    const NormalImpactResult r = normal_impact(p, c1.model.normal, c1.impacts[0].normal_speed);
    EXPECT_LT(rel(r.contact_duration, hertz_impact(20.0, p.e_star, p.r_star, p.m_star).duration), 1e-8);
    const BenchmarkCase tn = thornton_ning_case();
    EXPECT_EQ(tn.model.normal.law, NormalLaw::jkr_hysteretic);
}
