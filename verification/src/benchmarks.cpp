// Tabor verification — benchmark case data. Inputs from data/impact_benchmarks.md (public
// re-implementations of Chung & Ooi 2011: Yade, Kratos DEMApplication, LAMMPS unittest/granular).
#include "tabor/verification/benchmarks.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "tabor/verification/analytic.hpp"

namespace tabor::verification {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
const BenchMaterial glass{"glass", 48e9, 0.20, 2800};
const BenchMaterial limestone{"limestone", 20e9, 0.25, 2500};
const BenchMaterial al_alloy{"aluminium alloy", 70e9, 0.30, 2699};       // test 2 (ν = 0.33 in some scripts)
const BenchMaterial al_alloy_t4{"aluminium alloy", 70e9, 0.33, 2700};    // test 4
const BenchMaterial mg_alloy{"magnesium alloy", 40e9, 0.35, 1800};
const BenchMaterial alumina{"alumina", 380e9, 0.23, 4000};
const BenchMaterial cast_iron{"cast iron", 100e9, 0.25, 7000};
const BenchMaterial rigid{"rigid wall", inf, 0.0, 0.0};
const char* kSource = "Chung & Ooi, Granular Matter 13 (2011) 643; inputs as in data/impact_benchmarks.md "
                      "(Yade/Kratos/LAMMPS re-implementations; paper not checked)";

ObliqueSpec hertz_spec(double e, double mu) {
    ObliqueSpec s;
    s.normal.law = NormalLaw::hertz;
    s.normal.damping = e < 1.0;
    s.normal.restitution = e;
    s.friction = mu;
    return s;
}
}  // namespace

ContactPair benchmark_pair(const BenchmarkCase& c) {
    const Body bi = sphere(c.radius_i, c.material_i.rho);
    const Body bj = c.j_is_wall ? wall() : sphere(c.radius_j, c.material_j.rho);
    return make_pair(bi, c.material_i.E, c.material_i.nu, bj, c.material_j.E, c.material_j.nu);
}

std::vector<BenchmarkCase> chung_ooi_cases() {
    std::vector<BenchmarkCase> out;
    // Test 1: two identical spheres, ±10 m/s (relative 20 m/s), elastic.
    for (const auto& m : {glass, limestone}) {
        BenchmarkCase c{"chung_ooi_1_" + m.name, 1, "elastic normal impact of two identical spheres", kSource, m, m, 0.010, 0.010, false,
                        hertz_spec(1.0, 0.0), {{20.0, 0.0, 0.0, 0.0}}, "Hertz force-overlap curve; peak overlap, peak force, duration"};
        out.push_back(c);
    }
    // Test 2: sphere on a rigid plane, 0.2 m/s, elastic.
    for (const auto& m : {al_alloy, mg_alloy}) {
        BenchmarkCase c{"chung_ooi_2_" + m.name, 2, "elastic normal impact of a sphere on a rigid plane", kSource, m, rigid, 0.10, inf, true,
                        hertz_spec(1.0, 0.0), {{0.2, 0.0, 0.0, 0.0}}, "peak overlap, peak force, duration (rigid plane)"};
        out.push_back(c);
    }
    // Test 3: sphere on a plane of the same material, e = 0.2 ... 1.0, 3.9 m/s.
    for (const auto& m : {alumina, cast_iron})
        for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
            BenchmarkCase c{"chung_ooi_3_" + m.name + "_e" + std::to_string(e).substr(0, 3), 3, "normal impact with damping", kSource, m, m,
                            0.0025, inf, true, hertz_spec(e, 0.0), {{3.9, 0.0, 0.0, 0.0}}, "rebound/impact speed (model restitution)"};
            out.push_back(c);
        }
    // Test 4: oblique impact on a plane, resultant 3.9 m/s, incidence 5..85 deg, mu = 0.092, e = 0.98.
    for (const auto& m : {alumina, al_alloy_t4}) {
        BenchmarkCase c{"chung_ooi_4_" + m.name, 4, "oblique impact on a plane of the same material", kSource, m, m, 0.0025, inf, true,
                        hertz_spec(0.98, 0.092), {}, "tangential restitution, rebound spin, rebound angle vs incidence"};
        for (int deg = 5; deg <= 85; deg += 5) {
            const double th = deg * std::numbers::pi / 180.0;
            c.impacts.push_back({3.9 * std::cos(th), 3.9 * std::sin(th), 0.0, 0.0});
        }
        out.push_back(c);
    }
    // Test 5 (Kratos): v_n = 5 m/s, mu = 0.3, v_t/(mu v_n) swept; alumina sphere R = 2.5 mm on alumina.
    {
        BenchmarkCase c{"chung_ooi_5", 5, "oblique impact, constant normal speed, varying tangential speed", kSource, alumina, alumina, 0.0025, inf,
                        true, hertz_spec(0.98, 0.3), {}, "v_t'/(mu v_n) and R omega'/(mu v_n) vs v_t/(mu v_n)"};
        for (double r : {0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0}) c.impacts.push_back({5.0, r * 0.3 * 5.0, 0.0, 0.0});
        out.push_back(c);
    }
    // Test 6 (Kratos): spinning sphere on a plane, v_n = 0.2, R = 0.1, mu = 0.4, e = 0.5; Al alloy.
    {
        BenchmarkCase c{"chung_ooi_6", 6, "spinning sphere impacting a plane", kSource, al_alloy, al_alloy, 0.10, inf, true, hertz_spec(0.5, 0.4),
                        {}, "contact-point tangential restitution vs 3.5 mu (1+e) v_n / v_s; recoil angle"};
        for (double w : {-4.0, -2.0, -1.0, -0.5, 0.5, 1.0, 2.0, 4.0, 8.0}) c.impacts.push_back({0.2, 0.0, w, 0.0});
        out.push_back(c);
    }
    // Test 7 (Kratos): two identical spheres with equal and opposite spins, ±0.2 m/s.
    {
        BenchmarkCase c{"chung_ooi_7", 7, "two identical spheres, equal and opposite spins", kSource, al_alloy, al_alloy, 0.10, 0.10, false,
                        hertz_spec(0.5, 0.4), {}, "no relative slip: spins preserved, no tangential velocity"};
        // equal and opposite spins in the common frame roll the contact points together: ω_i = −ω_j
        for (double w : {0.5, 1.0, 2.0}) c.impacts.push_back({0.4, 0.0, w, -w});
        out.push_back(c);
    }
    // Test 8 (Kratos): spheres of different size (R = 0.1 spinning, R = 0.05 at rest), 0.2 m/s.
    {
        BenchmarkCase c{"chung_ooi_8", 8, "two spheres of different size, one spinning", kSource, al_alloy, al_alloy, 0.10, 0.05, false,
                        hertz_spec(0.5, 0.4), {}, "as test 6"};
        for (double w : {0.5, 1.0, 2.0, 4.0, 8.0}) c.impacts.push_back({0.2, 0.0, w, 0.0});
        out.push_back(c);
    }
    return out;
}

BenchmarkCase thornton_ning_case() {
    const BenchMaterial pa6{"PA6-like", 2.0e9, 0.4, 1140};
    BenchmarkCase c{"thornton_ning_jkr", 0, "JKR (hysteretic) impact of two equal spheres: sticking and e(v)",
                    "Thornton & Ning, Powder Technol. 99 (1998) 154: W = 7.09 (w^5 R*^4/E*^2)^{1/3}, e = sqrt(1 - (v_s/v)^2)",
                    pa6, pa6, 10e-6, 10e-6, false, {}, {}, "captured below v_s; restitution vs v/v_s"};
    c.model.normal.law = NormalLaw::jkr_hysteretic;
    c.model.normal.work_of_adhesion = 0.05;
    c.model.normal.damping = false;
    c.model.friction = 0.0;
    const ContactPair p = benchmark_pair(c);
    const double vs = jkr_sticking_velocity(0.05, p.e_star, p.r_star, p.m_star);
    for (double r : {0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 2.0, 5.0, 10.0, 20.0}) c.impacts.push_back({r * vs, 0.0, 0.0, 0.0});
    return c;
}

}  // namespace tabor::verification
