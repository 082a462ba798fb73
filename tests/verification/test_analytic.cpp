// Unit tests of the analytic references (verification/analytic.hpp). Every reference number says
// where it comes from.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"

using namespace tabor::verification;
namespace ct = tabor::contact;
constexpr double pi = std::numbers::pi;

TEST(Analytic, HertzDurationConstantIsTheBetaFunctionIntegral) {
    // 2.9432 is quoted in the brief/Johnson (1985) §11.4. Independent check: Simpson quadrature of
    // 2∫_0^1 dx/√(1 − x^{5/2}) after x = 1 − t² (smooth integrand 4t/√(1 − (1 − t²)^{5/2})).
    const int n = 20000;
    auto f = [](double t) {
        if (t == 0.0) return 4.0 / std::sqrt(2.5);  // limit: 1 − (1−t²)^{5/2} ≈ 2.5 t²
        return 4.0 * t / std::sqrt(1.0 - std::pow(1.0 - t * t, 2.5));
    };
    double s = f(0.0) + f(1.0);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(double(k) / n);
    const double simpson = s / (3.0 * n);
    EXPECT_NEAR(hertz_duration_constant(), simpson, 1e-10);
    EXPECT_NEAR(hertz_duration_constant(), 2.9432, 1e-4);
}

TEST(Analytic, HertzImpactMatchesTheUsualFormulas) {
    // Chung–Ooi test 1 glass pair (impact_benchmarks.md): t_c ≈ 2.868 (m*²/(R*E*²v))^{1/5}.
    const double E = ct::effective_modulus(48e9, 0.2, 48e9, 0.2), R = 0.005, m = 0.5 * 4.0 / 3.0 * pi * 1e-6 * 2800, v = 20.0;
    const HertzImpact h = hertz_impact(v, E, R, m);
    EXPECT_NEAR(h.duration / (2.868 * std::pow(m * m / (R * E * E * v), 0.2)), 1.0, 1e-4);  // 2.868 is rounded
    EXPECT_NEAR(0.5 * m * v * v, 8.0 / 15.0 * E * std::sqrt(R) * std::pow(h.peak_overlap, 2.5), 1e-12 * m * v * v);
    EXPECT_NEAR(h.peak_force, ct::hertz_force(h.peak_overlap, E, R), 1e-12 * h.peak_force);
}

TEST(Analytic, EdemFirstOrderRestitution) {
    // Derived in analytic.cpp: e = √(1 − 2π|β|) + O(β²); for e_in → 1, 1 − e ≈ π|β| ≈ 1 − e_in.
    EXPECT_NEAR(edem_hertz_restitution_first_order(1.0), 1.0, 1e-15);
    const double e = edem_hertz_restitution_first_order(0.999);
    EXPECT_NEAR((1.0 - e) / (1.0 - 0.999), 1.0, 2e-3);
}

TEST(Analytic, JkrSpecialPointsAgreeWithContactLaws) {
    // Two independent codings of the same closed forms (PHYSICS_NOTES.md; Maugis 1992).
    for (double w : {0.01, 0.1, 1.0}) {
        const double E = 1.3e9, R = 7e-6;
        const JkrSpecialPoints j = jkr_special_points(w, E, R);
        EXPECT_NEAR(j.a0 / ct::jkr_zero_load_contact_radius(w, E, R), 1.0, 1e-14);
        EXPECT_NEAR(j.pull_off_force / ct::jkr_pull_off_force(w, R), 1.0, 1e-13);
        EXPECT_NEAR(j.a_pull_off / (j.a0 / std::cbrt(4.0)), 1.0, 1e-14);
        EXPECT_NEAR(j.a_first_touch / ct::jkr_first_touch_contact_radius(w, E, R), 1.0, 1e-14);
        EXPECT_NEAR(j.force_first_touch / (-8.0 / 9.0 * 1.5 * pi * w * R), 1.0, 1e-13);
        EXPECT_NEAR(j.critical_overlap / ct::jkr_critical_overlap(w, E, R), 1.0, 1e-13);
        EXPECT_NEAR(j.a_critical / ct::jkr_critical_contact_radius(w, E, R), 1.0, 1e-14);
        EXPECT_NEAR(j.force_critical / (-5.0 / 9.0 * 1.5 * pi * w * R), 1.0, 1e-13);
        EXPECT_NEAR(ct::jkr_force(j.a0, w, E, R), 0.0, 1e-12 * j.pull_off_force);
    }
}

TEST(Analytic, JkrCycleEnergyAndStickingVelocity) {
    // 7.09 quoted by Thornton & Ning (1998); exact π^{5/3}(6·2^{2/3} + 1)/10 in contact_laws.
    EXPECT_NEAR(jkr_cycle_energy_constant(), ct::jkr_hysteresis_constant(), 1e-13);
    EXPECT_NEAR(jkr_cycle_energy_constant() / 7.09, 1.0, 5e-4);
    const double w = 0.05, E = 1.0e9, R = 5e-6, m = 1e-12;
    EXPECT_NEAR(jkr_cycle_energy(w, E, R) / ct::jkr_hysteresis_energy(w, E, R), 1.0, 1e-13);
    const double vs = jkr_sticking_velocity(w, E, R, m);
    EXPECT_NEAR(0.5 * m * vs * vs / jkr_cycle_energy(w, E, R), 1.0, 1e-14);
    EXPECT_EQ(thornton_ning_restitution(0.9 * vs, vs), 0.0);
    EXPECT_NEAR(thornton_ning_restitution(2.0 * vs, vs), std::sqrt(0.75), 1e-15);
    EXPECT_NEAR(dmt_pull_off(w, R), 2.0 * pi * w * R, 1e-20);
}

TEST(Analytic, MaugisDugdaleSatisfiesItsEquationAndTheJkrLimit) {
    // At large λ the MD curve tends to JKR P̄ = Ā³ − √(6Ā³), Δ̄ = Ā² − (2/3)√(6Ā) (Maugis 1992),
    // with an O(1/λ) correction (the cohesive-zone width ∝ 1/λ).
    for (double A : {0.5, 1.0, 1.7}) {
        const double Pj = A * A * A - std::sqrt(6.0 * A * A * A), Dj = A * A - (2.0 / 3.0) * std::sqrt(6.0 * A);
        const MaugisPoint p1 = maugis_dugdale_point(1e3, A), p2 = maugis_dugdale_point(1e4, A);
        EXPECT_LT(std::abs(p2.P - Pj), 0.2 * std::abs(p1.P - Pj) + 1e-12);  // converging ~1/λ
        EXPECT_NEAR(p2.P, Pj, 2e-3);
        EXPECT_NEAR(p2.Delta, Dj, 2e-3);
        EXPECT_GT(p2.m, 1.0);
    }
}

TEST(Analytic, MaugisDugdalePullOffLimits) {
    // λ → 0: DMT, P̄_c = 2; λ → ∞: JKR, P̄_c = 1.5 (Maugis 1992 Fig. 4; Johnson & Greenwood 1997).
    EXPECT_NEAR(maugis_dugdale_pull_off(1e-4), 2.0, 2e-3);
    EXPECT_NEAR(maugis_dugdale_pull_off(1e-6), 2.0, 1e-4);
    EXPECT_NEAR(maugis_dugdale_pull_off(1e3), 1.5, 3e-3);
    EXPECT_NEAR(maugis_dugdale_pull_off(1e4), 1.5, 5e-4);
    // monotonic transition between the two
    double prev = 2.0;
    for (double l : {0.01, 0.1, 0.3, 1.0, 3.0, 10.0, 100.0}) {
        const double pc = maugis_dugdale_pull_off(l);
        EXPECT_LT(pc, prev + 1e-9) << l;
        EXPECT_GT(pc, 1.5 - 1e-9) << l;
        prev = pc;
    }
    // displacement-controlled jump-out at large λ → JKR Δ̄_c = −3·6^{-2/3} (PHYSICS_NOTES δ_c in Maugis units)
    EXPECT_NEAR(maugis_dugdale_min_approach(1e4).Delta, -3.0 * std::pow(6.0, -2.0 / 3.0), 3e-3);
}

TEST(Analytic, MaugisAtZeroRadiusIsTheLimitOfSmallRadius) {
    for (double l : {0.1, 1.0, 5.0}) {
        const MaugisPoint p0 = maugis_dugdale_point(l, 0.0), p1 = maugis_dugdale_point(l, 1e-7);
        EXPECT_NEAR(p0.P, p1.P, 1e-5);
        EXPECT_NEAR(p0.Delta, p1.Delta, 1e-5);
        EXPECT_NEAR(p0.c, p1.c, 1e-5);
    }
}

TEST(Analytic, ChungOoiGrossSliding) {
    const GrossSliding g = chung_ooi_gross_sliding(3.0, 1.0, 0.1, 0.9, 0.0025);
    EXPECT_DOUBLE_EQ(g.vt_out, 3.0 - 0.1 * 1.9);
    EXPECT_DOUBLE_EQ(g.omega_out, 5.0 * 0.1 * 1.9 / (2.0 * 0.0025));
}

TEST(Analytic, SavkoorBriggsAtZeroTangentialForceIsJkrAndHertz) {
    // T = 0: the balance is JKR's (contact_laws.hpp: F(a) = 4E*a³/(3R*) − √(8πwE*a³), an
    // independent coding of [JKR]); w = 0 in addition: Hertz, a³ = 3PR*/(4E*).
    const double E = ct::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35), G = ct::effective_shear_modulus(3.4e9, 0.35, 3.4e9, 0.35);
    const double R = 13.75e-6, w = 0.02;
    const AdhesivePatchCoefficients c = savkoor_briggs_coefficients(E, G);
    const double fc = ct::jkr_pull_off_force(w, R);
    for (double P_over_fc : {-0.99, -0.5, 0.0, 1.0, 10.0, 1000.0}) {
        const double P = P_over_fc * fc;
        const double a = adhesive_patch_contact_radius(P, 0.0, w, R, c);
        EXPECT_NEAR(ct::jkr_force(a, w, E, R) / fc, P_over_fc, 1e-10) << P_over_fc;
        // the stable branch: larger than the radius at pull-off, a0/4^{1/3} [JKR]
        EXPECT_GT(a, ct::jkr_zero_load_contact_radius(w, E, R) / std::cbrt(4.0)) << P_over_fc;
    }
    EXPECT_NEAR(adhesive_patch_contact_radius(0.0, 0.0, w, R, c) / ct::jkr_zero_load_contact_radius(w, E, R), 1.0, 1e-14);
    EXPECT_NEAR(adhesive_patch_contact_radius(1e-3, 0.0, 0.0, R, c) / std::cbrt(3.0 * 1e-3 * R / (4.0 * E)), 1.0, 1e-14);
    EXPECT_TRUE(std::isnan(adhesive_patch_contact_radius(-1.01 * fc, 0.0, w, R, c)));  // below the pull-off load
}

TEST(Analytic, SavkoorBriggsUnderTangentialForceIsTheirPublishedForm) {
    // [SB77], as Johnson writes it [J97 §2]: 4E*a³/(3R*) = P + 3πwR* + √(6πwR*P + (3πwR*)² − T²E*/(4G*)),
    // written out here apart from analytic.cpp's quadratic in coefficients.
    const double E = 1.3e9, G = 0.4e9, R = 7e-6, w = 0.05;
    const AdhesivePatchCoefficients c = savkoor_briggs_coefficients(E, G);
    const double fc = 1.5 * pi * w * R;
    for (double P_over_fc : {-0.9, 0.0, 2.0, 20.0}) {
        const double P = P_over_fc * fc;
        const double tc = adhesive_patch_peel_force(P, w, R, c);
        // the peel force where the root vanishes: T_c² = (4G*/E*)(6πwR*P + (3πwR*)²)
        EXPECT_NEAR(tc / std::sqrt(4.0 * G / E * (6.0 * pi * w * R * P + std::pow(3.0 * pi * w * R, 2))), 1.0, 1e-13);
        for (double t : {0.0, 0.3, 0.7, 0.99}) {
            const double T = t * tc;
            const double a = adhesive_patch_contact_radius(P, T, w, R, c);
            const double sb = P + 3.0 * pi * w * R + std::sqrt(6.0 * pi * w * R * P + std::pow(3.0 * pi * w * R, 2) - T * T * E / (4.0 * G));
            EXPECT_NEAR(4.0 * E * a * a * a / (3.0 * R) / sb, 1.0, 1e-12) << P_over_fc << " " << t;
        }
        EXPECT_TRUE(std::isnan(adhesive_patch_contact_radius(P, 1.001 * tc, w, R, c)));
    }
    // P = 0: T_c = 6πwR*√(G*/E*), and the radius just below it is a0/2^{1/3} (x = b'/2 at a zero
    // discriminant: half of a0³)
    const double a0 = ct::jkr_zero_load_contact_radius(w, E, R);
    EXPECT_NEAR(adhesive_patch_peel_force(0.0, w, R, c) / (6.0 * pi * w * R * std::sqrt(G / E)), 1.0, 1e-13);
    EXPECT_NEAR(adhesive_patch_contact_radius(0.0, (1.0 - 1e-12) * adhesive_patch_peel_force(0.0, w, R, c), w, R, c) / (a0 / std::cbrt(2.0)), 1.0, 1e-5);
    EXPECT_EQ(adhesive_patch_peel_force(-fc, w, R, c), 0.0);  // no tangential force is carried at the pull-off load
}
