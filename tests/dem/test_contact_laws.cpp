// Tests of the pure contact-law functions (tabor/laws/contact_laws.hpp).
//
// Reference numbers: every constant below says where it comes from. "PHYSICS_NOTES" is
// docs/contact_physics.md (standard JKR/DMT results, Johnson 1985 / Maugis 1992);
// "pa6 toml" is data/pa6_sls_powder.toml;
// "benchmarks" is data/impact_benchmarks.md.
// The high-precision reference for a(delta) is an independent __float128 bisection of the
// original (unscaled) equation, so this test needs -lquadmath.
#include "tabor/laws/contact_laws.hpp"

#include <gtest/gtest.h>
#include <quadmath.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

namespace tc = tabor::contact;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double eps = std::numeric_limits<double>::epsilon();
constexpr double inf = std::numeric_limits<double>::infinity();

double rel(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

// Golden-section minimiser on [lo, hi] (unimodal f); returns the abscissa.
double golden_min(const std::function<double(double)>& f, double lo, double hi) {
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int i = 0; i < 200 && hi - lo > 4.0 * eps * std::fabs(hi); ++i) {
        if (f1 < f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = f(x1); }
        else         { lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = f(x2); }
    }
    return 0.5 * (lo + hi);
}

// Bisection for a sign change of f on [lo, hi], to the last bit.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
    double flo = f(lo);
    for (int i = 0; i < 2000; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        const double fm = f(mid);
        if ((fm < 0.0) == (flo < 0.0)) { lo = mid; flo = fm; } else { hi = mid; }
    }
    return 0.5 * (lo + hi);
}

// Composite Simpson on [a, b] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int n) {
    const double h = (b - a) / n;
    double s = f(a) + f(b);
    for (int i = 1; i < n; ++i) s += f(a + i * h) * ((i % 2) ? 4.0 : 2.0);
    return s * h / 3.0;
}

// ---------------------------------------------------------------- __float128 reference for a(delta)
using Q = __float128;
// pi to quad precision (piq needs -fext-numeric-literals, which -std=c++20 disables).
const Q piq = strtoflt128("3.14159265358979323846264338327950288", nullptr);

// Stable-branch root of delta = a^2/R - sqrt(2 pi w a/E) for the given double inputs, solved in
// quad precision (113-bit) by bisection in x = sqrt(a): g(x) = x^4/R - c x - delta, which is
// increasing for x > x_c = (c R/4)^{1/3} (g'(x_c) = 0). Independent of the library's algebra.
Q ref_contact_radius(double delta_d, double w_d, double E_d, double R_d) {
    const Q delta = delta_d, w = w_d, E = E_d, R = R_d;
    const Q c = sqrtq(2 * piq * w / E);
    const Q xc = cbrtq(c * R / 4);
    auto g = [&](Q x) { return x * x * x * x / R - c * x - delta; };
    Q lo = xc, hi = 2 * xc;
    while (g(hi) < 0) { lo = hi; hi *= 2; }
    for (int i = 0; i < 400; ++i) {
        const Q mid = (lo + hi) / 2;
        if (mid <= lo || mid >= hi) break;
        if (g(mid) < 0) lo = mid; else hi = mid;
    }
    const Q x = (lo + hi) / 2;
    return x * x;
}

// Condition number |delta/a * da/d delta| of the stable branch at a (quad precision).
Q ref_condition(Q a, double delta_d, double w_d, double E_d, double R_d) {
    const Q w = w_d, E = E_d, R = R_d, delta = delta_d;
    const Q ddelta_da = 2 * a / R - sqrtq(2 * piq * w / (E * a)) / 2;
    return fabsq(delta / (a * ddelta_da));
}

struct Params { const char* name; double w, E, R; };

// Effective properties of the PA6 powder (pa6 toml: E = 3.4 GPa, nu = 0.35, d50 = 55 um,
// Rumpf estimate Gamma = 2e-3 J/m^2 in EDEM's convention -> w = 4e-3; calibration range
// Gamma 1e-5 ... 1e-2).
const double pa6_E = tc::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35);
const double pa6_R = tc::effective_radius(27.5e-6, 27.5e-6);

std::vector<Params> parameter_sets() {
    return {
        {"unit", 1.0, 1.0, 1.0},
        {"pa6 Rumpf", tc::work_of_adhesion_from_edem_interfacial_energy(2e-3), pa6_E, pa6_R},
        {"pa6 low", tc::work_of_adhesion_from_edem_interfacial_energy(1e-5), pa6_E, pa6_R},
        {"pa6 high", tc::work_of_adhesion_from_edem_interfacial_energy(1e-2), pa6_E, pa6_R},
        {"pa6-Al wall", 4e-3, tc::effective_modulus(3.4e9, 0.35, 69e9, 0.33), tc::effective_radius(27.5e-6, inf)},
        {"glass mm", 0.1, 25e9, 5e-3},
        {"near Hertz", 1e-12, 1e10, 1e-3},
        {"soft sticky", 50.0, 1e5, 2e-2},
    };
}

}  // namespace

// =============================================================================== effective props

TEST(EffectiveProperties, SymmetricAndRigidLimits) {
    const double E1 = 3.4e9, n1 = 0.35, E2 = 69e9, n2 = 0.33;
    EXPECT_EQ(tc::effective_modulus(E1, n1, E2, n2), tc::effective_modulus(E2, n2, E1, n1));
    EXPECT_EQ(tc::effective_shear_modulus(E1, n1, E2, n2), tc::effective_shear_modulus(E2, n2, E1, n1));
    EXPECT_EQ(tc::effective_radius(1e-5, 3e-5), tc::effective_radius(3e-5, 1e-5));
    EXPECT_EQ(tc::effective_mass(2.0, 5.0), tc::effective_mass(5.0, 2.0));
    // Rigid partner: E* = E1/(1 - nu1^2), G* = E1/(2(2 - nu1)(1 + nu1)).
    EXPECT_NEAR(rel(tc::effective_modulus(E1, n1, inf, 0.3), E1 / (1 - n1 * n1)), 0.0, 4 * eps);
    EXPECT_NEAR(rel(tc::effective_modulus(inf, 0.3, E1, n1), E1 / (1 - n1 * n1)), 0.0, 4 * eps);
    EXPECT_NEAR(rel(tc::effective_shear_modulus(E1, n1, inf, 0.3), E1 / (2 * (2 - n1) * (1 + n1))), 0.0, 4 * eps);
    EXPECT_EQ(tc::effective_radius(1e-5, inf), 1e-5);
    EXPECT_EQ(tc::effective_radius(inf, 1e-5), 1e-5);
    EXPECT_EQ(tc::effective_mass(3e-9, inf), 3e-9);
    // Identical bodies: E* = E/(2(1 - nu^2)), R* = R/2, m* = m/2 (Chung-Ooi glass: E* = 25 GPa exactly,
    // 48e9/(2*0.96) = 25e9, by hand).
    EXPECT_NEAR(rel(tc::effective_modulus(48e9, 0.2, 48e9, 0.2), 25e9), 0.0, 4 * eps);
    EXPECT_NEAR(rel(tc::effective_radius(0.01, 0.01), 0.005), 0.0, 2 * eps);
    EXPECT_NEAR(rel(tc::effective_mass(1.0, 1.0), 0.5), 0.0, 2 * eps);
    // G* of two identical bodies = G/(2(2 - nu)); 1/G* = sum (2 - nu_i)/G_i (Mindlin/EDEM).
    const double G1 = tc::shear_modulus(E1, n1);
    EXPECT_NEAR(rel(tc::effective_shear_modulus(E1, n1, E1, n1), G1 / (2 * (2 - n1))), 0.0, 4 * eps);
    EXPECT_NEAR(rel(tc::shear_modulus(2.6e9, 0.3), 1e9), 0.0, 2 * eps);  // 2.6e9/2.6, by hand
}

TEST(TimeStep, RayleighSpotValue) {
    // PA6 d10 particle (pa6 toml): R = 12.5e-6 m, rho = 1140, E = 3.4e9, nu = 0.35. By hand:
    //   G = 3.4e9/2.7 = 1.259259259e9 Pa; sqrt(rho/G) = sqrt(9.0529412e-7) = 9.5146945e-4 s/m;
    //   pi R = 3.9269908e-5 m; numerator = 3.7364118e-8 s;
    //   denominator = 0.1631*0.35 + 0.8766 = 0.057085 + 0.8766 = 0.933685;
    //   dt_R = 3.7364118e-8 / 0.933685 = 4.0017905e-8 s.
    EXPECT_NEAR(tc::rayleigh_time_step(12.5e-6, 1140.0, 3.4e9, 0.35), 4.0017905e-8, 1e-14);
    // Scaling: dt_R is linear in R.
    EXPECT_NEAR(rel(tc::rayleigh_time_step(25e-6, 1140.0, 3.4e9, 0.35),
                    2 * tc::rayleigh_time_step(12.5e-6, 1140.0, 3.4e9, 0.35)), 0.0, 4 * eps);
}

// =============================================================================== Hertz-Mindlin

TEST(Hertz, ForceRadiusStiffness) {
    const double E = 25e9, R = 5e-3;
    EXPECT_EQ(tc::hertz_force(0.0, E, R), 0.0);
    EXPECT_EQ(tc::hertz_force(-1e-6, E, R), 0.0);
    EXPECT_EQ(tc::hertz_contact_radius(-1e-6, R), 0.0);
    const double d = 1e-5;
    EXPECT_NEAR(rel(tc::hertz_force(d, E, R), 4.0 / 3.0 * E * std::sqrt(R) * std::pow(d, 1.5)), 0.0, 4 * eps);
    const double a = tc::hertz_contact_radius(d, R);
    EXPECT_NEAR(rel(a, std::sqrt(R * d)), 0.0, 2 * eps);
    // S_n = dF/d delta: compare 2 E* a with a central difference of hertz_force.
    const double h = 1e-4 * d;
    const double dFdd = (tc::hertz_force(d + h, E, R) - tc::hertz_force(d - h, E, R)) / (2 * h);
    EXPECT_NEAR(rel(tc::normal_contact_stiffness(a, E), dFdd), 0.0, 1e-8);
    EXPECT_DOUBLE_EQ(tc::tangential_contact_stiffness(a, 1e9), 8e9 * a);
    // DMT with w = 0 and JKR with w = 0 are Hertz.
    EXPECT_EQ(tc::dmt_force(d, 0.0, E, R), tc::hertz_force(d, E, R));
    EXPECT_NEAR(rel(tc::jkr_force(a, 0.0, E, R), tc::hertz_force(d, E, R)), 0.0, 8 * eps);
}

TEST(Hertz, ChungOoiTest1PeakOverlapFromEnergyBalance) {
    // benchmarks, test 1 (glass): two identical spheres R = 0.010 m, +-10 m/s (v_rel = 20 m/s),
    // E = 48 GPa, nu = 0.20, rho = 2800 kg/m^3.
    const double R = 0.010, E = 48e9, nu = 0.2, rho = 2800.0, v = 20.0;
    const double m = rho * 4.0 / 3.0 * pi * R * R * R;
    const double ms = tc::effective_mass(m, m), Es = tc::effective_modulus(E, nu, E, nu);
    const double Rs = tc::effective_radius(R, R);
    // benchmarks closed form: alpha = (15 m* v^2 / (16 E* sqrt R*))^{2/5}
    const double alpha = std::pow(15.0 * ms * v * v / (16.0 * Es * std::sqrt(Rs)), 0.4);
    // Energy balance by quadrature: int_0^alpha F d delta, with delta = alpha t^2 so the integrand
    // 2 alpha t F(alpha t^2) ~ t^4 is smooth (Simpson error ~1e-15 at n = 2000).
    const double work = simpson([&](double t) { return 2.0 * alpha * t * tc::hertz_force(alpha * t * t, Es, Rs); },
                                0.0, 1.0, 2000);
    const double kinetic = 0.5 * ms * v * v;
    EXPECT_NEAR(rel(work, kinetic), 0.0, 1e-12);
    // Values for the record, computed by hand from the formulas above (python, double):
    //   m = 0.0117286126 kg, m* = 0.0058643063 kg, E* = 25 GPa, R* = 0.005 m,
    //   alpha = 2.74112702e-4 m, P = 4/3 E* sqrt(R*) alpha^{3/2} = 10696.889 N.
    EXPECT_NEAR(alpha, 2.74112702e-4, 1e-12);
    EXPECT_NEAR(tc::hertz_force(alpha, Es, Rs), 10696.889, 1e-3);
    // The force at alpha is the maximum: dF/d delta > 0, and the overlap with more energy grows.
    EXPECT_GT(tc::hertz_force(alpha * 1.001, Es, Rs), tc::hertz_force(alpha, Es, Rs));
}

TEST(Damping, EdemBeta) {
    EXPECT_EQ(tc::edem_damping_beta(1.0), 0.0);
    EXPECT_EQ(tc::edem_damping_beta(0.0), -1.0);
    // e = 0.5 (pa6 toml restitution): ln 0.5 = -0.6931472, sqrt(0.4804530 + 9.8696044) = 3.2171500,
    // beta = -0.2154538 (by hand; double: -0.2154537619662468).
    EXPECT_NEAR(tc::edem_damping_beta(0.5), -0.2154537619662468, 1e-15);
    double prev = -1.0;
    for (int i = 1; i <= 1000; ++i) {
        const double b = tc::edem_damping_beta(i / 1000.0);
        EXPECT_GT(b, prev) << "e = " << i / 1000.0;
        EXPECT_LE(b, 0.0);
        prev = b;
    }
    EXPECT_GT(tc::edem_damping_beta(1e-300), -1.0);
    // c = -2 sqrt(5/6) beta sqrt(S m*) >= 0, 0 for e = 1.
    const double S = 1e4, ms = 2e-10;
    EXPECT_EQ(tc::edem_damping_coefficient(1.0, S, ms), 0.0);
    EXPECT_NEAR(rel(tc::edem_damping_coefficient(0.5, S, ms),
                    2.0 * std::sqrt(5.0 / 6.0) * 0.2154537619662468 * std::sqrt(S * ms)), 0.0, 8 * eps);
    EXPECT_GT(tc::edem_damping_coefficient(0.2, S, ms), tc::edem_damping_coefficient(0.5, S, ms));
}

TEST(Rolling, TypeCStiffness) {
    // k_r = 2.25 k_n mu_r^2 R_r^2 (Ai et al. 2011): 2.25 * 1e4 * 0.01 * 1e-10 = 2.25e-8, by hand.
    EXPECT_NEAR(rel(tc::rolling_stiffness_type_c(1e4, 0.1, 1e-5), 2.25e-8), 0.0, 8 * eps);
}

// =============================================================================== JKR characteristic points

TEST(JKR, PullOffIsTheMinimumOfTheForce) {
    for (const auto& p : parameter_sets()) {
        SCOPED_TRACE(p.name);
        const double Fc = tc::jkr_pull_off_force(p.w, p.R);
        EXPECT_NEAR(rel(Fc, 1.5 * pi * p.w * p.R), 0.0, 2 * eps);  // PHYSICS_NOTES / JKR 1971
        const double a0 = tc::jkr_zero_load_contact_radius(p.w, p.E, p.R);
        auto F = [&](double a) { return tc::jkr_force(a, p.w, p.E, p.R); };
        const double amin = golden_min(F, 0.0, a0);
        // The minimum value is flat to first order, so it is found to ~eps; its location only to
        // ~sqrt(eps). PHYSICS_NOTES: minimum -F_c at a = a0/4^{1/3}.
        EXPECT_NEAR(rel(F(amin), -Fc), 0.0, 1e-13);
        EXPECT_NEAR(rel(amin, a0 / std::cbrt(4.0)), 0.0, 1e-6);
        // Location to full precision from dF/da = 4E* a^2/R* - (3/2) sqrt(8 pi w E* a) = 0.
        auto dF = [&](double a) { return 4 * p.E * a * a / p.R - 1.5 * std::sqrt(8 * pi * p.w * p.E * a); };
        EXPECT_NEAR(rel(bisect(dF, 0.1 * a0, a0), a0 / std::cbrt(4.0)), 0.0, 1e-14);
    }
}

TEST(JKR, ZeroLoadFirstTouchAndTurningPoint) {
    for (const auto& p : parameter_sets()) {
        SCOPED_TRACE(p.name);
        const double Fc = tc::jkr_pull_off_force(p.w, p.R);
        const double dc = tc::jkr_critical_overlap(p.w, p.E, p.R);
        const double a0 = tc::jkr_zero_load_contact_radius(p.w, p.E, p.R);
        // Zero load (PHYSICS_NOTES): a0^3 = 9 pi w R*^2/(2E*), F(a0) = 0, delta(a0) = a0^2/(3R*).
        EXPECT_NEAR(rel(a0, std::cbrt(9 * pi * p.w * p.R * p.R / (2 * p.E))), 0.0, 4 * eps);
        EXPECT_NEAR(tc::jkr_force(a0, p.w, p.E, p.R) / Fc, 0.0, 1e-14);
        EXPECT_NEAR(rel(tc::jkr_overlap(a0, p.w, p.E, p.R), a0 * a0 / (3 * p.R)), 0.0, 1e-14);
        // First touch (PHYSICS_NOTES): delta = 0 at a^3 = 2 pi w R*^2/E*, F = -(8/9) F_c.
        const double a1 = tc::jkr_first_touch_contact_radius(p.w, p.E, p.R);
        EXPECT_NEAR(tc::jkr_overlap(a1, p.w, p.E, p.R) / dc, 0.0, 1e-14);
        EXPECT_NEAR(rel(tc::jkr_force(a1, p.w, p.E, p.R), -8.0 / 9.0 * Fc), 0.0, 1e-14);
        EXPECT_NEAR(rel(tc::jkr_contact_radius(0.0, p.w, p.E, p.R), a1), 0.0, 1e-14);
        // Turning point of delta(a) (PHYSICS_NOTES): the minimum of delta(a) is delta_c, at
        // a_c = a0/6^{2/3}, with F = -(5/9) F_c; also delta_c = -a0^2/(2 6^{1/3} R*) (Maugis 1992, the JKR limit).
        auto d = [&](double a) { return tc::jkr_overlap(a, p.w, p.E, p.R); };
        EXPECT_NEAR(rel(d(golden_min(d, 0.0, a0)), dc), 0.0, 1e-13);
        auto dd = [&](double a) { return 2 * a / p.R - 0.5 * std::sqrt(2 * pi * p.w / (p.E * a)); };
        const double ac_num = bisect(dd, 0.01 * a0, a0);
        const double ac = tc::jkr_critical_contact_radius(p.w, p.E, p.R);
        EXPECT_NEAR(rel(ac_num, ac), 0.0, 1e-14);
        EXPECT_NEAR(rel(ac, a0 / std::pow(6.0, 2.0 / 3.0)), 0.0, 4 * eps);
        EXPECT_NEAR(rel(d(ac), dc), 0.0, 1e-14);
        EXPECT_NEAR(rel(dc, -0.75 * std::cbrt(pi * pi * p.w * p.w * p.R / (p.E * p.E))), 0.0, 4 * eps);
        EXPECT_NEAR(rel(dc, -a0 * a0 / (2 * std::cbrt(6.0) * p.R)), 0.0, 4 * eps);
        EXPECT_NEAR(rel(tc::jkr_force(ac, p.w, p.E, p.R), -5.0 / 9.0 * Fc), 0.0, 1e-14);
        EXPECT_LT(dc, 0.0);
    }
    EXPECT_EQ(tc::jkr_critical_overlap(0.0, 1e9, 1e-5), 0.0);
}

TEST(JKR, MaugisDimensionlessForm) {
    // PHYSICS_NOTES (Maugis 1992): with K = 4E*/3, A = a/(pi w R*^2/K)^{1/3},
    // Delta = delta/(pi^2 w^2 R*/K^2)^{1/3}, P = F/(pi w R*): P = A^3 - sqrt(6 A^3), Delta = A^2 - (2/3) sqrt(6 A).
    for (const auto& p : parameter_sets()) {
        SCOPED_TRACE(p.name);
        const double K = 4 * p.E / 3;
        const double sa = std::cbrt(pi * p.w * p.R * p.R / K), sd = std::cbrt(pi * pi * p.w * p.w * p.R / (K * K));
        for (double A : {0.05, 0.3, 1.0, 1.3, 2.0, 5.0}) {
            const double P = A * A * A - std::sqrt(6 * A * A * A), Dl = A * A - 2.0 / 3.0 * std::sqrt(6 * A);
            EXPECT_NEAR(tc::jkr_force(A * sa, p.w, p.E, p.R) / (pi * p.w * p.R), P, 1e-13 * (1 + std::fabs(P)));
            EXPECT_NEAR(tc::jkr_overlap(A * sa, p.w, p.E, p.R) / sd, Dl, 1e-13 * (1 + std::fabs(Dl)));
        }
    }
}

TEST(JKR, EdemFactorOfTwo) {
    // pa6 toml [convention]: EDEM's law with interfacial energy Gamma,
    //   F = -4 sqrt(pi Gamma E*) a^{3/2} + 4 E* a^3/(3 R*),  delta = a^2/R* - sqrt(4 pi Gamma a/E*),
    // is JKR with w = 2 Gamma; pull-off 1.5 pi w R* = 3 pi Gamma R*.
    const double E = pa6_E, R = pa6_R;
    for (double Gamma : {1e-5, 2e-3, 4e-3, 1e-2}) {
        SCOPED_TRACE(Gamma);
        const double w = tc::work_of_adhesion_from_edem_interfacial_energy(Gamma);
        EXPECT_EQ(tc::edem_interfacial_energy_from_work_of_adhesion(w), Gamma);
        auto F_edem = [&](double a) { return -4 * std::sqrt(pi * Gamma * E) * std::pow(a, 1.5) + 4 * E * a * a * a / (3 * R); };
        auto d_edem = [&](double a) { return a * a / R - std::sqrt(4 * pi * Gamma * a / E); };
        const double a0 = tc::jkr_zero_load_contact_radius(w, E, R);
        const double Fc = tc::jkr_pull_off_force(w, R), dc = tc::jkr_critical_overlap(w, E, R);
        for (double f : {0.1, 0.4, 0.63, 0.8, 1.0, 1.7, 10.0}) {
            const double a = f * a0;
            // Scaled by F_c and |delta_c| (not relative: F(a0) = 0 and delta(a_1) = 0 are in the set).
            EXPECT_NEAR((tc::jkr_force(a, w, E, R) - F_edem(a)) / Fc, 0.0, 1e-13 * (1 + std::fabs(F_edem(a)) / Fc));
            EXPECT_NEAR((tc::jkr_overlap(a, w, E, R) - d_edem(a)) / dc, 0.0, 1e-13 * (1 + std::fabs(d_edem(a) / dc)));
        }
        const double Fmin = F_edem(golden_min(F_edem, 0.0, a0));
        EXPECT_NEAR(rel(-Fmin, 3 * pi * Gamma * R), 0.0, 1e-13);
        EXPECT_NEAR(rel(tc::jkr_pull_off_force(w, R), 3 * pi * Gamma * R), 0.0, 2 * eps);
        // Feeding Gamma as if it were w would halve the pull-off: make that mistake visible.
        EXPECT_NEAR(tc::jkr_pull_off_force(Gamma, R) / tc::jkr_pull_off_force(w, R), 0.5, 1e-15);
    }
}

TEST(DMT, ForceAndPullOff) {
    const double w = 4e-3, E = pa6_E, R = pa6_R;
    // DMT pull-off 2 pi w R* (Derjaguin-Muller-Toporov 1975; PHYSICS_NOTES).
    EXPECT_NEAR(rel(tc::dmt_pull_off_force(w, R), 2 * pi * w * R), 0.0, 2 * eps);
    EXPECT_EQ(tc::dmt_force(0.0, w, E, R), 0.0);
    EXPECT_EQ(tc::dmt_force(-1e-9, w, E, R), 0.0);
    // Just inside contact the force is the pull-off tension; it is the minimum over delta > 0.
    EXPECT_NEAR(rel(tc::dmt_force(1e-300, w, E, R), -tc::dmt_pull_off_force(w, R)), 0.0, 2 * eps);
    for (double d : {1e-12, 1e-10, 1e-9, 1e-8})
        EXPECT_GT(tc::dmt_force(d, w, E, R), -tc::dmt_pull_off_force(w, R));
    // Maugis units (PHYSICS_NOTES): P = A^3 - 2 with delta = a^2/R*.
    const double K = 4 * E / 3, sa = std::cbrt(pi * w * R * R / K);
    for (double A : {0.5, 1.0, 2.0}) {
        const double a = A * sa;
        EXPECT_NEAR(tc::dmt_force(a * a / R, w, E, R) / (pi * w * R), A * A * A - 2.0, 1e-13);
    }
}

// =============================================================================== JKR hysteresis

TEST(JKR, HysteresisEnergyOfTheDisplacementControlledCycle) {
    // The cycle (Thornton & Ning 1998; PHYSICS_NOTES; benchmarks): approach with no force for
    // delta < 0; contact forms at delta = 0 and the force jumps (at constant delta, no work) to
    // -(8/9) F_c; loading to delta_max and unloading follow the same JKR curve; past delta = 0
    // the contact is stretched to delta_c where the force jumps from -(5/9) F_c to 0 (no work).
    // Net work put into the contact over the closed cycle:
    //   W = oint F d delta = int_0^{delta_max} F + int_{delta_max}^{delta_c} F = int_{delta_c}^0 (-F) d delta.
    // Reference constant: 7.09 quoted by Thornton & Ning 1998 (and PHYSICS_NOTES / benchmarks);
    // the library returns the exact closed form pi^{5/3}(6 2^{2/3}+1)/10 = 7.0921959718639...
    // (independently integrated with mpmath at 30 digits: 7.09219597186395882714695).
    EXPECT_NEAR(tc::jkr_hysteresis_constant(), 7.09219597186395882714695, 1e-14);
    EXPECT_NEAR(tc::jkr_hysteresis_constant(), 7.09, 0.005);  // agrees with the 3 quoted digits
    for (const auto& p : parameter_sets()) {
        SCOPED_TRACE(p.name);
        const double dc = tc::jkr_critical_overlap(p.w, p.E, p.R);
        const double W = tc::jkr_hysteresis_energy(p.w, p.E, p.R);
        EXPECT_NEAR(rel(W, 7.09219597186395882714695 * std::cbrt(std::pow(p.w, 5) * std::pow(p.R, 4) / (p.E * p.E))), 0.0, 1e-14);
        auto F_of_delta = [&](double d) { return tc::jkr_force(tc::jkr_contact_radius(d, p.w, p.E, p.R), p.w, p.E, p.R); };
        // (i) literal closed-cycle sum in delta, through jkr_contact_radius. delta_max = 2|delta_c|.
        // The square-root singularity of a(delta) at delta_c is removed by delta = delta_c + s^2.
        const double dmax = 2 * std::fabs(dc);
        const double load = simpson([&](double t) { return dmax * F_of_delta(dmax * t); }, 0.0, 1.0, 2000);
        const double unload_to_0 = -load;  // same curve back to delta = 0
        const double L = std::sqrt(-dc);
        const double stretch = -simpson([&](double s) { return 2 * s * F_of_delta(dc + s * s); }, 0.0, L, 2000);
        // (int_0^{delta_c} F d delta = -int_{delta_c}^0 F d delta; here in s from 0 to sqrt(|delta_c|))
        const double cycle = load + unload_to_0 + stretch;
        EXPECT_NEAR(rel(cycle, W), 0.0, 1e-10);
        // (ii) parametrised by a on [a_c, a_1]: W = -int F(a) delta'(a) da (analytic delta').
        const double ac = tc::jkr_critical_contact_radius(p.w, p.E, p.R);
        const double a1 = tc::jkr_first_touch_contact_radius(p.w, p.E, p.R);
        const double Wa = -simpson([&](double a) {
            return tc::jkr_force(a, p.w, p.E, p.R) * (2 * a / p.R - 0.5 * std::sqrt(2 * pi * p.w / (p.E * a)));
        }, ac, a1, 2000);
        EXPECT_NEAR(rel(Wa, W), 0.0, 1e-12);
    }
}

// =============================================================================== JKR a(delta)

TEST(JKRContactRadius, DomainAndLimits) {
    const double w = 4e-3, E = pa6_E, R = pa6_R;
    const double dc = tc::jkr_critical_overlap(w, E, R);
    EXPECT_TRUE(std::isnan(tc::jkr_contact_radius(std::nextafter(dc, -inf), w, E, R)));
    EXPECT_TRUE(std::isnan(tc::jkr_contact_radius(2 * dc, w, E, R)));
    EXPECT_TRUE(std::isnan(tc::jkr_contact_radius(std::nan(""), w, E, R)));
    // At the (rounded) bound the radius is the turning-point radius to ~sqrt(eps): the exact root
    // for the double delta_c differs from a_c by O(sqrt(rounding of delta_c)).
    EXPECT_NEAR(rel(tc::jkr_contact_radius(dc, w, E, R), tc::jkr_critical_contact_radius(w, E, R)), 0.0, 1e-7);
    // w = 0: exactly Hertz.
    for (double d : {-1e-6, 0.0, 1e-12, 1e-7, 1e-3}) EXPECT_EQ(tc::jkr_contact_radius(d, 0.0, E, R), tc::hertz_contact_radius(d, R));
    // w -> 0: tends to Hertz (relative correction ~ (|delta_c|/delta)^{3/4}).
    for (double wt : {1e-20, 1e-40, 1e-100, 1e-300, 5e-324}) {
        const double d = 1e-7;
        EXPECT_NEAR(rel(tc::jkr_contact_radius(d, wt, E, R), std::sqrt(R * d)), 0.0, 1e-5) << wt;
        EXPECT_EQ(tc::jkr_contact_radius(0.0, wt, E, R) > 0.0, true);
    }
    // Very large overlaps (Hertz-dominated; D up to ~1e23 exercises the series branch) stay finite.
    for (double d : {1e-3, 1.0, 1e10}) {
        const double a = tc::jkr_contact_radius(d, w, E, R);
        const double aref = static_cast<double>(ref_contact_radius(d, w, E, R));
        EXPECT_NEAR(rel(a, aref), 0.0, 1e-12) << d;
    }
}

TEST(JKRContactRadius, AccuracyAgainstQuadReference) {
    // (1) forward error vs the __float128 root for the SAME double delta:
    //     rel <= 1e-12 for r = (delta - delta_c)/|delta_c| in [1e-6, 1e12] (log sweep),
    //     rel <= 1e-12 + 4 eps cond for r in [1e-14, 1e-6], cond = |delta/a da/d delta|;
    // (2) backward error |jkr_overlap(a(delta)) - delta| <= 1e-13 max(|delta|, |delta_c|) everywhere;
    // plus a dense linear sweep through delta in [delta_c, 3|delta_c|] (the sign change of delta).
    double max_far = 0.0, max_near_ratio = 0.0, max_near = 0.0, max_back = 0.0, max_lin = 0.0;
    for (const auto& p : parameter_sets()) {
        SCOPED_TRACE(p.name);
        const double dc = tc::jkr_critical_overlap(p.w, p.E, p.R);
        std::vector<double> deltas;
        // Required range is r <= 1e6; the sweep goes on to 1e12 so that the large-D series branch
        // of the resolvent cubic (D > 1e7, i.e. r > ~2e7) is covered with the same bound.
        const int n = 1560;
        for (int i = 0; i <= n; ++i) {
            const double r = std::pow(10.0, -14.0 + 26.0 * i / n);  // 1e-14 ... 1e12
            deltas.push_back(dc + r * std::fabs(dc));
        }
        std::vector<double> lin;
        for (int i = 0; i <= 4000; ++i) lin.push_back(dc + (4.0 * std::fabs(dc)) * i / 4000.0);
        lin.push_back(0.0);
        lin.push_back(-0.0);
        for (double d : deltas) {
            const double a = tc::jkr_contact_radius(d, p.w, p.E, p.R);
            const Q aq = ref_contact_radius(d, p.w, p.E, p.R);
            const double e = static_cast<double>(fabsq((Q)a - aq) / aq);
            const double r = (d - dc) / std::fabs(dc);
            const double cond = static_cast<double>(ref_condition(aq, d, p.w, p.E, p.R));
            if (r >= 1e-6) {
                EXPECT_LE(e, 1e-12) << "delta = " << d << " r = " << r;
                max_far = std::max(max_far, e);
            } else {
                const double bound = 1e-12 + 4 * eps * cond;
                EXPECT_LE(e, bound) << "delta = " << d << " r = " << r << " cond = " << cond;
                max_near = std::max(max_near, e);
                max_near_ratio = std::max(max_near_ratio, e / (eps * std::max(cond, 1.0)));
            }
            const double back = std::fabs(tc::jkr_overlap(a, p.w, p.E, p.R) - d) / std::max(std::fabs(d), std::fabs(dc));
            EXPECT_LE(back, 1e-13) << "delta = " << d;
            max_back = std::max(max_back, back);
        }
        for (double d : lin) {
            const double a = tc::jkr_contact_radius(d, p.w, p.E, p.R);
            const Q aq = ref_contact_radius(d, p.w, p.E, p.R);
            const double e = static_cast<double>(fabsq((Q)a - aq) / aq);
            const double r = (d - dc) / std::fabs(dc);
            const double cond = static_cast<double>(ref_condition(aq, d, p.w, p.E, p.R));
            EXPECT_LE(e, r >= 1e-6 ? 1e-12 : 1e-12 + 4 * eps * cond) << "delta = " << d;
            if (r >= 1e-6) max_lin = std::max(max_lin, e);
            const double back = std::fabs(tc::jkr_overlap(a, p.w, p.E, p.R) - d) / std::max(std::fabs(d), std::fabs(dc));
            EXPECT_LE(back, 1e-13) << "delta = " << d;
            max_back = std::max(max_back, back);
        }
    }
    std::printf("  a(delta): max rel err r>=1e-6: %.3e; linear sweep: %.3e; r<1e-6: %.3e "
                "(max err/(eps*cond) = %.3e); max backward err: %.3e\n",
                max_far, max_lin, max_near, max_near_ratio, max_back);
}

// The force loop's warm start: Newton on s⁴/R* − c s − δ from the previous step's √a. Against the
// same __float128 root: relative error of a ≤ 1e-12 wherever it returns a value, from guesses 1 %
// and 30 % off on either side (a DEM step moves √a by ~1e-3 or less); NaN — so that the caller
// falls back to the closed form — when the guess or the root lies at the turning point.
TEST(JKRContactRadius, NewtonWarmStartAgainstQuadReference) {
    double max_e = 0.0;
    int returned = 0, refused = 0;
    for (const auto& p : parameter_sets()) {
        SCOPED_TRACE(p.name);
        const double dc = tc::jkr_critical_overlap(p.w, p.E, p.R);
        const double c = std::sqrt(2.0 * std::numbers::pi * p.w / p.E);
        for (int i = 0; i <= 400; ++i) {
            const double r = std::pow(10.0, -3.0 + 9.0 * i / 400);  // (δ − δ_c)/|δ_c| from 1e-3 to 1e6
            const double d = dc + r * std::fabs(dc);
            const double aq = static_cast<double>(ref_contact_radius(d, p.w, p.E, p.R));
            for (double f : {0.7, 0.99, 1.01, 1.3}) {
                const double s = tc::jkr_sqrt_radius_newton(d, c, p.R, f * std::sqrt(aq));
                if (std::isnan(s)) {
                    ++refused;
                    // a DEM-like guess (1 % off) away from the turning point is never refused
                    EXPECT_FALSE(r >= 0.1 && std::abs(f - 1.0) < 0.02) << "r = " << r << " guess factor " << f;
                    continue;
                }
                ++returned;
                const double e = std::abs(s * s - aq) / aq;
                EXPECT_LE(e, 1e-12) << "r = " << r << " guess factor " << f;
                max_e = std::max(max_e, e);
            }
            // the force from √a is the library's force of a
            const double s = std::sqrt(aq);
            EXPECT_NEAR(tc::jkr_force_from_sqrt_radius(s, c, p.E, p.R), tc::jkr_force(aq, p.w, p.E, p.R),
                        1e-12 * std::max(std::abs(tc::jkr_force(aq, p.w, p.E, p.R)), tc::jkr_pull_off_force(p.w, p.R)));
        }
        // at the turning point (s_c³ = cR*/4) Newton refuses, and below it (unstable branch) too
        const double sc = std::cbrt(c * p.R / 4.0);
        EXPECT_TRUE(std::isnan(tc::jkr_sqrt_radius_newton(dc, c, p.R, sc)));
        EXPECT_TRUE(std::isnan(tc::jkr_sqrt_radius_newton(0.5 * std::fabs(dc), c, p.R, 0.9 * sc)));
    }
    std::printf("Newton warm start: max relative error of a %.2e over %d solves (%d refused near the turning point)\n", max_e,
                returned, refused);
}
