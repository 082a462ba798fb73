// Tabor FEM reference — pure physics functions (see physics.hpp for equations and sources).
#include "tabor/fem/physics.hpp"

#include <numbers>

#include "tabor/laws/contact_laws.hpp"

namespace tabor::fem {

double lj_traction(double gap, double w, double z0) {
    const double s = z0 / gap, s3 = s * s * s;
    return 8.0 * w / (3.0 * z0) * (s3 - s3 * s3 * s3);
}

double lj_traction_derivative(double gap, double w, double z0) {
    const double s = z0 / gap, s2 = s * s, s4 = s2 * s2;
    return 8.0 * w / (3.0 * z0 * z0) * (9.0 * s4 * s4 * s2 - 3.0 * s4);
}

double lj_potential(double gap, double w, double z0) {
    const double s = z0 / gap, s2 = s * s, s4 = s2 * s2;
    return -4.0 * w / 3.0 * s2 + w / 3.0 * s4 * s4;
}

double lj_max_tension(double w, double z0) { return 16.0 * w / (9.0 * std::sqrt(3.0) * z0); }

SurfaceResponse lj_response(double gap, double w, double z0) {
    const double hc = lj_safeguard_gap_fraction * z0;
    if (gap >= hc) return {lj_traction(gap, w, z0), lj_traction_derivative(gap, w, z0), lj_potential(gap, w, z0)};
    const double pc = lj_traction(hc, w, z0), dpc = lj_traction_derivative(hc, w, z0), d = gap - hc;
    return {pc + dpc * d, dpc, lj_potential(hc, w, z0) + pc * d + 0.5 * dpc * d * d};
}

double tabor_parameter(double Rstar, double Estar, double w, double z0) {
    return std::cbrt(Rstar * w * w / (Estar * Estar * z0 * z0 * z0));
}

double equilibrium_distance_for_tabor(double Rstar, double Estar, double w, double mu) {
    return std::cbrt(Rstar * w * w / (Estar * Estar)) / mu;
}

double maugis_lambda_per_tabor() {
    // σ0 = 16w/(9√3 z0) in λ = σ0 (9R*/(2πwE*²))^{1/3}: λ = (16/(9√3)) (9/(2π))^{1/3} (R*w²/(E*²z0³))^{1/3}
    return 16.0 / (9.0 * std::sqrt(3.0)) * std::cbrt(9.0 / (2.0 * std::numbers::pi));
}

double maugis_lambda_from_tabor(double mu) { return maugis_lambda_per_tabor() * mu; }

const char* tabor_regime(double mu) {
    if (mu >= 5.0) return "JKR";
    if (mu <= 0.1) return "DMT";
    return "Maugis-Dugdale";
}

FemContact fem_contact_from_spheres(const TwoSpheres& s) {
    FemContact c;
    c.effective_radius_m = contact::effective_radius(s.radius1_m, s.radius2_m);
    c.effective_modulus_pa = contact::effective_modulus(s.youngs_modulus1_pa, s.poisson_ratio1, s.youngs_modulus2_pa, s.poisson_ratio2);
    c.radius1_m = s.radius1_m;
    c.radius2_m = s.radius2_m;
    return c;
}

double equal_sphere_youngs_modulus(double Estar, double poisson_ratio) { return 2.0 * Estar * (1.0 - poisson_ratio * poisson_ratio); }

double sphere_profile_gap(double r, double R1, double R2) {
    // R - sqrt(R² - r²) = r²/(R + sqrt(R² - r²)); R = inf gives 0.
    // beyond a sphere's radius there is no facing surface: infinite gap (no traction)
    auto sag = [r](double R) {
        return std::isinf(R) ? 0.0 : r < R ? r * r / (R + std::sqrt(R * R - r * r)) : std::numeric_limits<double>::infinity();
    };
    return sag(R1) + sag(R2);
}

}  // namespace tabor::fem
