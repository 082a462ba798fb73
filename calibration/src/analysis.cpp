// Training sets, ruled-out regions and matched curves (analysis.hpp).
#include "tabor/calibration/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tabor::calibration {

double squared_distance(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
    return s;
}

namespace {

double mean_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

}  // namespace

ObservableData assemble_observable(const std::vector<std::vector<double>>& points, std::vector<std::vector<double>> seed_values) {
    ObservableData d;
    d.seed_values = std::move(seed_values);
    d.seed_values.resize(points.size());
    double ss = 0.0;
    int dof = 0;
    for (const auto& v : d.seed_values) {
        if (v.size() < 2) continue;
        const double m = mean_of(v);
        for (double x : v) ss += (x - m) * (x - m);
        dof += static_cast<int>(v.size()) - 1;
    }
    if (dof > 0) d.pooled_seed_variance = ss / dof;
    for (std::size_t p = 0; p < points.size(); ++p) {
        const auto& v = d.seed_values[p];
        if (v.empty()) {
            d.without.push_back(p);
            continue;
        }
        d.with.push_back(p);
        d.train.x.push_back(points[p]);
        d.train.y.push_back(mean_of(v));
        d.train.noise_variance.push_back(std::isfinite(d.pooled_seed_variance) ? d.pooled_seed_variance / static_cast<double>(v.size()) : 0.0);
    }
    if (!std::isfinite(d.pooled_seed_variance) && !d.train.y.empty()) {
        const double my = mean_of(d.train.y);
        double vy = 0.0;
        for (double y : d.train.y) vy += (y - my) * (y - my);
        vy /= static_cast<double>(d.train.y.size());
        for (double& n : d.train.noise_variance) n = 1e-6 * std::max(vy, 1e-300);
    }
    return d;
}

std::vector<char> no_readout_region(const std::vector<std::vector<double>>& candidates, const std::vector<std::vector<double>>& points,
                                    const ObservableData& d) {
    std::vector<char> out(candidates.size(), 0);
    if (d.without.empty()) return out;
    std::vector<char> bad(points.size(), 0);
    for (std::size_t p : d.without) bad[p] = 1;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
        double best = std::numeric_limits<double>::infinity();
        std::size_t arg = 0;
        for (std::size_t p = 0; p < points.size(); ++p) {
            const double s = squared_distance(candidates[k], points[p]);
            if (s < best) best = s, arg = p;
        }
        out[k] = bad[arg];
    }
    return out;
}

double matched_target(const Measurement& m) {
    if (!m.interval) return m.value;
    return std::isfinite(m.lower) && std::isfinite(m.upper) ? 0.5 * (m.lower + m.upper) : (std::isfinite(m.lower) ? m.lower : m.upper);
}

std::vector<std::vector<double>> matched_curve(const Emulator& e, const Measurement& m, const std::vector<ParameterScale>& scales,
                                               const std::vector<double>& fixed_unit) {
    std::vector<std::vector<double>> curve;
    if (scales.size() < 2) return curve;
    const double target = matched_target(m);
    constexpr int n0 = 80, n1 = 200;
    std::vector<std::vector<double>> grid;
    grid.reserve(n0 * n1);
    std::vector<double> u = fixed_unit;
    u.resize(scales.size(), 0.5);
    for (int i = 0; i < n0; ++i)
        for (int j = 0; j < n1; ++j) {
            u[0] = (i + 0.5) / n0;
            u[1] = j / (n1 - 1.0);
            grid.push_back(u);
        }
    const std::vector<Prediction> pr = e.predict(grid);
    for (int i = 0; i < n0; ++i)
        for (int j = 1; j < n1; ++j) {
            const double a = pr[i * n1 + j - 1].mean - target, b = pr[i * n1 + j].mean - target;
            if ((a < 0) == (b < 0)) continue;
            const double u1 = (j - 1 + a / (a - b)) / (n1 - 1.0);
            const double u0 = (i + 0.5) / n0;
            curve.push_back({scales[0].to_value(u0), scales[1].to_value(u1)});
        }
    return curve;
}

}  // namespace tabor::calibration
