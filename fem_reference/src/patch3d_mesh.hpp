// Tabor FEM reference — the mesh of the 3-D patch problem (patch3d.hpp), shared by the stiffness
// solve (patch3d.cpp) and the partial-slip compliance (patch3d_compliance.cpp). Private to
// fem_reference/src: it includes deal.II.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <deal.II/base/function.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include "tabor/fem/patch3d.hpp"

namespace tabor::fem::detail {

using namespace dealii;

// Boundary ids of the block (lengths in units of the patch radius a: the patch edge is r = 1).
constexpr types::boundary_id kTopFree = 1, kBottom = 2, kMantle = 3, kPatch = 4;
constexpr types::manifold_id kCylinder = 1, kCore = 2;

/// The cell stiffness of isotropic linear elasticity, Ke_ij = ∫ (λ div φ_i div φ_j +
/// 2μ ε(φ_i):ε(φ_j)) dV, on the cell `fv` was reinitialised on (Lamé λ, μ); eps and div are
/// scratch of the cell's dof count.
inline void elasticity_cell_matrix(const FEValues<3>& fv, double lambda, double mu, FullMatrix<double>& Ke,
                                   std::vector<SymmetricTensor<2, 3>>& eps, std::vector<double>& div) {
    const FEValuesExtractors::Vector disp(0);
    const unsigned n = Ke.m(), nq = fv.n_quadrature_points;
    Ke = 0;
    for (unsigned q = 0; q < nq; ++q) {
        for (unsigned i = 0; i < n; ++i) {
            eps[i] = fv[disp].symmetric_gradient(i, q);
            div[i] = fv[disp].divergence(i, q);
        }
        const double w = fv.JxW(q);
        for (unsigned i = 0; i < n; ++i)
            for (unsigned j = 0; j <= i; ++j) Ke(i, j) += (lambda * div[i] * div[j] + 2.0 * mu * (eps[i] * eps[j])) * w;
    }
    for (unsigned i = 0; i < n; ++i)
        for (unsigned j = i + 1; j < n; ++j) Ke(i, j) = Ke(j, i);
}

/// The hanging-node constraints and u = 0 on the bottom and the mantle, added to `c` (reinitialised
/// on the locally relevant dofs by the caller, closed by the caller after any patch data).
inline void add_fixed_face_constraints(const Mapping<3>& mapping, const DoFHandler<3>& dof, AffineConstraints<double>& c) {
    DoFTools::make_hanging_node_constraints(dof, c);
    VectorTools::interpolate_boundary_values(mapping, dof, kBottom, Functions::ZeroFunction<3>(3), c);
    VectorTools::interpolate_boundary_values(mapping, dof, kMantle, Functions::ZeroFunction<3>(3), c);
}

/// ML algebraic multigrid for the elasticity matrix K of `dof`: the constant modes of the three
/// components as near-null space (no rotations), 2 smoother sweeps, aggregation threshold 0.02.
inline void initialize_elasticity_amg(TrilinosWrappers::PreconditionAMG& amg, const TrilinosWrappers::SparseMatrix& K, const DoFHandler<3>& dof,
                                      bool higher_order) {
    TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
    std::vector<std::vector<bool>> modes;
    DoFTools::extract_constant_modes(dof, ComponentMask(), modes);
    amg_data.constant_modes = modes;
    amg_data.elliptic = true;
    amg_data.higher_order_elements = higher_order;
    amg_data.smoother_sweeps = 2;
    amg_data.aggregation_threshold = 0.02;
    amg.initialize(K, amg_data);
}

/// The coarse mesh in units of a: a 2-D disk of radius 1 (deal.II's 5-cell ball) surrounded by
/// rings of 4 cells up to radius L (vertex radius: the outer rings are flat, so the mantle is a
/// square), each ring's outer radius q times its inner one (q ≤ 2, so the cells stay near aspect
/// 1.6), extruded downwards through the slices z = 0, −0.5, −1, −q, …, −L.
/// The circle r = 1 on the top face is a line of the mesh at every level: the patch is exactly
/// the set of top faces with centre r < 1.
inline void make_coarse_block(Triangulation<3>& block, double L) {
    const int n_rings = std::max(1, static_cast<int>(std::ceil(std::log2(L) - 1e-9)));
    const double q = std::pow(L, 1.0 / n_rings);
    std::vector<double> radii{1.0};
    for (int k = 1; k <= n_rings; ++k) radii.push_back(k == n_rings ? L : radii.back() * q);

    Triangulation<2> disk;
    GridGenerator::hyper_ball(disk, Point<2>(), 1.0);  // outer vertices at 45°, 135°, ...
    std::vector<Triangulation<2>> rings(n_rings);
    std::vector<const Triangulation<2>*> parts{&disk};
    const double c = std::cos(std::numbers::pi / 4), s = std::sin(std::numbers::pi / 4);
    for (int k = 0; k < n_rings; ++k) {
        GridGenerator::hyper_shell(rings[k], Point<2>(), radii[k], radii[k + 1], 4);  // vertices at 0°, 90°, ...
        GridTools::transform([c, s](const Point<2>& p) { return Point<2>(c * p[0] - s * p[1], s * p[0] + c * p[1]); }, rings[k]);
        parts.push_back(&rings[k]);
    }
    Triangulation<2> plane;
    GridGenerator::merge_triangulations(parts, plane, 1e-10);

    std::vector<double> slices{0.0, -0.5};
    for (double r : radii) slices.push_back(-r);
    std::vector<double> ascending(slices.rbegin(), slices.rend());
    GridGenerator::extrude_triangulation(plane, ascending, block);

    // Manifolds. Only the patch edge is curved: the faces and lines on the cylinder r = 1 follow it
    // (cylindrical manifold, axis z); the core column r < 1 and the first ring 1 < r < q are a
    // transfinite interpolation between that cylinder and their flat faces (as in deal.II's own
    // balls); the outer rings are flat. So refinement changes the domain only at the patch edge
    // (which it resolves): the far faces are a square prism (mantle: sides at L/√2 from the axis,
    // corners at L) whatever the refinement, and the refined FE spaces stay nested there.
    for (const auto& cell : block.active_cell_iterators()) {
        const Point<3> x = cell->center();
        cell->set_all_manifold_ids(std::hypot(x[0], x[1]) < q ? kCore : numbers::flat_manifold_id);
    }
    for (const auto& cell : block.active_cell_iterators()) {
        const Point<3> x = cell->center();
        if (std::hypot(x[0], x[1]) > q) cell->set_all_manifold_ids(numbers::flat_manifold_id);
    }
    for (const auto& cell : block.active_cell_iterators())
        for (const auto f : cell->face_indices()) {
            bool on_edge_cylinder = true;
            for (const auto v : cell->face(f)->vertex_indices()) {
                const Point<3>& y = cell->face(f)->vertex(v);
                on_edge_cylinder = on_edge_cylinder && std::fabs(std::hypot(y[0], y[1]) - 1.0) < 1e-9;
            }
            if (on_edge_cylinder) cell->face(f)->set_all_manifold_ids(kCylinder);
        }
    for (const auto& cell : block.active_cell_iterators())
        for (const auto f : cell->face_indices()) {
            if (!cell->face(f)->at_boundary()) continue;
            const Point<3> x = cell->face(f)->center();
            if (std::fabs(x[2]) < 1e-9) cell->face(f)->set_boundary_id(std::hypot(x[0], x[1]) < 1.0 ? kPatch : kTopFree);
            else if (std::fabs(x[2] + L) < 1e-9 * L) cell->face(f)->set_boundary_id(kBottom);
            else cell->face(f)->set_boundary_id(kMantle);
        }
}

/// The manifolds of the block (make_coarse_block's ids) on `tria`, then its refinement: `global`
/// uniform refinements; `patch_refinements` times the cells within `edge_band` diameters of the
/// patch disk {r ≤ 1, z = 0} (every cell touching the disk is among them, so all patch faces stay
/// on one level: no hanging nodes on the patch); `edge_refinements` times the cells within
/// `edge_band` diameters of the patch edge r = 1, z = 0. `core` must outlive `tria`'s use.
inline void refine_block(parallel::distributed::Triangulation<3>& tria, TransfiniteInterpolationManifold<3>& core, const Patch3dProblem& P) {
    tria.set_manifold(kCylinder, CylindricalManifold<3>(2));
    core.initialize(tria);
    tria.set_manifold(kCore, core);
    tria.refine_global(P.global_refinements);
    for (int e = 0; e < P.patch_refinements; ++e) {
        for (const auto& cell : tria.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            const Point<3> x = cell->center();
            const double d = std::hypot(std::max(std::hypot(x[0], x[1]) - 1.0, 0.0), x[2]);  // distance to the patch disk
            if (d < P.edge_band * cell->diameter()) cell->set_refine_flag();
        }
        tria.execute_coarsening_and_refinement();
    }
    for (int e = 0; e < P.edge_refinements; ++e) {
        for (const auto& cell : tria.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            const Point<3> x = cell->center();
            const double d = std::hypot(std::hypot(x[0], x[1]) - 1.0, x[2]);  // distance to the patch edge
            if (d < P.edge_band * cell->diameter()) cell->set_refine_flag();
        }
        tria.execute_coarsening_and_refinement();
    }
}

}  // namespace tabor::fem::detail
