// Tabor calibration — tests of the designs and of the parameter scales.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "tabor/calibration/design.hpp"

using namespace tabor::calibration;

// OpenTURNS 1.20 convention: the standard base-2 Sobol sequence without its initial all-zero
// point, so the 1-D sequence is 0.5, 0.75, 0.25, 0.375, 0.875, … (van der Corput in base 2 from
// index 1), and the second coordinate starts 0.5, 0.25, 0.75, 0.375.
TEST(Design, SobolKnownPointsAndRange) {
    const auto one_d = sobol_points(4, 1);
    ASSERT_EQ(one_d.size(), 4u);
    EXPECT_EQ(one_d[0][0], 0.5);
    EXPECT_EQ(one_d[1][0], 0.75);
    EXPECT_EQ(one_d[2][0], 0.25);
    EXPECT_EQ(one_d[3][0], 0.375);
    const auto two_d = sobol_points(3, 2);
    EXPECT_EQ(two_d[1], (std::vector<double>{0.75, 0.25}));
    EXPECT_EQ(two_d[2], (std::vector<double>{0.25, 0.75}));
    const auto skipped = sobol_points(2, 1, 1);
    EXPECT_EQ(skipped[0][0], 0.75);
    EXPECT_EQ(skipped[1][0], 0.25);
    const auto many = sobol_points(1024, 7);
    ASSERT_EQ(many.size(), 1024u);
    for (const auto& p : many) {
        ASSERT_EQ(p.size(), 7u);
        for (double v : p) {
            EXPECT_GE(v, 0.0);
            EXPECT_LE(v, 1.0);
        }
    }
    EXPECT_EQ(sobol_points(1024, 7), many);  // deterministic
    EXPECT_THROW((void)sobol_points(4, 0), std::invalid_argument);
}

// Latin hypercube property: in every dimension, floor(n u) over the n points is a permutation
// of 0 … n−1 (exactly one point per stratum [k/n, (k+1)/n)). Same seed ⇒ same design.
TEST(Design, OptimalLhsOnePointPerStratum) {
    const std::size_t n = 20, dim = 3;
    const auto design = optimal_lhs(n, dim, 42);
    ASSERT_EQ(design.size(), n);
    for (std::size_t k = 0; k < dim; ++k) {
        std::vector<std::size_t> strata;
        for (const auto& p : design) {
            ASSERT_EQ(p.size(), dim);
            EXPECT_GE(p[k], 0.0);
            EXPECT_LT(p[k], 1.0);
            strata.push_back(static_cast<std::size_t>(std::floor(p[k] * static_cast<double>(n))));
        }
        std::sort(strata.begin(), strata.end());
        std::vector<std::size_t> expected(n);
        std::iota(expected.begin(), expected.end(), 0u);
        EXPECT_EQ(strata, expected) << "dimension " << k;
    }
    EXPECT_EQ(optimal_lhs(n, dim, 42), design);
    EXPECT_NE(optimal_lhs(n, dim, 43), design);
    EXPECT_THROW((void)optimal_lhs(0, 2, 1), std::invalid_argument);
}

TEST(Design, ParameterScaleRoundTripAndEndpoints) {
    const ParameterScale linear{.lo = -2.0, .hi = 6.0};
    EXPECT_EQ(linear.to_value(0.0), -2.0);
    EXPECT_EQ(linear.to_value(1.0), 6.0);
    EXPECT_DOUBLE_EQ(linear.to_value(0.25), 0.0);
    const ParameterScale log{.lo = 1e-3, .hi = 10.0, .log = true};
    EXPECT_EQ(log.to_value(0.0), 1e-3);
    EXPECT_EQ(log.to_value(1.0), 10.0);
    EXPECT_EQ(log.to_unit(1e-3), 0.0);
    EXPECT_EQ(log.to_unit(10.0), 1.0);
    EXPECT_NEAR(log.to_value(0.5), std::sqrt(1e-3 * 10.0), 1e-15);  // geometric mean
    EXPECT_NEAR(log.to_unit(0.1), 0.5, 1e-15);                       // (ln 0.1 − ln 1e-3)/(ln 10 − ln 1e-3)
    for (double u = 0.0; u <= 1.0; u += 0.0625) {
        EXPECT_NEAR(linear.to_unit(linear.to_value(u)), u, 1e-15);
        EXPECT_NEAR(log.to_unit(log.to_value(u)), u, 1e-14);
    }
    EXPECT_THROW((void)ParameterScale({.lo = 0.0, .hi = 1.0, .log = true}).to_value(0.5), std::invalid_argument);
    EXPECT_THROW((void)ParameterScale({.lo = 1.0, .hi = 1.0}).to_unit(1.0), std::invalid_argument);
    EXPECT_THROW((void)log.to_unit(-1.0), std::invalid_argument);
}
