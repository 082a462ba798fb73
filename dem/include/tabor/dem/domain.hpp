// Tabor DEM — the simulation box: bounds and periodicity per axis.
#pragma once

#include <cmath>

#include "tabor/core/vec3.hpp"

namespace tabor::dem {

/// Axis-aligned box. Along a periodic axis positions are wrapped into [lo, hi) and distances use
/// the minimum image; along a non-periodic axis a particle outside [lo, hi] has left the domain.
struct Domain {
    Vec3 lo{}, hi{};
    bool periodic[3] = {false, false, false};

    double length(int k) const { return hi[k] - lo[k]; }

    /// Minimum-image separation vector: d − l·nearbyint(d/l) along each periodic axis.
    /// For |d| < l/2 the rounded quotient is at most 1/2 in magnitude and rounds to ±0, so the
    /// result is d − (±0) = d + 0 (−0 becomes +0, as in the full formula): that case, which is
    /// nearly every pair, is taken without the division and the libm call, bitwise the same.
    Vec3 min_image(Vec3 d) const {
        for (int k = 0; k < 3; ++k)
            if (periodic[k]) {
                const double l = length(k);
                if (std::abs(d[k]) < 0.5 * l) d[k] += 0.0;
                else d[k] -= l * std::nearbyint(d[k] / l);
            }
        return d;
    }
    /// Wrap a position into the box along periodic axes.
    void wrap(Vec3& x) const {
        for (int k = 0; k < 3; ++k)
            if (periodic[k]) {
                const double l = length(k);
                if (x[k] < lo[k] || x[k] >= hi[k]) {
                    x[k] -= l * std::floor((x[k] - lo[k]) / l);
                    if (x[k] >= hi[k]) x[k] = lo[k];  // rounding guard
                }
            }
    }
    /// True if x lies inside the box along every non-periodic axis.
    bool contains(const Vec3& x) const {
        for (int k = 0; k < 3; ++k)
            if (!periodic[k] && !(x[k] >= lo[k] && x[k] <= hi[k])) return false;
        return true;
    }
};

}  // namespace tabor::dem
