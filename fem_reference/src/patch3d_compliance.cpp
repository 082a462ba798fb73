// Tabor FEM reference — the 3-D block of patch3d.hpp condensed onto the x-dofs of its patch nodes,
// for the partial-slip history (partial_slip.hpp: the method and why). deal.II, p4est, Trilinos.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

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
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/vector_tools.h>

#include "patch3d_mesh.hpp"
#include "tabor/fem/partial_slip.hpp"

namespace tabor::fem {

using namespace dealii;
using namespace detail;

PatchCompliance compute_patch_compliance(const Patch3dProblem& P, PatchCommunicator which) {
    if (!(P.youngs_modulus_pa > 0) || !(P.poisson_ratio > -1.0 && P.poisson_ratio < 0.5))
        throw std::invalid_argument("patch3d compliance: E > 0 and -1 < nu < 0.5");
    if (!(P.radius_m > 0)) throw std::invalid_argument("patch3d compliance: radius > 0");
    if (!(P.block_size_over_radius >= 2.0)) throw std::invalid_argument("patch3d compliance: block size >= 2 a");
    if (P.degree != 1) throw std::invalid_argument("patch3d compliance: degree 1 (the contact nodes are the Q1 vertices of the patch)");
    if (P.edge_refinements != 0)
        throw std::invalid_argument("patch3d compliance: edge_refinements = 0 (extra levels at the edge leave hanging nodes on the patch; "
                                    "patch_refinements refines it uniformly)");
    const auto t0 = std::chrono::steady_clock::now();
    const MPI_Comm comm = which == PatchCommunicator::world ? MPI_COMM_WORLD : MPI_COMM_SELF;
    const double a = P.radius_m;

    // 1. The mesh and the elastic operator of patch3d.cpp (lengths in units of a), with the whole
    //    top face traction free: the patch loads come as nodal forces.
    Triangulation<3> coarse;
    make_coarse_block(coarse, P.block_size_over_radius);
    parallel::distributed::Triangulation<3> tria(comm);
    tria.copy_triangulation(coarse);
    TransfiniteInterpolationManifold<3> core;
    refine_block(tria, core, P);
    const FESystem<3> fe(FE_Q<3>(1), 3);
    const MappingQ<3> mapping(2);  // follows the curved patch edge (patch3d.cpp)
    DoFHandler<3> dof(tria);
    dof.distribute_dofs(fe);
    const IndexSet owned = dof.locally_owned_dofs();
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof, relevant);
    AffineConstraints<double> constraints;
    constraints.reinit(relevant);
    add_fixed_face_constraints(mapping, dof, constraints);
    constraints.close();

    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
    TrilinosWrappers::SparseMatrix K;
    K.reinit(owned, owned, dsp, comm);
    const double E = P.youngs_modulus_pa, nu = P.poisson_ratio;
    const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), mu = E / (2.0 * (1.0 + nu));
    const QGauss<3> quad(2);
    FEValues<3> fv(mapping, fe, quad, update_gradients | update_JxW_values);
    const unsigned nc = fe.n_dofs_per_cell();
    FullMatrix<double> Ke(nc, nc);
    std::vector<types::global_dof_index> idx(nc);
    std::vector<SymmetricTensor<2, 3>> eps(nc);
    std::vector<double> div(nc);
    double smallest = std::numeric_limits<double>::max();
    for (const auto& cell : dof.active_cell_iterators()) {
        if (!cell->is_locally_owned()) continue;
        smallest = std::min(smallest, cell->diameter());
        fv.reinit(cell);
        elasticity_cell_matrix(fv, lambda, mu, Ke, eps, div);
        cell->get_dof_indices(idx);
        constraints.distribute_local_to_global(Ke, idx, K);
    }
    K.compress(VectorOperation::add);

    // 2. The patch nodes: the x-dofs of the vertices of the patch faces, with their nodal area
    //    ∫φ_i dA and Hertz weight ∫√(1 − r²)φ_i dA (a² in mesh units), assembled on the faces
    //    (a 4-point Gauss rule per direction: √(1 − r²) has an unbounded slope at the edge).
    TrilinosWrappers::MPI::Vector area_v(owned, comm), weight_v(owned, comm);
    std::map<types::global_dof_index, Point<3>> seen;  // on this rank's cells
    {
        const QGauss<2> fquad(4);
        FEFaceValues<3> ffv(mapping, fe, fquad, update_values | update_quadrature_points | update_JxW_values);
        for (const auto& cell : dof.active_cell_iterators()) {
            if (!cell->is_locally_owned()) continue;
            for (const auto f : cell->face_indices()) {
                if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != kPatch) continue;
                for (const auto v : cell->face(f)->vertex_indices()) seen[cell->face(f)->vertex_dof_index(v, 0)] = cell->face(f)->vertex(v);
                ffv.reinit(cell, f);
                cell->get_dof_indices(idx);
                for (unsigned i = 0; i < nc; ++i) {
                    if (fe.system_to_component_index(i).first != 0) continue;
                    double A = 0.0, W = 0.0;
                    for (unsigned q = 0; q < fquad.size(); ++q) {
                        const Point<3>& x = ffv.quadrature_point(q);
                        const double phi = ffv.shape_value(i, q) * ffv.JxW(q);
                        A += phi;
                        W += std::sqrt(std::max(0.0, 1.0 - (x[0] * x[0] + x[1] * x[1]))) * phi;
                    }
                    if (A == 0.0 && W == 0.0) continue;
                    area_v.add(std::vector<types::global_dof_index>{idx[i]}, std::vector<double>{A});
                    weight_v.add(std::vector<types::global_dof_index>{idx[i]}, std::vector<double>{W});
                }
            }
        }
    }
    area_v.compress(VectorOperation::add);
    weight_v.compress(VectorOperation::add);

    // every rank gets the list of patch nodes (dof, x, y), sorted by dof and without repeats
    std::vector<double> mine;
    for (const auto& [d, x] : seen) {
        if (constraints.is_constrained(d))
            throw std::invalid_argument("patch3d compliance: a patch node is constrained (hanging node or fixed face): the patch must be "
                                        "refined uniformly (mesh.patch_refinements, edge_refinements = 0)");
        mine.insert(mine.end(), {static_cast<double>(d), x[0], x[1]});
    }
    const int n_ranks = static_cast<int>(Utilities::MPI::n_mpi_processes(comm));
    std::vector<int> counts(n_ranks), offsets(n_ranks, 0);
    const int my_count = static_cast<int>(mine.size());
    MPI_Allgather(&my_count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
    for (int r = 1; r < n_ranks; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    std::vector<double> all(offsets.back() + counts.back());
    MPI_Allgatherv(mine.data(), my_count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, comm);
    std::map<types::global_dof_index, std::pair<double, double>> nodes;
    for (std::size_t k = 0; k + 2 < all.size(); k += 3) nodes[static_cast<types::global_dof_index>(all[k])] = {all[k + 1], all[k + 2]};
    const std::size_t n = nodes.size();
    std::vector<types::global_dof_index> node_dof;
    PatchCompliance M;
    M.radius_m = a;
    for (const auto& [d, xy] : nodes) {
        node_dof.push_back(d);
        M.x_m.push_back(xy.first * a);
        M.y_m.push_back(xy.second * a);
    }
    std::vector<double> area(n, 0.0), weight(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        if (owned.is_element(node_dof[i])) {
            area[i] = area_v[node_dof[i]];
            weight[i] = weight_v[node_dof[i]];
        }
    MPI_Allreduce(MPI_IN_PLACE, area.data(), static_cast<int>(n), MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(MPI_IN_PLACE, weight.data(), static_cast<int>(n), MPI_DOUBLE, MPI_SUM, comm);
    for (std::size_t i = 0; i < n; ++i) {
        M.area_m2.push_back(area[i] * a * a);
        M.hertz_weight_m2.push_back(weight[i] * a * a);
    }

    // 3. One solve per node: a unit x-force there (Pa·a² in mesh units), the x-displacements of all
    //    patch nodes (units of a) form a column of C. One AMG hierarchy for all of them.
    TrilinosWrappers::PreconditionAMG amg;
    initialize_elasticity_amg(amg, K, dof, false);
    TrilinosWrappers::MPI::Vector rhs(owned, comm), x(owned, comm);
    std::vector<double> Cm(n * n, 0.0);  // mesh units; each rank fills the rows it owns
    for (std::size_t j = 0; j < n; ++j) {
        rhs = 0.0;
        if (owned.is_element(node_dof[j])) rhs[node_dof[j]] = 1.0;
        rhs.compress(VectorOperation::insert);
        x = 0.0;
        SolverControl control(P.cg_max_iterations, P.cg_relative_tolerance);  // |rhs| = 1
        SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
        try {
            cg.solve(K, x, rhs, amg);
        } catch (const SolverControl::NoConvergence& e) {
            throw std::runtime_error("patch3d compliance: CG did not converge in " + std::to_string(e.last_step) + " iterations (residual " +
                                     std::to_string(e.last_residual) + ")");
        }
        M.cg_iterations_total += control.last_step();
        M.cg_iterations_max = std::max(M.cg_iterations_max, static_cast<int>(control.last_step()));
        for (std::size_t i = 0; i < n; ++i)
            if (owned.is_element(node_dof[i])) Cm[i * n + j] = x[node_dof[i]];
    }
    MPI_Allreduce(MPI_IN_PLACE, Cm.data(), static_cast<int>(n * n), MPI_DOUBLE, MPI_SUM, comm);
    // SI: u (m) = a·u_mesh, F (N) = a²·F_mesh, so C (m/N) = C_mesh/a; symmetrised (CG leaves
    // an asymmetry of the order of its tolerance)
    M.compliance_m_per_n.assign(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) M.compliance_m_per_n[i * n + j] = 0.5 * (Cm[i * n + j] + Cm[j * n + i]) / a;

    M.n_dofs = dof.n_dofs();
    M.n_cells = tria.n_global_active_cells();
    M.smallest_cell_m = Utilities::MPI::min(smallest, comm) * a;
    M.n_ranks = n_ranks;
    M.wall_time_s = Utilities::MPI::max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), comm);
    return M;
}

}  // namespace tabor::fem
