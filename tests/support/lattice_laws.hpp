// Test support: the laws of the lattice beds used by the bitwise tests (test_force_chunks,
// test_sleep): softened PA6 spheres (E/10) with JKR adhesion, friction and type A rolling
// resistance between them, Hertz with friction and rolling resistance against a steel floor.
#pragma once

#include "tabor/dem/interaction.hpp"

namespace tabor::test {

inline const dem::Material kPa6Soft{"pa6", 3.4e8, 0.35, 1140.0};
inline const dem::Material kSteel{"steel", 2e11, 0.3, 7800.0};

/// jkr_edem_v1, w = 0.02 J/m², e = 0.5, μ = 0.5, μ_r = 0.1 (type A).
inline dem::Interaction adhesive_pair() {
    dem::Interaction pp;
    pp.normal = dem::NormalModel::jkr_edem_v1;
    pp.work_of_adhesion_j_m2 = 0.02;
    pp.restitution = 0.5;
    pp.sliding_friction = 0.5;
    pp.rolling_friction = 0.1;
    return pp;
}

/// Hertz, e = 0.5, μ = 0.4, μ_r = 0.1 (type A).
inline dem::Interaction hertz_wall() {
    dem::Interaction pw;
    pw.normal = dem::NormalModel::hertz;
    pw.restitution = 0.5;
    pw.sliding_friction = 0.4;
    pw.rolling_friction = 0.1;
    return pw;
}

}  // namespace tabor::test
