#include "tabor/verification/rigid_body.hpp"

#include <cmath>
#include <stdexcept>

#include "cvode_runner.hpp"

namespace tabor::verification {

JacobiSnCnDn jacobi_elliptic(double u, double m) {
    if (!(m >= 0.0 && m <= 1.0)) throw std::invalid_argument("jacobi_elliptic: parameter m outside [0, 1]");
    if (m < 1e-300) return {std::sin(u), std::cos(u), 1.0};
    if (m == 1.0) {
        const double s = 1.0 / std::cosh(u);
        return {std::tanh(u), s, s};
    }
    constexpr int kMax = 40;
    double a[kMax + 1], c[kMax + 1];
    a[0] = 1.0;
    double b = std::sqrt(1.0 - m);
    c[0] = std::sqrt(m);
    int n = 0;
    while (std::abs(c[n]) > 1e-17 * a[n] && n < kMax) {
        a[n + 1] = 0.5 * (a[n] + b);
        c[n + 1] = 0.5 * (a[n] - b);
        b = std::sqrt(a[n] * b);
        ++n;
    }
    double phi = std::ldexp(a[n] * u, n);
    double phi_prev = phi;
    for (int k = n; k > 0; --k) {
        phi_prev = phi;
        phi = 0.5 * (phi + std::asin(c[k] * std::sin(phi) / a[k]));
    }
    // phi = φ_0, phi_prev = φ_1
    const double s = std::sin(phi), cc = std::cos(phi);
    const double dn = n > 0 ? cc / std::cos(phi_prev - phi) : 1.0;
    return {s, cc, dn};
}

double complete_elliptic_k(double m) {
    if (!(m >= 0.0 && m < 1.0)) throw std::invalid_argument("complete_elliptic_k: parameter m outside [0, 1)");
    double a = 1.0, b = std::sqrt(1.0 - m);
    for (int k = 0; k < 60 && std::abs(a - b) > 1e-16 * a; ++k) {
        const double an = 0.5 * (a + b);
        b = std::sqrt(a * b);
        a = an;
    }
    return M_PI / (2.0 * a);
}

EulerTop::EulerTop(const std::array<double, 3>& I, double w1, double w3) {
    if (!(I[0] < I[1] && I[1] < I[2])) throw std::invalid_argument("EulerTop: expected I1 < I2 < I3");
    if (!(w1 > 0.0 && w3 > 0.0)) throw std::invalid_argument("EulerTop: expected omega1_0 > 0 and omega3_0 > 0");
    const double e2 = I[0] * w1 * w1 + I[2] * w3 * w3;                   // 2E
    const double m2 = I[0] * I[0] * w1 * w1 + I[2] * I[2] * w3 * w3;     // M²
    if (!(m2 > e2 * I[1])) throw std::invalid_argument("EulerTop: expected M² > 2 E I2 (rotation about body axis 3)");
    amp_[0] = std::sqrt((e2 * I[2] - m2) / (I[0] * (I[2] - I[0])));
    amp_[1] = std::sqrt((e2 * I[2] - m2) / (I[1] * (I[2] - I[1])));
    amp_[2] = std::sqrt((m2 - e2 * I[0]) / (I[2] * (I[2] - I[0])));
    rate_ = std::sqrt((I[2] - I[1]) * (m2 - e2 * I[0]) / (I[0] * I[1] * I[2]));
    m_ = (I[1] - I[0]) * (e2 * I[2] - m2) / ((I[2] - I[1]) * (m2 - e2 * I[0]));
    period_ = 4.0 * complete_elliptic_k(m_) / rate_;
}

std::array<double, 3> EulerTop::omega(double t) const {
    const JacobiSnCnDn j = jacobi_elliptic(rate_ * t, m_);
    return {amp_[0] * j.cn, amp_[1] * j.sn, amp_[2] * j.dn};
}

std::vector<std::array<double, 3>> euler_equations_cvode(const std::array<double, 3>& I, const std::array<double, 3>& w0,
                                                         const std::vector<double>& times, double rtol) {
    const double scale = std::sqrt(w0[0] * w0[0] + w0[1] * w0[1] + w0[2] * w0[2]);
    detail::CvodeRunner cv(3, 0, rtol, {rtol * 1e-3 * scale, rtol * 1e-3 * scale, rtol * 1e-3 * scale});
    cv.rhs = [&](double, const double* w, double* wd) {
        wd[0] = (I[1] - I[2]) * w[1] * w[2] / I[0];
        wd[1] = (I[2] - I[0]) * w[2] * w[0] / I[1];
        wd[2] = (I[0] - I[1]) * w[0] * w[1] / I[2];
    };
    std::vector<std::array<double, 3>> out;
    out.reserve(times.size());
    double y[3] = {w0[0], w0[1], w0[2]};
    cv.start(0.0, y);
    double t = 0.0;
    std::vector<int> found;
    for (double ts : times) {
        while (t < ts) cv.step(ts, t, y, found);
        out.push_back({y[0], y[1], y[2]});
    }
    return out;
}

namespace {
template <class F>
double gauss5(F f, double a, double b) {
    static const double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
    static const double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891, 0.2369268850561891};
    double s = 0.0;
    for (int k = 0; k < 5; ++k) s += w[k] * f(0.5 * (a + b) + 0.5 * (b - a) * x[k]);
    return 0.5 * (b - a) * s;
}
}  // namespace

AxialUnion two_sphere_union(double r1, double r2, double d) {
    if (!(d > std::abs(r1 - r2) && d < r1 + r2)) throw std::invalid_argument("two_sphere_union: expected |r1 − r2| < d < r1 + r2");
    const double zs = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    auto rho2 = [&](double z) { return z <= zs ? r1 * r1 - z * z : r2 * r2 - (z - d) * (z - d); };
    auto integ = [&](auto f) { return gauss5(f, -r1, zs) + gauss5(f, zs, d + r2); };
    AxialUnion u;
    u.volume = integ([&](double z) { return M_PI * rho2(z); });
    u.centroid_z = integ([&](double z) { return M_PI * z * rho2(z); }) / u.volume;
    u.axial_moment = integ([&](double z) { return 0.5 * M_PI * rho2(z) * rho2(z); });
    u.transverse_moment =
        integ([&](double z) { return M_PI * (0.25 * rho2(z) * rho2(z) + z * z * rho2(z)); }) - u.volume * u.centroid_z * u.centroid_z;
    return u;
}

double sphere_lens_volume(double r1, double r2, double d) {
    const double s = r1 + r2 - d;
    return M_PI * s * s * (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) * (r1 - r2)) / (12.0 * d);
}

}  // namespace tabor::verification
