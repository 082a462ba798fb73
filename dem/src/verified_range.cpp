#include "tabor/dem/verified_range.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

namespace tabor::dem {

namespace {
// Measured with `tabor verify` (full set) on 2026-12-13, verification.json → cases[].findings
// .errors_by_fraction, worst quantity at each fraction. Hertz: Chung & Ooi test 1 (glass and
// limestone, elastic); the adhesive laws: the damped PA6 impacts at 20 v_s.
const VerifiedLaw kTable[] = {
    {NormalModel::hertz, {0.0002, 0.0007, 0.0039, 0.0229, 0.1093}, 0.2, "chung_ooi_1_glass, chung_ooi_1_limestone"},
    {NormalModel::jkr_hysteretic, {0.0018, 0.0042, 0.0149, 0.0275, 0.1146}, 0.1, "adhesive_impact_jkr_hysteretic"},
    {NormalModel::jkr_edem_v1, {0.0009, 0.0033, 0.0058, 0.0146, 0.1011}, 0.2, "adhesive_impact_jkr_edem_v1"},
    {NormalModel::dmt, {0.0007, 0.0025, 0.0055, 0.0295, 0.1662}, 0.2, "adhesive_impact_dmt"},
    // The plastic laws' impacts (PA6, 3 v_y): the peak tension is left out. Their tension phase
    // after the plastic loading lasts only a few steps at these fractions (the case's findings,
    // tension_phase_steps_at_check_fraction), so its peak is missed by up to 100 % — read it
    // from a run at 5 % or less of the Rayleigh step.
    {NormalModel::thornton_ning, {0.0002, 0.0012, 0.0011, 0.0054, 0.1884}, 0.4, "plastic_thornton_ning_impact", "peak_tension_n"},
    {NormalModel::eepa, {0.0004, 0.0003, 0.0042, 0.0078, 0.0788}, 0.4, "plastic_eepa_impact", "peak_tension_n"},
    // The tabulated FEM law: the damped PA6 impact at e = 0.9 and 25 πwR*δ_s against CVODE with
    // the same table, worst over the three shipped tables data/fem_tables/pa6_mu{0.75,1,1.2}
    // (measured 2026-12-13; the worst quantity is the dissipated energy at every
    // fraction). The μ = 1.2 table sets it from 0.05 to 0.4 (why was not examined). Per table at
    // 0.1: μ = 0.75 0.29 %, μ = 1 0.26 %, μ = 1.2 1.16 %.
    {NormalModel::tabulated, {0.0044, 0.0116, 0.0242, 0.0200, 0.0961}, 0.05, "tabulated_impact"},
};
}  // namespace

std::optional<VerifiedLaw> verified_law(NormalModel law) {
    for (const VerifiedLaw& v : kTable)
        if (v.law == law) return v;
    return std::nullopt;
}

nlohmann::json verification_block(const std::vector<Interaction>& used, double fraction, std::vector<std::string>& warnings) {
    nlohmann::json laws = nlohmann::json::array();
    bool all_within = true;
    std::set<NormalModel> seen;
    bool tangential = false, rolling = false, capped = false;
    for (const Interaction& in : used) {
        tangential = tangential || in.sliding_friction > 0.0;
        // spring_capped differs from the verified rule only with tangential damping (e < 1)
        capped = capped || (in.sliding_friction > 0.0 && in.slip_rule == SlipRule::spring_capped && in.restitution < 1.0);
        rolling = rolling || (in.rolling_friction > 0.0 && in.rolling != RollingModel::none);
        // JKR and DMT with w = 0 are Hertz in the force loop
        const bool hertz_in_disguise = in.work_of_adhesion_j_m2 <= 0.0 && (in.normal == NormalModel::jkr_edem_v1 ||
                                                                          in.normal == NormalModel::jkr_hysteretic || in.normal == NormalModel::dmt);
        const NormalModel law = hertz_in_disguise ? NormalModel::hertz : in.normal;
        if (!seen.insert(law).second) continue;
        nlohmann::json rec;
        rec["law"] = std::string(to_string(law));
        const std::optional<VerifiedLaw> v = verified_law(law);
        if (!v) {
            rec["verified"] = false;
            rec["within_verified_range"] = false;
            all_within = false;
            warnings.push_back(fmt::format("the normal law '{}' has no verification record: its results are unverified", to_string(law)));
            laws.push_back(rec);
            continue;
        }
        rec["verified"] = true;
        rec["max_fraction_within_1_percent"] = v->max_fraction_within_1_percent;
        rec["evidence"] = std::string("tabor verify: ") + v->evidence;
        if (v->excluded) rec["not_covered"] = v->excluded;
        nlohmann::json sweep = nlohmann::json::array();
        for (std::size_t k = 0; k < kVerifiedFractions.size(); ++k)
            sweep.push_back({{"fraction", kVerifiedFractions[k]}, {"worst_relative_error", v->worst_error[k]}});
        rec["errors_by_fraction"] = sweep;
        // the error bound that applies: the nearest swept fraction at or above the run's
        const auto it = std::lower_bound(kVerifiedFractions.begin(), kVerifiedFractions.end(), fraction * (1.0 - 1e-9));
        if (it != kVerifiedFractions.end()) rec["error_bound_at_run_fraction"] = v->worst_error[static_cast<std::size_t>(it - kVerifiedFractions.begin())];
        const bool within = fraction <= v->max_fraction_within_1_percent * (1.0 + 1e-9);
        rec["within_verified_range"] = within;
        if (!within) {
            all_within = false;
            const std::string bound = it != kVerifiedFractions.end()
                                          ? fmt::format("; the verification measured errors up to {:.1f} % at {:g}", 100.0 * v->worst_error[static_cast<std::size_t>(it - kVerifiedFractions.begin())], *it)
                                          : std::string("; beyond the largest fraction verified");
            warnings.push_back(fmt::format("the time step is {:.3g} of the Rayleigh step, but '{}' is verified within 1 % only up to {:g}{}",
                                           fraction, to_string(law), v->max_fraction_within_1_percent, bound));
        }
        laws.push_back(rec);
    }
    nlohmann::json j;
    j["time_step_fraction_of_rayleigh"] = fraction;
    j["normal_laws"] = laws;
    if (tangential || rolling) {
        const bool within = fraction <= kTangentialAndRollingVerifiedFraction * (1.0 + 1e-9);
        j["tangential_and_rolling"] = {{"max_fraction_verified", kTangentialAndRollingVerifiedFraction},
                                       {"evidence", "tabor verify: chung_ooi_4..8 (within 2 % of mu(1+e)v_n), rolling_type_a, rolling_type_c"},
                                       {"within_verified_range", within}};
        if (!within) {
            all_within = false;
            warnings.push_back(fmt::format("the time step is {:.3g} of the Rayleigh step, but friction and rolling resistance are verified only at {:g}",
                                           fraction, kTangentialAndRollingVerifiedFraction));
        }
        j["tangential_and_rolling"]["slip_rule_verified"] = !capped;
        if (capped) {
            j["tangential_and_rolling"]["within_verified_range"] = false;
            all_within = false;
            warnings.push_back("slip_rule 'spring_capped' with tangential damping has no oblique-impact reference (the verification covers "
                               "'spring_carries_cap'): its friction results are unverified");
        }
    }
    j["within_verified_range"] = all_within;
    j["warnings"] = warnings;
    return j;
}

}  // namespace tabor::dem
