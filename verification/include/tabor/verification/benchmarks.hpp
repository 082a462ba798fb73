// Tabor verification — the Chung & Ooi (2011) single-impact benchmarks and the Thornton–Ning JKR
// sticking/restitution case, as data the comparison harness can run (through the ODE references
// here and through the DEM engine).
//
// Source of the inputs: Y.C. Chung, J.Y. Ooi, Granular Matter 13 (2011) 643–656,
// doi:10.1007/s10035-011-0277-0, AS TRANSCRIBED in data/impact_benchmarks.md from public
// re-implementations (Yade's Chung–Ooi scripts, Kratos DEMApplication benchmarks, LAMMPS
// unittest/granular) — the paper itself was not at hand. Tests 5–8 follow Kratos' versions.
// Thornton–Ning: C. Thornton, Z. Ning, Powder Technol. 99 (1998) 154.
#pragma once

#include <string>
#include <vector>

#include "tabor/verification/single_contact_ode.hpp"

namespace tabor::verification {

struct BenchMaterial {
    std::string name;
    double E = 0.0, nu = 0.0, rho = 0.0;
};

/// One benchmark case: two bodies (j may be a wall), the law, and the sweep of initial conditions.
struct BenchmarkCase {
    std::string name;         ///< e.g. "chung_ooi_1_glass"
    int chung_ooi_test = 0;   ///< 1..8, 0 for Thornton–Ning
    std::string description;
    std::string source;       ///< where the inputs come from
    BenchMaterial material_i, material_j;  ///< material_j.E = +inf: rigid wall
    double radius_i = 0.0, radius_j = 0.0; ///< radius_j = +inf: wall
    bool j_is_wall = true;
    ObliqueSpec model;        ///< normal law, damping (restitution), friction
    std::vector<ObliqueInitial> impacts;   ///< initial conditions (one per sweep point)
    std::string compare;      ///< quantities to compare
};

/// Bodies and effective properties of a case.
ContactPair benchmark_pair(const BenchmarkCase& c);

/// The Chung & Ooi tests 1–8 (materials as in impact_benchmarks.md; test 1 and 2 one case per
/// material, test 3 one case per (material, e) with e ∈ {0.2, 0.4, 0.6, 0.8, 1.0}, test 4 one case
/// per material with incidence 5…85° at 3.9 m/s).
std::vector<BenchmarkCase> chung_ooi_cases();

/// Thornton–Ning JKR impact: hysteretic JKR, a sweep of impact speeds around v_s (0.5 … 20 v_s),
/// undamped, so that e(v) = √(1 − (v_s/v)²) exactly. Inputs (documented in benchmarks.cpp): a
/// 10 µm-radius particle pair with the PA6-like properties of the seed study scale (E = 2 GPa,
/// ν = 0.4, ρ = 1140, w = 0.05 J/m²) — a representative cohesive-powder case, not TN98's numbers.
BenchmarkCase thornton_ning_case();

}  // namespace tabor::verification
