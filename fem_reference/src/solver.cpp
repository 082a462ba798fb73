// Tabor FEM reference — the deal.II solver (the only translation unit that includes deal.II, and
// only for dim = 2, to keep compile time low). Equations and the method: solver.hpp.
#include "tabor/fem/solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>

#include <fmt/format.h>
#include <numbers>
#include <stdexcept>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/solution_transfer.h>
#include <deal.II/numerics/vector_tools.h>

#include "tabor/laws/contact_laws.hpp"

namespace tabor::fem {

namespace {

using namespace dealii;
constexpr unsigned dim = 2;
constexpr types::boundary_id kFar = 0, kAxis = 1, kSurface = 2;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// The problem in scaled units: lengths in ℓ, stresses in E* (so forces in E*ℓ², energies E*ℓ³).
struct Scaled {
    double ell = 1.0;
    double Rstar = 0, R1 = 0, R2 = 0, z0 = 0, w = 0, k = 0, nu = 0.3;
    SurfaceLaw law = SurfaceLaw::lennard_jones;
    ProfileShape profile = ProfileShape::spheres;
};

/// Auto mesh sizes (scaled), from the physics of the case:
///   LJ: a0 = JKR zero-load radius, s = 0.31 a0/μ² the cohesive-zone length (PHYSICS_NOTES, Dugdale
///   crack estimate), a_hi = JKR a(δ_max); band = [0, a_hi + 4s + 2√(2R*z0)], band cells
///   min(s/4, a_hi/40, √(2R*z0)/4) (quadratic elements, 5 Gauss points per face: 20 points across s); zone = √(band² + 2R*·40 z0) (gap ≈ 40 z0 there: the LJ tail
///   beyond carries < 0.1 % of w), zone cells ≤ z0 R*/(4r) (the gap changes by < z0/4 per cell).
///   Repulsive: band = 1.3 a_hi, cells max(r, a_lo)/cells_per_radius.
struct MeshSizes {
    double band = 0, band_cell = 0, zone = 0, far = 0, a_lo = 0, per_radius = 24, grading = 0.35;
};

double surface_target(const MeshSizes& m, const Scaled& s, double r) {
    if (s.law == SurfaceLaw::repulsive) {
        const double rr = std::max(r, m.a_lo);
        return r <= m.band ? rr / m.per_radius : m.band / m.per_radius + m.grading * (r - m.band);
    }
    if (r <= m.band) return m.band_cell;
    const double tail = s.z0 * s.Rstar / (4.0 * r);
    return std::max(m.band_cell, std::min(tail, m.band_cell + m.grading * (r - m.band)));
}

/// The cell-size target at x from a surface target f(r): f at the surface point below x (clamped to
/// the zone), grown by `grading` per unit distance from it into the body.
template <class SurfaceTarget>
double graded_target(const MeshSizes& m, const Point<dim>& x, const SurfaceTarget& f) {
    const double r = x[0], z = std::max(x[1], 0.0);
    const double rp = std::min(std::max(r, 0.0), m.zone);
    const double d = r <= m.zone ? z : std::hypot(r - m.zone, z);
    return f(rp) + m.grading * d;
}

double target_size(const MeshSizes& m, const Scaled& s, const Point<dim>& x) {
    return graded_target(m, x, [&](double rp) { return surface_target(m, s, rp); });
}

class Solver {
public:
    Solver(const Scaled& s, const MeshSizes& m, const MeshSpec& spec)
        : s_(s), m_(m), fe_(FE_Q<dim>(spec.degree), dim), dof_(tria_), mapping_(spec.mapping_degree),
          face_q_(spec.face_quadrature), cell_q_(spec.degree + 1) {
        make_mesh();
        setup();
        assemble_elastic();
    }

    unsigned n_cells() const { return tria_.n_active_cells(); }
    unsigned n_dofs() const { return dof_.n_dofs(); }
    double smallest_cell() const {
        double h = std::numeric_limits<double>::infinity();
        for (const auto& c : tria_.active_cell_iterators()) h = std::min(h, c->diameter() / std::sqrt(2.0));
        return h;
    }
    long factorizations = 0;
    bool debug_ = std::getenv("TABOR_FEM_DEBUG") != nullptr;

    Vector<double> zero() const { return Vector<double>(dof_.n_dofs()); }

    /// Surface integrals at state u: optionally the residual part, tangent part (convexified or not).
    struct Surface {
        double force = 0, energy = 0, min_gap = std::numeric_limits<double>::infinity(), contact_radius = 0;
        double max_dz = 0;
        bool negative_slope = false;
    };

    SurfaceResponse law(double h) const {
        return s_.law == SurfaceLaw::lennard_jones ? lj_response(h, s_.w, s_.z0) : penalty_response(h, s_.k);
    }
    double profile(double r) const {
        return s_.profile == ProfileShape::spheres ? sphere_profile_gap(r, s_.R1, s_.R2) : paraboloid_profile_gap(r, s_.Rstar);
    }

    Surface surface(const Vector<double>& u, double delta, Vector<double>* residual, SparseMatrix<double>* jac, bool convexify,
                    bool contact_radius = false) {
        Surface out;
        FEFaceValues<dim>& fv = face_values_;
        const unsigned nd = fe_.n_dofs_per_cell(), nq = face_q_.size();
        std::vector<double> uz(nq);
        Vector<double> lr(nd);
        FullMatrix<double> lk(nd, nd);
        std::vector<types::global_dof_index> dofs(nd);
        std::vector<std::pair<double, double>> rp;  // (r, p) for the contact radius
        const FEValuesExtractors::Scalar z_comp(1);
        for (const auto& [cell, f] : surface_faces_) {
            fv.reinit(cell, f);
            fv[z_comp].get_function_values(u, uz);
            cell->get_dof_indices(dofs);
            lr = 0;
            lk = 0;
            for (unsigned q = 0; q < nq; ++q) {
                const double r = fv.quadrature_point(q)[0];
                const double h = profile(r) - delta + uz[q];
                const SurfaceResponse sr = law(h);
                const double dA = kTwoPi * r * fv.JxW(q);
                out.force -= sr.traction * dA;
                out.energy += sr.potential * dA;
                out.min_gap = std::min(out.min_gap, h);
                if (sr.derivative < 0) out.negative_slope = true;
                if (contact_radius) rp.emplace_back(r, sr.traction);
                if (!residual && !jac) continue;
                const double slope = convexify ? std::max(sr.derivative, 0.0) : sr.derivative;
                for (unsigned i = 0; i < nd; ++i) {
                    if (fe_.system_to_component_index(i).first != 1) continue;
                    const double ni = fv.shape_value(i, q);
                    lr(i) += sr.traction * ni * dA;
                    if (jac)
                        for (unsigned j = 0; j < nd; ++j)
                            if (fe_.system_to_component_index(j).first == 1) lk(i, j) += slope * ni * fv.shape_value(j, q) * dA;
                }
            }
            if (residual) cons_.distribute_local_to_global(lr, dofs, *residual);
            if (jac) cons_.distribute_local_to_global(lk, dofs, *jac);
        }
        if (contact_radius && !rp.empty()) {
            std::sort(rp.begin(), rp.end());
            int last = -1;
            for (int i = 0; i < static_cast<int>(rp.size()); ++i)
                if (rp[i].second < 0) last = i;
            if (last >= 0) {
                if (last + 1 < static_cast<int>(rp.size())) {
                    const auto [r0, p0] = rp[last];
                    const auto [r1, p1] = rp[last + 1];
                    out.contact_radius = r0 + (r1 - r0) * p0 / (p0 - p1);
                } else {
                    out.contact_radius = rp[last].first;
                }
            }
        }
        return out;
    }

    /// Residual R(u; δ) = Ku + ∫p v_z (constrained rows zero); returns the elastic energy ½u·Ku.
    double residual(const Vector<double>& u, double delta, Vector<double>& r) {
        K_.vmult(r, u);
        cons_.set_zero(r);
        const double el = 0.5 * (u * r);
        surface(u, delta, &r, nullptr, false);
        cons_.set_zero(r);
        return el;
    }

    double elastic_energy(const Vector<double>& u) {
        Vector<double> r(u.size());
        K_.vmult(r, u);
        cons_.set_zero(r);
        return 0.5 * (u * r);
    }

    double potential(const Vector<double>& u, double delta) { return elastic_energy(u) + surface(u, delta, nullptr, nullptr, false).energy; }

    /// Solve J du = −r with J the (consistent or convexified) tangent at u.
    void newton_direction(const Vector<double>& u, double delta, bool convexify, const Vector<double>& r, Vector<double>& du) {
        J_.copy_from(K_);
        surface(u, delta, nullptr, &J_, convexify);
        solve_with_J(r, du);
    }
    /// r = R(u; δ) and J = tangent at u in one pass over the surface; then du = −J⁻¹ r.
    void residual_and_direction(const Vector<double>& u, double delta, Vector<double>& r, Vector<double>& du) {
        K_.vmult(r, u);
        cons_.set_zero(r);
        J_.copy_from(K_);
        surface(u, delta, &r, &J_, false);
        cons_.set_zero(r);
        solve_with_J(r, du);
    }
    void solve_with_J(const Vector<double>& r, Vector<double>& du) {
        direct_.initialize(J_);
        ++factorizations;
        du = r;
        du *= -1.0;
        direct_.solve(du);
        cons_.distribute(du);
    }

    double max_surface_dz(const Vector<double>& du) const {
        double m = 0;
        for (auto i : surface_z_dofs_) m = std::max(m, std::abs(du(i)));
        return m;
    }

    /// Full Newton with the consistent tangent. `cap` limits max|du_z| on the surface per
    /// iteration (LJ: keeps iterates out of the far side of the potential). Returns converged.
    bool newton(Vector<double>& u, double delta, double tol, int max_it, double cap, int& its) {
        Vector<double> r(u.size()), du(u.size());
        std::vector<double> history;
        for (its = 0; its < max_it;) {
            residual_and_direction(u, delta, r, du);
            ++its;
            // stagnation (no equilibrium nearby, e.g. past a fold): give up early, the caller halves the step
            history.push_back(r.l2_norm());
            // (LJ only: the penalty law's semi-smooth Newton is non-monotone while its active set settles)
            if (cap > 0 && its > 8 && history.back() > 0.5 * history[history.size() - 4]) return false;
            const double m = max_surface_dz(du);
            double alpha = 1.0;
            if (cap > 0 && m > cap) alpha = cap / m;
            u.add(alpha, du);
            if (!std::isfinite(u.l2_norm())) return false;
            if (debug_) std::fprintf(stderr, "  newton it %d delta %.6e |r| %.3e |du| %.3e max dz %.3e alpha %.3f\n", its, delta, r.l2_norm(), du.linfty_norm(), m, alpha);
            if (alpha == 1.0 && du.linfty_norm() <= tol) return true;
        }
        return false;
    }

    /// Minimise Π(·; δ) from u: convexified-tangent directions (descent: K + ∫max(p',0) is SPD)
    /// with an Armijo line search on Π; then full Newton polishes. Returns converged.
    bool minimise(Vector<double>& u, double delta, double tol, int max_it, double cap, int& its) {
        Vector<double> r(u.size()), du(u.size()), trial(u.size());
        double handover = cap > 0 ? 0.02 * cap : 1e2 * tol;  // try Newton's quadratic basin below this step
        for (its = 0; its < max_it;) {
            residual(u, delta, r);
            newton_direction(u, delta, true, r, du);
            ++its;
            const double slope = r * du;  // < 0
            const double pi0 = potential(u, delta);
            double alpha = 1.0;
            const double m = max_surface_dz(du);
            if (cap > 0 && m > 10 * cap) alpha = 10 * cap / m;
            bool accepted = false;
            double pi_acc = pi0;
            for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
                trial = u;
                trial.add(alpha, du);
                const double pi1 = potential(trial, delta);
                if (std::isfinite(pi1) && pi1 <= pi0 + 1e-4 * alpha * slope) { accepted = true; pi_acc = pi1; break; }
            }
            // Expanding search: past a fold the convexified tangent is far stiffer than the true one
            // along the mode that lost stability, so the full step creeps; double α while Π keeps
            // falling (at most 10 z0 of surface motion per iteration).
            if (accepted && alpha == 1.0) {
                Vector<double> further(u.size());
                for (int ex = 0; ex < 12; ++ex) {
                    const double a2 = 2.0 * alpha;
                    if (cap > 0 && a2 * m > 10 * cap) break;
                    further = u;
                    further.add(a2, du);
                    const double pi2 = potential(further, delta);
                    if (!(std::isfinite(pi2) && pi2 < pi_acc)) break;
                    alpha = a2;
                    pi_acc = pi2;
                    trial = further;
                }
            }
            if (debug_) std::fprintf(stderr, "  minimise it %d delta %.6e Pi %.9e slope %.3e alpha %.3e |du| %.3e\n", its, delta, pi0, slope, alpha, du.linfty_norm());
            if (!accepted) break;
            u = trial;
            if (du.linfty_norm() * alpha <= handover) {
                trial = u;
                int polish = 0;
                const bool ok = newton(trial, delta, tol, 25, cap, polish);
                its += polish;
                if (ok) { u = trial; return true; }
                handover *= 0.1;
            }
        }
        int polish = 0;
        const bool ok = newton(u, delta, tol, 25, cap, polish);
        its += polish;
        return ok;
    }

    /// A smooth synthetic displacement for the tangent check: u_z = A exp(−(r² + z²)/b²), u_r = B r exp(...).
    Vector<double> synthetic(double A, double b) {
        struct F : Function<dim> {
            double A, b;
            F(double A_, double b_) : Function<dim>(dim), A(A_), b(b_) {}
            double value(const Point<dim>& p, unsigned c) const override {
                const double e = std::exp(-(p[0] * p[0] + p[1] * p[1]) / (b * b));
                return c == 1 ? A * e : 0.1 * A * p[0] / b * e;
            }
        } f(A, b);
        Vector<double> u(dof_.n_dofs());
        VectorTools::interpolate(mapping_, dof_, f, u);
        cons_.distribute(u);
        return u;
    }
    void jacobian_vmult(const Vector<double>& u, double delta, const Vector<double>& v, Vector<double>& out) {
        J_.copy_from(K_);
        surface(u, delta, nullptr, &J_, false);
        J_.vmult(out, v);
        cons_.set_zero(out);
    }
    const AffineConstraints<double>& constraints() const { return cons_; }

    /// The surface cells as (r_left, r_right, size), size = diameter/√2 as in make_mesh.
    std::vector<std::array<double, 3>> surface_cells() const {
        std::vector<std::array<double, 3>> out;
        for (const auto& [cell, f] : surface_faces_) {
            const double r0 = cell->face(f)->vertex(0)[0], r1 = cell->face(f)->vertex(1)[0];
            out.push_back({std::min(r0, r1), std::max(r0, r1), cell->diameter() / std::sqrt(2.0)});
        }
        return out;
    }

    /// The cell-size target of the adaptive mesh at x: target_size with the surface target lowered to
    /// the edge window's (physics.hpp: edge_surface_target), graded into depth the same way.
    double adaptive_target(const Point<dim>& x, const EdgeWindow& win) const {
        return graded_target(m_, x, [&](double rp) { return edge_surface_target(rp, win, m_.grading, surface_target(m_, s_, rp)); });
    }

    /// One refinement event, if the mesh needs one: when some cell is larger than the target of the
    /// window `core`, refine to the window widened by `margin` (and, with `coarsen`, merge cells
    /// whose parent still meets the target of the window widened by 2·margin: 2 × 1.25 × size ≤
    /// target, the 1.25 allowing for the parent's centre lying off the child's), carrying `carry`
    /// over with SolutionTransfer and redistributing the hanging-node constraints; then K is
    /// re-assembled. Vectors of another size (an unset state) are left alone. Returns whether the
    /// mesh changed.
    bool adapt(const EdgeWindow& core, double margin, bool coarsen, const std::vector<Vector<double>*>& carry) {
        const auto size = [](const auto& cell) { return cell->diameter() / std::sqrt(2.0); };
        bool need = false;
        for (const auto& cell : tria_.active_cell_iterators())
            if (size(cell) > adaptive_target(cell->center(), core)) { need = true; break; }
        if (!need) return false;
        const EdgeWindow fine = widened(core, margin), keep = widened(core, 2.0 * margin);
        for (int pass = 0; pass < 40; ++pass) {
            bool any = false;
            for (const auto& cell : tria_.active_cell_iterators()) {
                if (size(cell) > adaptive_target(cell->center(), fine)) {
                    cell->set_refine_flag();
                    any = true;
                } else if (coarsen && pass == 0 && cell->level() > 0 && 2.5 * size(cell) <= adaptive_target(cell->center(), keep)) {
                    cell->set_coarsen_flag();
                    any = true;
                }
            }
            if (!any) break;
            std::vector<Vector<double>*> moved;
            std::vector<Vector<double>> in;
            for (Vector<double>* v : carry)
                if (v->size() == dof_.n_dofs()) { moved.push_back(v); in.push_back(*v); }
            SolutionTransfer<dim, Vector<double>> transfer(dof_);
            tria_.prepare_coarsening_and_refinement();
            transfer.prepare_for_coarsening_and_refinement(in);
            tria_.execute_coarsening_and_refinement();
            setup();
            std::vector<Vector<double>> out(in.size(), Vector<double>(dof_.n_dofs()));
            transfer.interpolate(in, out);
            for (std::size_t i = 0; i < moved.size(); ++i) {
                cons_.distribute(out[i]);
                *moved[i] = out[i];
            }
        }
        assemble_elastic();
        return true;
    }

private:
    void make_mesh() {
        GridGenerator::quarter_hyper_ball(tria_, Point<dim>(0, 0), m_.far);
        const double eps = 1e-10 * m_.far;
        for (const auto& cell : tria_.active_cell_iterators())
            for (const unsigned f : cell->face_indices()) {
                if (!cell->face(f)->at_boundary()) continue;
                const Point<dim> c = cell->face(f)->center();
                if (std::abs(c[0]) < eps) {
                    cell->face(f)->set_boundary_id(kAxis);
                    cell->face(f)->set_manifold_id(numbers::flat_manifold_id);
                } else if (std::abs(c[1]) < eps) {
                    cell->face(f)->set_boundary_id(kSurface);
                    cell->face(f)->set_manifold_id(numbers::flat_manifold_id);
                } else {
                    cell->face(f)->set_boundary_id(kFar);
                }
            }
        for (int it = 0; it < 80; ++it) {
            bool any = false;
            for (const auto& cell : tria_.active_cell_iterators())
                if (cell->diameter() / std::sqrt(2.0) > target_size(m_, s_, cell->center())) {
                    cell->set_refine_flag();
                    any = true;
                }
            if (!any) break;
            tria_.execute_coarsening_and_refinement();
        }
    }

    /// DoFs, constraints, sparsity and the surface lists of the current triangulation (called again
    /// after every adaptive refinement event).
    void setup() {
        K_.clear();
        J_.clear();
        surface_faces_.clear();
        surface_z_dofs_.clear();
        dof_.distribute_dofs(fe_);
        cons_.clear();
        DoFTools::make_hanging_node_constraints(dof_, cons_);
        VectorTools::interpolate_boundary_values(mapping_, dof_, kAxis, Functions::ZeroFunction<dim>(dim), cons_,
                                                 fe_.component_mask(FEValuesExtractors::Scalar(0)));
        VectorTools::interpolate_boundary_values(mapping_, dof_, kFar, Functions::ZeroFunction<dim>(dim), cons_);
        cons_.close();
        DynamicSparsityPattern dsp(dof_.n_dofs());
        DoFTools::make_sparsity_pattern(dof_, dsp, cons_, false);
        sparsity_.copy_from(dsp);
        K_.reinit(sparsity_);
        J_.reinit(sparsity_);
        std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
        std::vector<bool> seen(dof_.n_dofs(), false);
        for (const auto& cell : dof_.active_cell_iterators())
            for (const unsigned f : cell->face_indices())
                if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == kSurface) {
                    surface_faces_.emplace_back(cell, f);
                    cell->get_dof_indices(dofs);
                    for (unsigned i = 0; i < fe_.n_dofs_per_cell(); ++i)
                        if (fe_.system_to_component_index(i).first == 1 && fe_.has_support_on_face(i, f) && !seen[dofs[i]]) {
                            seen[dofs[i]] = true;
                            surface_z_dofs_.push_back(dofs[i]);
                        }
                }
    }

    /// Axisymmetric linear elasticity, strain (ε_rr, ε_zz, ε_θθ, γ_rz) = (∂_r u_r, ∂_z u_z, u_r/r,
    /// ∂_z u_r + ∂_r u_z), isotropic D with E = E*(1−ν²) (scaled E* = 1), weight 2πr.
    void assemble_elastic() {
        const double E = 1.0 - s_.nu * s_.nu, nu = s_.nu;
        const double lam = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
        const double D[4][4] = {{lam + 2 * mu, lam, lam, 0}, {lam, lam + 2 * mu, lam, 0}, {lam, lam, lam + 2 * mu, 0}, {0, 0, 0, mu}};
        FEValues<dim> fv(mapping_, fe_, cell_q_, update_values | update_gradients | update_quadrature_points | update_JxW_values);
        const unsigned nd = fe_.n_dofs_per_cell();
        FullMatrix<double> lk(nd, nd);
        Vector<double> lr(nd);
        Vector<double> dummy(dof_.n_dofs());
        std::vector<types::global_dof_index> dofs(nd);
        std::vector<std::array<double, 4>> B(nd);
        for (const auto& cell : dof_.active_cell_iterators()) {
            fv.reinit(cell);
            lk = 0;
            for (unsigned q = 0; q < cell_q_.size(); ++q) {
                const double r = fv.quadrature_point(q)[0];
                for (unsigned i = 0; i < nd; ++i) {
                    const unsigned c = fe_.system_to_component_index(i).first;
                    const double N = fv.shape_value(i, q);
                    const Tensor<1, dim> g = fv.shape_grad(i, q);
                    B[i] = c == 0 ? std::array<double, 4>{g[0], 0.0, N / r, g[1]} : std::array<double, 4>{0.0, g[1], 0.0, g[0]};
                }
                const double dV = kTwoPi * r * fv.JxW(q);
                for (unsigned i = 0; i < nd; ++i) {
                    double DB[4];
                    for (int a = 0; a < 4; ++a) DB[a] = D[a][0] * B[i][0] + D[a][1] * B[i][1] + D[a][2] * B[i][2] + D[a][3] * B[i][3];
                    for (unsigned j = 0; j < nd; ++j)
                        lk(i, j) += (DB[0] * B[j][0] + DB[1] * B[j][1] + DB[2] * B[j][2] + DB[3] * B[j][3]) * dV;
                }
            }
            cell->get_dof_indices(dofs);
            lr = 0;
            cons_.distribute_local_to_global(lk, lr, dofs, K_, dummy);
        }
    }

    Scaled s_;
    MeshSizes m_;
    Triangulation<dim> tria_;
    FESystem<dim> fe_;
    DoFHandler<dim> dof_;
    MappingQ<dim> mapping_;
    QGauss<dim - 1> face_q_;
    QGauss<dim> cell_q_;
    AffineConstraints<double> cons_;
    SparsityPattern sparsity_;
    SparseMatrix<double> K_, J_;
    SparseDirectUMFPACK direct_;
    FEFaceValues<dim> face_values_{mapping_, fe_, face_q_, update_values | update_quadrature_points | update_JxW_values};
    std::vector<std::pair<DoFHandler<dim>::active_cell_iterator, unsigned>> surface_faces_;
    std::vector<types::global_dof_index> surface_z_dofs_;
};

void validate(const FemProblem& p) {
    auto bad = [](const std::string& m) { throw std::invalid_argument("fem: " + m); };
    const auto& c = p.contact;
    if (!(c.effective_radius_m > 0 && std::isfinite(c.effective_radius_m))) bad("effective radius must be finite and > 0");
    if (!(c.effective_modulus_pa > 0 && std::isfinite(c.effective_modulus_pa))) bad("effective modulus must be finite and > 0");
    if (!(p.poisson_ratio > -1 && p.poisson_ratio < 0.5)) bad("poisson_ratio must be in (-1, 0.5)");
    if (p.law == SurfaceLaw::lennard_jones && !(p.work_of_adhesion_j_m2 > 0 && p.equilibrium_distance_m > 0))
        bad("the Lennard-Jones law needs work of adhesion > 0 and equilibrium distance z0 > 0");
    if (!(p.path.delta_max_m > p.path.delta_start_m)) bad("delta_max must exceed delta_start");
    if (p.path.delta_end_m > p.path.delta_max_m) bad("delta_end must not exceed delta_max");
    if (p.path.steps_per_branch < 2) bad("steps_per_branch must be >= 2");
    if (p.path.log_spacing && !(p.path.delta_start_m > 0)) bad("log spacing needs delta_start > 0");
    if (p.law == SurfaceLaw::repulsive && !(p.path.delta_start_m > 0)) bad("the repulsive (Hertz) law needs delta_start > 0 (it sets the smallest contact)");
    if (p.mesh.adaptive && p.law != SurfaceLaw::lennard_jones)
        bad("adaptive mesh refinement is for the Lennard-Jones law (the repulsive law's a-priori mesh follows sqrt(R* delta))");
    if (p.mesh.adaptive && !(p.mesh.adaptive_start_factor >= 1.0 && p.mesh.adaptive_start_factor <= 64.0))
        bad("adaptive_start_factor must be in [1, 64]");
}

struct Setup {
    Scaled s;
    MeshSizes m;
    double u_scale = 1;  // scaled length for the Newton tolerance
    EdgeLengths edge;    // scaled; the adaptive mesh's edge criterion (LJ)
    double edge_cell_scale = 1;  // 2^−refinement_offset
};

Setup make_setup(const FemProblem& p) {
    validate(p);
    Setup st;
    const double R = p.contact.effective_radius_m, E = p.contact.effective_modulus_pa, w = p.work_of_adhesion_j_m2, z0 = p.equilibrium_distance_m;
    const double dmax = p.path.delta_max_m;
    MeshSizes m;
    m.grading = p.mesh.grading;
    m.per_radius = p.mesh.cells_per_radius;
    double ell;
    if (p.law == SurfaceLaw::lennard_jones) {
        const double a0 = contact::jkr_zero_load_contact_radius(w, E, R);
        const double mu = tabor_parameter(R, E, w, z0);
        const double s_cz = 0.31 * a0 / (mu * mu);
        const double a_hi = dmax > contact::jkr_critical_overlap(w, E, R) ? contact::jkr_contact_radius(dmax, w, E, R) : a0;
        const double neck = std::sqrt(2.0 * R * z0);
        ell = std::max(a_hi, neck);
        st.edge = {s_cz, neck};
        m.band = p.mesh.band_radius_m > 0 ? p.mesh.band_radius_m : a_hi + 4.0 * s_cz + 2.0 * neck;
        m.band_cell = p.mesh.band_cell_m > 0 ? p.mesh.band_cell_m : std::min({s_cz / 4.0, a_hi / 40.0, neck / 4.0});
        const double depth = 40.0 * z0 + std::max(0.0, -p.path.delta_start_m);
        m.zone = p.mesh.zone_radius_m > 0 ? p.mesh.zone_radius_m : std::sqrt(m.band * m.band + 2.0 * R * depth);
        st.u_scale = std::max({std::abs(dmax), std::abs(p.path.delta_start_m), z0});
    } else {
        const double a_lo = std::sqrt(R * p.path.delta_start_m), a_hi = std::sqrt(R * dmax);
        ell = a_hi;
        m.a_lo = a_lo;
        m.band = p.mesh.band_radius_m > 0 ? p.mesh.band_radius_m : 1.3 * a_hi;
        m.zone = p.mesh.zone_radius_m > 0 ? p.mesh.zone_radius_m : m.band;
        m.band_cell = a_lo / m.per_radius;
        st.u_scale = dmax;
    }
    const double scale = std::pow(0.5, p.mesh.refinement_offset);
    m.band_cell *= scale;
    m.per_radius /= scale;
    st.edge_cell_scale = scale;
    // adaptive: start coarser; the edge window is refined along the path (solve_fem)
    if (p.mesh.adaptive) m.band_cell *= p.mesh.adaptive_start_factor;
    m.far = p.mesh.far_field_factor * m.zone;
    // The mesh this asks for must be one a direct solver can factor in memory: a band at least one
    // cell wide and inside the zone, and no more than kMaxBandCells cells across the band (the
    // presets use a few hundred to a few thousand; 1e5 is far beyond any converged curve).
    constexpr double kMaxBandCells = 1e5;
    auto bad_mesh = [&](const std::string& what) {
        throw std::invalid_argument(fmt::format("fem: {} (band radius {:.3e} m, band cell {:.3e} m, zone radius {:.3e} m)", what, m.band,
                                                m.band_cell, m.zone));
    };
    if (!(std::isfinite(m.band) && std::isfinite(m.band_cell) && std::isfinite(m.zone) && std::isfinite(m.far) && m.band_cell > 0))
        bad_mesh("the mesh sizes are not finite positive lengths");
    if (m.band < m.band_cell) bad_mesh("mesh.band_radius_m must be at least one band cell");
    if (m.zone < m.band) bad_mesh("mesh.zone_radius_m must be at least the band radius");
    if (m.band / m.band_cell > kMaxBandCells)
        bad_mesh(fmt::format("the band would be {:.3g} cells wide, more than {:g}: lower refinement_offset, or use inputs "
                             "(Tabor parameter, work of adhesion, approach) of a contact the mesh can resolve",
                             m.band / m.band_cell, kMaxBandCells));
    if (m.zone > 1e6 * m.band || m.band > 1e3 * R) bad_mesh("the zone or the band is out of proportion with the contact");
    // to scaled units
    Scaled& s = st.s;
    s.ell = ell;
    s.Rstar = R / ell;
    s.R1 = p.contact.radius1_m > 0 ? p.contact.radius1_m / ell : s.Rstar;
    s.R2 = p.contact.radius1_m > 0 ? p.contact.radius2_m / ell : std::numeric_limits<double>::infinity();
    s.z0 = z0 / ell;
    s.w = w / (E * ell);
    s.nu = p.poisson_ratio;
    s.law = p.law;
    s.profile = p.profile;
    if (p.law == SurfaceLaw::repulsive) s.k = p.penalty_stiffness_factor / (m.a_lo / ell);
    m.band /= ell;
    m.band_cell /= ell;
    m.zone /= ell;
    m.far /= ell;
    m.a_lo /= ell;
    st.edge.cohesive_zone /= ell;
    st.edge.neck /= ell;
    st.m = m;
    st.u_scale /= ell;
    return st;
}


/// Displacement-controlled path following on one Solver: load from δ_start to δ_max, unload to
/// δ_end, with secant prediction, step halving, jumps at folds and (optionally) adaptive
/// refinement at the contact edge. solve_fem is start, two branches and summarise.
class PathTracer {
public:
    PathTracer(const FemProblem& p, const Setup& st, const std::function<void(const FemPoint&)>& progress)
        : p_(p), st_(st), s_(st.s), ell_(s_.ell), E_(p.contact.effective_modulus_pa), Fs_(E_ * ell_ * ell_), Es_(E_ * ell_ * ell_ * ell_),
          solver_(s_, st.m, p.mesh), progress_(progress), lj_(p.law == SurfaceLaw::lennard_jones), tol_(p.newton_tolerance * st.u_scale),
          cap_(lj_ ? s_.z0 : 0.0), edge_margin_(st.edge.cohesive_zone + st.edge.neck) {
        if (std::getenv("TABOR_FEM_DEBUG"))
            std::fprintf(stderr, "fem: %u cells, %u dofs, band %.3e cell %.3e zone %.3e far %.3e (scaled, ell = %.3e m)\n", solver_.n_cells(),
                         solver_.n_dofs(), st.m.band, st.m.band_cell, st.m.zone, st.m.far, ell_);
        res_.n_cells = res_.initial_cells = res_.max_cells = solver_.n_cells();
        res_.n_dofs = res_.initial_dofs = res_.max_dofs = solver_.n_dofs();
        res_.smallest_cell_m = solver_.smallest_cell() * ell_;
        initial_surface_ = solver_.surface_cells();
        res_.band_cell_m = st.m.band_cell * ell_;
        res_.band_radius_m = st.m.band * ell_;
        res_.zone_radius_m = st.m.zone * ell_;
        res_.far_field_m = st.m.far * ell_;
        res_.penalty_stiffness_pa_m = s_.k * E_ / ell_;
        if (lj_) res_.tabor_parameter = tabor_parameter(p.contact.effective_radius_m, E_, p.work_of_adhesion_j_m2, p.equilibrium_distance_m);
        u_ = solver_.zero();
    }

    FemResult run() {
        const double d0 = p_.path.delta_start_m / ell_, dmax = p_.path.delta_max_m / ell_, dend = p_.path.delta_end_m / ell_;
        if (!start(d0)) return res_;
        bool ok = branch(d0, dmax, +1, p_.path.log_spacing);
        if (ok && dend < dmax) ok = branch(dmax, dend, -1, false);
        summarise(ok, dend < dmax);
        return res_;
    }

private:
    /// One branch's moving state: the accepted δ, the previous state for the secant predictor and
    /// the last accepted step (NaN: none, e.g. after a jump).
    struct Branch {
        double d = 0;
        Vector<double> trial, u_prev;
        double d_prev = std::numeric_limits<double>::quiet_NaN();
        double last_step = std::numeric_limits<double>::quiet_NaN();
    };

    /// Record the state u_ at δ (scaled) as a point of the path.
    FemPoint record(double delta, int branch, int its, bool after_jump) {
        const auto sf = solver_.surface(u_, delta, nullptr, nullptr, false, true);
        FemPoint pt;
        pt.delta_m = delta * ell_;
        pt.force_n = sf.force * Fs_;
        pt.contact_radius_m = sf.contact_radius * ell_;
        pt.elastic_energy_j = solver_.elastic_energy(u_) * Es_;
        pt.surface_energy_j = sf.energy * Es_;
        pt.min_gap_m = sf.min_gap * ell_;
        pt.branch = branch;
        pt.newton_iterations = its;
        pt.after_jump = after_jump;
        if (lj_) res_.min_gap_over_z0 = std::min(res_.min_gap_over_z0, sf.min_gap / s_.z0);
        res_.points.push_back(pt);
        if (progress_) progress_(pt);
        return pt;
    }

    /// The equilibrium at δ_start (Newton, else minimisation of Π), recorded and adapted.
    bool start(double d0) {
        int its = 0;
        if (!solver_.newton(u_, d0, tol_, p_.newton_max_iterations, cap_, its) &&
            !solver_.minimise(u_, d0, tol_, p_.minimise_max_iterations, cap_, its)) {
            res_.message = "no equilibrium at delta_start";
            return false;
        }
        res_.total_newton_iterations += its;
        record(d0, +1, its, false);
        Vector<double> none;
        return adapt(d0, +1, none);
    }

    /// Adaptive refinement at the contact edge (MeshSpec::adaptive), after an accepted state at δ = d:
    /// the edge is the contact radius of the recorded state (where the traction turns from
    /// compression to tension: Surface::contact_radius; 0 while separated, the edge is then the axis),
    /// the window and cell follow physics.hpp (contact_edge_window). When the mesh changes, u_ and
    /// the states the path keeps (`u_prev` for the secant predictor, the separated state for a later
    /// jump-out) are carried over, and the state at δ is re-solved by Newton from the carried one (the
    /// minimisation as fallback) and re-recorded in place of the state on the coarser mesh. At most 4
    /// events per state (the edge moves a little on the finer mesh; the refinement converges at once
    /// in practice). The margin (hysteresis of widened()) is s + neck, the window's inner half-width.
    bool adapt(double d, int sign, Vector<double>& u_prev) {
        if (!p_.mesh.adaptive) return true;
        for (int ev = 0; ev < 4; ++ev) {
            const EdgeWindow win = contact_edge_window(res_.points.back().contact_radius_m / ell_, st_.edge, st_.edge_cell_scale);
            if (!solver_.adapt(win, edge_margin_, p_.mesh.adaptive_coarsen, {&u_, &u_prev, &separated_state_})) return true;
            ++res_.refinement_events;
            res_.max_cells = std::max(res_.max_cells, solver_.n_cells());
            res_.max_dofs = std::max(res_.max_dofs, solver_.n_dofs());
            int it = 0;
            const bool ok = solver_.newton(u_, d, tol_, p_.newton_max_iterations, cap_, it) ||
                            solver_.minimise(u_, d, tol_, p_.minimise_max_iterations, cap_, it);
            res_.total_newton_iterations += it;
            if (!ok) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "no equilibrium after adaptive refinement at delta = %.6e m", d * ell_);
                res_.message = buf;
                return false;
            }
            const FemPoint before = res_.points.back();
            res_.points.pop_back();
            const FemPoint now = record(d, sign, before.newton_iterations + it, before.after_jump);
            if (solver_.debug_)
                std::fprintf(stderr, "fem adapt: delta %.6e edge %.3e cell %.3e -> %u cells %u dofs, force %.6e -> %.6e N\n", d * ell_,
                             win.inner * ell_, win.cell * ell_, solver_.n_cells(), solver_.n_dofs(), before.force_n, now.force_n);
        }
        return true;
    }

    /// One branch from `from` to `to` (nominal steps, linear or logarithmic), each step halved
    /// until it lands on the same branch, or carried across a fold (jump).
    bool branch(double from, double to, int sign, bool log_steps) {
        const int n = p_.path.steps_per_branch;
        const double ratio = log_steps ? std::pow(to / from, 1.0 / n) : 1.0;
        Branch b;
        b.d = from;
        b.trial = u_;
        // secant predictor: u(d + Δ) ≈ u + (u − u_prev) Δ/(d − d_prev) along a smooth branch
        b.u_prev = u_;
        while ((to - b.d) * sign > 1e-14 * std::max(std::abs(to), std::abs(from))) {
            const double nominal = log_steps ? b.d * (ratio - 1.0) : (to - from) / n;
            // restart from twice the last accepted step (not the nominal one) so that a run of small
            // steps towards a fold does not repeat the failed large ones
            double step =
                std::isfinite(b.last_step) ? std::copysign(std::min(std::abs(nominal), 2.0 * std::abs(b.last_step)), nominal) : nominal;
            for (;;) {
                double target = b.d + step;
                if ((target - to) * sign > 0) target = to;
                int it = 0;
                bool ok = false;
                if (try_step(b, target, it, ok)) {
                    if (!accept(b, target, sign, it)) return false;
                    break;
                }
                if (std::abs(step) > p_.path.min_step_fraction * std::abs(nominal) * 1.0000001) {
                    // (the secant predictor is kept: it points along the branch)
                    step *= 0.5;
                    continue;
                }
                // a fold: no nearby equilibrium. Carry the state to the other branch at `target`.
                if (!jump(b, target, sign, it, ok)) return false;
                break;
            }
        }
        return true;
    }

    /// Newton from the secant prediction at `target` into b.trial; true when it converged (`ok`)
    /// on the same branch. A step is on the same branch if the surface moved by little AND the
    /// force is where the branch leads: within the jump threshold (0.05 πwR*) of the secant
    /// extrapolation of the last two states (of the last state when there is no secant, e.g. after
    /// a jump). At μ ≈ 1 the neck that forms at the jump-in lifts the surface by less than z0, so
    /// the displacement test alone let a full step straddle the jump-in (measured: μ = 1, a step of
    /// 0.05 Δ̄ took F from −0.56 to −1.41 πwR* with no jump recorded). Against the secant, not the
    /// last force: on a steep but smooth branch (μ = 0.1) a test on |ΔF| alone cut every step to ~1/8.
    bool try_step(Branch& b, double target, int& it, bool& ok) {
        b.trial = u_;
        if (std::isfinite(b.d_prev)) b.trial.add((target - b.d) / (b.d - b.d_prev), u_), b.trial.add(-(target - b.d) / (b.d - b.d_prev), b.u_prev);
        ok = solver_.newton(b.trial, target, tol_, p_.newton_max_iterations, cap_, it);
        res_.total_newton_iterations += it;
        Vector<double> diff = b.trial;
        diff -= u_;
        const double jump_force = std::numbers::pi * p_.work_of_adhesion_j_m2 * p_.contact.effective_radius_m * 0.05;
        double f_pred = res_.points.back().force_n;
        if (std::isfinite(b.d_prev) && res_.points.size() >= 2) {
            const FemPoint& p1 = res_.points[res_.points.size() - 1];
            const FemPoint& p0 = res_.points[res_.points.size() - 2];
            f_pred = p1.force_n + (p1.force_n - p0.force_n) * (target - b.d) / (b.d - b.d_prev);
        }
        const bool small_change =
            !lj_ || (solver_.max_surface_dz(diff) <= 3.0 * std::abs(target - b.d) + s_.z0 &&
                     (!ok || !p_.path.force_jump_test ||
                      std::abs(solver_.surface(b.trial, target, nullptr, nullptr, false).force * Fs_ - f_pred) < jump_force));
        return ok && small_change;
    }

    /// b.trial at `target` becomes the accepted state: recorded, the secant moved on, adapted.
    bool accept(Branch& b, double target, int sign, int it) {
        b.u_prev = u_;
        b.d_prev = b.d;
        b.last_step = target - b.d;
        u_ = b.trial;
        b.d = target;
        record(b.d, sign, it, false);
        return adapt(b.d, sign, b.u_prev);
    }

    /// At a fold (no nearby equilibrium even at the smallest step): find the state at `target` on
    /// the other branch and record the jump, or, if its force is on the same branch after all,
    /// accept it as an ordinary point. `ok`: whether Newton converged at `target` in the last try.
    bool jump(Branch& b, double target, int sign, int it, bool ok) {
        FemJump j;
        j.branch = sign;
        j.delta_before_m = b.d * ell_;
        j.force_before_n = res_.points.back().force_n;
        // energy at the new δ from the old state is what the system holds just after the imposed step
        const double pi_before = solver_.potential(u_, b.d);
        if (!ok && !jump_out(b, target, sign, j.force_before_n, it)) return false;
        const double pi_after = solver_.potential(b.trial, target);
        // A real jump changes the force by a finite amount; a "fold" whose new state is on the same
        // branch (the step only needed to be smaller than the smallest allowed one) is recorded as
        // an ordinary point.
        const double f_after = solver_.surface(b.trial, target, nullptr, nullptr, false).force * Fs_;
        const double force_scale = lj_ ? std::numbers::pi * p_.work_of_adhesion_j_m2 * p_.contact.effective_radius_m : std::abs(j.force_before_n);
        // (the penalty law's energy is convex: it has no jumps at all)
        if (!lj_ || on_turn_secant(b, ok, target, f_after, force_scale) || std::abs(f_after - j.force_before_n) < 0.05 * force_scale)
            return accept(b, target, sign, it);
        b.d_prev = std::numeric_limits<double>::quiet_NaN();  // no secant across a jump
        b.last_step = std::numeric_limits<double>::quiet_NaN();
        if (sign > 0) separated_state_ = u_;  // the last separated state, before the jump-in
        u_ = b.trial;
        b.d = target;
        record(b.d, sign, it, true);
        if (!adapt(b.d, sign, b.u_prev)) return false;
        j.delta_after_m = b.d * ell_;
        j.force_after_n = res_.points.back().force_n;
        j.energy_drop_j = (pi_before - pi_after) * Es_;
        // the step itself moves the energy by ∫F dδ over [d_before, target]; that is in the trapezoid.
        res_.jumps.push_back(j);
        return true;
    }

    /// Jump-out (unloading): the neck snaps and the surfaces fall back to the separated branch.
    /// Minimising Π from the fold state crawls here (measured: μ = 5, 18686 dofs, 400 iterations
    /// moved the surface by < 1e-3 z0): the convexified tangent is dominated by the stiff repulsive
    /// core of the contact zone, so its descent direction barely peels the neck. The separated
    /// equilibrium is instead found at once by Newton from a separated state — the last one before
    /// the jump-in, or the rigid far-field state u = 0 — and accepted if it converges below the
    /// fold's energy Π(u_fold; δ_target) (a jump goes downhill) with a different force. Otherwise
    /// the minimisation from the fold state. The state goes into b.trial; false if none is found.
    bool jump_out(Branch& b, double target, int sign, double force_before_n, int& it) {
        bool found = false;
        if (sign < 0 && lj_) {
            std::vector<Vector<double>> guesses;
            if (separated_state_.size() == u_.size()) guesses.push_back(separated_state_);
            guesses.push_back(solver_.zero());
            const double pi_fold = solver_.potential(u_, target);
            for (const auto& g : guesses) {
                b.trial = g;
                int itg = 0;
                const bool conv = solver_.newton(b.trial, target, tol_, p_.newton_max_iterations, cap_, itg);
                res_.total_newton_iterations += itg;
                if (!conv) continue;
                const double f_g = solver_.surface(b.trial, target, nullptr, nullptr, false).force * Fs_;
                if (solver_.potential(b.trial, target) < pi_fold &&
                    std::abs(f_g - force_before_n) >= 0.05 * std::numbers::pi * p_.work_of_adhesion_j_m2 * p_.contact.effective_radius_m) {
                    found = true;
                    it = itg;
                    break;
                }
            }
        }
        if (!found) b.trial = u_;
        if (!found && !solver_.minimise(b.trial, target, tol_, p_.minimise_max_iterations, cap_, it)) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "no equilibrium found after a jump at delta = %.6e m", target * ell_);
            res_.message = buf;
            return false;
        }
        if (!found) res_.total_newton_iterations += it;
        return true;
    }

    /// At the first step of a branch (the turn at δ_max) there is no secant yet, and the force test
    /// of try_step compared with the last force: on a steep unloading branch (F ≈ 40 πwR* at Δ̄ ≈ 11)
    /// even the smallest step changed F by more than 0.05 πwR*, and each was recorded as a
    /// jump-out, which reset the secant again (measured: 151 false jump-outs, then the DEM table
    /// could not be built). A converged state whose force lies on the secant of the last two
    /// recorded states (the path reverses along the same equilibrium curve) is an ordinary point.
    /// Only this case changes: a path that never declares a fold at a turn is unchanged. (Using that
    /// secant as f_pred in try_step instead also fixes it, one level deeper, but accepts the first
    /// unloading step of every path unhalved: measured on maugis.toml, the pull-off moved by 0.02 %
    /// and the shipped tables would no longer be reproduced by their presets.)
    bool on_turn_secant(const Branch& b, bool ok, double target, double f_after, double force_scale) const {
        if (!(ok && lj_ && !std::isfinite(b.d_prev) && res_.points.size() >= 2 && !res_.points.back().after_jump)) return false;
        const FemPoint& p1 = res_.points[res_.points.size() - 1];
        const FemPoint& p0 = res_.points[res_.points.size() - 2];
        if (p1.delta_m == p0.delta_m) return false;
        const double f_sec = p1.force_n + (p1.force_n - p0.force_n) * (target * ell_ - p1.delta_m) / (p1.delta_m - p0.delta_m);
        return std::abs(f_after - f_sec) < 0.05 * force_scale;
    }

    /// Mesh figures at the end; pull-off (largest tension, on unloading if there is one), jumps,
    /// hysteresis (trapezoid of F dδ over the path).
    void summarise(bool ok, bool has_unload) {
        const auto cell_at = [](const std::vector<std::array<double, 3>>& cells, double r) {
            for (const auto& c : cells)
                if (r >= c[0] && r <= c[1]) return c[2];
            return 0.0;
        };
        res_.factorizations = solver_.factorizations;
        res_.n_cells = solver_.n_cells();
        res_.n_dofs = solver_.n_dofs();
        res_.smallest_cell_m = solver_.smallest_cell() * ell_;
        if (!res_.points.empty()) {
            const double a = res_.points.back().contact_radius_m / ell_;
            res_.final_edge_radius_m = a * ell_;
            res_.edge_cell_final_m = cell_at(solver_.surface_cells(), a) * ell_;
            res_.edge_cell_initial_m = cell_at(initial_surface_, a) * ell_;
        }
        double fmin = 0, dmin = 0;
        for (const auto& pt : res_.points)
            if ((!has_unload || pt.branch < 0) && pt.force_n < fmin) { fmin = pt.force_n; dmin = pt.delta_m; }
        res_.pull_off_force_n = -fmin;
        res_.pull_off_delta_m = dmin;
        for (const auto& j : res_.jumps) {
            if (j.branch > 0 && std::isnan(res_.jump_in_delta_m)) res_.jump_in_delta_m = j.delta_before_m;
            if (j.branch < 0 && std::isnan(res_.jump_out_delta_m)) res_.jump_out_delta_m = j.delta_before_m;
            res_.jump_energy_j += j.energy_drop_j;
        }
        double W = 0;
        for (std::size_t k = 1; k < res_.points.size(); ++k)
            W += 0.5 * (res_.points[k].force_n + res_.points[k - 1].force_n) * (res_.points[k].delta_m - res_.points[k - 1].delta_m);
        res_.hysteresis_energy_j = W;
        res_.completed = ok;
        if (ok) res_.message = "completed";
    }

    const FemProblem& p_;
    const Setup& st_;
    const Scaled& s_;
    const double ell_, E_, Fs_, Es_;  ///< length scale; force and energy scales E*ℓ², E*ℓ³
    Solver solver_;
    const std::function<void(const FemPoint&)>& progress_;
    const bool lj_;
    const double tol_, cap_, edge_margin_;
    FemResult res_;
    Vector<double> u_;                 ///< the accepted state
    Vector<double> separated_state_;   ///< the last state before the jump-in: a guess after a jump-out
    std::vector<std::array<double, 3>> initial_surface_;  ///< surface cells of the starting mesh (r_left, r_right, size)
};

}  // namespace

FemResult solve_fem(const FemProblem& p, const std::function<void(const FemPoint&)>& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    const Setup st = make_setup(p);
    FemResult res = PathTracer(p, st, progress).run();
    res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

TangentCheck check_tangent_fd(const FemProblem& p, double delta_m, double epsilon_rel) {
    const Setup st = make_setup(p);
    const Scaled& s = st.s;
    Solver solver(s, st.m, p.mesh);
    // a bump of the surface towards the indenter (u_z < 0) of 0.5 z0 (LJ): at δ = −z0 the gaps run from
    // 0.5 z0 (repulsion, below the safeguard) through the equilibrium to the softening tail
    const double A = p.law == SurfaceLaw::lennard_jones ? -0.5 * s.z0 : -0.5 * st.u_scale;
    const double delta = delta_m / s.ell;
    Vector<double> u = solver.synthetic(A, st.m.band);
    const auto sf = solver.surface(u, delta, nullptr, nullptr, false);
    TangentCheck out;
    out.negative_slope_sampled = sf.negative_slope;
    out.min_gap_over_z0 = s.z0 > 0 ? sf.min_gap / s.z0 : sf.min_gap;
    out.max_gap_over_z0 = 0;
    for (int k = 0; k < 3; ++k) {
        Vector<double> v = solver.synthetic(s.z0 > 0 ? s.z0 : st.u_scale, st.m.band * (0.3 + 0.5 * k));
        for (unsigned i = 0; i < v.size(); ++i) v(i) *= 1.0 + 0.3 * std::sin(1.7 * i + k);
        solver.constraints().distribute(v);
        Vector<double> Jv(u.size()), rp(u.size()), rm(u.size()), up = u, um = u;
        solver.jacobian_vmult(u, delta, v, Jv);
        const double eps = epsilon_rel;
        up.add(eps, v);
        um.add(-eps, v);
        solver.residual(up, delta, rp);
        solver.residual(um, delta, rm);
        rp -= rm;
        rp /= 2 * eps;
        rp -= Jv;
        out.max_rel_error = std::max(out.max_rel_error, rp.linfty_norm() / Jv.linfty_norm());
    }
    return out;
}

}  // namespace tabor::fem
