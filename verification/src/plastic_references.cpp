// Tabor verification — closed forms and the CVODE impact ODE for the elasto-plastic adhesive laws.
// Equations and sources: tabor/verification/plastic.hpp. The closed forms below are written from the
// papers' relations and share no code with dem/contact_laws.cpp; the ODE calls the pure laws
// (thornton_ning_force, eepa_force) but keeps their history itself (phase switch at the turning point).
#include "tabor/verification/plastic.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "cvode_runner.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"

namespace tabor::verification {

namespace {
constexpr double pi = std::numbers::pi;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Bisection of a sign change of f on [lo, hi] to the last bit (f(lo) < 0 < f(hi) or the reverse).
double bisect(const std::function<double(double)>& f, double lo, double hi) {
    const bool neg_lo = f(lo) < 0.0;
    for (int i = 0; i < 2000; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        if ((f(mid) < 0.0) == neg_lo) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

/// The JKR curve of radius rho, written out (Johnson's w): δ(a), F(a) and the primitive G of F δ'.
struct JkrCurve {
    double w, E, rho;
    double overlap(double a) const { return a * a / rho - std::sqrt(2.0 * pi * w * a / E); }
    double force(double a) const { return 4.0 * E * a * a * a / (3.0 * rho) - std::sqrt(8.0 * pi * w * E * a * a * a); }
    double G(double a) const {
        const double A = 4.0 * E / (3.0 * rho), B = std::sqrt(8.0 * pi * w * E), D = std::sqrt(2.0 * pi * w / E);
        return 8.0 * E * std::pow(a, 5) / (15.0 * rho * rho) - (2.0 / 7.0) * (0.5 * A * D + 2.0 * B / rho) * std::pow(a, 3.5) +
               pi * w * a * a;
    }
    double touch_radius() const { return w > 0.0 ? std::cbrt(2.0 * pi * w * rho * rho / E) : 0.0; }    // δ = 0
    double critical_radius() const { return w > 0.0 ? std::cbrt(pi * w * rho * rho / (8.0 * E)) : 0.0; }  // min δ
};
}  // namespace

// ----------------------------------------------------------------------------- Thornton–Ning

TnCycleReference thornton_ning_cycle(double w, double E, double R, double py, double dmax, double m) {
    TnCycleReference c;
    c.max_overlap = dmax;
    const JkrCurve load{w, E, R};
    const double at = load.touch_radius();
    c.yield_radius = std::max(pi * py * R / (2.0 * E), at);  // Hertzian centre pressure 2E*a/(πR*) = p_y
    c.yield_overlap = load.overlap(c.yield_radius);
    c.yield_force = load.force(c.yield_radius);
    const double w_yield = load.G(c.yield_radius) - load.G(at);
    c.yield_velocity = std::sqrt(2.0 * w_yield / m);
    if (dmax > c.yield_overlap) {
        const double dd = dmax - c.yield_overlap;
        c.contact_radius_at_max = std::sqrt(c.yield_radius * c.yield_radius + R * dd);
        c.max_force = c.yield_force + pi * py * R * dd;
        const double ap3 = std::pow(c.contact_radius_at_max, 3);
        c.plastic_radius = 4.0 * E * ap3 / (3.0 * (c.max_force + std::sqrt(8.0 * pi * w * E * ap3)));
        c.loading_work = w_yield + c.yield_force * dd + 0.5 * pi * py * R * dd * dd;
    } else {
        c.contact_radius_at_max = w > 0.0 ? bisect([&](double a) { return load.overlap(a) - dmax; }, load.critical_radius(), c.yield_radius)
                                          : std::sqrt(R * std::max(dmax, 0.0));
        c.max_force = load.force(c.contact_radius_at_max);
        c.plastic_radius = R;
        c.loading_work = load.G(c.contact_radius_at_max) - load.G(at);
    }
    const JkrCurve unload{w, E, c.plastic_radius};
    c.plastic_overlap = dmax - unload.overlap(c.contact_radius_at_max);
    const double ac = unload.critical_radius();
    c.separation_overlap = c.plastic_overlap + unload.overlap(ac);
    c.pull_off_force = 1.5 * pi * w * c.plastic_radius;
    c.unloading_work = unload.G(c.contact_radius_at_max) - unload.G(ac);
    c.dissipated_energy = c.loading_work - c.unloading_work;
    return c;
}

TnImpactReference thornton_ning_impact(double w, double E, double R, double m, double py, double v) {
    TnImpactReference r;
    const double K = 0.5 * m * v * v;
    const TnCycleReference y = thornton_ning_cycle(w, E, R, py, 0.0, m);  // the yield data only
    const JkrCurve load{w, E, R};
    const double w_yield = load.G(y.yield_radius) - load.G(load.touch_radius());
    if (!(K > w_yield)) throw std::invalid_argument("thornton_ning_impact: below the yield velocity (elastic JKR)");
    // π p_y R*/2 Δ² + F_y Δ − (K − W_y) = 0, in the cancellation-free form of the positive root
    const double c = K - w_yield;
    const double dd = 2.0 * c / (y.yield_force + std::sqrt(y.yield_force * y.yield_force + 2.0 * pi * py * R * c));
    r.cycle = thornton_ning_cycle(w, E, R, py, y.yield_overlap + dd, m);
    r.captured = r.cycle.dissipated_energy >= K;
    r.restitution = r.captured ? 0.0 : std::sqrt(1.0 - r.cycle.dissipated_energy / K);
    return r;
}

double thornton_1997_restitution(double x) {
    if (x <= 1.0) return 1.0;
    const double y = 1.0 / x;
    return std::sqrt(6.0 * std::sqrt(3.0) / 5.0) * std::sqrt(1.0 - y * y / 6.0) *
           std::pow(y / (y + 2.0 * std::sqrt(6.0 / 5.0 - y * y / 5.0)), 0.25);
}

// ----------------------------------------------------------------------------- EEPA

EepaCycleReference eepa_cycle(const contact::EepaParameters& p, double dmax) {
    EepaCycleReference c;
    const double n = p.exponent, chi = p.adhesion_exponent, k1 = p.k1, k2 = p.k1 / (1.0 - p.plasticity_ratio);
    const double f0 = p.constant_pull_off_n, ka = p.adhesion_stiffness;
    const double dp = dmax * std::pow(p.plasticity_ratio, 1.0 / n);
    c.plastic_overlap = dp;
    double dmin = dp;  // k_adh = 0: the line meets the constant f0 at δ_p
    if (ka > 0.0 && dp > 0.0) {
        if (n == 1.0 && chi == 1.0) dmin = k2 * dp / (k2 + ka);
        else dmin = bisect([&](double d) { return k2 * (std::pow(d, n) - std::pow(dp, n)) + ka * std::pow(d, chi); }, 0.0, dp);
    }
    c.min_overlap = dmin;
    c.max_force = f0 + k1 * std::pow(dmax, n);
    c.pull_off_force = -(f0 - ka * std::pow(dmin, chi));
    c.loading_work = f0 * dmax + k1 * std::pow(dmax, n + 1.0) / (n + 1.0);
    c.unloading_work = f0 * dmax + k2 * ((std::pow(dmax, n + 1.0) - std::pow(dmin, n + 1.0)) / (n + 1.0) - std::pow(dp, n) * (dmax - dmin)) -
                       ka * std::pow(dmin, chi + 1.0) / (chi + 1.0);
    c.dissipated_energy = c.loading_work - c.unloading_work;
    return c;
}

EepaImpactReference eepa_impact(const contact::EepaParameters& p, double m, double v) {
    EepaImpactReference r;
    const double K = 0.5 * m * v * v, n = p.exponent;
    auto work = [&](double d) { return p.constant_pull_off_n * d + p.k1 * std::pow(d, n + 1.0) / (n + 1.0) - K; };
    double hi = std::pow(K * (n + 1.0) / p.k1, 1.0 / (n + 1.0));  // the root without f0
    while (work(hi) < 0.0) hi *= 2.0;
    r.max_overlap = bisect(work, 0.0, hi);  // convex, 0 − K < 0 at δ = 0: one crossing
    r.cycle = eepa_cycle(p, r.max_overlap);
    r.captured = r.cycle.dissipated_energy >= K;
    r.restitution = r.captured ? 0.0 : std::sqrt(1.0 - r.cycle.dissipated_energy / K);
    return r;
}

// ----------------------------------------------------------------------------- CVODE

namespace {
void check_plastic(const dem::Interaction& law) {
    if (law.normal != dem::NormalModel::thornton_ning && law.normal != dem::NormalModel::eepa)
        throw std::invalid_argument("plastic_normal_impact: the law must be thornton_ning or eepa");
    if (law.restitution != 1.0) throw std::invalid_argument("plastic_normal_impact: undamped only (restitution = 1)");
}
double plastic_force(const ContactPair& p, const dem::Interaction& law, double d, double dmax) {
    if (law.normal == dem::NormalModel::eepa) return contact::eepa_force(d, dmax, law.eepa);
    const contact::ThorntonNingPoint tp = contact::thornton_ning_force(d, dmax, law.work_of_adhesion_j_m2, p.e_star, p.r_star, law.yield_pressure_pa);
    return tp.in_contact ? tp.force_n : 0.0;
}
}  // namespace

double plastic_end_overlap(const ContactPair& p, const dem::Interaction& law, double max_overlap) {
    check_plastic(law);
    if (law.normal == dem::NormalModel::eepa) return 0.0;
    return contact::thornton_ning_unloading(max_overlap, law.work_of_adhesion_j_m2, p.e_star, p.r_star, law.yield_pressure_pa)
        .separation_overlap_m;
}

NormalImpactResult plastic_normal_impact(const ContactPair& p, const dem::Interaction& law, double v_in, const OdeSettings& o) {
    check_plastic(law);
    if (!(v_in > 0.0)) throw std::invalid_argument("plastic_normal_impact: impact speed must be > 0");
    NormalImpactResult res;
    res.impact_speed = v_in;
    const double m = p.m_star;
    const double K = 0.5 * m * v_in * v_in;
    const double ds = hertz_impact(v_in, p.e_star, p.r_star, m).peak_overlap;  // scale of the overlap (for atol)
    const double t_max = o.t_max > 0.0 ? o.t_max : 1000.0 * ds / v_in;
    double dmax = 0.0;
    bool loading = true;
    double d_end = 0.0;
    auto force = [&](const double* y) { return plastic_force(p, law, y[0], loading ? std::max(y[0], 0.0) : dmax); };
    detail::CvodeRunner cv(3, 2, o.rtol, {o.rtol * o.atol_scale * ds, o.rtol * o.atol_scale * v_in, o.rtol * o.atol_scale * K});
    cv.rhs = [&](double, const double* y, double* yd) {
        const double F = force(y);
        yd[0] = y[1];
        yd[1] = -F / m;
        yd[2] = F * y[1];  // ∫F dδ: ½m*δ̇² + y[2] is conserved
    };
    cv.roots = [&](double, const double* y, double* g) {
        if (loading) {
            g[0] = y[1] / v_in;  // turning point
            g[1] = 1.0;
        } else {
            g[0] = (y[0] - d_end) / ds;  // separation
            g[1] = y[1] / v_in;          // a second turning point: captured
        }
    };
    cv.set_directions({-1, 1});
    std::array<double, 3> y{0.0, v_in, 0.0};
    cv.start(0.0, y.data());
    auto record = [&](double tt, const double* yy) {
        const double F = force(yy);
        res.samples.push_back({tt, yy[0], yy[1], F, F});
    };
    if (o.record_steps) record(0.0, y.data());
    std::vector<int> found;
    double t = 0.0;
    while (t < t_max) {
        const bool root = cv.step(t_max, t, y.data(), found);
        res.max_energy_error = std::max(res.max_energy_error, std::abs(0.5 * m * y[1] * y[1] + y[2] - K) / K);
        if (o.record_steps) record(t, y.data());
        if (!root) continue;
        if (loading && found[0]) {
            loading = false;
            dmax = y[0];
            res.peak_overlap = dmax;
            res.peak_force = plastic_force(p, law, dmax, dmax);
            res.peak_elastic_force = res.peak_force;
            d_end = plastic_end_overlap(p, law, dmax);
            y[1] = 0.0;
            cv.start(t, y.data());
            continue;
        }
        if (!loading && found[0] && y[1] < 0.0) {
            res.separated = true;
            break;
        }
        if (!loading && found[1]) {
            res.captured = true;
            break;
        }
    }
    res.steps = cv.steps;
    res.finish(t, y[1], m);
    if (!res.separated) res.dissipated_energy = K;
    return res;
}

}  // namespace tabor::verification
