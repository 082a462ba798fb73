// Tests of the scenario readouts on synthetic data: heaps of known angle built from particles,
// force-displacement curves with known plateaus, layers of known packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "tabor/scenarios/readouts.hpp"

namespace sc = tabor::scenarios;
using tabor::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ------------------------------------------------------------------------------------------------
// Heap synthesis
// ------------------------------------------------------------------------------------------------

struct Cloud {
    std::vector<Vec3> pos;
    std::vector<double> rad;
    void add(Vec3 p, double r) { pos.push_back(p); rad.push_back(r); }
};

/// Surface of the synthetic heap: apex at base_top + H on the axis (0, 0), flank angle theta_pos
/// for azimuth |phi| <= 80 deg (x > 0 side), theta_neg for |phi| >= 100 deg, the tangent blended
/// linearly in between (a continuous surface, no cliff).
struct Cone {
    double base_top, H, theta_pos, theta_neg;
    double tan_at(double x, double y) const {
        const double a = std::abs(std::atan2(y, x)) / kDeg;
        const double w = std::clamp((a - 80.0) / 20.0, 0.0, 1.0);
        return (1.0 - w) * std::tan(theta_pos) + w * std::tan(theta_neg);
    }
    double surface(double x, double y) const {
        return base_top + H - std::hypot(x, y) * tan_at(x, y);
    }
    double base_radius(double x) const { return H / std::tan(x >= 0.0 ? theta_pos : theta_neg); }
};

/// Flat base layer on the floor z = 0: a square lattice of spheres of diameter d (regular) or
/// two random loose sub-layers of polydisperse spheres (rough), out to radius R.
void add_base_layer(Cloud& c, double R, double d, bool rough, std::mt19937_64& rng) {
    if (!rough) {
        const int n = static_cast<int>(R / d) + 1;
        for (int i = -n; i <= n; ++i)
            for (int j = -n; j <= n; ++j) {
                const double x = i * d, y = j * d;
                if (std::hypot(x, y) <= R) c.add({x, y, d / 2}, d / 2);
            }
        return;
    }
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double area = kPi * R * R;
    const int n = static_cast<int>(2.0 * area / (d * d));  // ~2 particles per d^2
    for (int k = 0; k < n; ++k) {
        const double dd = 25e-6 + 70e-6 * U(rng);
        const double rho = R * std::sqrt(U(rng)), ph = 2 * kPi * U(rng);
        c.add({rho * std::cos(ph), rho * std::sin(ph), dd / 2 + 0.5 * d * U(rng)}, dd / 2);
    }
}

/// Regular dense heap: simple cubic lattice of spheres of diameter d whose tops lie under the
/// cone surface.
void add_lattice_cone(Cloud& c, const Cone& cone, double d) {
    const double R = std::max(cone.base_radius(1.0), cone.base_radius(-1.0));
    const int n = static_cast<int>(R / d) + 1;
    const int nz = static_cast<int>(cone.H / d) + 1;
    for (int k = 0; k < nz; ++k)
        for (int i = -n; i <= n; ++i)
            for (int j = -n; j <= n; ++j) {
                const double x = i * d, y = j * d, z = cone.base_top + d / 2 + k * d;
                if (z + d / 2 <= cone.surface(x, y)) c.add({x, y, z}, d / 2);
            }
}

/// Rough polydisperse heap: diameters uniform in 25-95 um, centres at random under the cone
/// surface (tops below it, overlaps allowed, fill ~0.55 by volume), then a random jitter of
/// +-jitter in each coordinate (some particles stick out of the surface).
void add_random_cone(Cloud& c, const Cone& cone, std::mt19937_64& rng, double jitter) {
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double R = std::max(cone.base_radius(1.0), cone.base_radius(-1.0));
    const double vol = kPi * R * R * cone.H / 3.0;
    const double mean_vol = kPi / 6.0 * ((95e-6 * 95e-6 * 95e-6 * 95e-6 - 25e-6 * 25e-6 * 25e-6 * 25e-6) / (4 * 70e-6));
    const int n = static_cast<int>(0.55 * vol / mean_vol);
    int placed = 0;
    while (placed < n) {
        const double dd = 25e-6 + 70e-6 * U(rng);
        const double rho = R * std::sqrt(U(rng)), ph = 2 * kPi * U(rng);
        const double x = rho * std::cos(ph), y = rho * std::sin(ph);
        const double z = cone.base_top + dd / 2 + (cone.H - dd / 2) * U(rng);
        if (z + dd / 2 > cone.surface(x, y)) continue;
        c.add({x + jitter * (2 * U(rng) - 1), y + jitter * (2 * U(rng) - 1),
               z + jitter * (2 * U(rng) - 1)}, dd / 2);
        ++placed;
    }
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Heap tests
// ------------------------------------------------------------------------------------------------

TEST(HeapReadout, RegularLatticeConesOfKnownAngle) {
    const double d = 55e-6, R = 2.0e-3;
    for (double ang : {20.0, 37.0, 45.0}) {
        std::mt19937_64 rng(1);
        Cloud c;
        add_base_layer(c, 1.4 * R, d, false, rng);
        const Cone cone{d, R * std::tan(ang * kDeg), ang * kDeg, ang * kDeg};
        add_lattice_cone(c, cone, d);
        const auto r = sc::measure_heap(c.pos, c.rad, 0.0, 0.0, 0.0);
        ASSERT_TRUE(r.ok) << r.reason;
        std::printf("[lattice cone %4.1f deg] N=%zu measured %.3f +- %.3f deg, H=%.4g m (true %.4g), "
                    "R_base=%.4g m (true %.4g), base=%.4g m, rms=%.3g m\n",
                    ang, r.particles, r.angle_of_repose_deg, r.angle_of_repose_std_deg,
                    r.heap_height_m, cone.H, r.heap_base_radius_m, R, r.base_level_m,
                    r.fit_rms_residual_m);
        EXPECT_NEAR(r.angle_of_repose_deg, ang, 0.5);
        EXPECT_EQ(r.valid_sectors, 8);
        EXPECT_NEAR(r.base_level_m, d, 1e-12);
        EXPECT_NEAR(r.heap_height_m, cone.H, 2 * d);
        EXPECT_NEAR(r.heap_base_radius_m, R, 3 * d);
        EXPECT_LT(r.angle_of_repose_std_deg, 1.0);
    }
}

TEST(HeapReadout, RoughPolydisperseConesOfKnownAngle) {
    const double R = 2.0e-3;
    for (double ang : {20.0, 37.0, 45.0}) {
        std::mt19937_64 rng(20240 + static_cast<int>(ang));
        Cloud c;
        add_base_layer(c, 1.4 * R, 55e-6, true, rng);
        // Heap starts on the rough base: the base surface is ~ max(z + r) of that layer.
        const Cone cone{80e-6, R * std::tan(ang * kDeg), ang * kDeg, ang * kDeg};
        add_random_cone(c, cone, rng, 10e-6);
        const auto r = sc::measure_heap(c.pos, c.rad, 0.0, 0.0, 0.0);
        ASSERT_TRUE(r.ok) << r.reason;
        std::printf("[rough cone %4.1f deg] N=%zu measured %.3f +- %.3f deg, H=%.4g m, R_base=%.4g m "
                    "(true %.4g), base=%.4g m, rms=%.3g m\n",
                    ang, r.particles, r.angle_of_repose_deg, r.angle_of_repose_std_deg,
                    r.heap_height_m, r.heap_base_radius_m, R, r.base_level_m, r.fit_rms_residual_m);
        EXPECT_NEAR(r.angle_of_repose_deg, ang, 0.5);
        EXPECT_EQ(r.valid_sectors, 8);
        EXPECT_NEAR(r.heap_base_radius_m, R, 0.1 * R);
        EXPECT_GT(r.fit_rms_residual_m, 1e-6);
    }
}

TEST(HeapReadout, AsymmetricHeapHasLargeSpreadAndPerSectorAngles) {
    const double d = 55e-6, R = 2.0e-3;
    std::mt19937_64 rng(7);
    Cloud c;
    add_base_layer(c, 2.2 * R, d, true, rng);
    const double H = R * std::tan(45.0 * kDeg);
    const Cone cone{80e-6, H, 30.0 * kDeg, 45.0 * kDeg};  // x >= 0: 30 deg, x < 0: 45 deg
    add_random_cone(c, cone, rng, 10e-6);
    const auto r = sc::measure_heap(c.pos, c.rad, 0.0, 0.0, 0.0);
    ASSERT_TRUE(r.ok) << r.reason;
    ASSERT_EQ(r.sectors.size(), 8u);
    std::printf("[asymmetric 30/45] mean %.3f +- %.3f deg; sectors:", r.angle_of_repose_deg,
                r.angle_of_repose_std_deg);
    for (const auto& s : r.sectors) std::printf(" %.2f", s.angle_deg);
    std::printf("\n");
    // Sectors 0 and 7 (azimuth -45..45 deg) lie on the 30 deg side, 3 and 4 (135..225 deg) on
    // the 45 deg side; 1, 2, 5, 6 contain half a blend zone each.
    for (int s : {0, 7}) EXPECT_NEAR(r.sectors[static_cast<std::size_t>(s)].angle_deg, 30.0, 0.75) << s;
    for (int s : {3, 4}) EXPECT_NEAR(r.sectors[static_cast<std::size_t>(s)].angle_deg, 45.0, 0.75) << s;
    for (int s : {1, 6}) {
        EXPECT_GT(r.sectors[static_cast<std::size_t>(s)].angle_deg, 29.5) << s;
        EXPECT_LT(r.sectors[static_cast<std::size_t>(s)].angle_deg, 36.0) << s;
    }
    for (int s : {2, 5}) {
        EXPECT_GT(r.sectors[static_cast<std::size_t>(s)].angle_deg, 38.0) << s;
        EXPECT_LT(r.sectors[static_cast<std::size_t>(s)].angle_deg, 45.5) << s;
    }
    EXPECT_NEAR(r.angle_of_repose_deg, 37.5, 1.5);
    EXPECT_GT(r.angle_of_repose_std_deg, 6.0);  // a sharp split would give 7.5 * sqrt(8/7) = 8.0
    // The two sides have different base radii.
    EXPECT_GT(r.sectors[0].base_radius_m, 1.4 * r.sectors[3].base_radius_m);
}

TEST(HeapReadout, ExplicitBaseLevelHopperCutAndFailures) {
    const double d = 55e-6, R = 1.5e-3;
    std::mt19937_64 rng(3);
    Cloud c;
    add_base_layer(c, 1.4 * R, d, false, rng);
    const Cone cone{d, R * std::tan(37 * kDeg), 37 * kDeg, 37 * kDeg};
    add_lattice_cone(c, cone, d);
    // Powder left in a hopper above the heap: ignored with the centre-height cut.
    for (int k = 0; k < 50; ++k) c.add({1e-4 * std::cos(k), 1e-4 * std::sin(k), 3e-3}, d / 2);
    sc::HeapOptions o;
    o.base_level_m = d;
    o.max_centre_z_m = 2.5e-3;
    const auto r = sc::measure_heap(c.pos, c.rad, 0.0, 0.0, 0.0, o);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_FALSE(r.base_level_estimated);
    EXPECT_NEAR(r.angle_of_repose_deg, 37.0, 0.5);
    const auto none = sc::measure_heap({}, {}, 0.0, 0.0, 0.0);
    EXPECT_FALSE(none.ok);
    EXPECT_FALSE(none.reason.empty());
    // A flat layer only: no heap.
    Cloud flat;
    add_base_layer(flat, R, d, false, rng);
    const auto f = sc::measure_heap(flat.pos, flat.rad, 0.0, 0.0, 0.0);
    EXPECT_FALSE(f.ok);
}

// Detached particles: spheres rolling on the floor beyond the base layer set rho_max,
// and so the ring the base level is estimated from; HeapOptions::exclude_detached ignores them.
// References: the lattice base layer's tops lie at z = d, the rollers' (diameter 0.6 d, on the
// floor) at 0.6 d; a readout that ignores the rollers must equal the clean heap's bit for bit.
TEST(HeapReadout, DetachedRollersDoNotMoveTheBaseLevel) {
    const double d = 55e-6, R = 1.5e-3;
    std::mt19937_64 rng(3);
    Cloud c;
    add_base_layer(c, 1.4 * R, d, false, rng);
    const Cone cone{d, R * std::tan(37 * kDeg), 37 * kDeg, 37 * kDeg};
    add_lattice_cone(c, cone, d);
    Cloud rolled = c;
    for (int k = 0; k < 8; ++k) {  // 1.7R..1.98R from the axis, ~2 mm apart: touching nothing
        const double rho = (1.7 + 0.04 * k) * R, ph = 0.785 * k;
        rolled.add({rho * std::cos(ph), rho * std::sin(ph), 0.3 * d}, 0.3 * d);
    }
    sc::HeapOptions on;
    on.exclude_detached = true;
    const auto ref = sc::measure_heap(c.pos, c.rad, 0.0, 0.0, 0.0);
    const auto ref_on = sc::measure_heap(c.pos, c.rad, 0.0, 0.0, 0.0, on);
    const auto bad = sc::measure_heap(rolled.pos, rolled.rad, 0.0, 0.0, 0.0);
    const auto good = sc::measure_heap(rolled.pos, rolled.rad, 0.0, 0.0, 0.0, on);
    ASSERT_TRUE(ref.ok) << ref.reason;
    EXPECT_NEAR(ref.base_level_m, d, 1e-12);
    EXPECT_NEAR(ref.angle_of_repose_deg, 37.0, 0.5);
    // every sphere of the lattice heap touches a neighbour: the option changes nothing
    EXPECT_EQ(ref_on.detached_particles, 0u);
    EXPECT_EQ(ref_on.particles, ref.particles);
    EXPECT_EQ(ref_on.angle_of_repose_deg, ref.angle_of_repose_deg);
    // the rollers alone make the outer ring: the estimated base drops to their tops
    EXPECT_NEAR(bad.base_level_m, 0.6 * d, 1e-12);
    // ignored as detached, they leave the clean heap's readout
    EXPECT_EQ(good.detached_particles, 8u);
    EXPECT_EQ(good.particles, ref.particles);
    EXPECT_EQ(good.base_level_m, ref.base_level_m);
    EXPECT_EQ(good.angle_of_repose_deg, ref.angle_of_repose_deg);
    EXPECT_EQ(good.heap_height_m, ref.heap_height_m);
}

// ------------------------------------------------------------------------------------------------
// Uniaxial tests
// ------------------------------------------------------------------------------------------------

namespace {

constexpr double kArea = kPi * 0.25e-3 * 0.25e-3;  // mould diameter 0.5 mm
constexpr double kP = 141.0 * kArea;                // plateau force of fc = 141 Pa
constexpr double kX = 2e-4;                         // displacement range (m)

struct Curve { std::vector<double> x, f; };

/// n points on [0, kX]; shape(u) the noiseless force at u = x/kX; additive Gaussian noise of
/// standard deviation noise_rel * kP (seeded mt19937_64).
template <class Shape>
Curve make_curve(Shape shape, double noise_rel, unsigned seed, int n = 1000) {
    Curve c;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> N(0.0, 1.0);
    for (int k = 0; k < n; ++k) {
        const double u = static_cast<double>(k) / (n - 1);
        c.x.push_back(u * kX);
        c.f.push_back(shape(u) + noise_rel * kP * N(rng));
    }
    return c;
}

/// Linear rise to kP at u = 0.2, flat to u = 0.7, then a late rise of slope 6 kP per range.
double rise_plateau_rise(double u) {
    if (u < 0.2) return kP * u / 0.2;
    if (u < 0.7) return kP;
    return kP * (1.0 + 6.0 * (u - 0.7));
}

/// Linear rise to 1.4 kP at u = 0.15, linear drop to kP at u = 0.3, flat to the end.
double peak_then_plateau(double u) {
    if (u < 0.15) return 1.4 * kP * u / 0.15;
    if (u < 0.3) return kP * (1.4 - 0.4 * (u - 0.15) / 0.15);
    return kP;
}

}  // namespace

TEST(UniaxialReadout, RisePlateauLateRiseWithNoise) {
    const auto c = make_curve(rise_plateau_rise, 0.05, 12345);
    const auto r = sc::measure_uniaxial(c.x, c.f, kArea);
    ASSERT_TRUE(r.plateau_found) << r.reason;
    std::printf("[rise-plateau-rise 5%% noise, seed 12345] plateau %.4g N (true %.4g, err %.2f%%), "
                "std %.3g N, from %.3f to %.3f of the range (true 0.2-0.7), end: %s, fc %.2f Pa\n",
                r.plateau_force_mean_n, kP, 100 * (r.plateau_force_mean_n / kP - 1),
                r.plateau_force_std_n, r.plateau_start_m / kX, r.plateau_end_m / kX,
                r.plateau_end_cause.c_str(), r.unconfined_yield_strength_pa);
    EXPECT_NEAR(r.plateau_force_mean_n, kP, 0.02 * kP);
    EXPECT_NEAR(r.unconfined_yield_strength_pa, 141.0, 0.02 * 141.0);
    EXPECT_NEAR(r.plateau_start_m / kX, 0.2, 0.05);
    EXPECT_NEAR(r.plateau_end_m / kX, 0.7, 0.05);
    EXPECT_EQ(r.plateau_end_cause, "rise");
    EXPECT_FALSE(r.peak_force_n.has_value());
    EXPECT_FALSE(r.peak_strength_pa.has_value());
    EXPECT_NEAR(r.plateau_force_std_n, 0.05 * kP, 0.01 * kP);
}

TEST(UniaxialReadout, PeakThenPlateau) {
    const auto c = make_curve(peak_then_plateau, 0.03, 777);
    const auto r = sc::measure_uniaxial(c.x, c.f, kArea);
    ASSERT_TRUE(r.plateau_found) << r.reason;
    ASSERT_TRUE(r.peak_force_n.has_value());
    std::printf("[peak-then-plateau 3%% noise, seed 777] plateau %.4g N (err %.2f%%), from %.3f "
                "(true 0.3), peak %.4g N (true %.4g, err %.2f%%) at %.3f (true 0.15), end %s\n",
                r.plateau_force_mean_n, 100 * (r.plateau_force_mean_n / kP - 1), r.plateau_start_m / kX,
                *r.peak_force_n, 1.4 * kP, 100 * (*r.peak_force_n / (1.4 * kP) - 1),
                *r.peak_displacement_m / kX, r.plateau_end_cause.c_str());
    EXPECT_NEAR(r.plateau_force_mean_n, kP, 0.02 * kP);
    EXPECT_NEAR(r.plateau_start_m / kX, 0.3, 0.05);
    EXPECT_NEAR(*r.peak_force_n, 1.4 * kP, 0.05 * 1.4 * kP);
    EXPECT_NEAR(*r.peak_displacement_m / kX, 0.15, 0.03);
    EXPECT_NEAR(*r.peak_strength_pa, 1.4 * 141.0, 0.05 * 1.4 * 141.0);
    EXPECT_EQ(r.plateau_end_cause, "end_of_data");
}

TEST(UniaxialReadout, MonotoneRiseHasNoPlateau) {
    const auto lin = make_curve([](double u) { return kP * u; }, 0.02, 1);
    const auto convex = make_curve([](double u) { return kP * u * u; }, 0.02, 2);
    const auto concave = make_curve([](double u) { return kP * std::sqrt(u); }, 0.02, 3);
    for (const auto* c : {&lin, &convex, &concave}) {
        const auto r = sc::measure_uniaxial(c->x, c->f, kArea);
        EXPECT_FALSE(r.plateau_found);
        EXPECT_NE(r.reason.find("no plateau"), std::string::npos) << r.reason;
        EXPECT_EQ(r.unconfined_yield_strength_pa, 0.0);
        EXPECT_FALSE(r.peak_force_n.has_value());
    }
    std::printf("[monotone rise] reason: %s\n", sc::measure_uniaxial(lin.x, lin.f, kArea).reason.c_str());
    // Bad input is reported, not thrown.
    EXPECT_FALSE(sc::measure_uniaxial({0, 1}, {0, 1}, kArea).reason.empty());
    std::vector<double> back(lin.x.rbegin(), lin.x.rend());
    EXPECT_NE(sc::measure_uniaxial(back, lin.f, kArea).reason.find("non-decreasing"), std::string::npos);
}

TEST(UniaxialReadout, BrittlePeakWithoutPlateau) {
    // Rise to 1.5 kP at u = 0.4, then a steady decline to 0.2 kP: a peak, no plateau.
    const auto c = make_curve([](double u) { return u < 0.4 ? 1.5 * kP * u / 0.4 : kP * (1.5 - 1.3 * (u - 0.4) / 0.6); },
                              0.03, 55);
    const auto r = sc::measure_uniaxial(c.x, c.f, kArea);
    EXPECT_FALSE(r.plateau_found);
    ASSERT_TRUE(r.peak_force_n.has_value()) << r.reason;
    std::printf("[brittle peak 3%% noise, seed 55] no plateau; peak %.4g N (true %.4g, err %.2f%%) at %.3f (true 0.4)\n",
                *r.peak_force_n, 1.5 * kP, 100 * (*r.peak_force_n / (1.5 * kP) - 1), *r.peak_displacement_m / kX);
    EXPECT_NEAR(*r.peak_force_n, 1.5 * kP, 0.05 * 1.5 * kP);
    EXPECT_NEAR(*r.peak_displacement_m / kX, 0.4, 0.03);
}

// Stick-slip plateau: a bed whose spheres do not roll (type A static_kinetic) fails in slip
// events; between them the lid force relaxes. Shape: linear rise to kP at u = 0.1, then on
// [0.1, 0.6] eight teeth that each decay linearly from 1.15 kP to 0.85 kP and jump back (their
// mean is kP by construction), then a late rise of slope 6 kP per range; 3 % noise. The plateau
// mean must be kP within 3 % (the teeth are cut at the plateau's ends: up to half a tooth, ±15 %
// over 1/16 of the plateau, biases the mean by < 1 %) and must span most of [0.1, 0.6].
TEST(UniaxialReadout, StickSlipSawtoothPlateau) {
    const auto shape = [](double u) {
        if (u < 0.1) return kP * u / 0.1;
        if (u < 0.6) {
            const double phase = std::fmod((u - 0.1) / (0.5 / 8.0), 1.0);
            return kP * (1.15 - 0.30 * phase);
        }
        return kP * (1.0 + 6.0 * (u - 0.6));
    };
    const auto c = make_curve(shape, 0.03, 4242);
    const auto r = sc::measure_uniaxial(c.x, c.f, kArea);
    ASSERT_TRUE(r.plateau_found) << r.reason;
    std::printf("[stick-slip sawtooth ±15%%, 3%% noise, seed 4242] plateau %.4g N (err %.2f%%) from %.3f to %.3f (true 0.1-0.6), end %s\n",
                r.plateau_force_mean_n, 100 * (r.plateau_force_mean_n / kP - 1), r.plateau_start_m / kX, r.plateau_end_m / kX,
                r.plateau_end_cause.c_str());
    EXPECT_NEAR(r.plateau_force_mean_n, kP, 0.03 * kP);
    EXPECT_GT(r.plateau_end_m - r.plateau_start_m, 0.3 * kX);
    EXPECT_EQ(r.plateau_end_cause, "rise");
}

TEST(UniaxialReadout, MovingMedianMatchesBruteForce) {
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<int> D(0, 20);  // many ties
    std::vector<double> v(301);
    for (double& e : v) e = D(rng);
    for (int w : {1, 4, 5, 31, 400}) {
        const auto m = sc::moving_median(v, w);
        const int h = (w % 2 == 0 ? w + 1 : w) / 2;
        for (int i = 0; i < static_cast<int>(v.size()); ++i) {
            std::vector<double> win(v.begin() + std::max(0, i - h),
                                    v.begin() + std::min(static_cast<int>(v.size()), i + h + 1));
            std::sort(win.begin(), win.end());
            const std::size_t k = win.size();
            const double ref = k % 2 ? win[k / 2] : 0.5 * (win[k / 2 - 1] + win[k / 2]);
            ASSERT_EQ(m[static_cast<std::size_t>(i)], ref) << "w=" << w << " i=" << i;
        }
    }
}

TEST(UniaxialReadout, NoiseRobustnessOverSeeds) {
    for (double noise : {0.05, 0.10}) {
        double worst = 0.0, worst_start = 0.0, worst_end = 0.0;
        int found = 0;
        for (unsigned seed = 100; seed < 150; ++seed) {
            const auto c = make_curve(rise_plateau_rise, noise, seed);
            const auto r = sc::measure_uniaxial(c.x, c.f, kArea);
            if (!r.plateau_found) continue;
            ++found;
            worst = std::max(worst, std::abs(r.plateau_force_mean_n / kP - 1));
            worst_start = std::max(worst_start, std::abs(r.plateau_start_m / kX - 0.2));
            worst_end = std::max(worst_end, std::abs(r.plateau_end_m / kX - 0.7));
        }
        std::printf("[noise %.0f%%, seeds 100-149] plateau found %d/50, worst mean error %.2f%%, "
                    "worst start error %.3f, worst end error %.3f (fractions of the range)\n",
                    100 * noise, found, 100 * worst, worst_start, worst_end);
        if (noise == 0.05) {
            EXPECT_EQ(found, 50);
            EXPECT_LT(worst, 0.02);
        }
    }
}

// ------------------------------------------------------------------------------------------------
// Spreading tests
// ------------------------------------------------------------------------------------------------

TEST(SpreadingGeometry, DiscRectangleAndSphereBoxVolumes) {
    const double r = 1.0;
    // Quarter, half and full disc; rectangle inside the disc.
    EXPECT_NEAR(sc::disc_rectangle_area(0, 0, r, 0, 5, 0, 5), kPi / 4, 1e-14);
    EXPECT_NEAR(sc::disc_rectangle_area(0, 0, r, -5, 5, 0, 5), kPi / 2, 1e-14);
    EXPECT_NEAR(sc::disc_rectangle_area(0, 0, r, -5, 5, -5, 5), kPi, 1e-14);
    EXPECT_NEAR(sc::disc_rectangle_area(0, 0, r, -0.5, 0.5, -0.3, 0.6), 0.9, 1e-14);
    EXPECT_EQ(sc::disc_rectangle_area(0, 0, r, 1.0, 2.0, -1, 1), 0.0);
    // Generic case against a fine midpoint rule on the chord length.
    {
        const double cx = 0.3, cy = -0.2, x0 = -0.4, x1 = 0.9, y0 = -0.7, y1 = 0.35;
        const int m = 2000000;
        double a = 0.0;
        for (int k = 0; k < m; ++k) {
            const double x = x0 + (x1 - x0) * (k + 0.5) / m;
            const double s = std::sqrt(std::max(0.0, r * r - (x - cx) * (x - cx)));
            a += std::max(0.0, std::min(y1, cy + s) - std::max(y0, cy - s));
        }
        a *= (x1 - x0) / m;
        EXPECT_NEAR(sc::disc_rectangle_area(cx, cy, r, x0, x1, y0, y1), a, 1e-9);
    }
    const double V = 4.0 / 3.0 * kPi;
    EXPECT_NEAR(sc::sphere_box_volume({0, 0, 0}, r, 0, 5, 0, 5, -5, 5), V / 4, 1e-13);
    EXPECT_NEAR(sc::sphere_box_volume({0, 0, 0}, r, 0, 5, 0, 5, 0, 5), V / 8, 1e-13);
    EXPECT_NEAR(sc::sphere_box_volume({0, 0.3, 0}, r, 0, 5, -5, 5, -5, 5), V / 2, 1e-13);
    EXPECT_NEAR(sc::sphere_slab_volume(0, r, 0, 5), V / 2, 1e-14);
    // A partition of space into boxes conserves the sphere volume (each piece integrated alone).
    double worst = 0.0;
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (int t = 0; t < 200; ++t) {
        const Vec3 c{U(rng), U(rng), U(rng)};
        const double h = 0.37;
        double sum = 0.0;
        for (int i = -8; i < 8; ++i)
            for (int j = -8; j < 8; ++j)
                sum += sc::sphere_box_volume(c, r, i * h, (i + 1) * h, j * h, (j + 1) * h, -0.25, 0.4);
        const double ref = sc::sphere_slab_volume(c.z, r, -0.25, 0.4);
        worst = std::max(worst, std::abs(sum / ref - 1));
    }
    std::printf("[sphere-box volume] worst relative error of a 16x16 partition sum over 200 spheres: %.2e\n", worst);
    EXPECT_LT(worst, 1e-9);
}

namespace {

constexpr double kR = 27.5e-6;  // sphere radius of the lattice layers

/// Square monolayer of spheres of radius kR on the plate z = 0, spacing 2 kR, covering
/// [0, nx*2kR] x [0, ny*2kR]; keep(i, j) selects the lattice sites.
template <class Keep>
Cloud square_monolayer(int nx, int ny, Keep keep) {
    Cloud c;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            if (keep(i, j)) c.add({(2 * i + 1) * kR, (2 * j + 1) * kR, kR}, kR);
    return c;
}

}  // namespace

TEST(SpreadingReadout, SquareMonolayerHasAnalyticPacking) {
    const int n = 40, m = 20;
    const auto c = square_monolayer(n, m, [](int, int) { return true; });
    const sc::SpreadingRegion reg{0, n * 2 * kR, 0, m * 2 * kR, 0.0, 2 * kR};
    sc::SpreadingOptions o;
    o.cell_size_m = 4 * kR;  // 2 x 2 spheres per cell
    o.reference_packing_fraction = kPi / 6;
    const auto r = sc::measure_spreading(c.pos, c.rad, reg, o);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(r.nx, 20);
    EXPECT_EQ(r.ny, 10);
    std::printf("[square monolayer] packing %.12f (pi/6 = %.12f) std %.2e, coverage %.3f, Ra %.2e Sq %.2e, "
                "mass ratio %.12f\n", r.packing_fraction_mean, kPi / 6, r.packing_fraction_std,
                r.coverage, r.roughness_ra_m, r.roughness_sq_m, r.deposited_mass_ratio);
    EXPECT_NEAR(r.packing_fraction_mean, kPi / 6, 1e-10);
    EXPECT_LT(r.packing_fraction_std, 1e-10);
    EXPECT_EQ(r.coverage, 1.0);
    EXPECT_EQ(r.empty_patch_count, 0);
    EXPECT_NEAR(r.surface_height_mean_m, 2 * kR, 1e-15);
    EXPECT_LT(r.roughness_ra_m, 1e-15);
    EXPECT_LT(r.roughness_sq_m, 1e-15);
    EXPECT_NEAR(r.deposited_mass_ratio, 1.0, 1e-10);
    EXPECT_EQ(r.particles_touching, c.pos.size());
    // A thicker nominal layer dilutes the packing in proportion.
    const sc::SpreadingRegion thick{0, n * 2 * kR, 0, m * 2 * kR, 0.0, 3 * kR};
    EXPECT_NEAR(sc::measure_spreading(c.pos, c.rad, thick, o).packing_fraction_mean, kPi / 9, 1e-10);
    // A thinner one clips the spheres at the layer top: segment of height 1.5 r per sphere.
    const sc::SpreadingRegion thin{0, n * 2 * kR, 0, m * 2 * kR, 0.0, 1.5 * kR};
    const double seg = sc::sphere_slab_volume(kR, kR, 0, 1.5 * kR);
    EXPECT_NEAR(sc::measure_spreading(c.pos, c.rad, thin, o).packing_fraction_mean,
                seg / (4 * kR * kR * 1.5 * kR), 1e-10);
    // Volume weights (clump members, dem::solid_volume_weights) scale each sphere's solid volume:
    // weight 0.8 on every sphere gives 0.8 π/6; a wrong-sized weight vector is refused.
    const std::vector<double> w(c.pos.size(), 0.8);
    EXPECT_NEAR(sc::measure_spreading(c.pos, c.rad, reg, o, &w).packing_fraction_mean, 0.8 * kPi / 6, 1e-10);
    const std::vector<double> short_w(c.pos.size() - 1, 1.0);
    const auto bad = sc::measure_spreading(c.pos, c.rad, reg, o, &short_w);
    EXPECT_FALSE(bad.ok);
    EXPECT_NE(bad.reason.find("weights"), std::string::npos) << bad.reason;
}

TEST(SpreadingReadout, PeriodicHexagonalMonolayerWithCellsCuttingSpheres) {
    // Close-packed rows: spacing 2r along x, rows sqrt(3) r apart, odd rows shifted by r.
    const int n = 30, rows = 20;
    Cloud c;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < n; ++i)
            c.add({(2 * i + (j % 2)) * kR, j * std::sqrt(3.0) * kR, kR}, kR);
    const sc::SpreadingRegion reg{0, n * 2 * kR, 0, rows * std::sqrt(3.0) * kR, 0.0, 2 * kR};
    sc::SpreadingOptions o;
    o.cell_size_m = 3.3 * kR;  // cells cut spheres everywhere
    o.periodic_x = o.periodic_y = true;
    const auto r = sc::measure_spreading(c.pos, c.rad, reg, o);
    ASSERT_TRUE(r.ok);
    const double ana = kPi / (3 * std::sqrt(3.0));
    std::printf("[hex monolayer, periodic] packing %.12f (pi/(3 sqrt 3) = %.12f), per-cell std %.4f, "
                "%dx%d cells\n", r.packing_fraction_mean, ana, r.packing_fraction_std, r.nx, r.ny);
    EXPECT_NEAR(r.packing_fraction_mean, ana, 1e-10);
    EXPECT_GT(r.packing_fraction_std, 1e-3);
    EXPECT_EQ(r.coverage, 1.0);
}

TEST(SpreadingReadout, HalfCoveredPlateAndEmptyPatches) {
    const int n = 40, m = 20;
    const sc::SpreadingRegion reg{0, n * 2 * kR, 0, m * 2 * kR, 0.0, 2 * kR};
    sc::SpreadingOptions o;
    o.cell_size_m = 4 * kR;
    o.reference_packing_fraction = kPi / 6;
    const double cell_area = 16 * kR * kR;
    {
        const auto c = square_monolayer(n, m, [&](int i, int) { return i < n / 2; });
        const auto r = sc::measure_spreading(c.pos, c.rad, reg, o);
        EXPECT_EQ(r.coverage, 0.5);
        EXPECT_EQ(r.empty_patch_count, 1);
        EXPECT_NEAR(r.empty_patch_largest_area_m2, 0.5 * reg.x_max_m * reg.y_max_m, 1e-18);
        EXPECT_NEAR(r.deposited_mass_ratio, 0.5, 1e-10);
        EXPECT_NEAR(r.packing_fraction_mean, kPi / 12, 1e-10);
        EXPECT_NEAR(r.packing_fraction_std, kPi / 12, 1e-10);  // half pi/6, half 0
        EXPECT_NEAR(r.packing_fraction_mean_covered, kPi / 6, 1e-10);
        std::printf("[half covered] coverage %.3f, patches %d, largest %.4g m2 (true %.4g)\n", r.coverage,
                    r.empty_patch_count, r.empty_patch_largest_area_m2, 0.5 * reg.x_max_m * reg.y_max_m);
    }
    {
        // Two holes: 3x2 cells (sites 4..9 x 6..9) and 1x1 cell (sites 30,31 x 2,3).
        const auto c = square_monolayer(n, m, [](int i, int j) {
            const bool h1 = i >= 4 && i < 10 && j >= 6 && j < 10;
            const bool h2 = i >= 30 && i < 32 && j >= 2 && j < 4;
            return !(h1 || h2);
        });
        const auto r = sc::measure_spreading(c.pos, c.rad, reg, o);
        EXPECT_EQ(r.empty_patch_count, 2);
        EXPECT_NEAR(r.empty_patch_largest_area_m2, 6 * cell_area, 1e-18);
        EXPECT_NEAR(r.empty_patch_mean_area_m2, 3.5 * cell_area, 1e-18);
        EXPECT_NEAR(r.coverage, 1.0 - 7.0 / 200.0, 1e-15);
    }
    {
        // Empty strips along both y edges: one patch when periodic in y, two otherwise.
        const auto c = square_monolayer(n, m, [](int, int j) { return j >= 2 && j < 18; });
        const auto r2 = sc::measure_spreading(c.pos, c.rad, reg, o);
        EXPECT_EQ(r2.empty_patch_count, 2);
        o.periodic_y = true;
        const auto r1 = sc::measure_spreading(c.pos, c.rad, reg, o);
        EXPECT_EQ(r1.empty_patch_count, 1);
        EXPECT_NEAR(r1.empty_patch_largest_area_m2, 40 * cell_area, 1e-18);
    }
}

TEST(SpreadingReadout, RandomLayersConserveClippedVolume) {
    // Random polydisperse spheres (overlaps allowed, so the packing may exceed 1) crossing cell
    // edges, the region edges (periodic case), the plate and the layer top.
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const sc::SpreadingRegion reg{-0.3e-3, 0.9e-3, 0.1e-3, 0.7e-3, 1e-4, 100e-6};
    for (bool periodic : {true, false}) {
        Cloud c;
        double ref = 0.0;
        for (int k = 0; k < 3000; ++k) {
            const double r = 0.5 * (25e-6 + 70e-6 * U(rng));
            // Periodic: centres anywhere in the region (spheres cross the edges and wrap).
            // Not periodic: discs inside the region in x-y.
            const double m = periodic ? 0.0 : r;
            const double x = reg.x_min_m + m + (reg.x_max_m - reg.x_min_m - 2 * m) * U(rng);
            const double y = reg.y_min_m + m + (reg.y_max_m - reg.y_min_m - 2 * m) * U(rng);
            const double z = reg.z_plate_m - 0.5 * r + 1.3 * reg.layer_thickness_m * U(rng);
            c.add({x, y, z}, r);
            ref += sc::sphere_slab_volume(z, r, reg.z_plate_m, reg.z_plate_m + reg.layer_thickness_m);
        }
        sc::SpreadingOptions o;
        o.cell_size_m = 110e-6;
        o.periodic_x = o.periodic_y = periodic;
        const auto r = sc::measure_spreading(c.pos, c.rad, reg, o);
        ASSERT_TRUE(r.ok);
        double sum = 0.0;
        for (double v : r.cell_solid_volume_m3) sum += v;
        std::printf("[random layer, periodic=%d] %dx%d cells, sum of cell volumes / clipped sphere volume - 1 "
                    "= %.2e, packing %.4f +- %.4f, coverage %.3f, Ra %.3g m, Sq %.3g m\n",
                    periodic, r.nx, r.ny, sum / ref - 1, r.packing_fraction_mean, r.packing_fraction_std,
                    r.coverage, r.roughness_ra_m, r.roughness_sq_m);
        EXPECT_NEAR(sum / ref, 1.0, 1e-10);
        EXPECT_NEAR(r.layer_solid_volume_m3 / ref, 1.0, 1e-10);
        EXPECT_NEAR(r.deposited_mass_kg, 1140.0 * ref, 1e-10 * 1140.0 * ref);
        EXPECT_GT(r.roughness_sq_m, r.roughness_ra_m * 0.99);
        EXPECT_NEAR(r.packing_fraction_mean * (reg.x_max_m - reg.x_min_m) * (reg.y_max_m - reg.y_min_m) *
                        reg.layer_thickness_m / ref, 1.0, 1e-10);
    }
}
