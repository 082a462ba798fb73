// Tabor calibration — tests of history matching (implausibility) on analytic simulators with a
// known non-implausible set.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tabor/calibration/design.hpp"
#include "tabor/calibration/emulator.hpp"
#include "tabor/calibration/history_matching.hpp"
#include "calibration_test_support.hpp"

using namespace tabor::calibration;
using tabor::calibration::testing::Stopwatch;

namespace {

/// Emulator of the analytic simulator f(x) = x0 + x1 on a 25-point optimised LHS. The simulator
/// is deterministic: the nugget 1e-8 (sd 1e-4, 0.2 % of σ_obs = 0.05) is only numerical.
Emulator emulate_sum(std::uint64_t seed) {
    TrainingSet training;
    training.x = optimal_lhs(25, 2, seed);
    for (const auto& x : training.x) {
        training.y.push_back(x[0] + x[1]);
        training.noise_variance.push_back(1e-8);
    }
    return Emulator::fit(training);
}

}  // namespace

// f1(x) = x0 + x1, z1 = 1.0 ± 0.05 on [0, 1]², emulated from 25 points; I evaluated on 4000 Sobol
// points. Exact non-implausible set (no emulator uncertainty, v = 0): |x0 + x1 − 1| ≤ 3 · 0.05 =
// 0.15, a diagonal band of area A(w) = 1 − (1 − w)² = 0.2775 for half-width w = 0.15.
// Why IoU ≥ 0.8: emulator uncertainty widens the band to w' = 3√(σ² + v); IoU = A(w)/A(w') ≥ 0.8
// ⇔ w' ≤ 0.192 ⇔ √v ≤ 0.040 = 0.8 σ_obs. A mean error δ shifts the band: IoU ≈ (2w − δ)/(2w + δ)
// ≥ 0.8 ⇔ δ ≤ 0.033 ≈ 0.67 σ_obs. So 0.8 is where the emulator's error, rather than the
// measurement's, would start to shape the non-implausible set; the Sobol estimate of the areas
// (4000 points) is accurate to well under 0.01. Also reported: IoU against the band that uses the
// emulator's own v, |x0 + x1 − 1| ≤ 3√(σ² + v(x)), which isolates errors of the mean.
TEST(HistoryMatching, LinearSimulatorBandMatchesTruth) {
    Stopwatch clock;
    const Emulator emulator = emulate_sum(11);
    const double fit_s = clock.seconds();
    const auto sample = sobol_points(4000, 2);
    const auto predictions = emulator.predict(sample);
    const Measurement z1{.value = 1.0, .sd = 0.05};
    std::size_t emulated = 0, exact = 0, both = 0, either = 0, with_v_both = 0, with_v_either = 0;
    double max_v = 0.0, max_mean_err = 0.0;
    for (std::size_t i = 0; i < sample.size(); ++i) {
        const double s = sample[i][0] + sample[i][1];
        const bool in_emulated = implausibility(z1, predictions[i]) <= kImplausibilityCutoff;
        const bool in_exact = std::abs(s - 1.0) <= 3.0 * 0.05;
        const bool in_with_v = std::abs(s - 1.0) <= 3.0 * std::sqrt(0.05 * 0.05 + predictions[i].variance);
        emulated += in_emulated;
        exact += in_exact;
        both += in_emulated && in_exact;
        either += in_emulated || in_exact;
        with_v_both += in_emulated && in_with_v;
        with_v_either += in_emulated || in_with_v;
        max_v = std::max(max_v, predictions[i].variance);
        max_mean_err = std::max(max_mean_err, std::abs(predictions[i].mean - s));
    }
    const double iou = static_cast<double>(both) / static_cast<double>(either);
    const double iou_v = static_cast<double>(with_v_both) / static_cast<double>(with_v_either);
    const LooValidation loo = emulator.leave_one_out();
    std::cout << "[HM] emulator: " << emulator.describe().dump() << "\n"
              << "[HM] non-implausible: emulated " << emulated << ", exact " << exact << " of 4000 (exact area 0.2775 -> "
              << 0.2775 * 4000 << ")\n"
              << "[HM] IoU vs exact band = " << iou << ", IoU vs band with emulator v = " << iou_v
              << ", max v = " << max_v << ", max |m - f| = " << max_mean_err << ", LOO max|e| = " << loo.max_abs_standardised
              << ", total time " << clock.seconds() << " s (fit " << fit_s << " s)\n";
    RecordProperty("iou", std::to_string(iou));
    EXPECT_GE(iou, 0.8);
    EXPECT_GE(iou_v, 0.8);
}

// Two observables of the same simulator: z1 = 1.0 ± 0.05 and z2 = 1.6 ± 0.05 on f2 = x0 + x1.
// Exact sets: |s − 1| ≤ 0.15 and |s − 1.6| ≤ 0.15 (s = x0 + x1 ∈ [0, 2]): each is a band of
// positive area, and they are disjoint (1.15 < 1.45), so the joint max-rule set is empty, while
// with two observables the second-max rule is the minimum: its set is the union of the two.
TEST(HistoryMatching, ConflictingObservablesGiveEmptyJointSet) {
    const Emulator e1 = emulate_sum(11);
    const Emulator e2 = emulate_sum(12);
    const auto sample = sobol_points(4000, 2);
    const auto p1 = e1.predict(sample);
    const auto p2 = e2.predict(sample);
    const Measurement z1{.value = 1.0, .sd = 0.05}, z2{.value = 1.6, .sd = 0.05};
    std::size_t n1 = 0, n2 = 0, n_max = 0, n_second = 0, n_union = 0;
    for (std::size_t i = 0; i < sample.size(); ++i) {
        const std::vector<double> per{implausibility(z1, p1[i]), implausibility(z2, p2[i])};
        const bool in1 = per[0] <= kImplausibilityCutoff, in2 = per[1] <= kImplausibilityCutoff;
        n1 += in1;
        n2 += in2;
        n_union += in1 || in2;
        n_max += joint_implausibility(per, JointRule::max) <= kImplausibilityCutoff;
        n_second += joint_implausibility(per, JointRule::second_max) <= kImplausibilityCutoff;
    }
    std::cout << "[HM2] set sizes of 4000: z1 " << n1 << ", z2 " << n2 << ", joint(max) " << n_max
              << ", joint(second_max) " << n_second << ", union " << n_union << "\n";
    EXPECT_GT(n1, 0u);
    EXPECT_GT(n2, 0u);
    EXPECT_EQ(n_max, 0u);
    EXPECT_EQ(n_second, n_union);
}

// Interval and one-sided measurements against hand-computed values (header formula):
// I = d(m, [a, b]) / √(σ_disc² + v), d = max(a − m, m − b, 0). Numbers chosen so that the
// denominator is exactly 0.05 = √(0.03² + 0.04²); expected values are exact to round-off (1e-12).
TEST(HistoryMatching, IntervalMeasurement) {
    const Measurement band{.interval = true, .lower = 0.9, .upper = 1.1, .discrepancy_sd = 0.03};
    EXPECT_EQ(implausibility(band, {1.0, 0.0016}), 0.0);
    EXPECT_EQ(implausibility(band, {0.9, 0.0016}), 0.0);  // on the boundary
    EXPECT_NEAR(implausibility(band, {1.3, 0.0016}), 0.2 / 0.05, 1e-12);
    EXPECT_NEAR(implausibility(band, {0.8, 0.0016}), 0.1 / 0.05, 1e-12);
    const Measurement at_least{.interval = true, .lower = 2.0, .discrepancy_sd = 0.03};  // upper = +∞
    EXPECT_NEAR(implausibility(at_least, {1.0, 0.0016}), 1.0 / 0.05, 1e-12);
    EXPECT_EQ(implausibility(at_least, {1e6, 0.0016}), 0.0);
    const Measurement at_most{.interval = true, .upper = -1.0};  // lower = −∞, no discrepancy
    EXPECT_EQ(implausibility(at_most, {-3.0, 0.0}), 0.0);
    EXPECT_EQ(implausibility(at_most, {0.0, 0.0}), std::numeric_limits<double>::infinity());
    EXPECT_NEAR(implausibility(at_most, {0.0, 0.25}), 1.0 / 0.5, 1e-12);
    // the point-value formula, for comparison: |z − m| / √(σ_obs² + σ_disc² + v)
    const Measurement value{.value = 1.0, .sd = 0.03, .discrepancy_sd = 0.0};
    EXPECT_NEAR(implausibility(value, {1.1, 0.0016}), 0.1 / 0.05, 1e-12);
    EXPECT_THROW((void)implausibility(Measurement{.interval = true, .lower = 2.0, .upper = 1.0}, {0.0, 0.0}),
                 std::invalid_argument);
    EXPECT_THROW((void)implausibility(Measurement{.value = 1.0, .sd = -0.1}, {0.0, 0.0}), std::invalid_argument);
}

TEST(HistoryMatching, JointImplausibilityRules) {
    EXPECT_EQ(joint_implausibility({1.0, 5.0, 3.0}, JointRule::max), 5.0);
    EXPECT_EQ(joint_implausibility({1.0, 5.0, 3.0}, JointRule::second_max), 3.0);
    EXPECT_EQ(joint_implausibility({5.0, 1.0, 3.0, 0.5}, JointRule::second_max), 3.0);
    EXPECT_EQ(joint_implausibility({4.0, 4.0}, JointRule::second_max), 4.0);
    EXPECT_EQ(joint_implausibility({2.0}, JointRule::max), 2.0);
    EXPECT_EQ(joint_implausibility({2.0}, JointRule::second_max), 2.0);  // one observable: the largest
    EXPECT_TRUE(std::isnan(joint_implausibility({1.0, std::nan("")}, JointRule::max)));
    EXPECT_THROW((void)joint_implausibility({}, JointRule::max), std::invalid_argument);
}

// discrepancy_needed solves I = 3 for σ_disc: with that discrepancy the implausibility is exactly
// the cut-off (a value and an interval, each from outside), and 0 is returned where I ≤ 3 already.
TEST(HistoryMatching, DiscrepancyNeededSolvesTheCutOff) {
    const Measurement value{.value = 1.0, .sd = 0.05};
    const Measurement interval{.interval = true, .lower = 1.6, .upper = 2.0};
    for (const Measurement& z : {value, interval}) {
        for (const Prediction p : {Prediction{1.45, 0.0004}, Prediction{0.2, 0.01}, Prediction{2.9, 0.0}}) {
            const double d = discrepancy_needed(z, p);
            ASSERT_GT(d, 0.0);
            Measurement with = z;
            with.discrepancy_sd = d;
            EXPECT_NEAR(implausibility(with, p), kImplausibilityCutoff, 1e-12);
        }
    }
    EXPECT_EQ(discrepancy_needed(value, Prediction{1.1, 0.0}), 0.0);     // I = 2
    EXPECT_EQ(discrepancy_needed(interval, Prediction{1.7, 0.0}), 0.0);  // inside
    EXPECT_DOUBLE_EQ(uncertainty_unit(value), 0.05);
    EXPECT_DOUBLE_EQ(uncertainty_unit(interval), 0.4 / std::sqrt(12.0));
    const Measurement bound{.interval = true, .upper = 0.2};
    EXPECT_TRUE(std::isnan(uncertainty_unit(bound)));
}

// Where the gap lies, on exact predictions m = s (no emulator variance) over s ∈ [0, 2] in steps
// of 0.001, for A: 1 ± 0.05 and B: s ∈ [1.6, 2] — two observables that cannot both hold.
//  - A's discrepancy alone: B must hold (s ≥ 1.6), the least A needs is at s = 1.6:
//    √((0.6/3)² − 0.05²) = √0.0375 = 0.19365.
//  - B's alone: A must hold (|s − 1| ≤ 0.15), the least B needs is at s = 1.15: 0.45/3 = 0.15.
//  - A common factor f on the units (0.05 for A, 0.4/√12 = 0.11547 for B): min over s of
//    max(√(((s − 1)/3)² − 0.05²)/0.05, ((1.6 − s)/3)/0.11547); the two are equal at s = 1.22201,
//    f = 1.09116 (root of the difference by Brent's method, scipy.optimize.brentq).
// Tolerances: the grid step 0.001 times the slopes of the needed discrepancies (≤ 1/3 and ≤ 2.9).
TEST(HistoryMatching, LeastDiscrepancyOfTwoConflictingObservables) {
    const Measurement a{.value = 1.0, .sd = 0.05};
    const Measurement b{.interval = true, .lower = 1.6, .upper = 2.0};
    std::vector<std::vector<double>> implaus(2), needed(2);
    std::vector<double> s;
    for (int k = 0; k <= 2000; ++k) {
        const Prediction p{k * 0.001, 0.0};
        s.push_back(p.mean);
        implaus[0].push_back(implausibility(a, p));
        implaus[1].push_back(implausibility(b, p));
        needed[0].push_back(discrepancy_needed(a, p));
        needed[1].push_back(discrepancy_needed(b, p));
    }
    const LeastDiscrepancy ld = least_discrepancy(implaus, needed, {uncertainty_unit(a), uncertainty_unit(b)});
    EXPECT_NEAR(ld.per_observable[0], std::sqrt(0.0375), 1e-3);
    EXPECT_NEAR(s[ld.per_observable_at[0]], 1.6, 1e-3);
    EXPECT_NEAR(ld.per_observable[1], 0.15, 1e-3);
    EXPECT_NEAR(s[ld.per_observable_at[1]], 1.15, 2e-3);
    EXPECT_NEAR(ld.uniform_factor, 1.09116, 3e-3);
    EXPECT_NEAR(s[ld.uniform_at], 1.22201, 2e-3);
    // A third observable ruled out everywhere (no readout): nothing can rescue the joint set by
    // the others' discrepancies, and the uniform factor is infinite.
    implaus.push_back(std::vector<double>(s.size(), std::numeric_limits<double>::infinity()));
    needed.push_back(implaus.back());
    const LeastDiscrepancy none = least_discrepancy(implaus, needed, {0.05, 0.11547, 1.0});
    EXPECT_TRUE(std::isinf(none.per_observable[0]));
    EXPECT_TRUE(std::isinf(none.per_observable[1]));
    EXPECT_TRUE(std::isinf(none.uniform_factor));
}
