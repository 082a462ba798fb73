// Mesh and block-size study of the 3-D patch stiffness (tabor/fem/patch3d.hpp): one markdown row
// per mesh, the measured stiffness against the closed form. The tables in docs/fem_reference.md
// ("3-D patch stiffness", "Normal Hertz in 3-D") were made with it:
//   tabor_patch3d_study normal|tangential|hertz mixed|bonded L/a edge_min edge_max [degree] [global] [cg_amg|direct]
// "reaction/kδ − 1" compares the patch reaction with the energy's stiffness (normal, tangential:
// 0 to the solver tolerance); for hertz, M2 = ∫p r² dA/(P a²) (Hertz: 0.4) and the smallest gap
// outside the patch over δ (Hertz: ≥ 0).
// PA6 (E = 3.4 GPa, ν = 0.35), a = 10 µm; under mpirun every rank takes part and rank 0 prints.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tabor/fem/patch3d.hpp"

int main(int argc, char** argv) {
    namespace tf = tabor::fem;
    const tf::MpiSession mpi(argc, argv);
    if (argc < 6) {
        std::fprintf(stderr, "usage: %s normal|tangential|hertz mixed|bonded L/a edge_min edge_max [degree] [global] [cg_amg|direct]\n", argv[0]);
        return 2;
    }
    tf::Patch3dProblem p;
    p.youngs_modulus_pa = 3.4e9;
    p.poisson_ratio = 0.35;
    p.radius_m = 1e-5;
    p.displacement_m = 1e-8;
    const std::string load = argv[1];
    p.load = load == "tangential" ? tf::PatchLoad::tangential : load == "hertz" ? tf::PatchLoad::hertz : tf::PatchLoad::normal;
    p.condition = std::string(argv[2]) == "bonded" ? tf::PatchCondition::bonded : tf::PatchCondition::mixed;
    p.block_size_over_radius = std::atof(argv[3]);
    p.degree = argc > 6 ? std::atoi(argv[6]) : 1;
    p.global_refinements = argc > 7 ? std::atoi(argv[7]) : 0;
    p.solver = argc > 8 && std::string(argv[8]) == "direct" ? tf::PatchSolver::direct : tf::PatchSolver::cg_amg;
    const bool root = tf::MpiSession::world_rank() == 0;
    if (root)
        std::printf("| load | condition | L/a | degree | global | edge | solver | k (N/m) | closed form (N/m) | error | reaction/kδ − 1 | M2 | min gap/δ | dofs | cells | CG its | solve (s) | wall (s) | patch area/πa² | volume/πL³ |\n"
                    "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int e = std::atoi(argv[4]); e <= std::atoi(argv[5]); ++e) {
        p.edge_refinements = e;
        const tf::Patch3dResult r = tf::solve_patch3d(p);
        if (root)
            std::printf("| %s | %s | %g | %d | %d | %d | %s | %.6e | %.6e | %+.3f %% | %+.1e | %.4f | %+.4f | %llu | %llu | %d | %.1f | %.1f | %.5f | %.5f |\n",
                        argv[1], argv[2], p.block_size_over_radius, p.degree, p.global_refinements, e,
                        p.solver == tf::PatchSolver::direct ? "KLU" : "CG+AMG", r.stiffness_n_m, r.closed_form_n_m, 100.0 * r.relative_error,
                        r.patch_force_n / (r.stiffness_n_m * p.displacement_m) - 1.0, r.second_moment_over_force_a2, r.min_gap_outside_over_delta,
                        r.n_dofs, r.n_cells, r.cg_iterations, r.solve_time_s, r.wall_time_s, r.patch_area_over_pi_a2, r.volume_over_pi_l3);
        std::fflush(stdout);
    }
    return 0;
}
