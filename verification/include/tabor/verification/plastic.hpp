// Tabor verification — references for the elasto-plastic adhesive laws (Thornton–Ning 1998, EEPA):
// closed forms written from the papers' relations (sharing no code with dem/contact_laws.cpp), and a
// CVODE single-contact impact ODE that calls the pure laws but handles their history itself (a
// loading phase until the turning point, then an unloading phase at fixed δ_max), independently of
// the DEM force loop's per-step history update.
//
// References:
//   [T97]  C. Thornton, J. Appl. Mech. 64 (1997) 383: elastic-perfectly plastic spheres, e(v).
//   [TN98] C. Thornton, Z. Ning, Powder Technol. 99 (1998) 154: the adhesive elastic-plastic law.
//   [Th14] S.C. Thakur et al., Granular Matter 16 (2014) 383: EEPA.
// The model equations are those of dem/contact_laws.hpp (block comments "Thornton–Ning" and "EEPA").
#pragma once

#include "tabor/dem/interaction.hpp"
#include "tabor/verification/single_contact_ode.hpp"

namespace tabor::verification {

// ---------------------------------------------------------------------------------------------
// Thornton–Ning, closed forms
// ---------------------------------------------------------------------------------------------

/// One displacement-controlled cycle 0 → δ_max → separation, in closed form. The work along the
/// JKR curve of radius ρ (R* when loading, R_p when unloading) is G_ρ(a_2) − G_ρ(a_1), with the
/// primitive of F(a)δ'(a)
///   G_ρ(a) = 8E*a⁵/(15ρ²) − (2/7)(AD/2 + 2B/ρ) a^{7/2} + πwa²,  A = 4E*/(3ρ), B = √(8πwE*), D = √(2πw/E*);
/// the plastic branch contributes F_y(δ_max − δ_y) + πp_yR*(δ_max − δ_y)²/2. Only for an elastic
/// δ_max < δ_y with w > 0 is a root needed: a(δ_max) by bisection of the monotone δ(a) on a ≥ a_c.
struct TnCycleReference {
    double yield_radius = 0.0, yield_overlap = 0.0, yield_force = 0.0;  ///< a_y, δ_y, F_y
    double yield_velocity = 0.0;        ///< impact speed that just reaches yield: ½m*v_y² = loading work to δ_y
    double max_overlap = 0.0, max_force = 0.0, contact_radius_at_max = 0.0;
    double plastic_radius = 0.0, plastic_overlap = 0.0;  ///< R_p, δ_p
    double separation_overlap = 0.0;    ///< δ_p + δ_c(R_p)
    double pull_off_force = 0.0;        ///< (3/2)πwR_p: the largest tension on the unloading curve
    double loading_work = 0.0;          ///< ∫_0^{δ_max} F dδ (from the first touch at δ = 0)
    double unloading_work = 0.0;        ///< ∫_{δ_sep}^{δ_max} F dδ along the unloading curve
    double dissipated_energy = 0.0;     ///< loading − unloading work
};
TnCycleReference thornton_ning_cycle(double w, double Estar, double Rstar, double yield_pressure, double max_overlap,
                                     double mstar = 1.0);

/// Impact (undamped) at approach speed v from the first touch: δ_max from ½m*v² = loading work
/// (a quadratic on the plastic branch), then e = √(1 − W_cycle/(½m*v²)); 0 when W_cycle ≥ ½m*v²
/// (captured). Requires v > v_y (plastic); below v_y the law is elastic JKR (see jkr_* in analytic.hpp).
struct TnImpactReference {
    TnCycleReference cycle;
    double restitution = 0.0;
    bool captured = false;
};
TnImpactReference thornton_ning_impact(double w, double Estar, double Rstar, double mstar, double yield_pressure, double v);

/// Thornton (1997), the printed closed form for the non-adhesive law, v_i > v_y:
///   e = (6√3/5)^{1/2} [1 − (1/6)(v_y/v_i)²]^{1/2} { (v_y/v_i) / [(v_y/v_i) + 2√(6/5 − (1/5)(v_y/v_i)²)] }^{1/4}
/// (1 for v_i ≤ v_y), with v_y the yield velocity. Used to cross-check thornton_ning_impact (w = 0).
double thornton_1997_restitution(double v_over_vy);

// ---------------------------------------------------------------------------------------------
// EEPA, closed forms
// ---------------------------------------------------------------------------------------------

/// One displacement-controlled cycle 0 → δ_max → 0: δ_p = δ_max λ_p^{1/n}; the unloading line meets
/// the adhesive branch at δ_min, the root of k2(δ^n − δ_p^n) + k_adh δ^χ = 0 on (0, δ_p] (closed form
/// k2δ_p/(k2 + k_adh) for n = χ = 1, else bisection of that monotone function to the last bit);
/// pull-off −f_min = −(f0 − k_adh δ_min^χ); works ∫F dδ of each branch in closed form.
struct EepaCycleReference {
    double plastic_overlap = 0.0, min_overlap = 0.0;
    double max_force = 0.0;
    double pull_off_force = 0.0;   ///< magnitude of the largest tension f_min (≥ −f0)
    double loading_work = 0.0, unloading_work = 0.0, dissipated_energy = 0.0;
};
EepaCycleReference eepa_cycle(const contact::EepaParameters& p, double max_overlap);

/// Undamped impact from δ = 0 at speed v: δ_max from ½m*v² = f0 δ_max + k1 δ_max^{n+1}/(n+1) (bisection),
/// e = √(1 − W_cycle/(½m*v²)) or captured.
struct EepaImpactReference {
    EepaCycleReference cycle;
    double max_overlap = 0.0;
    double restitution = 0.0;
    bool captured = false;
};
EepaImpactReference eepa_impact(const contact::EepaParameters& p, double mstar, double v);

// ---------------------------------------------------------------------------------------------
// CVODE impact ODE with history
// ---------------------------------------------------------------------------------------------

/// Undamped normal impact (law.restitution must be 1: these laws dissipate by plasticity) of the
/// pair under dem::NormalModel::thornton_ning or ::eepa, from the first touch (δ = 0) at approach
/// speed v_in: m*δ̈ = −F(δ, δ_max). Phase 1 (loading, δ_max = δ) until the root δ̇ = 0; phase 2
/// (unloading/reloading at the fixed δ_max of that root) until the separation root δ = δ_end
/// (Thornton–Ning: δ_sep of thornton_ning_unloading; EEPA: 0) with δ̇ < 0, or capture (the root
/// δ̇ = 0 with δ̇ increasing: a turning point inside the adhesive well, which undamped motion can
/// never leave). Result as for normal_impact; peak_force = F(δ_max), contact_duration from δ = 0 to
/// δ_end, dissipated_energy = ½m*(v_in² − v_out²), max_energy_error from the conserved
/// ½m*δ̇² + ∫F dδ (integrated as a third state).
NormalImpactResult plastic_normal_impact(const ContactPair& p, const dem::Interaction& law, double v_in, const OdeSettings& o = {});

/// Overlap at which the plastic law stops acting on separation after the maximum overlap δ_max
/// (for the DEM probe's contact duration).
double plastic_end_overlap(const ContactPair& p, const dem::Interaction& law, double max_overlap);

}  // namespace tabor::verification
