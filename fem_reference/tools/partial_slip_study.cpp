// Mesh and block-size study of Cattaneo–Mindlin partial slip on the 3-D block
// (tabor/fem/partial_slip.hpp): one markdown row per mesh and amplitude, the FEM against the
// closed forms. The tables in docs/fem_reference.md ("Partial slip") were made with it:
//   tabor_partial_slip_study L/a level_min level_max [steps_per_branch]
// PA6 (E = 3.4 GPa, ν = 0.35), a = 10 µm, P = 10 mN, μ_f = 0.5; cycles at Q*/μP = 0.2 … 0.95.
// Under mpirun every rank takes part and rank 0 prints.
#include <cstdio>
#include <cstdlib>

#include "tabor/fem/partial_slip.hpp"

int main(int argc, char** argv) {
    namespace tf = tabor::fem;
    const tf::MpiSession mpi(argc, argv);
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s L/a level_min level_max [steps_per_branch]\n", argv[0]);
        return 2;
    }
    tf::Patch3dProblem p;
    p.youngs_modulus_pa = 3.4e9;
    p.poisson_ratio = 0.35;
    p.radius_m = 1e-5;
    p.load = tf::PatchLoad::tangential;
    p.block_size_over_radius = std::atof(argv[1]);
    p.edge_refinements = 0;
    tf::PartialSlipLoading l;
    l.normal_force_n = 1e-2;
    l.friction_coefficient = 0.5;
    l.amplitudes_over_mu_p = {0.2, 0.4, 0.6, 0.8, 0.95};
    l.steps_per_branch = argc > 4 ? std::atoi(argv[4]) : 16;
    const bool root = tf::MpiSession::world_rank() == 0;
    if (root)
        std::printf("| L/a | patch levels | nodes | dofs | Q*/μP | δ err | δ err (own k) | c/a FEM | c/a CM | W err | W err (own k) | loop/Σf·Δs − 1 | "
                    "k err | P_h/P | CG its max | compliance (s) | history (s) | ranks |\n"
                    "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int e = std::atoi(argv[2]); e <= std::atoi(argv[3]); ++e) {
        p.patch_refinements = e;
        const tf::PatchCompliance m = tf::compute_patch_compliance(p);
        const tf::PartialSlipResult r = tf::run_partial_slip(m, l, p.youngs_modulus_pa, p.poisson_ratio);
        const double s = r.no_slip_stiffness_n_m / r.closed_form_stiffness_n_m;
        if (root)
            for (const auto& c : r.cycles)
                std::printf("| %g | %d | %zu | %llu | %.2f | %+.2f %% | %+.2f %% | %.4f | %.4f | %+.2f %% | %+.2f %% | %+.2e | %+.2f %% | %.5f | %d | %.1f | %.2f | %d |\n",
                            p.block_size_over_radius, e, m.size(), m.n_dofs, c.amplitude_over_mu_p,
                            100 * (c.displacement_at_amplitude_m / c.closed_form_displacement_m - 1),
                            100 * (s * c.displacement_at_amplitude_m / c.closed_form_displacement_m - 1), c.stick_radius_at_amplitude_m / p.radius_m,
                            c.closed_form_stick_radius_m / p.radius_m, 100 * (c.loop_area_j / c.closed_form_dissipation_j - 1),
                            100 * (s * c.loop_area_j / c.closed_form_dissipation_j - 1), c.loop_area_j / c.frictional_work_j - 1, 100 * (s - 1),
                            r.normal_force_over_p, m.cg_iterations_max, m.wall_time_s, r.history_time_s, m.n_ranks);
        std::fflush(stdout);
    }
    return 0;
}
