// Tests of the FEM reference's pure physics functions (tabor/fem/physics.hpp).
// Every reference value says where it comes from: the definition of the law (integrals and
// extrema computed here numerically, independently of the closed forms), PHYSICS_NOTES
// (docs/contact_physics.md), or Johnson (1985) for the effective properties.
#include "tabor/fem/physics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

namespace tf = tabor::fem;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double w = 0.02, z0 = 4e-10;  // any positive values; results are checked relative

double central(const std::function<double(double)>& f, double x, double h) { return (f(x + h) - f(x - h)) / (2 * h); }

// Composite Simpson on [a, b] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int n) {
    const double h = (b - a) / n;
    double s = f(a) + f(b);
    for (int i = 1; i < n; ++i) s += f(a + i * h) * ((i % 2) ? 4.0 : 2.0);
    return s * h / 3.0;
}

}  // namespace

TEST(LennardJonesLaw, ZeroAtEquilibriumDistance) {
    EXPECT_NEAR(tf::lj_traction(z0, w, z0), 0.0, 1e-12 * w / z0);
    EXPECT_GT(tf::lj_traction(1.5 * z0, w, z0), 0.0);  // tension beyond z0
    EXPECT_LT(tf::lj_traction(0.9 * z0, w, z0), 0.0);  // repulsion inside
}

TEST(LennardJonesLaw, IntegralFromZ0ToInfinityIsTheWorkOfAdhesion) {
    // definition of w [PHYSICS_NOTES]: ∫_{z0}^{∞} p dh = w. Substitute h = z0/t, dh = z0/t² dt, t ∈ (0, 1].
    const auto f = [](double t) { return t > 0 ? tf::lj_traction(z0 / t, w, z0) * z0 / (t * t) : 0.0; };
    EXPECT_NEAR(simpson(f, 0.0, 1.0, 20000) / w, 1.0, 1e-10);
}

TEST(LennardJonesLaw, MaximumTensionAndItsLocation) {
    // PHYSICS_NOTES: maximum 16w/(9√3 z0) at h = 3^{1/6} z0; found here by a golden-section search.
    double lo = z0, hi = 3 * z0;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 200; ++i) {
        const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
        if (tf::lj_traction(x1, w, z0) > tf::lj_traction(x2, w, z0)) hi = x2; else lo = x1;
    }
    const double h_max = 0.5 * (lo + hi);
    EXPECT_NEAR(h_max / z0, std::pow(3.0, 1.0 / 6.0), 1e-7);
    EXPECT_NEAR(tf::lj_traction(h_max, w, z0) / tf::lj_max_tension(w, z0), 1.0, 1e-12);
    EXPECT_NEAR(tf::lj_max_tension(w, z0) * z0 / w, 16.0 / (9.0 * std::sqrt(3.0)), 1e-14);
    EXPECT_NEAR(tf::lj_traction_derivative(h_max, w, z0) * z0 * z0 / w, 0.0, 1e-6);
}

TEST(LennardJonesLaw, DerivativeAndPotentialAgreeWithFiniteDifferences) {
    for (double h : {0.6 * z0, 0.9 * z0, z0, 1.2 * z0, 2.0 * z0, 7.0 * z0}) {
        const double dp = central([](double x) { return tf::lj_traction(x, w, z0); }, h, 1e-6 * h);
        EXPECT_NEAR(tf::lj_traction_derivative(h, w, z0) / dp, 1.0, 1e-6) << h / z0;
        const double dphi = central([](double x) { return tf::lj_potential(x, w, z0); }, h, 1e-6 * h);
        EXPECT_NEAR((tf::lj_traction(h, w, z0) - dphi) * z0 / w, 0.0, 1e-7) << h / z0;
    }
    EXPECT_NEAR(tf::lj_potential(z0, w, z0) / w, -1.0, 1e-14);  // φ(z0) = −w: the work of separation
    EXPECT_NEAR(tf::lj_potential(1e6 * z0, w, z0) / w, 0.0, 1e-11);
}

TEST(LennardJonesLaw, SafeguardIsC1AndKeepsThePotentialConsistent) {
    const double hc = tf::lj_safeguard_gap_fraction * z0;
    const auto above = tf::lj_response(hc * (1 + 1e-12), w, z0), below = tf::lj_response(hc * (1 - 1e-12), w, z0);
    EXPECT_NEAR(above.traction / below.traction, 1.0, 1e-9);
    EXPECT_NEAR(above.derivative / below.derivative, 1.0, 1e-9);
    EXPECT_NEAR(above.potential / below.potential, 1.0, 1e-9);
    for (double h : {-0.5 * z0, 0.1 * z0, 0.4 * z0}) {  // φ' = p and p' = dp/dh below h_c too
        const double dphi = central([](double x) { return tf::lj_response(x, w, z0).potential; }, h, 1e-4 * z0);
        EXPECT_NEAR(tf::lj_response(h, w, z0).traction / dphi, 1.0, 1e-8);
        const double dp = central([](double x) { return tf::lj_response(x, w, z0).traction; }, h, 1e-4 * z0);
        EXPECT_NEAR(tf::lj_response(h, w, z0).derivative / dp, 1.0, 1e-8);
    }
    for (double h : {0.7 * z0, 3.0 * z0}) {  // exact law above h_c
        EXPECT_EQ(tf::lj_response(h, w, z0).traction, tf::lj_traction(h, w, z0));
    }
}

TEST(PenaltyLaw, RepulsiveOnlyWithConsistentPotential) {
    const double k = 1e18;
    EXPECT_EQ(tf::penalty_traction(1e-9, k), 0.0);
    EXPECT_DOUBLE_EQ(tf::penalty_traction(-1e-9, k), -1e9);
    EXPECT_EQ(tf::penalty_traction_derivative(-1e-9, k), k);
    EXPECT_DOUBLE_EQ(tf::penalty_potential(-1e-9, k), 0.5 * k * 1e-18);
    EXPECT_EQ(tf::penalty_potential(1e-9, k), 0.0);
}

TEST(TaborParameter, DefinitionAndInverse) {
    const double R = 13.75e-6, E = 1.9e9;
    // μ = (R* w²/(E*² z0³))^{1/3} [Tabor 1977; PHYSICS_NOTES], evaluated here as a power
    EXPECT_NEAR(tf::tabor_parameter(R, E, w, z0) / std::pow(R * w * w / (E * E * z0 * z0 * z0), 1.0 / 3.0), 1.0, 1e-14);
    EXPECT_NEAR(tf::tabor_parameter(R, E, w, tf::equilibrium_distance_for_tabor(R, E, w, 3.7)), 3.7, 1e-13);
    EXPECT_STREQ(tf::tabor_regime(7.0), "JKR");
    EXPECT_STREQ(tf::tabor_regime(0.05), "DMT");
    EXPECT_STREQ(tf::tabor_regime(1.0), "Maugis-Dugdale");
}

TEST(TaborParameter, MaugisLambdaMatchesTheLennardJonesMaximumTension) {
    // λ = σ0 (9R*/(2πwE*²))^{1/3} with σ0 = the LJ maximum tension [M92]; PHYSICS_NOTES quotes 1.157 μ.
    const double R = 13.75e-6, E = 1.9e9;
    const double lambda = tf::lj_max_tension(w, z0) * std::cbrt(9.0 * R / (2.0 * pi * w * E * E));
    EXPECT_NEAR(tf::maugis_lambda_from_tabor(tf::tabor_parameter(R, E, w, z0)) / lambda, 1.0, 1e-13);
    EXPECT_NEAR(tf::maugis_lambda_per_tabor(), 1.157, 5e-4);
}

TEST(DemToFemMap, EffectiveRadiusAndModulus) {
    // [J85 ch. 4]: 1/R* = 1/R1 + 1/R2, 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2
    tf::TwoSpheres eq{27.5e-6, 3.4e9, 0.35, 27.5e-6, 3.4e9, 0.35};
    const auto c = tf::fem_contact_from_spheres(eq);
    EXPECT_NEAR(c.effective_radius_m / (27.5e-6 / 2), 1.0, 1e-15);
    EXPECT_NEAR(c.effective_modulus_pa / (3.4e9 / (2 * (1 - 0.35 * 0.35))), 1.0, 1e-15);
    EXPECT_NEAR(tf::equal_sphere_youngs_modulus(c.effective_modulus_pa, 0.35) / 3.4e9, 1.0, 1e-15);  // and back
    tf::TwoSpheres wall{10e-6, 3.4e9, 0.35};  // rigid flat: R2 = E2 = inf
    const auto cw = tf::fem_contact_from_spheres(wall);
    EXPECT_EQ(cw.effective_radius_m, 10e-6);
    EXPECT_NEAR(cw.effective_modulus_pa / (3.4e9 / (1 - 0.35 * 0.35)), 1.0, 1e-15);
    tf::TwoSpheres un{10e-6, 3.4e9, 0.35, 30e-6, 69e9, 0.33};
    const auto cu = tf::fem_contact_from_spheres(un);
    EXPECT_NEAR(cu.effective_radius_m / 7.5e-6, 1.0, 1e-15);
    EXPECT_NEAR(cu.effective_modulus_pa / (1.0 / ((1 - 0.35 * 0.35) / 3.4e9 + (1 - 0.33 * 0.33) / 69e9)), 1.0, 1e-15);
    EXPECT_EQ(cu.radius1_m, 10e-6);
    EXPECT_EQ(cu.radius2_m, 30e-6);
}

TEST(DemToFemMap, SphereProfileIsTheParaboloidToLeadingOrder) {
    // R − √(R² − r²) = r²/(2R) (1 + r²/(4R²) + ...): the two-sphere sags against r²/(2R*)
    const double R1 = 10e-6, R2 = 30e-6, Rs = 7.5e-6;
    for (double r : {1e-8, 1e-7, 1e-6}) {
        const double exact = r * r / (2 * R1) * (1 + r * r / (4 * R1 * R1)) + r * r / (2 * R2) * (1 + r * r / (4 * R2 * R2));
        EXPECT_NEAR(tf::sphere_profile_gap(r, R1, R2) / exact, 1.0, 2.0 * std::pow(r / R1, 4) + 1e-14) << r;
        EXPECT_NEAR(tf::sphere_profile_gap(r, R1, R2) / tf::paraboloid_profile_gap(r, Rs), 1.0, 0.3 * (r / R1) * (r / R1)) << r;
    }
    EXPECT_EQ(tf::sphere_profile_gap(2e-6, 1e-6, 5e-6), std::numeric_limits<double>::infinity());  // no facing surface
}

// The adaptive mesh's edge criterion (physics.hpp: contact_edge_window, edge_surface_target): the
// stated formulas, evaluated by hand for lengths s = 1, neck = 2 (any unit).
TEST(ContactEdgeWindow, CellAndWindowFollowTheStatedFormulas) {
    const tf::EdgeLengths L{1.0, 2.0};
    // separated (a = 0): the edge is the axis; cell min(s/4, neck/4, neck/40) = 0.05
    const tf::EdgeWindow w0 = tf::contact_edge_window(0.0, L, 1.0);
    EXPECT_DOUBLE_EQ(w0.inner, 0.0);
    EXPECT_DOUBLE_EQ(w0.outer, 1.0 + 2.0 * 2.0);
    EXPECT_DOUBLE_EQ(w0.cell, 0.05);
    // a = 10: inner a − s − neck = 7, outer a + s + 2 neck = 15, cell min(0.25, 0.5, 10/40) = 0.25
    const tf::EdgeWindow w1 = tf::contact_edge_window(10.0, L, 1.0);
    EXPECT_DOUBLE_EQ(w1.inner, 7.0);
    EXPECT_DOUBLE_EQ(w1.outer, 15.0);
    EXPECT_DOUBLE_EQ(w1.cell, 0.25);
    // the mesh study scales only the cell
    EXPECT_DOUBLE_EQ(tf::contact_edge_window(10.0, L, 0.25).cell, 0.0625);
    EXPECT_DOUBLE_EQ(tf::contact_edge_window(10.0, L, 0.25).outer, 15.0);
    // widened: the inner end stays on the axis side of 0
    const tf::EdgeWindow ww = tf::widened(w1, 8.0);
    EXPECT_DOUBLE_EQ(ww.inner, 0.0);
    EXPECT_DOUBLE_EQ(ww.outer, 23.0);
    // target: the cell inside, + grading × distance outside, capped by the coarse target
    EXPECT_DOUBLE_EQ(tf::edge_surface_target(10.0, w1, 0.5, 4.0), 0.25);
    EXPECT_DOUBLE_EQ(tf::edge_surface_target(17.0, w1, 0.5, 4.0), 0.25 + 0.5 * 2.0);
    EXPECT_DOUBLE_EQ(tf::edge_surface_target(3.0, w1, 0.5, 4.0), 0.25 + 0.5 * 4.0);
    EXPECT_DOUBLE_EQ(tf::edge_surface_target(40.0, w1, 0.5, 4.0), 4.0);
}
