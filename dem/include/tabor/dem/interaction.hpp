// Tabor DEM — materials and the interaction table (per species pair and per species–geometry pair).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tabor/laws/tabulated_law.hpp"
#include "tabor/laws/contact_laws.hpp"

namespace tabor::dem {

/// Bulk elastic material of a particle species or a wall.
struct Material {
    std::string name;
    double youngs_modulus_pa = 0.0;
    double poisson_ratio = 0.0;
    double density_kg_m3 = 0.0;  ///< solid density; unused for walls
};

/// Normal contact law, chosen by name at set-up.
enum class NormalModel {
    hertz,           ///< Hertz–Mindlin (no slip), EDEM's formulation
    jkr_edem_v1,     ///< EDEM 2018/2019 JKR: one curve on approach and separation, force from δ_c on
    jkr_hysteretic,  ///< physical JKR (Thornton–Ning; EDEM "JKR V2"; LAMMPS): forms at δ = 0, breaks at δ_c
    dmt,             ///< Derjaguin–Muller–Toporov: Hertz minus the constant 2πwR*, breaks at δ = 0
    thornton_ning,   ///< Thornton & Ning 1998: JKR to the limiting pressure p_y, plastic loading, unloading with R_p
    eepa,            ///< Edinburgh elasto-plastic adhesion (Thakur et al. 2014; EDEM's EEPA)
    tabulated,       ///< FEM-resolved Lennard-Jones contact, tabulated in Maugis units (laws/tabulated_law.hpp)
};

/// Rolling resistance model.
enum class RollingModel {
    none,
    type_a,  ///< EDEM standard: constant directional torque τ = −μ_r N R_i ω̂_i (Ai et al. 2011, model A)
    type_c,  ///< elastic–plastic spring–dashpot (Ai et al. 2011, model C / EPSD)
};

/// What the Mindlin spring keeps when a step's trial force F_t = −S_t ξ − c_t v_t exceeds the
/// Coulomb cap μN. Both return the cap along the trial force for that step; they differ in ξ.
enum class SlipRule {
    /// ξ = −F_t/S_t: the spring alone is set to the cap (contact_force.hpp; verified against the
    /// CVODE oblique-impact reference, SlipRule::spring_carries_cap there). Where the trial force
    /// was over the cap only through its damping part (|S_t ξ| < μN < |F_t|) this LENGTHENS the
    /// spring: the damping force is stored as elastic energy. In a static adhesive packing with
    /// strong damping each stick-slip onset then adds energy, and the packing can heat up and fall
    /// apart (tests/dem/test_slip_rule.cpp: a two-layer bed at e = 0.1 reaches cm/s).
    spring_carries_cap,
    /// The spring is only ever shortened: if |S_t ξ| > μN it is scaled along its own direction to
    /// μN, otherwise it is kept. A slip never raises the stored energy ½S_t|ξ|². Without tangential
    /// damping the two rules are identical. No oblique-impact reference for this rule yet.
    spring_capped,
};

NormalModel parse_normal_model(std::string_view name);    ///< throws std::invalid_argument listing the choices
RollingModel parse_rolling_model(std::string_view name);  ///< throws std::invalid_argument listing the choices
std::string_view to_string(NormalModel m);
std::string_view to_string(RollingModel m);
SlipRule parse_slip_rule(std::string_view name);          ///< throws std::invalid_argument listing the choices
std::string_view to_string(SlipRule r);

/// Coefficients of one interaction (a species pair, or a species with one geometry).
/// Adhesion is stored as the work of adhesion w (J/m²) only; EDEM's interfacial energy Γ = w/2 is
/// converted at input (`contact::work_of_adhesion_from_edem_interfacial_energy`).
struct Interaction {
    double restitution = 0.5;           ///< coefficient of restitution e ∈ (0, 1]
    double sliding_friction = 0.5;      ///< μ ≥ 0
    double rolling_friction = 0.0;      ///< μ_r ≥ 0 (dimensionless, lever arm = radius)
    double work_of_adhesion_j_m2 = 0.0; ///< w ≥ 0
    NormalModel normal = NormalModel::hertz;
    RollingModel rolling = RollingModel::type_a;
    double rolling_damping_ratio = 0.3; ///< η_r of type C (fraction of the critical rolling damping)
    SlipRule slip_rule = SlipRule::spring_carries_cap;  ///< the Mindlin spring on slip (SlipRule)
    /// thornton_ning: limiting contact pressure p_y (Pa, > 0); uses work_of_adhesion_j_m2 for adhesion.
    double yield_pressure_pa = 0.0;
    /// eepa: k1, λ_p, n, f0, k_adh, χ (contact::EepaParameters documents each and its unit).
    contact::EepaParameters eepa{};
    /// tabulated: the table (Maugis units, one Tabor parameter μ), the file it came from, the LJ
    /// range z0 of this pair (with w, R*, E* it gives each contact's μ), and the relative tolerance
    /// on μ within which a contact may use the table (beyond: an error naming the contact).
    std::shared_ptr<const contact::TabulatedLaw> tabulated;
    std::string tabulated_law_file;
    double equilibrium_distance_m = 0.0;
    double tabulated_tabor_tolerance = contact::kDefaultTaborTolerance;
};

/// Pre-computed coefficients used by the force loop for one entry of the table.
struct PairCoefficients {
    Interaction in;
    double e_star_pa = 0.0;  ///< E*
    double g_star_pa = 0.0;  ///< G*
    double damping_beta = 0.0;  ///< EDEM's β = ln e/√(ln²e + π²) of `in.restitution` (≤ 0)
    double jkr_c = 0.0;         ///< √(2πw/E*) (m^{1/2}) of the JKR laws (contact::jkr_sqrt_radius_newton)
    double tangential_damping_ratio = 0.0;  ///< √(4G*/E*) = √(S_t/S_n) for S_t = 8G*a, S_n = 2E*a: c_t = c_n × this
};

/// Interaction table: `species × species` and `species × geometry` entries.
class InteractionTable {
public:
    InteractionTable() = default;
    InteractionTable(std::vector<Material> species_materials, std::vector<Material> geometry_materials);

    std::size_t species_count() const { return species_.size(); }
    std::size_t geometry_count() const { return geometries_.size(); }

    void set_pair(std::size_t a, std::size_t b, const Interaction& in);       ///< symmetric
    void set_wall(std::size_t species, std::size_t geometry, const Interaction& in);
    const Interaction& pair_interaction(std::size_t a, std::size_t b) const { return pp_[a * species_.size() + b].in; }
    const Interaction& wall_interaction(std::size_t s, std::size_t g) const { return pw_[s * geometries_.size() + g].in; }
    const PairCoefficients& pair(std::size_t a, std::size_t b) const { return pp_[a * species_.size() + b]; }
    const PairCoefficients& wall(std::size_t s, std::size_t g) const { return pw_[s * geometries_.size() + g]; }
    const Material& species_material(std::size_t s) const { return species_[s]; }
    const Material& geometry_material(std::size_t g) const { return geometries_[g]; }

private:
    std::vector<Material> species_, geometries_;
    std::vector<PairCoefficients> pp_, pw_;
};

}  // namespace tabor::dem
