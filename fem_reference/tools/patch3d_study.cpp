// Mesh and block-size study of the 3-D patch stiffness (tabor/fem/patch3d.hpp): one markdown row
// per mesh, the measured stiffness against the closed form. The table in docs/fem_reference.md
// ("3-D patch stiffness") was made with it:
//   tabor_patch3d_study normal|tangential mixed|bonded L/a edge_min edge_max [degree] [global]
// PA6 (E = 3.4 GPa, ν = 0.35), a = 10 µm; under mpirun every rank takes part and rank 0 prints.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tabor/fem/patch3d.hpp"

int main(int argc, char** argv) {
    namespace tf = tabor::fem;
    const tf::MpiSession mpi(argc, argv);
    if (argc < 6) {
        std::fprintf(stderr, "usage: %s normal|tangential mixed|bonded L/a edge_min edge_max [degree] [global]\n", argv[0]);
        return 2;
    }
    tf::Patch3dProblem p;
    p.youngs_modulus_pa = 3.4e9;
    p.poisson_ratio = 0.35;
    p.radius_m = 1e-5;
    p.displacement_m = 1e-8;
    p.load = std::string(argv[1]) == "tangential" ? tf::PatchLoad::tangential : tf::PatchLoad::normal;
    p.condition = std::string(argv[2]) == "bonded" ? tf::PatchCondition::bonded : tf::PatchCondition::mixed;
    p.block_size_over_radius = std::atof(argv[3]);
    p.degree = argc > 6 ? std::atoi(argv[6]) : 1;
    p.global_refinements = argc > 7 ? std::atoi(argv[7]) : 0;
    const bool root = tf::MpiSession::world_rank() == 0;
    if (root)
        std::printf("| load | condition | L/a | degree | global | edge | k (N/m) | closed form (N/m) | error | dofs | cells | CG its | wall (s) | patch area/πa² | volume/πL³ |\n"
                    "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int e = std::atoi(argv[4]); e <= std::atoi(argv[5]); ++e) {
        p.edge_refinements = e;
        const tf::Patch3dResult r = tf::solve_patch3d(p);
        if (root)
            std::printf("| %s | %s | %g | %d | %d | %d | %.6e | %.6e | %+.3f %% | %llu | %llu | %d | %.1f | %.5f | %.5f |\n", argv[1], argv[2],
                        p.block_size_over_radius, p.degree, p.global_refinements, e, r.stiffness_n_m, r.closed_form_n_m,
                        100.0 * r.relative_error, r.n_dofs, r.n_cells, r.cg_iterations, r.wall_time_s, r.patch_area_over_pi_a2, r.volume_over_pi_l3);
        std::fflush(stdout);
    }
    return 0;
}
