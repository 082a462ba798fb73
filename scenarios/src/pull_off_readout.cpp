// Pull-off readout of a colloidal-probe test (readouts.hpp, section 4).
#include <algorithm>
#include <cmath>

#include "tabor/scenarios/readouts.hpp"

namespace tabor::scenarios {

PullOffReadout measure_pull_off(const std::vector<double>& load_force_n, const std::vector<double>& pull_force_n) {
    PullOffReadout r;
    if (load_force_n.empty() || pull_force_n.empty()) {
        r.reason = load_force_n.empty() ? "the load stage has no rows" : "the pull stage has no rows";
        return r;
    }
    r.preload_force_n = *std::max_element(load_force_n.begin(), load_force_n.end());
    if (!(r.preload_force_n > 0.0)) {
        r.reason = "the probe never pressed on the particle in the load stage (no compressive force)";
        return r;
    }
    for (std::size_t i = 0; i < pull_force_n.size(); ++i)
        if (-pull_force_n[i] > r.pull_off_force_n) {
            r.pull_off_force_n = -pull_force_n[i];
            r.pull_off_index = i;
        }
    const double scale = std::max(r.preload_force_n, r.pull_off_force_n);
    if (std::abs(pull_force_n.back()) > 1e-9 * scale) {
        r.reason = "the contact had not broken at the end of the pull stage (the probe still carries a force)";
        return r;
    }
    r.separated = true;
    return r;
}

}  // namespace tabor::scenarios
