// Tabor FEM reference — 3-D elastic block under a rigid circular patch (see patch3d.hpp for the
// problem, the method and the sources). The only 3-D translation unit that includes deal.II.
#include "tabor/fem/patch3d.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/vector_tools.h>

namespace tabor::fem {

namespace {

using namespace dealii;

// Boundary ids of the block (lengths in units of the patch radius a: the patch edge is r = 1).
constexpr types::boundary_id kTopFree = 1, kBottom = 2, kMantle = 3, kPatch = 4;
constexpr types::manifold_id kCylinder = 1, kCore = 2;

/// The coarse mesh in units of a: a 2-D disk of radius 1 (deal.II's 5-cell ball) surrounded by
/// rings of 4 cells up to radius L (vertex radius: the outer rings are flat, so the mantle is a
/// square), each ring's outer radius q times its inner one (q ≤ 2, so the cells stay near aspect
/// 1.6), extruded downwards through the slices z = 0, −0.5, −1, −q, …, −L.
/// The circle r = 1 on the top face is a line of the mesh at every level: the patch is exactly
/// the set of top faces with centre r < 1.
void make_coarse_block(Triangulation<3>& block, double L) {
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

}  // namespace

struct MpiSession::Impl {
    std::unique_ptr<Utilities::MPI::MPI_InitFinalize> init;
};

MpiSession::MpiSession(int& argc, char**& argv) : impl_(new Impl) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) impl_->init = std::make_unique<Utilities::MPI::MPI_InitFinalize>(argc, argv, 1);
}

MpiSession::MpiSession() : impl_(new Impl) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
        static int argc = 1;
        static char name[] = "tabor";
        static char* args[] = {name, nullptr};
        static char** argv = args;
        impl_->init = std::make_unique<Utilities::MPI::MPI_InitFinalize>(argc, argv, 1);
    }
}

MpiSession::~MpiSession() { delete impl_; }

int MpiSession::world_rank() { return static_cast<int>(Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)); }
int MpiSession::world_size() { return static_cast<int>(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)); }

Patch3dResult solve_patch3d(const Patch3dProblem& P, PatchCommunicator which) {
    if (!(P.youngs_modulus_pa > 0) || !(P.poisson_ratio > -1.0 && P.poisson_ratio < 0.5))
        throw std::invalid_argument("patch3d: E > 0 and -1 < nu < 0.5 (compressible: the displacement formulation locks at 0.5)");
    if (!(P.radius_m > 0) || !(P.displacement_m > 0)) throw std::invalid_argument("patch3d: radius and displacement > 0");
    if (!(P.block_size_over_radius >= 2.0)) throw std::invalid_argument("patch3d: block size >= 2 a");
    if (P.degree < 1 || P.degree > 2) throw std::invalid_argument("patch3d: degree 1 or 2");
    const auto t0 = std::chrono::steady_clock::now();
    const MPI_Comm comm = which == PatchCommunicator::world ? MPI_COMM_WORLD : MPI_COMM_SELF;

    // lengths in units of a (the mesh), moduli in Pa: forces in Pa·a², stiffness F/δ in Pa·a
    const double L = P.block_size_over_radius, delta = P.displacement_m / P.radius_m;
    Triangulation<3> coarse;
    make_coarse_block(coarse, L);
    parallel::distributed::Triangulation<3> tria(comm);
    tria.copy_triangulation(coarse);
    tria.set_manifold(kCylinder, CylindricalManifold<3>(2));
    TransfiniteInterpolationManifold<3> core;
    core.initialize(tria);
    tria.set_manifold(kCore, core);

    tria.refine_global(P.global_refinements);
    for (int e = 0; e < P.edge_refinements; ++e) {
        for (const auto& cell : tria.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            const Point<3> x = cell->center();
            const double d = std::hypot(std::hypot(x[0], x[1]) - 1.0, x[2]);  // distance to the patch edge
            if (d < P.edge_band * cell->diameter()) cell->set_refine_flag();
        }
        tria.execute_coarsening_and_refinement();
    }

    const FESystem<3> fe(FE_Q<3>(P.degree), 3);
    // The mapping follows the manifolds (degree ≥ 2): with a Q1 mapping a coarse cell next to a
    // refined one keeps straight edges while the refined cell's vertices lie on the transfinite
    // interpolation, which leaves slivers of missing volume at every coarse–fine interface (the
    // discrete patch area stalled 1 % below πa² with edge refinement alone).
    const unsigned mapping_degree = std::max(2, P.degree);
    const MappingQ<3> mapping(mapping_degree);
    DoFHandler<3> dof(tria);
    dof.distribute_dofs(fe);
    const IndexSet owned = dof.locally_owned_dofs();
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof, relevant);

    const unsigned loaded = P.load == PatchLoad::normal ? 2 : 0;
    std::vector<double> patch_u(3, 0.0);
    patch_u[loaded] = P.load == PatchLoad::normal ? -delta : delta;
    ComponentMask patch_mask(3, P.condition == PatchCondition::bonded);
    patch_mask.set(loaded, true);

    AffineConstraints<double> constraints;
    constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof, constraints);
    VectorTools::interpolate_boundary_values(mapping, dof, kBottom, Functions::ZeroFunction<3>(3), constraints);
    VectorTools::interpolate_boundary_values(mapping, dof, kMantle, Functions::ZeroFunction<3>(3), constraints);
    VectorTools::interpolate_boundary_values(mapping, dof, kPatch, Functions::ConstantFunction<3>(patch_u), constraints, patch_mask);
    constraints.close();

    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
    TrilinosWrappers::SparseMatrix K;
    K.reinit(owned, owned, dsp, comm);
    TrilinosWrappers::MPI::Vector rhs(owned, comm), x(owned, comm);

    // isotropic elasticity: σ = λ tr(ε) I + 2μ ε
    const double E = P.youngs_modulus_pa, nu = P.poisson_ratio;
    const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), mu = E / (2.0 * (1.0 + nu));
    const QGauss<3> quad(P.degree + 1);
    FEValues<3> fv(mapping, fe, quad, update_gradients | update_JxW_values);
    const FEValuesExtractors::Vector disp(0);
    const unsigned n = fe.n_dofs_per_cell(), nq = quad.size();
    FullMatrix<double> Ke(n, n);
    Vector<double> fe_rhs(n);
    std::vector<types::global_dof_index> idx(n);
    std::vector<SymmetricTensor<2, 3>> eps(n);
    std::vector<double> div(n);
    double smallest = std::numeric_limits<double>::max();
    for (const auto& cell : dof.active_cell_iterators()) {
        if (!cell->is_locally_owned()) continue;
        smallest = std::min(smallest, cell->diameter());
        fv.reinit(cell);
        Ke = 0;
        fe_rhs = 0;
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
        cell->get_dof_indices(idx);
        constraints.distribute_local_to_global(Ke, fe_rhs, idx, K, rhs);  // the patch displacement enters rhs
    }
    K.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);

    const auto t1 = std::chrono::steady_clock::now();
    TrilinosWrappers::PreconditionAMG amg;
    TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
    std::vector<std::vector<bool>> modes;
    DoFTools::extract_constant_modes(dof, ComponentMask(), modes);
    amg_data.constant_modes = modes;
    amg_data.elliptic = true;
    amg_data.higher_order_elements = P.degree > 1;
    amg_data.smoother_sweeps = 2;
    amg_data.aggregation_threshold = 0.02;
    amg.initialize(K, amg_data);
    SolverControl control(P.cg_max_iterations, P.cg_relative_tolerance * rhs.l2_norm());
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    try {
        cg.solve(K, x, rhs, amg);
    } catch (const SolverControl::NoConvergence& e) {
        throw std::runtime_error("patch3d: CG did not converge in " + std::to_string(e.last_step) + " iterations (residual " +
                                 std::to_string(e.last_residual) + ")");
    }
    constraints.distribute(x);
    const auto t2 = std::chrono::steady_clock::now();

    // strain energy W = ½ ∫ σ:ε dV of the discrete solution (with the patch data, hanging nodes)
    TrilinosWrappers::MPI::Vector u(owned, relevant, comm);
    u = x;
    std::vector<SymmetricTensor<2, 3>> strain(nq);
    double W = 0.0;
    for (const auto& cell : dof.active_cell_iterators()) {
        if (!cell->is_locally_owned()) continue;
        fv.reinit(cell);
        fv[disp].get_function_symmetric_gradients(u, strain);
        for (unsigned q = 0; q < nq; ++q) {
            const double tr = trace(strain[q]);
            W += 0.5 * (lambda * tr * tr + 2.0 * mu * (strain[q] * strain[q])) * fv.JxW(q);
        }
    }
    W = Utilities::MPI::sum(W, comm);

    // geometry of the discrete domain (the mapping's cells): patch area over πa², volume over πL³
    double patch_area = 0.0, volume = 0.0;
    {
        const QGauss<2> fquad(P.degree + 1);
        FEFaceValues<3> ffv(mapping, fe, fquad, update_JxW_values);
        FEValues<3> vv(mapping, fe, quad, update_JxW_values);
        for (const auto& cell : dof.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            vv.reinit(cell);
            for (unsigned q = 0; q < nq; ++q) volume += vv.JxW(q);
            for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == kPatch) {
                    ffv.reinit(cell, f);
                    for (unsigned q = 0; q < fquad.size(); ++q) patch_area += ffv.JxW(q);
                }
        }
        patch_area = Utilities::MPI::sum(patch_area, comm);
        volume = Utilities::MPI::sum(volume, comm);
    }

    Patch3dResult r;
    const double a = P.radius_m;
    // W in Pa·a³ (strain energy density Pa over a volume in a³): W_SI = W a³; k = 2W/δ² with δ in m
    r.strain_energy_j = W * a * a * a;
    r.stiffness_n_m = 2.0 * r.strain_energy_j / (P.displacement_m * P.displacement_m);
    r.closed_form_n_m = P.load == PatchLoad::normal ? punch_normal_stiffness(E, nu, a) : patch_tangential_stiffness(E, nu, a);
    r.relative_error = r.stiffness_n_m / r.closed_form_n_m - 1.0;
    r.patch_area_over_pi_a2 = patch_area / std::numbers::pi;
    r.volume_over_pi_l3 = volume / (std::numbers::pi * L * L * L);
    r.n_dofs = dof.n_dofs();
    r.n_cells = tria.n_global_active_cells();
    r.smallest_cell_m = Utilities::MPI::min(smallest, comm) * a;
    r.cg_iterations = static_cast<int>(control.last_step());
    r.cg_residual = control.last_value();
    r.solve_time_s = std::chrono::duration<double>(t2 - t1).count();
    r.wall_time_s = Utilities::MPI::max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), comm);
    r.n_ranks = static_cast<int>(Utilities::MPI::n_mpi_processes(comm));
    r.rank = static_cast<int>(Utilities::MPI::this_mpi_process(comm));
    return r;
}

}  // namespace tabor::fem
