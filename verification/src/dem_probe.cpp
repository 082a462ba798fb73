#include "tabor/verification/dem_probe.hpp"

#include <cmath>
#include <limits>
#include <memory>

#include "tabor/dem/contact_force.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/dem/simulation.hpp"

namespace tabor::verification {

using tabor::Vec3;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool is_wall(const ProbeBodies& b) { return !std::isfinite(b.radius_b_m); }

/// How far beyond touching the law acts: |δ_c| of JKR for every adhesive law (as before), the
/// table's far end for the tabulated law (dem::interaction_range_m).
double probe_range(const dem::Interaction& law, double es, double rs) {
    if (law.normal == dem::NormalModel::tabulated) {
        dem::PairCoefficients c;
        c.in = law;
        c.e_star_pa = es;
        return dem::interaction_range_m(c, rs);
    }
    return law.work_of_adhesion_j_m2 > 0 ? -contact::jkr_critical_overlap(law.work_of_adhesion_j_m2, es, rs) : 0.0;
}

/// A simulation holding sphere a (species 0) and either sphere b (species 1) or a plane z = 0.
std::unique_ptr<dem::Simulation> make_probe(const ProbeBodies& b, const dem::Interaction& law, double timestep_fraction) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"a", b.a, dem::SizeDistribution::mono(2 * b.radius_a_m)});
    const double span = 50.0 * b.radius_a_m + (is_wall(b) ? 0.0 : 50.0 * b.radius_b_m);
    sim->domain.lo = {-span, -span, -span};
    sim->domain.hi = {span, span, span};
    if (is_wall(b)) {
        sim->geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "wall", 0));
        sim->table = dem::InteractionTable({b.a}, {b.b});
        sim->table.set_pair(0, 0, law);
        sim->table.set_wall(0, 0, law);
    } else {
        sim->species.push_back({"b", b.b, dem::SizeDistribution::mono(2 * b.radius_b_m)});
        sim->table = dem::InteractionTable({b.a, b.b}, {});
        for (std::size_t i = 0; i < 2; ++i)
            for (std::size_t j = 0; j < 2; ++j) sim->table.set_pair(i, j, law);
    }
    sim->timestep_fraction = timestep_fraction;
    return sim;
}

double effective_mass(const dem::Simulation& s, bool wall) {
    const double ma = s.particles.mass_kg[0];
    return wall ? ma : contact::effective_mass(ma, s.particles.mass_kg[1]);
}

}  // namespace

ImpactOutcome dem_impact(const ImpactCase& c) {
    const bool wall = is_wall(c.bodies);
    auto sim = make_probe(c.bodies, c.law, c.timestep_fraction);
    const double ra = c.bodies.radius_a_m, rb = c.bodies.radius_b_m;
    // start just outside the interaction range (EDEM's JKR V1 attracts before contact)
    const double es = contact::effective_modulus(c.bodies.a.youngs_modulus_pa, c.bodies.a.poisson_ratio, c.bodies.b.youngs_modulus_pa,
                                                 c.bodies.b.poisson_ratio);
    const double rs = wall ? ra : contact::effective_radius(ra, rb);
    const double range = probe_range(c.law, es, rs);
    const double gap = range + 1e-4 * ra;
    if (wall) {
        sim->add_particle(0, ra, {0, 0, ra + gap}, {c.tangential_speed_m_s, 0, -c.normal_speed_m_s});
    } else {
        sim->add_particle(0, ra, {-ra - 0.5 * gap, 0, 0}, {0.5 * c.normal_speed_m_s, 0, 0.5 * c.tangential_speed_m_s});
        sim->add_particle(1, rb, {rb + 0.5 * gap, 0, 0}, {-0.5 * c.normal_speed_m_s, 0, -0.5 * c.tangential_speed_m_s});
    }
    sim->particles.omega[0] = c.spin_a_rad_s;
    if (!wall) sim->particles.omega[1] = c.spin_b_rad_s;
    sim->initialize();

    ImpactOutcome out;
    out.time_step_s = sim->dt;
    const double e0 = sim->kinetic_energy();
    const double ms = effective_mass(*sim, wall);
    // Hertz duration estimate (Johnson 1985) to bound the run
    const double alpha = std::pow(15.0 * ms * c.normal_speed_m_s * c.normal_speed_m_s / (16.0 * es * std::sqrt(rs)), 0.4);
    const double tmax = c.max_time_s > 0 ? c.max_time_s : 200.0 * 2.94 * alpha / c.normal_speed_m_s;
    auto overlap = [&] {
        const auto& p = sim->particles;
        return wall ? ra - p.x[0].z : ra + rb - tabor::norm(p.x[1] - p.x[0]);
    };
    auto normal_force = [&] {  // on a, along the outward normal of the contact (repulsive > 0)
        const auto& p = sim->particles;
        return wall ? p.force[0].z : -p.force[0].x;
    };
    bool interacting = false;
    double prev_t = sim->time, prev_d = overlap();
    double t_start = NAN;
    while (sim->time < tmax) {
        sim->advance();
        const double d = overlap();
        const bool now = sim->pair_contacts() + sim->wall_contact_count() > 0;
        if (std::isnan(t_start) && d >= c.start_overlap_m && prev_d < c.start_overlap_m)
            t_start = prev_t + (sim->time - prev_t) * (c.start_overlap_m - prev_d) / (d - prev_d);
        if (now) {
            const double f = normal_force();
            out.overlap_m.push_back(d);
            out.force_n.push_back(f);
            out.peak_overlap_m = std::max(out.peak_overlap_m, d);
            out.peak_force_n = std::max(out.peak_force_n, f);
            out.peak_tension_n = std::max(out.peak_tension_n, -f);
        }
        if (interacting && !now) {
            out.separated = true;
            // the law stopped acting between the previous step and this one, at end_overlap_m
            const double t_end = d < prev_d ? prev_t + (sim->time - prev_t) * (prev_d - c.end_overlap_m) / (prev_d - d) : sim->time;
            out.contact_duration_s = t_end - t_start;
            break;
        }
        interacting = now;
        prev_t = sim->time;
        prev_d = d;
    }
    const auto& p = sim->particles;
    if (wall) {
        out.normal_restitution = p.v[0].z / c.normal_speed_m_s;
        out.centre_tangential_velocity_after_m_s = p.v[0].x;
        out.tangential_velocity_after_m_s = p.v[0].x - p.omega[0].y * ra;  // contact point at −R e_z: v + ω × (−R e_z)
    } else {
        const Vec3 rel = p.v[1] - p.v[0];
        out.normal_restitution = rel.x / c.normal_speed_m_s;
        out.centre_tangential_velocity_after_m_s = p.v[0].z - p.v[1].z;
        out.tangential_velocity_after_m_s = (p.v[0].z - p.omega[0].y * ra) - (p.v[1].z + p.omega[1].y * rb);
    }
    out.spin_a_after_rad_s = p.omega[0].y;
    out.spin_b_after_rad_s = wall ? 0.0 : p.omega[1].y;
    out.dissipated_energy_j = e0 - sim->kinetic_energy();
    return out;
}

PullOffOutcome dem_pull_off(const ProbeBodies& bodies, const dem::Interaction& law, double max_overlap_m, double speed_m_s,
                            double timestep_fraction) {
    ProbeBodies b = bodies;
    b.radius_b_m = kInf;  // displacement control through a moving wall
    auto sim = make_probe(b, law, timestep_fraction);
    const double ra = b.radius_a_m;
    const double es = contact::effective_modulus(b.a.youngs_modulus_pa, b.a.poisson_ratio, b.b.youngs_modulus_pa, b.b.poisson_ratio);
    const double range = probe_range(law, es, ra);
    const double start_gap = range + 0.02 * max_overlap_m + 1e-15;
    sim->add_particle(0, ra, {0, 0, ra + start_gap});
    // an immovable sphere: mass and inertia × 1e12
    auto& p = sim->particles;
    p.mass_kg[0] *= 1e12;
    p.inertia_kg_m2[0] *= 1e12;
    p.inv_mass[0] = 1.0 / p.mass_kg[0];
    p.inv_inertia[0] = 1.0 / p.inertia_kg_m2[0];
    sim->initialize();
    dem::Geometry& wall = *sim->geometries[0];
    PullOffOutcome out;
    out.time_step_s = sim->dt;
    auto overlap = [&] { return ra - (p.x[0].z - wall.position().z); };
    wall.set_velocity({0, 0, speed_m_s});
    while (overlap() < max_overlap_m) {
        sim->advance();
        out.overlap_m.push_back(overlap());
        out.force_n.push_back(-wall.force().z);
    }
    wall.set_velocity({0, 0, -speed_m_s});
    bool touched = false;
    const double stop = -2.0 * range - 0.05 * max_overlap_m;
    while (overlap() > stop) {
        sim->advance();
        const double d = overlap(), f = -wall.force().z;
        out.overlap_m.push_back(d);
        out.force_n.push_back(f);
        out.pull_off_force_n = std::max(out.pull_off_force_n, -f);
        if (sim->wall_contact_count() > 0) touched = true;
        if (touched && sim->wall_contact_count() == 0) {
            out.separation_overlap_m = d;
            break;
        }
    }
    // ∮ F dδ, trapezoid rule (approach and withdrawal)
    for (std::size_t k = 1; k < out.overlap_m.size(); ++k)
        out.dissipated_energy_j += 0.5 * (out.force_n[k] + out.force_n[k - 1]) * (out.overlap_m[k] - out.overlap_m[k - 1]);
    return out;
}

RollingOutcome dem_rolling(const RollingCase& c) {
    ProbeBodies b = c.bodies;
    b.radius_b_m = kInf;
    auto sim = make_probe(b, c.law, c.timestep_fraction);
    const double r = b.radius_a_m;
    const double gn = c.g_m_s2 * std::cos(c.incline_rad);
    sim->gravity = {c.g_m_s2 * std::sin(c.incline_rad), 0.0, -gn};
    const double m = b.a.density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r;
    const double es = contact::effective_modulus(b.a.youngs_modulus_pa, b.a.poisson_ratio, b.b.youngs_modulus_pa, b.b.poisson_ratio);
    const double d0 = std::isnan(c.initial_overlap_m) ? std::pow(3.0 * m * gn / (4.0 * es * std::sqrt(r)), 2.0 / 3.0)  // static Hertz overlap
                                                      : c.initial_overlap_m;
    sim->type_a_rolling = c.per_contact_cap ? dem::Simulation::TypeARolling::per_contact_cap : dem::Simulation::TypeARolling::static_kinetic;
    // a long domain along x: the sphere may travel u·t
    const double travel = std::abs(c.u0_m_s) * c.t_end_s + 0.5 * c.g_m_s2 * c.t_end_s * c.t_end_s + 10 * r;
    sim->domain.lo = {-travel - 10 * r, -10 * r, -10 * r};
    sim->domain.hi = {travel + 10 * r, 10 * r, 10 * r};
    sim->add_particle(0, r, {0, 0, r - d0}, {c.u0_m_s, 0, 0});
    sim->particles.omega[0] = {0, c.omega0_rad_s, 0};
    sim->initialize();
    RollingOutcome out;
    out.time_step_s = sim->dt;
    const long steps = static_cast<long>(std::ceil(c.t_end_s / sim->dt));
    const long every = std::max<long>(1, steps / 100);
    for (long k = 0; k < steps; ++k) {
        sim->advance();
        if (k % every == 0) {
            out.t_s.push_back(sim->time);
            out.u_m_s.push_back(sim->particles.v[0].x);
            out.omega_rad_s.push_back(sim->particles.omega[0].y);
        }
    }
    out.u_end_m_s = sim->particles.v[0].x;
    out.omega_end_rad_s = sim->particles.omega[0].y;
    out.displacement_m = sim->particles.x[0].x;
    return out;
}

}  // namespace tabor::verification
