#include "tabor/laws/parameter_map.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tabor::contact {

namespace {
void require_positive(double v, const char* what) {
    if (!(std::isfinite(v) && v > 0.0))
        throw std::invalid_argument(std::string("coupling: ") + what + " must be finite and > 0 (got " + std::to_string(v) + ")");
}
}  // namespace

MaugisScales maugis_scales(const DemContactParameters& p) {
    require_positive(p.effective_radius_m, "effective radius R*");
    require_positive(p.effective_modulus_pa, "effective modulus E*");
    require_positive(p.work_of_adhesion_j_m2, "work of adhesion w");
    require_positive(p.equilibrium_distance_m, "equilibrium distance z0");
    constexpr double pi = std::numbers::pi;
    const double R = p.effective_radius_m, E = p.effective_modulus_pa, w = p.work_of_adhesion_j_m2, z0 = p.equilibrium_distance_m;
    const double K = 4.0 * E / 3.0;
    MaugisScales s;
    s.force_n = pi * w * R;
    s.approach_m = std::cbrt(pi * pi * w * w * R / (K * K));
    s.contact_radius_m = std::cbrt(pi * w * R * R / K);
    s.energy_j = s.force_n * s.approach_m;
    s.tabor_parameter = std::cbrt(R * w * w / (E * E * z0 * z0 * z0));
    s.z0_over_approach = z0 / s.approach_m;
    return s;
}

double equilibrium_distance_for_tabor(double R, double E, double w, double mu) {
    require_positive(R, "effective radius R*");
    require_positive(E, "effective modulus E*");
    require_positive(w, "work of adhesion w");
    require_positive(mu, "Tabor parameter");
    return std::cbrt(R * w * w / (E * E)) / mu;
}

DimensionalPoint to_dimensional(const MaugisScales& s, double delta_bar, double force_bar) {
    return {delta_bar * s.approach_m, force_bar * s.force_n};
}

DimensionalPoint to_nondimensional(const MaugisScales& s, double overlap_m, double force_n) {
    return {overlap_m / s.approach_m, force_n / s.force_n};
}

}  // namespace tabor::contact
