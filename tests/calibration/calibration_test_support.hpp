// Tabor calibration tests — small deterministic helpers shared by the test files.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <random>

namespace tabor::calibration::testing {

/// Standard normal deviates that are identical on every platform: std::mt19937_64 is fully
/// specified by the C++ standard (std::normal_distribution is not), and the Box–Muller transform
/// (Box & Muller 1958, Ann. Math. Stat. 29(2)) z = √(−2 ln u1) cos(2π u2) is applied by hand.
class PortableNormal {
public:
    explicit PortableNormal(std::uint64_t seed) : engine_(seed) {}
    double operator()() {
        const double u1 = uniform_open();
        const double u2 = uniform_open();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
    }

private:
    double uniform_open() {  // (0, 1): 53 random bits, shifted by half an ulp away from 0
        return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53;
    }
    std::mt19937_64 engine_;
};

/// Wall-clock seconds since construction.
class Stopwatch {
public:
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace tabor::calibration::testing
