// Tabor verification — analytic references. See analytic.hpp for equations and sources.
#include "tabor/verification/analytic.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "tabor/verification/numerics.hpp"

namespace tabor::verification {

namespace {
constexpr double pi = std::numbers::pi;
}

double hertz_duration_constant() {
    // 2 ∫_0^1 (1 − x^p)^{-1/2} dx = (2/p) B(1/p, 1/2), p = 5/2 (substitute u = x^p).
    return 0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
}

HertzImpact hertz_impact(double v, double Estar, double Rstar, double mstar) {
    HertzImpact h;
    h.peak_overlap = std::pow(15.0 * mstar * v * v / (16.0 * Estar * std::sqrt(Rstar)), 0.4);
    h.peak_force = (4.0 / 3.0) * Estar * std::sqrt(Rstar) * std::pow(h.peak_overlap, 1.5);
    h.duration = hertz_duration_constant() * h.peak_overlap / v;
    return h;
}

// Derivation (first order in β): along the undamped path x'² = 1 − x^{5/2}; the damping term
// (5/2)|β| x^{1/4} x' removes Δ(x'²/2) = (5/2)|β| ∮ x^{1/4} x'² dτ = (5/2)|β| · 2∫_0^1 x^{1/4}
// √(1 − x^{5/2}) dx. With u = x^{5/2}: 2·(2/5) ∫_0^1 u^{-1/2}(1−u)^{1/2} du = (4/5) B(1/2, 3/2)
// = (4/5)(π/2) = 2π/5, so Δ(x'²/2) = π|β| and e² = 1 − 2π|β|.
double edem_hertz_restitution_first_order(double e_in) {
    const double le = std::log(e_in);
    const double beta = le / std::sqrt(le * le + pi * pi);
    return std::sqrt(1.0 - 2.0 * pi * std::abs(beta));
}

MaugisScales maugis_scales(double w, double Estar, double Rstar) {
    const double K = 4.0 * Estar / 3.0;
    return {std::cbrt(pi * w * Rstar * Rstar / K), std::cbrt(pi * pi * w * w * Rstar / (K * K)), pi * w * Rstar};
}

JkrSpecialPoints jkr_special_points(double w, double Estar, double Rstar) {
    const MaugisScales s = maugis_scales(w, Estar, Rstar);
    auto P = [](double A) { return A * A * A - std::sqrt(6.0 * A * A * A); };
    auto D = [](double A) { return A * A - (2.0 / 3.0) * std::sqrt(6.0 * A); };
    JkrSpecialPoints j;
    const double A0 = std::cbrt(6.0);               // P̄ = 0: Ā^{3/2} = √6
    const double Apo = std::cbrt(1.5);              // dP̄/dĀ = 0: Ā^{3/2} = √6/2
    const double Atouch = std::cbrt(8.0 / 3.0);     // Δ̄ = 0: Ā^{3/2} = 2√6/3
    const double Ac = std::cbrt(1.0 / 6.0);         // dΔ̄/dĀ = 0: Ā^{3/2} = 1/√6
    j.a0 = A0 * s.a_scale;
    j.pull_off_force = -P(Apo) * s.force_scale;
    j.a_pull_off = Apo * s.a_scale;
    j.overlap_pull_off = D(Apo) * s.delta_scale;
    j.a_first_touch = Atouch * s.a_scale;
    j.force_first_touch = P(Atouch) * s.force_scale;
    j.critical_overlap = D(Ac) * s.delta_scale;
    j.a_critical = Ac * s.a_scale;
    j.force_critical = P(Ac) * s.force_scale;
    return j;
}

namespace {
// −P̄ dΔ̄/dĀ = (7√6/3)Ā^{5/2} − 2Ā⁴ − 2Ā; antiderivative:
double jkr_cycle_antiderivative(double A) {
    return (2.0 * std::sqrt(6.0) / 3.0) * std::pow(A, 3.5) - 0.4 * std::pow(A, 5.0) - A * A;
}
}  // namespace

double jkr_cycle_energy_constant() {
    const double I = jkr_cycle_antiderivative(std::cbrt(8.0 / 3.0)) - jkr_cycle_antiderivative(std::cbrt(1.0 / 6.0));
    // πwR*·(π²w²R*/K²)^{1/3} = π^{5/3} (3/4)^{2/3} (w⁵R*⁴/E*²)^{1/3}
    return I * std::pow(pi, 5.0 / 3.0) * std::pow(0.75, 2.0 / 3.0);
}

double jkr_cycle_energy(double w, double Estar, double Rstar) {
    return jkr_cycle_energy_constant() * std::cbrt(std::pow(w, 5.0) * std::pow(Rstar, 4.0) / (Estar * Estar));
}

double jkr_sticking_velocity(double w, double Estar, double Rstar, double mstar) {
    return std::sqrt(2.0 * jkr_cycle_energy(w, Estar, Rstar) / mstar);
}

double thornton_ning_restitution(double v, double v_s) {
    if (!(v > v_s)) return 0.0;
    const double r = v_s / v;
    return std::sqrt(1.0 - r * r);
}

double dmt_pull_off(double w, double Rstar) { return 2.0 * pi * w * Rstar; }

AdhesivePatchCoefficients savkoor_briggs_coefficients(double Estar, double Gstar) {
    return {2.0 * Estar, 8.0 * Gstar, 4.0 * Estar / 3.0};
}

double adhesive_patch_contact_radius(double P, double T, double w, double Rstar, const AdhesivePatchCoefficients& c) {
    // (c_h/R)² x² − b x + q = 0 with b = 2P c_h/R + 4πw c_n, q = P² + T² c_n/c_t. Written in the
    // Hertz load P_H = (c_h/R) x it reads P_H² − b' P_H + q = 0, b' = 2P + 4πw c_n R/c_h.
    // s = πw c_n R*/c_h is the pull-off load magnitude ((3/2)πwR* with the closed forms)
    const double s = pi * w * c.normal * Rstar / c.hertz;
    const double b = 2.0 * P + 4.0 * s;                                       // b' above
    const double disc = 4.0 * s * (P + s) - T * T * c.normal / c.tangential;  // (b'² − 4q)/4
    if (!(disc >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double p_hertz = 0.5 * b + std::sqrt(disc);
    if (!(p_hertz > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return std::cbrt(p_hertz * Rstar / c.hertz);
}

double adhesive_patch_peel_force(double P, double w, double Rstar, const AdhesivePatchCoefficients& c) {
    const double s = pi * w * c.normal * Rstar / c.hertz;
    const double t2 = 4.0 * s * (P + s) * c.tangential / c.normal;
    return t2 > 0.0 ? std::sqrt(t2) : 0.0;
}

double maugis_lambda(double sigma0, double w, double Estar, double Rstar) {
    return sigma0 * std::cbrt(9.0 * Rstar / (2.0 * pi * w * Estar * Estar));
}

namespace {
// s − arctan s without cancellation for small s (series s³/3 − s⁵/5 + …).
double s_minus_atan(double s) {
    if (s < 0.02) {
        const double s2 = s * s;
        double term = s * s2, sum = 0.0;
        for (int k = 1; k <= 8; ++k) {
            sum += ((k % 2) ? 1.0 : -1.0) * term / (2 * k + 1);
            term *= s2;
        }
        return sum;
    }
    return s - std::atan(s);
}

// Left side of MD eq. (1) minus 1, in s = √(m² − 1). Monotonic: d/dm of the first bracket is
// 2s/m + 2m·atan s > 0, of the second (m/s)atan s + 1/m − 1 ≥ 1/m > 0 (since atan s ≥ s/m).
double md_eq1(double lambda, double A, double s) {
    const double m = std::sqrt(1.0 + s * s);
    const double at = std::atan(s);
    const double b1 = s_minus_atan(s) + s * s * at;            // s + (m² − 2) atan s
    const double b2 = s * at - s * s / (1.0 + m);              // s atan s − m + 1
    return 0.5 * lambda * A * A * b1 + (4.0 * lambda * lambda * A / 3.0) * b2 - 1.0;
}
}  // namespace

MaugisPoint maugis_dugdale_point(double lambda, double A) {
    if (!(lambda > 0.0) || !(A >= 0.0)) throw std::invalid_argument("maugis_dugdale_point: need lambda > 0, A >= 0");
    MaugisPoint p;
    p.A = A;
    if (A == 0.0) {
        // λ(π/4)c² + (4λ²/3)(π/2 − 1)c − 1 = 0, positive root
        const double qa = lambda * pi / 4.0, qb = (4.0 * lambda * lambda / 3.0) * (pi / 2.0 - 1.0);
        const double c = 2.0 / (qb + std::sqrt(qb * qb + 4.0 * qa));
        p.m = std::numeric_limits<double>::infinity();
        p.c = c;
        p.P = -(pi / 2.0) * lambda * c * c;
        p.Delta = -(4.0 / 3.0) * lambda * c;
        return p;
    }
    double hi = 1.0;
    while (md_eq1(lambda, A, hi) < 0.0) hi *= 2.0;
    const double s = brent_root([&](double x) { return md_eq1(lambda, A, x); }, 0.0, hi, 0.0);
    const double m = std::sqrt(1.0 + s * s);
    const double at = std::atan(s);
    p.m = m;
    p.c = m * A;
    p.P = A * A * A - lambda * A * A * (s + m * m * at);
    p.Delta = A * A - (4.0 / 3.0) * lambda * A * s;
    return p;
}

std::vector<MaugisPoint> maugis_dugdale_curve(double lambda, const std::vector<double>& A_values) {
    std::vector<MaugisPoint> out;
    out.reserve(A_values.size());
    for (double A : A_values) out.push_back(maugis_dugdale_point(lambda, A));
    return out;
}

namespace {
// Minimise f on [0, Amax] by a grid then golden section on the bracketing cell.
template <class F>
double grid_golden_min(F f, double Amax, int n, double* xmin) {
    int best = 0;
    double fbest = f(0.0);
    for (int i = 1; i <= n; ++i) {
        const double fx = f(Amax * i / n);
        if (fx < fbest) { fbest = fx; best = i; }
    }
    double lo = Amax * std::max(best - 1, 0) / n, hi = Amax * std::min(best + 1, n) / n;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < 200 && hi - lo > 1e-13 * (1.0 + hi); ++it) {
        if (f1 < f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = f(x1); }
        else { lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = f(x2); }
    }
    double x = 0.5 * (lo + hi), fx = f(x);
    if (fbest < fx && best == 0) { x = 0.0; fx = fbest; }
    const double f0 = f(0.0);
    if (f0 <= fx) { x = 0.0; fx = f0; }
    if (xmin) *xmin = x;
    return fx;
}
}  // namespace

double maugis_dugdale_pull_off(double lambda, double* A_at_min) {
    const double fmin = grid_golden_min([&](double A) { return maugis_dugdale_point(lambda, A).P; }, 3.0, 600, A_at_min);
    return -fmin;
}

MaugisPoint maugis_dugdale_min_approach(double lambda) {
    double A = 0.0;
    grid_golden_min([&](double x) { return maugis_dugdale_point(lambda, x).Delta; }, 3.0, 600, &A);
    return maugis_dugdale_point(lambda, A);
}

GrossSliding chung_ooi_gross_sliding(double vt, double vn, double mu, double e, double R, double omega_in) {
    return {vt - mu * (1.0 + e) * vn, omega_in + 5.0 * mu * (1.0 + e) * vn / (2.0 * R)};
}

}  // namespace tabor::verification
