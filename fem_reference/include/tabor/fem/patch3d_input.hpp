// Tabor FEM reference — the input of the 3-D patch problem (`tabor fem FILE` with
// `[problem] kind = "bonded_patch_3d"`, validated: file:line, key, expected, got) and its output
// (OUT/fem_summary.json). No deal.II here.
//
// Input file (lengths in m, moduli in Pa; examples/fem/tangential_bonded_patch.toml):
//   [problem]  kind = "bonded_patch_3d"
//   [run]      name
//   [material] youngs_modulus_pa, poisson_ratio (in (-1, 0.5): compressible)
//   [patch]    radius_m, load = "normal" | "tangential" | "both" | "hertz" | "partial_slip",
//              condition = "mixed" | "bonded" (hertz: mixed), displacement_over_radius (δ/a, default
//              1e-3; the problem is linear; hertz: the sphere radius is R = a²/δ, so δ/a = a/R);
//              partial_slip only: normal_force_n (P), friction_coefficient (μ_f)
//   [partial_slip] (load = "partial_slip" only) cycle_amplitudes_over_mu_p (increasing, in (0, 1)),
//              steps_per_branch (default 16), max_active_set_iterations (default 2000)
//   [mesh]     block_size_over_radius (L/a in [2, 1024], default 16), global_refinements [0, 3],
//              patch_refinements [0, 6] (default 0; partial_slip: 2), edge_refinements [0, 8]
//              (default 3; partial_slip: 0 and only 0), edge_band (cell diameters, default 1),
//              degree (1 | 2; partial_slip: 1)
//   [solver]   cg_relative_tolerance (default 1e-10), cg_max_iterations (default 5000),
//              method = "cg_amg" (default) | "direct" (Amesos KLU; not with partial_slip)
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/fem/partial_slip.hpp"
#include "tabor/fem/patch3d.hpp"

namespace tabor::fem {

/// The `[problem] kind` of a FEM input file: "axisymmetric_adhesion" (the default, the 2-D
/// solver) or "bonded_patch_3d". Throws tabor::ConfigError (syntax, or an unknown kind).
std::string fem_problem_kind(const std::string& file, const std::vector<std::string>& overrides = {});

/// `load = "partial_slip"`: the model to condense (material, radius, mesh, solver) and the history.
struct PartialSlipCase {
    Patch3dProblem model;
    PartialSlipLoading loading;
};

struct Patch3dRun {
    std::string file, name;
    std::vector<Patch3dProblem> cases;  ///< one per load ("both": normal, then tangential); empty for partial_slip
    std::optional<PartialSlipCase> partial_slip;
};

/// Read and validate a 3-D patch input (with `--set key=value` overrides). Throws tabor::ConfigError.
Patch3dRun load_patch3d_input(const std::string& file, const std::vector<std::string>& overrides = {});

/// The summary: inputs, and per case the stiffness, the closed form, the relative error, dofs,
/// cells, CG iterations, wall time.
nlohmann::json patch3d_summary_json(const Patch3dRun& run, const std::vector<Patch3dResult>& results);

/// Write OUT/fem_summary.json (through a temporary: nothing is half written).
void write_patch3d_outputs(const Patch3dRun& run, const std::vector<Patch3dResult>& results, const std::filesystem::path& out_dir);

/// The partial-slip summary: inputs, the condensed model (nodes, dofs, CG iterations, wall), the
/// no-slip stiffness, per cycle the FEM's δ(Q*), c(Q*), loop area and frictional work beside the
/// closed forms, and the whole Q–δ–c history.
nlohmann::json partial_slip_summary_json(const Patch3dRun& run, const PatchCompliance& model, const PartialSlipResult& result);

/// Write OUT/fem_summary.json and OUT/partial_slip_curve.csv (Q, δ, c per load step).
void write_partial_slip_outputs(const Patch3dRun& run, const PatchCompliance& model, const PartialSlipResult& result,
                                const std::filesystem::path& out_dir);

}  // namespace tabor::fem
