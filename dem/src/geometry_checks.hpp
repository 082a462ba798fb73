// Tabor DEM — argument checks shared by the geometry sources (internal to dem/src/).
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tabor/core/vec3.hpp"

namespace tabor::dem::geometry_checks {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline std::string fmt_vec(const Vec3& v) {
    std::ostringstream s;
    s.precision(17);
    s << '(' << v.x << ", " << v.y << ", " << v.z << ')';
    return s.str();
}

[[noreturn]] inline void bad(const std::string& shape, const std::string& name, const std::string& msg) {
    throw std::invalid_argument(shape + " '" + name + "': " + msg);
}

inline void require_point(const Vec3& p, const char* what, const char* shape, const std::string& name) {
    if (!is_finite(p)) bad(shape, name, std::string(what) + " must be finite, got " + fmt_vec(p));
}

inline Vec3 require_direction(const Vec3& d, const char* what, const char* shape, const std::string& name) {
    if (!is_finite(d)) bad(shape, name, std::string(what) + " must be finite, got " + fmt_vec(d));
    const double n = norm(d);
    if (!(n > 0.0) || !std::isfinite(n)) bad(shape, name, std::string(what) + " must be a non-zero vector, got " + fmt_vec(d));
    return d / n;
}

inline void require_positive(double v, const char* what, const char* shape, const std::string& name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
        std::ostringstream s;
        s << what << " must be finite and > 0, got " << v;
        bad(shape, name, s.str());
    }
}

}  // namespace tabor::dem::geometry_checks
