// Tabor verification — the comparison harness behind `tabor verify`: cases run the DEM engine
// (dem_probe.hpp) and an independent reference (analytic.hpp, single_contact_ode.hpp), and record
// one Check per compared quantity with the tolerance stated once, as a physical statement.
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tabor::verification {

/// One compared quantity.
struct Check {
    std::string case_name;
    std::string quantity;          ///< e.g. "peak_force_n"
    double value = 0.0;            ///< the DEM's
    double reference = 0.0;
    std::string reference_source;  ///< "formula: ...", "paper: ...", "solver: CVODE BDF rtol 1e-10"
    double rel_error = 0.0;        ///< |value − reference| / |reference| (absolute if reference = 0, see abs_reference)
    double tolerance = 0.0;        ///< on rel_error
    bool passed = false;
    double timestep_fraction = 0.0;  ///< of the Rayleigh step, where the DEM ran at one
    std::string note;
};

/// A curve for the report (e.g. force–overlap, DEM vs reference, or error vs Δt).
struct Curve {
    std::string case_name, name, x_label, y_label;
    std::vector<std::string> series;                 ///< one label per y column
    std::vector<double> x;
    std::vector<std::vector<double>> y;              ///< y[series][point]
    bool log_x = false, log_y = false;
};

/// What one case produces.
struct CaseResult {
    std::vector<Check> checks;
    std::vector<Curve> curves;
    nlohmann::json extra = nlohmann::json::object();  ///< case-specific findings (e.g. observed orders)
};

struct Case {
    std::string name;
    std::string description;
    bool in_quick = true;   ///< part of `tabor verify --quick`
    std::function<CaseResult(bool quick)> run;
    /// Instead of `run`, for a case that keeps work between invocations (a run cache) under the
    /// output directory of `tabor verify`.
    std::function<CaseResult(bool quick, const std::filesystem::path& out_dir)> run_in_dir = nullptr;
    /// The case solves with MPI (the 3-D FEM: p4est, Trilinos): run_verification keeps MPI
    /// initialised while the selected cases run and finalises it before the report is rendered.
    bool needs_mpi = false;
};

/// All registered cases, in report order.
const std::vector<Case>& all_cases();

/// Build a Check: rel_error = |v − ref| / |ref|, passed = rel_error ≤ tol.
Check make_check(const std::string& case_name, const std::string& quantity, double value, double reference, double tolerance,
                 const std::string& source, double timestep_fraction = 0.0, const std::string& note = "");

/// Build a Check whose error is measured on a stated physical scale instead of the reference
/// itself: rel_error = |v − ref| / scale (e.g. μ(1+e)v_n for a rebound velocity that may be ~0).
Check make_check_on_scale(const std::string& case_name, const std::string& quantity, double value, double reference, double scale,
                          double tolerance, const std::string& source, double timestep_fraction, const std::string& note);

/// A case stopped by SIGINT/SIGTERM with its work kept (e.g. a run's checkpoint): `tabor verify`
/// exits 3, and running it again continues.
struct VerifyInterrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct VerifyOptions {
    std::vector<std::string> cases;  ///< empty: all (or the quick set)
    bool quick = false;
    std::filesystem::path out_dir = "out/verify";
};

/// Run the selected cases, write OUT/verification.json and OUT/curves/*.csv (`tabor verify` then
/// renders OUT/verification.html from them with reports/render_verification.py). Returns the number of failed checks. Throws std::invalid_argument for an
/// unknown case name (listing the known ones).
int run_verification(const VerifyOptions& opt);

}  // namespace tabor::verification
