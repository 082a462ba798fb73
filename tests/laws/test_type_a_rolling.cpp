// contact::type_a_rolling_torque: type A rolling resistance as a static/kinetic friction of a
// body's spin (laws/contact_laws.hpp). The numbers are arbitrary but of the size of a 45 µm PA6
// sphere (I ~ 1e-19 kg m², Δt ~ 1e-7 s); every expected value follows from the rule itself,
//   τ_stop = −(I ω_{n+1/2}/Δt + T_other);  τ = τ_stop if |τ_stop| ≤ S, else S τ_stop/|τ_stop|.
#include <gtest/gtest.h>

#include <cmath>

#include "tabor/core/vec3.hpp"
#include "tabor/laws/contact_laws.hpp"

using tabor::Vec3;
namespace contact = tabor::contact;

namespace {
constexpr double kI = 3.5e-19, kDt = 1.0e-7;
}  // namespace

// Stick: |τ_stop| ≤ S returns τ_stop exactly (the same floating-point expression), and the next
// half-step spin ω + (Δt/I)(T_other + τ) is then 0 to rounding.
TEST(TypeARollingTorque, StickBelowThresholdReturnsTheStoppingTorque) {
    const Vec3 w{0.3, -1.2, 0.5}, t{2e-13, 4e-13, -1e-13};
    const Vec3 stop = -((kI * w) / kDt + t);  // |stop| = 4.87e-12 N m
    const double S = 2.0 * tabor::norm(stop);
    const Vec3 tau = contact::type_a_rolling_torque(S, kI, w, kDt, t);
    EXPECT_EQ(tau, stop);
    const Vec3 next = w + (kDt / kI) * (t + tau);
    EXPECT_LT(tabor::norm(next), 1e-15 * tabor::norm(w));
    // the boundary |τ_stop| = S still sticks
    EXPECT_EQ(contact::type_a_rolling_torque(tabor::norm(stop), kI, w, kDt, t), stop);
    // at rest under a torque below S: the static case, τ = −T_other exactly
    EXPECT_EQ(contact::type_a_rolling_torque(1e-12, kI, Vec3{}, kDt, t), -t);
}

// Roll: |τ_stop| > S returns S along τ_stop (size S to rounding, parallel to τ_stop); the spin
// then keeps moving the way the other torques drive it.
TEST(TypeARollingTorque, RollAboveThresholdReturnsSAlongTheStoppingTorque) {
    const Vec3 w{0.3, -1.2, 0.5}, t{2e-13, 4e-13, -1e-13};
    const Vec3 stop = -((kI * w) / kDt + t);
    const double S = 0.25 * tabor::norm(stop);
    const Vec3 tau = contact::type_a_rolling_torque(S, kI, w, kDt, t);
    EXPECT_NEAR(tabor::norm(tau), S, 1e-15 * S);
    EXPECT_LT(tabor::norm(tabor::cross(tau, stop)), 1e-15 * S * tabor::norm(stop));
    EXPECT_GT(tabor::dot(tau, stop), 0.0);
    // at rest under a torque above S: S against the torque (the body starts to roll)
    const Vec3 at_rest = contact::type_a_rolling_torque(0.5 * tabor::norm(t), kI, Vec3{}, kDt, t);
    EXPECT_NEAR(tabor::norm(at_rest + 0.5 * t), 0.0, 1e-15 * tabor::norm(t));
}

// Once I|ω|/Δt ≫ |T_other| the rule is EDEM's kinetic −S ω̂: τ_stop deviates from −ω̂ by an angle
// of at most |T_other| Δt/(I|ω|) (here 1e-6), so |τ − (−S ω̂)| ≤ S·1e-6 (+ rounding).
TEST(TypeARollingTorque, ReducesToMinusSOmegaHatWhenTheSpinDominates) {
    const Vec3 w{40.0, -25.0, 10.0};
    const double spin_torque = kI * tabor::norm(w) / kDt;  // 1.7e-10 N m
    const Vec3 t = (1e-6 * spin_torque) * tabor::normalized(Vec3{1.0, 2.0, 3.0});
    const double S = 1e-3 * spin_torque;
    const Vec3 tau = contact::type_a_rolling_torque(S, kI, w, kDt, t);
    const Vec3 edem = -S * tabor::normalized(w);
    EXPECT_LE(tabor::norm(tau - edem), 1.0e-6 * S + 1e-15 * S);
    EXPECT_GT(tabor::norm(tau - edem), 0.0);  // (not identical: the direction still feels T_other)
}

// No type A contact (S = 0): no torque; the momentum form is the sphere form with L = I ω.
TEST(TypeARollingTorque, NoContactNoTorqueAndMomentumForm) {
    const Vec3 w{0.3, -1.2, 0.5}, t{2e-13, 4e-13, -1e-13};
    EXPECT_EQ(contact::type_a_rolling_torque(0.0, kI, w, kDt, t), Vec3{});
    for (double S : {1e-13, 1e-12, 1e-11})
        EXPECT_EQ(contact::type_a_rolling_torque_from_momentum(S, kI * w, kDt, t), contact::type_a_rolling_torque(S, kI, w, kDt, t));
}
