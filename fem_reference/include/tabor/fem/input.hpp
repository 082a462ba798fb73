// Tabor FEM reference — the `tabor fem FILE.toml` input (validated: file:line, key, expected, got)
// and the per-run outputs (fem_curve.csv, fem_summary.json).
//
// Input file (every key documented in examples/fem/README.md; lengths in m, moduli in Pa):
//   [run]      name
//   [contact]  radius_m, radius2_m (default radius_m), wall (R2 = inf), youngs_modulus_pa,
//              poisson_ratio, youngs_modulus2_pa, poisson_ratio2 (default: body 1), rigid2
//              — or effective_radius_m + effective_modulus_pa directly.
//   [surface]  law = "lennard_jones" | "repulsive"; work_of_adhesion_j_m2 | edem_interfacial_energy_j_m2
//              (Γ = w/2); equilibrium_distance_m | tabor_parameter (z0 from μ); profile = "spheres" | "paraboloid"
//   [path]     delta_{start,max,end} with one unit suffix each: _m, _over_radius (δ/R*),
//              _maugis (Δ̄ = δ/(π²w²R*/K²)^{1/3}, K = 4E*/3), _over_z0; steps_per_branch,
//              log_spacing, min_step_fraction
//   [mesh]     refinement_offset, far_field_factor, cells_per_radius, grading, band_cell_m,
//              band_radius_m, zone_radius_m, degree, mapping_degree, face_quadrature, adaptive,
//              adaptive_start_factor, adaptive_coarsen (adaptive refinement at the contact edge, LJ only)
//   [solver]   poisson_ratio, newton_tolerance, newton_max_iterations, penalty_stiffness_factor
//   [survey]   optional: radii_m = [...], edem_interfacial_energy_j_m2 = [...] (Tabor parameters
//              of every combination, equal spheres of the [contact] material, in the summary)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/laws/tabulated_law.hpp"
#include "tabor/fem/solver.hpp"

namespace tabor::fem {

struct FemRun {
    std::string file, name;
    FemProblem problem;
    std::vector<double> survey_radii_m, survey_edem_gamma_j_m2;
    double survey_youngs_modulus_pa = 0, survey_poisson_ratio = 0;
};

/// Read and validate an input file (with `--set key=value` overrides). Throws tabor::ConfigError.
FemRun load_fem_input(const std::string& file, const std::vector<std::string>& overrides = {});

/// The summary as JSON (inputs, results, references, mesh, timing, optional Tabor survey).
nlohmann::json fem_summary_json(const FemRun& run, const FemResult& result);

/// The `tabulated` DEM law of a completed Lennard-Jones load–unload path
/// (contact::tabulated_law_from_path in Maugis units of the problem's R*, E*, w; metadata: μ, w,
/// z0, R*, E*, the scales, the jumps, the first row's force — the cut-off below Δ̄_min — and
/// `source`). Throws std::invalid_argument for a repulsive law, an incomplete run or no unloading.
contact::TabulatedLaw tabulated_law_from_fem(const FemProblem& problem, const FemResult& result, const std::string& source = "");

/// Write OUT/fem_curve.csv (delta_m, force_n, contact_radius_m, elastic_energy_j, surface_energy_j,
/// branch, newton_iterations, after_jump) and OUT/fem_summary.json; for a completed Lennard-Jones
/// load–unload path also OUT/tabulated_law.csv (the DEM table, laws/tabulated_law.hpp) and
/// OUT/tabulated_law.json (its provenance and dimensional scales). Writes to temporaries first, so
/// nothing is half written.
void write_fem_outputs(const FemRun& run, const FemResult& result, const std::filesystem::path& out_dir);

}  // namespace tabor::fem
