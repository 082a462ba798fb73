#include "tabor/dem/interaction.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "tabor/laws/contact_laws.hpp"

namespace tabor::dem {

NormalModel parse_normal_model(std::string_view name) {
    if (name == "hertz" || name == "hertz_mindlin") return NormalModel::hertz;
    if (name == "jkr_edem_v1") return NormalModel::jkr_edem_v1;
    if (name == "jkr_hysteretic") return NormalModel::jkr_hysteretic;
    if (name == "dmt") return NormalModel::dmt;
    if (name == "thornton_ning") return NormalModel::thornton_ning;
    if (name == "eepa") return NormalModel::eepa;
    if (name == "tabulated") return NormalModel::tabulated;
    throw std::invalid_argument("unknown normal model '" + std::string(name) +
                                "' (expected one of: hertz, jkr_edem_v1, jkr_hysteretic, dmt, thornton_ning, eepa, tabulated)");
}

RollingModel parse_rolling_model(std::string_view name) {
    if (name == "none") return RollingModel::none;
    if (name == "type_a") return RollingModel::type_a;
    if (name == "type_c") return RollingModel::type_c;
    throw std::invalid_argument("unknown rolling model '" + std::string(name) +
                                "' (expected one of: none, type_a, type_c)");
}

SlipRule parse_slip_rule(std::string_view name) {
    if (name == "spring_carries_cap") return SlipRule::spring_carries_cap;
    if (name == "spring_capped") return SlipRule::spring_capped;
    throw std::invalid_argument("unknown slip rule '" + std::string(name) + "' (expected one of: spring_carries_cap, spring_capped)");
}

std::string_view to_string(SlipRule r) {
    switch (r) {
        case SlipRule::spring_carries_cap: return "spring_carries_cap";
        case SlipRule::spring_capped: return "spring_capped";
    }
    return "?";
}

std::string_view to_string(NormalModel m) {
    switch (m) {
        case NormalModel::hertz: return "hertz";
        case NormalModel::jkr_edem_v1: return "jkr_edem_v1";
        case NormalModel::jkr_hysteretic: return "jkr_hysteretic";
        case NormalModel::dmt: return "dmt";
        case NormalModel::thornton_ning: return "thornton_ning";
        case NormalModel::eepa: return "eepa";
        case NormalModel::tabulated: return "tabulated";
    }
    return "?";
}

std::string_view to_string(RollingModel m) {
    switch (m) {
        case RollingModel::none: return "none";
        case RollingModel::type_a: return "type_a";
        case RollingModel::type_c: return "type_c";
    }
    return "?";
}

namespace {
PairCoefficients make_coefficients(const Material& a, const Material& b, const Interaction& in) {
    PairCoefficients c;
    c.in = in;
    c.e_star_pa = contact::effective_modulus(a.youngs_modulus_pa, a.poisson_ratio, b.youngs_modulus_pa, b.poisson_ratio);
    c.g_star_pa = contact::effective_shear_modulus(a.youngs_modulus_pa, a.poisson_ratio, b.youngs_modulus_pa, b.poisson_ratio);
    c.damping_beta = contact::edem_damping_beta(in.restitution);
    c.jkr_c = (in.work_of_adhesion_j_m2 > 0.0 && std::isfinite(c.e_star_pa) && c.e_star_pa > 0.0)
                  ? std::sqrt(2.0 * std::numbers::pi * in.work_of_adhesion_j_m2 / c.e_star_pa)
                  : 0.0;
    c.tangential_damping_ratio = c.e_star_pa > 0.0 ? std::sqrt(4.0 * c.g_star_pa / c.e_star_pa) : 0.0;
    return c;
}
}  // namespace

InteractionTable::InteractionTable(std::vector<Material> species_materials, std::vector<Material> geometry_materials)
    : species_(std::move(species_materials)), geometries_(std::move(geometry_materials)) {
    pp_.resize(species_.size() * species_.size());
    pw_.resize(species_.size() * geometries_.size());
    for (std::size_t a = 0; a < species_.size(); ++a) {
        for (std::size_t b = 0; b < species_.size(); ++b) pp_[a * species_.size() + b] = make_coefficients(species_[a], species_[b], {});
        for (std::size_t g = 0; g < geometries_.size(); ++g) pw_[a * geometries_.size() + g] = make_coefficients(species_[a], geometries_[g], {});
    }
}

void InteractionTable::set_pair(std::size_t a, std::size_t b, const Interaction& in) {
    pp_[a * species_.size() + b] = make_coefficients(species_[a], species_[b], in);
    pp_[b * species_.size() + a] = make_coefficients(species_[b], species_[a], in);
}

void InteractionTable::set_wall(std::size_t s, std::size_t g, const Interaction& in) {
    pw_[s * geometries_.size() + g] = make_coefficients(species_[s], geometries_[g], in);
}

}  // namespace tabor::dem
