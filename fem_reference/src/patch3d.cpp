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
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/vector_tools.h>

#include "patch3d_mesh.hpp"

namespace tabor::fem {

using namespace dealii;
using namespace detail;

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

namespace {

/// The Hertz load's patch data in mesh units (a = 1): u_z = −δ (1 − r²/2), the surface −δ + r²/(2R)
/// of a rigid sphere of radius R = a²/δ = 1/δ; u_x, u_y are not prescribed (frictionless).
class HertzPatchDisplacement : public Function<3> {
public:
    explicit HertzPatchDisplacement(double delta) : Function<3>(3), delta_(delta) {}
    double value(const Point<3>& p, const unsigned int component) const override {
        return component == 2 ? -delta_ * (1.0 - 0.5 * (p[0] * p[0] + p[1] * p[1])) : 0.0;
    }

private:
    double delta_;
};

}  // namespace

Patch3dResult solve_patch3d(const Patch3dProblem& P, PatchCommunicator which) {
    if (!(P.youngs_modulus_pa > 0) || !(P.poisson_ratio > -1.0 && P.poisson_ratio < 0.5))
        throw std::invalid_argument("patch3d: E > 0 and -1 < nu < 0.5 (compressible: the displacement formulation locks at 0.5)");
    if (!(P.radius_m > 0) || !(P.displacement_m > 0)) throw std::invalid_argument("patch3d: radius and displacement > 0");
    if (!(P.block_size_over_radius >= 2.0)) throw std::invalid_argument("patch3d: block size >= 2 a");
    if (P.degree < 1 || P.degree > 2) throw std::invalid_argument("patch3d: degree 1 or 2");
    if (P.load == PatchLoad::hertz && P.condition != PatchCondition::mixed)
        throw std::invalid_argument("patch3d: the Hertz load is frictionless (condition mixed)");
    const auto t0 = std::chrono::steady_clock::now();
    const MPI_Comm comm = which == PatchCommunicator::world ? MPI_COMM_WORLD : MPI_COMM_SELF;

    // lengths in units of a (the mesh), moduli in Pa: forces in Pa·a², stiffness F/δ in Pa·a
    const double L = P.block_size_over_radius, delta = P.displacement_m / P.radius_m;
    Triangulation<3> coarse;
    make_coarse_block(coarse, L);
    parallel::distributed::Triangulation<3> tria(comm);
    tria.copy_triangulation(coarse);
    TransfiniteInterpolationManifold<3> core;
    detail::refine_block(tria, core, P);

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

    const unsigned loaded = P.load == PatchLoad::tangential ? 0 : 2;
    std::vector<double> patch_u(3, 0.0);
    patch_u[loaded] = P.load == PatchLoad::tangential ? delta : -delta;
    ComponentMask patch_mask(3, P.condition == PatchCondition::bonded);
    patch_mask.set(loaded, true);
    const Functions::ConstantFunction<3> rigid_patch(patch_u);
    const HertzPatchDisplacement hertz_patch(delta);
    const Function<3>& patch_data = P.load == PatchLoad::hertz ? static_cast<const Function<3>&>(hertz_patch) : rigid_patch;

    // the fixed faces and the hanging nodes only: what the reaction's test field must respect
    AffineConstraints<double> fixed;
    fixed.reinit(relevant);
    add_fixed_face_constraints(mapping, dof, fixed);
    fixed.close();
    AffineConstraints<double> constraints;
    constraints.reinit(relevant);
    add_fixed_face_constraints(mapping, dof, constraints);
    VectorTools::interpolate_boundary_values(mapping, dof, kPatch, patch_data, constraints, patch_mask);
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
        elasticity_cell_matrix(fv, lambda, mu, Ke, eps, div);
        fe_rhs = 0;
        cell->get_dof_indices(idx);
        constraints.distribute_local_to_global(Ke, fe_rhs, idx, K, rhs);  // the patch displacement enters rhs
    }
    K.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);

    const auto t1 = std::chrono::steady_clock::now();
    SolverControl control(P.cg_max_iterations, P.cg_relative_tolerance * rhs.l2_norm());
    if (P.solver == PatchSolver::direct) {
        // Amesos KLU: the whole matrix is gathered and factorised on one process
        TrilinosWrappers::SolverDirect::AdditionalData direct_data(false, "Amesos_Klu");
        SolverControl direct_control(1, 0.0);
        TrilinosWrappers::SolverDirect direct(direct_control, direct_data);
        direct.solve(K, x, rhs);
    } else {
        TrilinosWrappers::PreconditionAMG amg;
        initialize_elasticity_amg(amg, K, dof, P.degree > 1);
        SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
        try {
            cg.solve(K, x, rhs, amg);
        } catch (const SolverControl::NoConvergence& e) {
            throw std::runtime_error("patch3d: CG did not converge in " + std::to_string(e.last_step) + " iterations (residual " +
                                     std::to_string(e.last_residual) + ")");
        }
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

    // The patch reaction F = a(u, v) and, for the Hertz load, its second moment a(u, v2): v is the
    // unit load direction and v2 = (x² + y²) times it at every dof not held by the fixed faces
    // (hanging dofs interpolated from their masters), so both equal the patch's own nodal reactions
    // paired with 1 and with the interpolant of r² (u is in equilibrium against the difference).
    TrilinosWrappers::MPI::Vector v_owned(owned, comm), v2_owned(owned, comm);
    {
        const std::vector<Point<3>>& unit = fe.get_unit_support_points();
        for (const auto& cell : dof.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            cell->get_dof_indices(idx);
            for (unsigned i = 0; i < n; ++i) {
                if (fe.system_to_component_index(i).first != loaded) continue;
                if (!owned.is_element(idx[i]) || fixed.is_constrained(idx[i])) continue;
                const Point<3> xq = mapping.transform_unit_to_real_cell(cell, unit[i]);
                v_owned[idx[i]] = 1.0;
                v2_owned[idx[i]] = xq[0] * xq[0] + xq[1] * xq[1];
            }
        }
        v_owned.compress(VectorOperation::insert);
        v2_owned.compress(VectorOperation::insert);
        fixed.distribute(v_owned);
        fixed.distribute(v2_owned);
    }
    TrilinosWrappers::MPI::Vector v(owned, relevant, comm), v2(owned, relevant, comm);
    v = v_owned;
    v2 = v2_owned;
    double F = 0.0, M2 = 0.0;
    {
        Vector<double> ue(n), ve(n), v2e(n), Ku(n);
        for (const auto& cell : dof.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            fv.reinit(cell);
            cell->get_dof_values(v, ve);
            if (ve.linfty_norm() == 0.0) continue;
            elasticity_cell_matrix(fv, lambda, mu, Ke, eps, div);
            cell->get_dof_values(u, ue);
            cell->get_dof_values(v2, v2e);
            Ke.vmult(Ku, ue);
            F += ve * Ku;
            M2 += v2e * Ku;
        }
        F = Utilities::MPI::sum(F, comm);
        M2 = Utilities::MPI::sum(M2, comm);
    }

    // Hertz: the smallest gap between the sphere (−δ + δ r²/2 in mesh units) and the free top face
    // (u_z at its vertices, r > 1), over δ
    double min_gap = std::numeric_limits<double>::infinity();
    if (P.load == PatchLoad::hertz) {
        for (const auto& cell : dof.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            for (const auto f : cell->face_indices()) {
                if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != kTopFree) continue;
                for (const auto vtx : cell->face(f)->vertex_indices()) {
                    const Point<3>& xv = cell->face(f)->vertex(vtx);
                    const double r2 = xv[0] * xv[0] + xv[1] * xv[1];
                    if (r2 <= 1.0 + 1e-9) continue;
                    const double uz = u[cell->face(f)->vertex_dof_index(vtx, 2)];
                    min_gap = std::min(min_gap, (delta * (0.5 * r2 - 1.0) - uz) / delta);
                }
            }
        }
        min_gap = Utilities::MPI::min(min_gap, comm);
    }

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
    // F in Pa·a²; the patch pushes the block down (normal, hertz: F < 0) or along +x
    r.patch_force_n = (P.load == PatchLoad::tangential ? F : -F) * a * a;
    if (P.load == PatchLoad::hertz) {
        r.stiffness_n_m = r.patch_force_n / P.displacement_m;
        r.closed_form_n_m = hertz_rigid_sphere_force(E, nu, a, P.displacement_m) / P.displacement_m;
        r.second_moment_over_force_a2 = M2 / F;
        r.min_gap_outside_over_delta = min_gap;
    } else {
        r.stiffness_n_m = 2.0 * r.strain_energy_j / (P.displacement_m * P.displacement_m);
        r.closed_form_n_m = P.load == PatchLoad::normal ? punch_normal_stiffness(E, nu, a) : patch_tangential_stiffness(E, nu, a);
    }
    r.relative_error = r.stiffness_n_m / r.closed_form_n_m - 1.0;
    r.patch_area_over_pi_a2 = patch_area / std::numbers::pi;
    r.volume_over_pi_l3 = volume / (std::numbers::pi * L * L * L);
    r.n_dofs = dof.n_dofs();
    r.n_cells = tria.n_global_active_cells();
    r.smallest_cell_m = Utilities::MPI::min(smallest, comm) * a;
    r.cg_iterations = P.solver == PatchSolver::direct ? 0 : static_cast<int>(control.last_step());
    r.cg_residual = control.last_value();
    r.solve_time_s = std::chrono::duration<double>(t2 - t1).count();
    r.wall_time_s = Utilities::MPI::max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), comm);
    r.n_ranks = static_cast<int>(Utilities::MPI::n_mpi_processes(comm));
    r.rank = static_cast<int>(Utilities::MPI::this_mpi_process(comm));
    return r;
}

}  // namespace tabor::fem
