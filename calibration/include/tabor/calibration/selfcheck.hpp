// Tabor calibration — the self-check of the gap diagnosis on data whose effect is withheld:
// synthetic measurements from the presets with one catalogue effect switched on at parameter
// values the diagnosis is not told (the campaign's [[selfcheck]] cases), noise of the size of the
// measurement uncertainties added, and the diagnosis handed only those values. A case passes when
// the withheld effect is ranked first, is needed and closes the gap; the null case (data from the
// base model itself) passes when the diagnosis finds no gap.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tabor/calibration/campaign.hpp"
#include "tabor/calibration/runner.hpp"

namespace tabor::calibration {

struct SelfcheckOptions {
    std::filesystem::path out_dir = "out/selfcheck";
    int jobs = 1;
    RunFunction run = run_scenario_request;
    bool progress = true;
};

/// Run every case (runs cached in OUT/cache, so a rerun or an interrupted check resumes), write
/// OUT/cases/K_EFFECT/diagnosis.json for each and OUT/selfcheck.json (atomically) with the
/// confusion table: withheld effect → the rank it received, the top effect, the verdict, pass.
/// Synthetic measurement of an observable: the mean of its seeds at the truth (run.seed =
/// design.seed + 1000, …: seeds the design does not use) plus a normal draw of its sd
/// (diagnosis.noise_seed); a two-sided interval keeps its width and is centred on that value.
/// Throws ConfigError for a campaign without cases, or with a one-sided bound (no width to keep).
nlohmann::json selfcheck(const Campaign& campaign, const SelfcheckOptions& options);

}  // namespace tabor::calibration
