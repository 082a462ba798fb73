// Tabor DEM — contact laws as pure functions (see the header for equations and sources).
#include "tabor/laws/contact_laws.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace tabor::contact {

namespace {
constexpr double pi = std::numbers::pi;
}  // namespace

// ----------------------------------------------------------------------------- effective props

double effective_modulus(double E1, double nu1, double E2, double nu2) {
    // (1 - nu^2)/inf == 0, so a rigid partner drops out without a special case.
    return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

double effective_shear_modulus(double E1, double nu1, double E2, double nu2) {
    return 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / E1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / E2);
}

double effective_radius(double R1, double R2) { return 1.0 / (1.0 / R1 + 1.0 / R2); }

double effective_mass(double m1, double m2) { return 1.0 / (1.0 / m1 + 1.0 / m2); }

double rayleigh_time_step(double radius, double density, double E, double nu) {
    const double G = shear_modulus(E, nu);
    return pi * radius * std::sqrt(density / G) / (0.1631 * nu + 0.8766);
}

// ----------------------------------------------------------------------------- Hertz-Mindlin

double hertz_force(double overlap, double Estar, double Rstar) {
    if (!(overlap > 0.0)) return 0.0;
    return (4.0 / 3.0) * Estar * std::sqrt(Rstar) * overlap * std::sqrt(overlap);
}

double hertz_contact_radius(double overlap, double Rstar) {
    if (!(overlap > 0.0)) return 0.0;
    return std::sqrt(Rstar * overlap);
}

double edem_damping_beta(double restitution) {
    if (restitution <= 0.0) return -1.0;  // limit of ln e / sqrt(ln^2 e + pi^2) as e -> 0+
    const double l = std::log(restitution);
    return l / std::sqrt(l * l + pi * pi);
}

double edem_damping_coefficient(double restitution, double stiffness, double mstar) {
    return -2.0 * std::sqrt(5.0 / 6.0) * edem_damping_beta(restitution) * std::sqrt(stiffness * mstar);
}

// ----------------------------------------------------------------------------- JKR

double jkr_zero_load_contact_radius(double w, double Estar, double Rstar) {
    // a0^3 = 9 pi w R*^2 / (2 E*), grouped to avoid forming R*^2.
    return std::cbrt(4.5 * pi * w / Estar * Rstar) * std::cbrt(Rstar);
}

double jkr_first_touch_contact_radius(double w, double Estar, double Rstar) {
    // a^3 = 2 pi w R*^2 / E*
    return std::cbrt(2.0 * pi * w / Estar * Rstar) * std::cbrt(Rstar);
}

namespace {
// Shared long-double scales of the JKR curve: c = sqrt(2 pi w/E*) and (R* c)^{1/3}. In these,
// delta_c = D_c (R* c)^{1/3} c = -(3/4)(pi^2 w^2 R*/E*^2)^{1/3}, with D_c = -(3/4) 4^{-1/3}.
template <class L>
struct JkrScales {
    L c, Rc13;
};
template <class L = long double>
JkrScales<L> jkr_scales(double w, double Estar, double Rstar) {
    const L c = std::sqrt(2 * std::numbers::pi_v<L> * static_cast<L>(w) / static_cast<L>(Estar));
    return {c, std::cbrt(static_cast<L>(Rstar) * c)};
}
constexpr long double cbrt4_L = 1.587401051968199474751705639272308L;  // 4^{1/3}
constexpr long double Dc_L = -0.75L / cbrt4_L;                          // -(3/4) 4^{-1/3}
template <class L>
double critical_overlap_from(const JkrScales<L>& k) { return static_cast<double>(static_cast<L>(Dc_L) * k.Rc13 * k.c); }
/// Double precision suffices unless w/E* is so small that the scales underflow.
bool jkr_double_scales_ok(const JkrScales<double>& k) { return std::isnormal(k.c) && std::isnormal(k.Rc13) && k.c > 1e-100; }
}  // namespace

double jkr_critical_overlap(double w, double Estar, double Rstar) {
    // -(3/4) (pi^2 w^2 R*/E*^2)^{1/3} = D_c (R* c)^{1/3} c; jkr_contact_radius
    // uses the very same code for its domain test, so `delta >= jkr_critical_overlap(...)` is
    // exactly its domain.
    const JkrScales<double> kd = jkr_scales<double>(w, Estar, Rstar);
    if (jkr_double_scales_ok(kd)) return critical_overlap_from(kd);
    return critical_overlap_from(jkr_scales<long double>(w, Estar, Rstar));
}

double jkr_critical_contact_radius(double w, double Estar, double Rstar) {
    // a_c = a0 / 6^{2/3}; a_c^3 = a0^3/36 = pi w R*^2/(8 E*)
    return std::cbrt(0.125 * pi * w / Estar * Rstar) * std::cbrt(Rstar);
}

// Closed-form stable branch a(delta).
//
// With x = sqrt(a) and c = sqrt(2 pi w/E*), delta = a^2/R* - c sqrt(a) becomes x^4 - R* c x - R* delta = 0.
// Scaling x = X (R* c)^{1/3} gives the one-parameter quartic
//     X^4 - X - D = 0,   D = R* delta / (R* c)^{4/3} = delta / (R*^{1/3} c^{4/3}),
// whose turning point (double root) is X_c = 4^{-1/3}, D_c = -(3/4) 4^{-1/3} (this is delta_c).
// Ferrari: (X^2 + m)^2 = 2m X^2 + X + D + m^2 is a perfect square 2m (X + 1/(4m))^2 when m solves
// the resolvent cubic m^3 + D m - 1/8 = 0 (its positive root; the only real root for D > D_c; at
// D = D_c it is the SIMPLE root m_c = 2^{-1/3}, the double root is -2^{-4/3}, so m(D) is smooth and
// well conditioned there). Taking the + branch twice, with s = sqrt(2m):
//     X = ( s + sqrt(t) ) / 2,     t = 2/s - s^2.
// t -> 0 at the turning point (this is the square-root singularity of a(delta)). To avoid the
// cancellation in 2/s - s^2 we use  t = (4 - s^6)/(s (2 + s^3)),  4 - s^6 = 4 - 8 m^3 = 3 + 8 D m,
// and, from the cubic, the exact rearrangement
//     3 + 8 D m = (D - D_c) [ 8 m + K m_c / (m^2 + m m_c + m_c^2 + D) ],   K = 6 2^{-2/3},
// (K m_c = 3; the denominator is > m_c^2 + D_c = 0.157 on the branch), so the only subtraction left is
// D - D_c itself, i.e. the conditioning of the problem. Evaluated in double (the force loop calls
// it for every JKR contact); the error stays within ~1.5 eps * cond, cond = |delta/a da/ddelta|, the
// best any method can do from a double delta (measured against a __float128 reference in
// tests/dem/test_contact_laws.cpp). Long double is used only when the scales underflow in double.
// Cubic: Cardano u = cbrt(1/16 + sqrt(1/256 + D^3/27)), v = -D/(3u); m = u + v for D < 0 (u, v > 0)
// and m = (u^3 + v^3)/(u^2 - uv + v^2) = 1/(8 (u^2 + v^2 + D/3)) for D >= 0 (no cancellation);
// for D > 1e7 the series m = 1/(8D) (1 - 1/(64 D^3)); then one Newton step on the cubic (simple,
// well-separated root: f' = 3m^2 + D > 0.5 on the branch). Then a = X^2 (R* c)^{2/3}.
namespace {
/// The algorithm above in floating type L. In double its error stays within a few eps·cond (the
/// conditioning of a(δ) itself: measured ≤ 1.5 eps·cond near δ_c, ≤ 2.3e-13 relative elsewhere, by
/// tests/dem/test_contact_laws.cpp); long double is used only when w/E* is so small that the scales
/// underflow in double (w below ~1e-280 J/m², never physical, but the limit w → 0 stays exact).
template <class L>
double jkr_contact_radius_in(double overlap, const JkrScales<L>& k) {
    const L c = k.c, Rc13 = k.Rc13;                    // Rc13 = (R* c)^{1/3}
    const L D = static_cast<L>(overlap) / (Rc13 * c);  // R* delta/(R* c)^{4/3}
    constexpr L cbrt4 = static_cast<L>(cbrt4_L);
    constexpr L mc = static_cast<L>(0.793700525984099737375852819636154L);  // 2^{-1/3}
    constexpr L Dc = static_cast<L>(Dc_L);
    L Delta = D - Dc;
    if (Delta < L(0)) Delta = L(0);  // overlap == delta_c up to the rounding of the bound

    L m;
    if (D > L(1e7)) {
        m = L(1) / (L(8) * D) * (L(1) - L(1) / (L(64) * D * D * D));
    } else {
        L disc = L(1) / L(256) + D * D * D / L(27);
        if (disc < L(0)) disc = L(0);
        const L u = std::cbrt(L(1) / L(16) + std::sqrt(disc));
        const L v = -D / (L(3) * u);
        m = (D >= L(0)) ? L(1) / (L(8) * (u * u + v * v + D / L(3))) : u + v;
    }
    m -= (m * m * m + D * m - L(0.125)) / (L(3) * m * m + D);

    const L s = std::sqrt(L(2) * m);
    constexpr L K = L(6) / cbrt4;  // 6 * 2^{-2/3}
    const L num = Delta * (L(8) * m + K * mc / (m * m + m * mc + mc * mc + D));
    const L t = num / (s * (L(2) + s * s * s));
    const L X = L(0.5) * (s + std::sqrt(t));
    return static_cast<double>(X * X * Rc13 * Rc13);
}
}  // namespace

JkrState jkr_state(double overlap, double w, double Estar, double Rstar) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (std::isnan(overlap) || std::isnan(w) || std::isnan(Estar) || std::isnan(Rstar)) return {nan, nan};
    if (w == 0.0) return {0.0, hertz_contact_radius(overlap, Rstar)};
    // the domain test uses the very same scales as jkr_critical_overlap, so both agree exactly
    const JkrScales<double> kd = jkr_scales<double>(w, Estar, Rstar);
    if (jkr_double_scales_ok(kd)) {
        const double dc = critical_overlap_from(kd);
        return {dc, overlap < dc ? nan : jkr_contact_radius_in(overlap, kd)};
    }
    const JkrScales<long double> kl = jkr_scales<long double>(w, Estar, Rstar);
    const double dc = critical_overlap_from(kl);
    return {dc, overlap < dc ? nan : jkr_contact_radius_in(overlap, kl)};
}

double jkr_contact_radius(double overlap, double w, double Estar, double Rstar) {
    return jkr_state(overlap, w, Estar, Rstar).contact_radius;
}

double jkr_hysteresis_constant() {
    // W = -int_{a_c}^{a_1} F(a) delta'(a) da. With w = E* = R* = 1:
    //   -F delta' = -(8/3) a^4 + (14/3) sqrt(2 pi) a^{5/2} - 2 pi a,
    //   primitive P(a) = -(8/15) a^5 + (4/3) sqrt(2 pi) a^{7/2} - pi a^2.
    // With a = t pi^{1/3}: P = pi^{5/3} g(t), g(t) = -(8/15) t^5 + (4 sqrt2/3) t^{7/2} - t^2,
    // t_1 = 2^{1/3} (first touch), t_c = 1/2 (turning point): g(t_1) = (3/5) 2^{2/3}, g(t_c) = -1/10.
    // Hence W = pi^{5/3} (6 2^{2/3} + 1)/10 = 7.0921959718639...
    return std::pow(pi, 5.0 / 3.0) * (6.0 * std::cbrt(4.0) + 1.0) / 10.0;
}

double jkr_hysteresis_energy(double w, double Estar, double Rstar) {
    // (w^5 R*^4/E*^2)^{1/3} = w R* (w/E*)^{2/3} R*^{1/3}
    const double q = std::cbrt(w / Estar);
    return jkr_hysteresis_constant() * w * Rstar * q * q * std::cbrt(Rstar);
}

// ----------------------------------------------------------------------------- DMT

double dmt_force(double overlap, double w, double Estar, double Rstar) {
    if (!(overlap > 0.0)) return 0.0;
    return hertz_force(overlap, Estar, Rstar) - dmt_pull_off_force(w, Rstar);
}

// ----------------------------------------------------------------------------- Thornton–Ning

ThorntonNingYield thornton_ning_yield(double w, double Estar, double Rstar, double yield_pressure) {
    // the centre value of the Hertzian part of the JKR pressure, 2E*a/(πR*), reaches p_y
    double ay = pi * yield_pressure * Rstar / (2.0 * Estar);
    if (w > 0.0) ay = std::max(ay, jkr_first_touch_contact_radius(w, Estar, Rstar));  // yield at first touch (small R*)
    return {ay, jkr_overlap(ay, w, Estar, Rstar), jkr_force(ay, w, Estar, Rstar)};
}

namespace {
/// R_p of the JKR curve through (a_p, F_max): 4E*a_p³/(3R_p) − √(8πwE*a_p³) = F_max.
double tn_plastic_radius(double ap, double fmax, double w, double Estar) {
    return 4.0 * Estar * ap * ap * ap / (3.0 * (fmax + std::sqrt(8.0 * pi * w * Estar * ap * ap * ap)));
}
}  // namespace

ThorntonNingPoint thornton_ning_loading(double overlap, double w, double Estar, double Rstar, double yield_pressure) {
    const ThorntonNingYield y = thornton_ning_yield(w, Estar, Rstar, yield_pressure);
    if (overlap <= y.overlap_m) {
        const double a = jkr_contact_radius(overlap, w, Estar, Rstar);
        if (std::isnan(a)) return {false, 0.0, 0.0, Rstar};
        return {true, jkr_force(a, w, Estar, Rstar), a, Rstar};
    }
    const double a = std::sqrt(y.contact_radius_m * y.contact_radius_m + Rstar * (overlap - y.overlap_m));
    const double f = y.force_n + pi * yield_pressure * Rstar * (overlap - y.overlap_m);
    return {true, f, a, std::max(Rstar, tn_plastic_radius(a, f, w, Estar))};
}

ThorntonNingUnloading thornton_ning_unloading(double max_overlap, double w, double Estar, double Rstar, double yield_pressure) {
    ThorntonNingUnloading u{};
    u.max_overlap_m = max_overlap;
    const ThorntonNingYield y = thornton_ning_yield(w, Estar, Rstar, yield_pressure);
    if (max_overlap <= y.overlap_m) {  // elastic so far: plain JKR
        const double a = jkr_contact_radius(max_overlap, w, Estar, Rstar);
        u.contact_radius_at_max_m = a;
        u.max_force_n = jkr_force(a, w, Estar, Rstar);
        u.plastic_radius_m = Rstar;
        u.plastic_overlap_m = 0.0;
    } else {
        const double ap = std::sqrt(y.contact_radius_m * y.contact_radius_m + Rstar * (max_overlap - y.overlap_m));
        u.contact_radius_at_max_m = ap;
        u.max_force_n = y.force_n + pi * yield_pressure * Rstar * (max_overlap - y.overlap_m);
        // R_p ≥ R* holds exactly in real arithmetic (see the header); max() removes rounding at δ_y
        u.plastic_radius_m = std::max(Rstar, tn_plastic_radius(ap, u.max_force_n, w, Estar));
        u.plastic_overlap_m = std::max(0.0, max_overlap - jkr_overlap(ap, w, Estar, u.plastic_radius_m));
    }
    u.separation_overlap_m = u.plastic_overlap_m + jkr_critical_overlap(w, Estar, u.plastic_radius_m);
    u.pull_off_force_n = jkr_pull_off_force(w, u.plastic_radius_m);
    return u;
}

ThorntonNingPoint thornton_ning_force(double overlap, double max_overlap, double w, double Estar, double Rstar,
                                      double yield_pressure) {
    if (overlap >= max_overlap) return thornton_ning_loading(overlap, w, Estar, Rstar, yield_pressure);
    const ThorntonNingUnloading u = thornton_ning_unloading(max_overlap, w, Estar, Rstar, yield_pressure);
    const double rel = overlap - u.plastic_overlap_m;  // overlap measured on the unloading curve
    if (w <= 0.0) {
        if (rel < 0.0) return {false, 0.0, 0.0, u.plastic_radius_m};
        const double a = std::sqrt(u.plastic_radius_m * rel);
        return {true, 4.0 * Estar * a * a * a / (3.0 * u.plastic_radius_m), a, u.plastic_radius_m};
    }
    const JkrState js = jkr_state(rel, w, Estar, u.plastic_radius_m);
    if (rel < js.critical_overlap) return {false, 0.0, 0.0, u.plastic_radius_m};
    return {true, jkr_force(js.contact_radius, w, Estar, u.plastic_radius_m), js.contact_radius, u.plastic_radius_m};
}

double thornton_ning_plastic_radius_bound(double w, double Estar, double Rstar, double yield_pressure) {
    const double ay = thornton_ning_yield(w, Estar, Rstar, yield_pressure).contact_radius_m;
    return std::max(Rstar, 2.0 * Estar * std::sqrt(ay * ay + Rstar * Rstar) / (pi * yield_pressure));
}

// ----------------------------------------------------------------------------- EEPA

double eepa_plastic_overlap(double max_overlap, const EepaParameters& p) {
    return max_overlap * std::pow(p.plasticity_ratio, 1.0 / p.exponent);
}

double eepa_force(double overlap, double max_overlap, const EepaParameters& p) {
    if (!(overlap > 0.0)) return 0.0;
    const double dn = std::pow(overlap, p.exponent);
    const double dpn = std::pow(eepa_plastic_overlap(std::max(max_overlap, overlap), p), p.exponent);
    const double f_load = p.constant_pull_off_n + p.k1 * dn;
    const double f_unload = p.constant_pull_off_n + eepa_unloading_stiffness(p) * (dn - dpn);
    const double f_adh = p.constant_pull_off_n - p.adhesion_stiffness * std::pow(overlap, p.adhesion_exponent);
    return std::max(f_adh, std::min(f_load, f_unload));
}

double eepa_coulomb_load(double overlap, double normal_force, const EepaParameters& p) {
    if (!(overlap > 0.0)) return 0.0;
    const double f_adh = p.constant_pull_off_n - p.adhesion_stiffness * std::pow(overlap, p.adhesion_exponent);
    return std::max(normal_force - f_adh, 0.0);
}

}  // namespace tabor::contact
