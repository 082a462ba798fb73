// Tabor DEM — uniaxial (unconfined compression) plateau readout (see readouts.hpp).
#include "tabor/scenarios/readouts.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>

namespace tabor::scenarios {

std::vector<double> moving_median(const std::vector<double>& values, int window) {
    const std::size_t n = values.size();
    std::vector<double> out(n);
    if (n == 0) return out;
    if (window < 1) window = 1;
    if (window % 2 == 0) ++window;
    const std::size_t h = static_cast<std::size_t>(window / 2);
    // Sorted copy of the current window [lo, hi], updated by binary-search insert / erase.
    std::vector<double> sorted;
    sorted.reserve(static_cast<std::size_t>(window) + 1);
    std::size_t lo = 0, hi = 0;  // window is [lo, hi)
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t want_lo = i >= h ? i - h : 0;
        const std::size_t want_hi = std::min(n, i + h + 1);
        for (; hi < want_hi; ++hi)
            sorted.insert(std::upper_bound(sorted.begin(), sorted.end(), values[hi]), values[hi]);
        for (; lo < want_lo; ++lo)
            sorted.erase(std::lower_bound(sorted.begin(), sorted.end(), values[lo]));
        const std::size_t m = sorted.size();
        out[i] = m % 2 == 1 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
    }
    return out;
}

UniaxialReadout measure_uniaxial(const std::vector<double>& x, const std::vector<double>& F,
                                 double area_m2, const UniaxialOptions& opt) {
    UniaxialReadout out;
    const std::size_t n = x.size();
    out.points = n;
    if (F.size() != n) { out.reason = "displacement and force arrays differ in size"; return out; }
    if (n < 10) { out.reason = "fewer than 10 points"; return out; }
    if (!(area_m2 > 0.0)) { out.reason = "bed cross-section must be > 0"; return out; }
    for (std::size_t k = 0; k < n; ++k) {
        if (!std::isfinite(x[k]) || !std::isfinite(F[k])) { out.reason = "non-finite data"; return out; }
        if (k > 0 && x[k] < x[k - 1]) { out.reason = "displacement is not non-decreasing"; return out; }
    }
    const double X = x[n - 1] - x[0];
    if (!(X > 0.0)) { out.reason = "zero displacement range"; return out; }

    int win = opt.median_window > 0 ? opt.median_window : std::max<int>(5, static_cast<int>(n / 20));
    if (win % 2 == 0) ++win;
    out.median_window = win;
    const std::vector<double> Fs = moving_median(F, win);
    // The loaded travel: from the first row whose smoothed force is compressive (the lid's approach
    // through air is not part of the test, and would make a plateau's required length depend on
    // how far above the bed the stage started; the median ignores a lone touch at the start).
    std::size_t first_loaded = 0;
    while (first_loaded < n && !(Fs[first_loaded] > 0.0)) ++first_loaded;
    const double X_loaded = first_loaded < n ? x[n - 1] - x[first_loaded] : 0.0;
    if (!(X_loaded > 0.0)) { out.reason = "no plateau: the lid carried no compressive force over a non-zero travel"; return out; }

    // Prefix sums of the raw data in scaled variables (u = (x - x0)/X, f = F / Fscale).
    double Fscale = 0.0;
    for (double f : F) Fscale = std::max(Fscale, std::abs(f));
    if (!(Fscale > 0.0)) Fscale = 1.0;
    std::vector<double> Su(n + 1, 0.0), Suu(n + 1, 0.0), Sf(n + 1, 0.0), Suf(n + 1, 0.0), Sff(n + 1, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
        const double u = (x[k] - x[0]) / X, f = F[k] / Fscale;
        Su[k + 1] = Su[k] + u;
        Suu[k + 1] = Suu[k] + u * u;
        Sf[k + 1] = Sf[k] + f;
        Suf[k + 1] = Suf[k] + u * f;
        Sff[k + 1] = Sff[k] + f * f;
    }
    // Relative change of the least-squares line across [i, j]: |dF/dx| (x_j - x_i) / mean(F)
    // = |df/du| (u_j - u_i) / mean(f).
    auto rel_change = [&](std::size_t i, std::size_t j) {
        const double m = static_cast<double>(j - i + 1);
        const double su = Su[j + 1] - Su[i], suu = Suu[j + 1] - Suu[i];
        const double sf = Sf[j + 1] - Sf[i], suf = Suf[j + 1] - Suf[i];
        const double den = m * suu - su * su;
        const double mean = sf / m;
        if (!(den > 0.0) || !(mean > 0.0)) return 1e300;
        return std::abs((m * suf - su * sf) / den) / mean * (x[j] - x[i]) / X;
    };
    auto max_change = [&](std::size_t i, std::size_t j) {
        const std::size_t mid = i + (j - i) / 2;
        return std::max({rel_change(i, j), rel_change(i, mid), rel_change(mid, j)});
    };

    // Two pointers with monotone deques: for each j the smallest i with max <= (1+band) min.
    std::deque<std::size_t> qmax, qmin;
    std::size_t i = 0;
    bool found = false;
    std::size_t bi = 0, bj = 0;
    double best_len = -1.0;
    double longest_band = 0.0, longest_band_change = 0.0;  // diagnostics for the reason
    const double min_len = opt.min_length_m > 0.0 ? opt.min_length_m : opt.min_length_fraction * X_loaded;
    for (std::size_t j = 0; j < n; ++j) {
        if (!(Fs[j] > 0.0)) { qmax.clear(); qmin.clear(); i = j + 1; continue; }
        while (!qmax.empty() && Fs[qmax.back()] <= Fs[j]) qmax.pop_back();
        qmax.push_back(j);
        while (!qmin.empty() && Fs[qmin.back()] >= Fs[j]) qmin.pop_back();
        qmin.push_back(j);
        while (Fs[qmax.front()] > (1.0 + opt.band_rel) * Fs[qmin.front()]) {
            ++i;
            while (qmax.front() < i) qmax.pop_front();
            while (qmin.front() < i) qmin.pop_front();
        }
        const double len = x[j] - x[i];
        if (j == i) continue;
        // Whole interval and both halves: a rounded peak (rising half, falling half) is no
        // plateau even when its mean slope is small.
        const double rc = max_change(i, j);
        if (len > longest_band) { longest_band = len; longest_band_change = rc; }
        if (len >= min_len && rc <= opt.max_relative_change && len > best_len) {
            found = true; best_len = len; bi = i; bj = j;
        }
    }

    const double m_over = 1.0 + opt.peak_margin_rel;
    if (!found) {
        std::ostringstream os;
        os << "no plateau: no interval of length >= " << opt.min_length_fraction
           << " of the loaded travel with max/min <= " << 1.0 + opt.band_rel
           << " and a relative change <= " << opt.max_relative_change << " (longest band interval: "
           << longest_band / X_loaded << " of the loaded travel, relative change " << longest_band_change << ")";
        out.reason = os.str();
        std::size_t p = 0;
        for (std::size_t k = 1; k < n; ++k)
            if (Fs[k] > Fs[p]) p = k;
        const double M = Fs[p];
        for (std::size_t k = p + 1; k < n; ++k)
            if (M > 0.0 && Fs[k] <= M / m_over) {
                out.peak_force_n = M;
                out.peak_displacement_m = x[p];
                out.peak_strength_pa = M / area_m2;
                break;
            }
        return out;
    }

    // Trim the ends to the rows whose smoothed force lies within ±band/2 of the plateau's median:
    // the band lets an interval begin on the tail of a post-peak decline (or end on the foot of
    // the late rise) whose force is up to a band away from the level the plateau settles at.
    {
        std::vector<double> level(Fs.begin() + static_cast<std::ptrdiff_t>(bi), Fs.begin() + static_cast<std::ptrdiff_t>(bj) + 1);
        std::nth_element(level.begin(), level.begin() + static_cast<std::ptrdiff_t>(level.size() / 2), level.end());
        const double med = level[level.size() / 2];
        const auto near_level = [&](std::size_t k) { return std::abs(Fs[k] - med) <= 0.5 * opt.band_rel * med; };
        std::size_t ti = bi, tj = bj;
        while (ti < tj && !near_level(ti)) ++ti;
        while (tj > ti && !near_level(tj)) --tj;
        if (x[tj] - x[ti] >= min_len) { bi = ti; bj = tj; }
    }

    out.plateau_found = true;
    out.plateau_first_index = bi;
    out.plateau_last_index = bj;
    out.plateau_start_m = x[bi];
    out.plateau_end_m = x[bj];
    const double m = static_cast<double>(bj - bi + 1);
    double mean = 0.0;
    for (std::size_t k = bi; k <= bj; ++k) mean += F[k];
    mean /= m;
    double ss = 0.0;
    for (std::size_t k = bi; k <= bj; ++k) ss += (F[k] - mean) * (F[k] - mean);
    out.plateau_force_mean_n = mean;
    out.plateau_force_std_n = m > 1 ? std::sqrt(ss / (m - 1)) : 0.0;
    out.plateau_relative_change = max_change(bi, bj);
    out.unconfined_yield_strength_pa = mean / area_m2;

    double pmin = 1e300, pmax = -1e300;
    for (std::size_t k = bi; k <= bj; ++k) { pmin = std::min(pmin, Fs[k]); pmax = std::max(pmax, Fs[k]); }
    out.plateau_end_cause = "end_of_data";
    for (std::size_t k = bj + 1; k < n; ++k) {
        if (Fs[k] > pmax) { out.plateau_end_cause = "rise"; break; }
        if (Fs[k] < pmin) { out.plateau_end_cause = "drop"; break; }
    }

    double M = -1e300;
    std::size_t p = 0;
    for (std::size_t k = 0; k < bi; ++k)
        if (Fs[k] > M) { M = Fs[k]; p = k; }
    if (bi > 0 && M > m_over * mean) {
        out.peak_force_n = M;
        out.peak_displacement_m = x[p];
        out.peak_strength_pa = M / area_m2;
    }
    return out;
}

}  // namespace tabor::scenarios
