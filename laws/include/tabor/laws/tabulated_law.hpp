// Tabor laws — the `tabulated` DEM normal law: the force–approach curves of the FEM-resolved
// Lennard-Jones contact (fem_reference/, `tabor fem`), stored in Maugis units (parameter_map.hpp:
// Δ̄ = δ/δ_s, P̄ = F/(πwR*), Ā = a/a_s) for ONE Tabor parameter μ, with the two equilibrium
// branches and the jumps between them.
//
// Branches (the per-contact history remembers which one a contact is on):
//   approach — the surfaces apart (no adhesive neck): F(Δ̄) from the far end of the table,
//              Δ̄_min, to the jump-in Δ̄_in (the last stable state on loading);
//   contact  — the neck formed: F(Δ̄) from the jump-out Δ̄_out (the last stable state on
//              unloading) to the deepest loading Δ̄_max.
// Switching (displacement control, as in the FEM): a contact on `approach` that reaches Δ̄ ≥ Δ̄_in
// jumps in to `contact`; a contact on `contact` that falls to Δ̄ < Δ̄_out jumps out to `approach`.
// Below Δ̄_min there is no force (the table's first |P̄| is its cut-off, in the header); above
// Δ̄_max the law refuses (an explicit error: the FEM did not go there). Without jumps (low μ,
// DMT-like) the two branches are the same curve and the switch is a no-op.
//
// Interpolation: monotone piecewise-cubic Hermite (Fritsch & Carlson, SIAM J. Numer. Anal. 17
// (1980) 238; the PCHIP slopes of Fritsch & Butland 1984 — weighted harmonic means, zero at a
// local extremum of the data), so between two table points the force stays between their values:
// no overshoot that the FEM did not compute, and the pull-off (the smallest P̄ of the data) is
// reproduced exactly.
//
// File (CSV, written by `tabor fem` as tabulated_law.csv; provenance in tabulated_law.json):
//   # tabor tabulated normal law v1   (first line, exactly)
//   # tabor_parameter = 1.0           (required: the μ of the table)
//   # <any other '# key = value' metadata or comment lines>
//   branch,delta_bar,force_bar,contact_radius_bar
//   approach,-3.1,-0.0017,0
//   ...
//   contact,-1.02,-0.55,0.61
//   ...
// Each branch: at least 2 rows, Δ̄ strictly increasing within the branch, all values finite.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace tabor::contact {

/// A malformed or missing table file: the message names the file, the line, what was expected and
/// what was found.
class TableError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// One branch sampled at strictly increasing x, with PCHIP slopes precomputed.
class MonotoneCubic {
public:
    MonotoneCubic() = default;
    /// Throws std::invalid_argument unless x is strictly increasing, sizes match and n ≥ 2.
    MonotoneCubic(std::vector<double> x, std::vector<double> y);
    /// Value at x (x within [front, back]; outside: the end value — callers check the range).
    double operator()(double x) const;
    double x_min() const { return x_.front(); }
    double x_max() const { return x_.back(); }
    const std::vector<double>& x() const { return x_; }
    const std::vector<double>& y() const { return y_; }
    const std::vector<double>& slopes() const { return d_; }
    bool empty() const { return x_.empty(); }

private:
    std::vector<double> x_, y_, d_;
};

/// Fritsch–Carlson/Butland PCHIP slopes at the data points: d_k = 0 where the secants Δ_{k−1},
/// Δ_k differ in sign (or one is 0), else the weighted harmonic mean
/// (w1+w2)/(w1/Δ_{k−1} + w2/Δ_k), w1 = 2h_k + h_{k−1}, w2 = h_k + 2h_{k−1}; end slopes by the
/// shape-preserving three-point formula (Moler, Numerical Computing with MATLAB, pchip).
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y);

enum class Branch : std::uint32_t { approach = 0, contact = 1 };

/// Force (P̄) and contact radius (Ā) at a point of a branch.
struct TablePoint {
    double force_bar = 0.0;
    double contact_radius_bar = 0.0;
};

/// Outcome of one evaluation with branch switching.
struct TabulatedEvaluation {
    enum class Status { active, no_interaction, above_table };
    Status status = Status::no_interaction;
    Branch branch = Branch::approach;  ///< the branch after switching
    TablePoint point;
};

class TabulatedLaw {
public:
    TabulatedLaw() = default;
    /// Build from the two branches (Δ̄ strictly increasing each; radius optional, zeros allowed).
    TabulatedLaw(double tabor_parameter, std::vector<double> approach_x, std::vector<double> approach_force,
                 std::vector<double> approach_radius, std::vector<double> contact_x, std::vector<double> contact_force,
                 std::vector<double> contact_radius, std::map<std::string, std::string> metadata = {});

    double tabor_parameter() const { return mu_; }
    double delta_min() const { return approach_f_.x_min(); }     ///< Δ̄_min: below, no force
    double delta_max() const { return contact_f_.x_max(); }      ///< Δ̄_max: above, an error
    double jump_in_delta() const { return approach_f_.x_max(); } ///< Δ̄_in
    double jump_out_delta() const { return contact_f_.x_min(); } ///< Δ̄_out
    /// Smallest P̄ on the contact branch (the pull-off, < 0 for an adhesive table).
    double pull_off_force_bar() const { return pull_off_; }
    const MonotoneCubic& approach_force() const { return approach_f_; }
    const MonotoneCubic& contact_force() const { return contact_f_; }
    const std::map<std::string, std::string>& metadata() const { return meta_; }
    std::string source_file;  ///< the file it was read from (error messages)

    /// F and a on one branch at Δ̄ (no switching; Δ̄ inside the branch's range).
    TablePoint on_branch(Branch b, double delta_bar) const;

    /// The law with history: from `branch` at Δ̄, switch at the jumps (approach → contact when
    /// Δ̄ ≥ Δ̄_in, contact → approach when Δ̄ < Δ̄_out), then evaluate. Δ̄ < Δ̄_min on approach:
    /// no_interaction (branch reset to approach); Δ̄ > Δ̄_max: above_table.
    TabulatedEvaluation evaluate(double delta_bar, Branch branch) const;

private:
    double mu_ = 0.0, pull_off_ = 0.0;
    MonotoneCubic approach_f_, approach_a_, contact_f_, contact_a_;
    std::map<std::string, std::string> meta_;
};

/// One recorded state of a displacement-controlled FEM path (fem_reference FemPoint), already in
/// table units: branch +1 loading, −1 unloading; after_jump marks the first state after a jump.
struct PathPoint {
    double delta_bar = 0.0, force_bar = 0.0, contact_radius_bar = 0.0;
    int branch = +1;
    bool after_jump = false;
};

/// The table of a load–unload path (in order): approach = the loading states before the first
/// jump-in (all of them if there is none); contact = the unloading states from the deepest one
/// (the last loading state) down to the last state before the jump-out (all if there is none),
/// reordered by increasing Δ̄. States at a Δ̄ not above the previous one (a repeated δ) are
/// dropped. Throws std::invalid_argument if the path has no unloading part or the branches do not
/// overlap as TabulatedLaw requires.
TabulatedLaw tabulated_law_from_path(double tabor_parameter, const std::vector<PathPoint>& path,
                                     std::map<std::string, std::string> metadata = {});

/// Read a table (format above). Throws TableError naming the file, the line, what was expected.
TabulatedLaw read_tabulated_law(const std::filesystem::path& file);

/// Write a table in that format (metadata as '# key = value' lines after the tabor_parameter).
/// Writes to a temporary first, then renames.
void write_tabulated_law(const std::filesystem::path& file, const TabulatedLaw& law);

/// The relative tolerance on μ within which a contact may use a table of another μ by default.
/// The FEM pull-off is 1.787, 1.670, 1.583 πwR* at μ = 0.5, 1, 2 (verification case fem_maugis), i.e.
/// d ln P/d ln μ ≈ −0.08 … −0.10: a contact 10 % off the table's μ has a pull-off ≈ 1 % off the
/// table's. The jump positions move more with μ (not quantified here): a tighter tolerance
/// (interaction key `tabulated_tabor_tolerance`) or one table per size class is the remedy.
constexpr double kDefaultTaborTolerance = 0.10;

}  // namespace tabor::contact
