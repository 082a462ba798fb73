// Tabor DEM — the time-step range in which each contact law has been verified, and the
// `verification` block every run records in its summary.json.
//
// The numbers are the results of `tabor verify` (verification/src/cases.cpp), copied here so that a
// run needs no verification output at hand. tests/verification/test_verified_range.cpp runs the
// same cases again and fails if a number here no longer matches what the verification measures.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/dem/interaction.hpp"

namespace tabor::dem {

/// The time-step fractions (of the Rayleigh step) that the verification sweeps.
inline constexpr std::array<double, 5> kVerifiedFractions = {0.05, 0.1, 0.2, 0.4, 1.0};

/// What the verification measured for one normal law.
struct VerifiedLaw {
    NormalModel law;
    /// Largest relative error over the compared quantities (peak force and overlap, contact
    /// duration, restitution, dissipated energy, peak tension) and over the cases named in
    /// `evidence`, at each fraction of `kVerifiedFractions`.
    std::array<double, 5> worst_error;
    double max_fraction_within_1_percent;  ///< the largest swept fraction whose worst error is ≤ 1 %
    const char* evidence;                  ///< the `tabor verify` cases
    const char* excluded = nullptr;        ///< a quantity left out of worst_error, with the reason in `evidence`
};

/// The table entry of a law; empty if the law has not been verified (no entry).
std::optional<VerifiedLaw> verified_law(NormalModel law);

/// Also verified at 20 % of the Rayleigh step (not swept): the Mindlin spring with the Coulomb cap
/// (Chung & Ooi tests 4–8, within 2 % of μ(1+e)v_n) and rolling resistance types A and C.
inline constexpr double kTangentialAndRollingVerifiedFraction = 0.2;

/// The `verification` block of summary.json for a run at `fraction` of the Rayleigh step whose
/// interactions (initial table and stage switches) are `used`: one record per normal law with its
/// verified range and the error measured at the nearest swept fraction at or above `fraction`, and
/// `within_verified_range`. `warnings` receives one line per law outside its range.
nlohmann::json verification_block(const std::vector<Interaction>& used, double fraction, std::vector<std::string>& warnings);

}  // namespace tabor::dem
