// Tabor DEM — the simulation state in checkpoints: save_state and load_state, byte for byte.
#include "tabor/dem/simulation.hpp"
#include "simulation_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tabor/core/binary_io.hpp"
#include "tabor/laws/contact_laws.hpp"


namespace tabor::dem {

using namespace simulation_internal;

namespace {
void write_interaction(BinaryWriter& w, const Interaction& in) {
    w.write(in.restitution);
    w.write(in.sliding_friction);
    w.write(in.rolling_friction);
    w.write(in.work_of_adhesion_j_m2);
    w.write(static_cast<std::uint64_t>(in.normal));
    w.write(static_cast<std::uint64_t>(in.rolling));
    w.write(in.rolling_damping_ratio);
    w.write(in.yield_pressure_pa);  // checkpoint version 2: the plastic laws' parameters
    w.write(in.eepa.k1);
    w.write(in.eepa.plasticity_ratio);
    w.write(in.eepa.exponent);
    w.write(in.eepa.constant_pull_off_n);
    w.write(in.eepa.adhesion_stiffness);
    w.write(in.eepa.adhesion_exponent);
    // checkpoint version 6: the tabulated law, its data included (a restart does not need the file)
    w.write(in.tabulated_law_file);
    w.write(in.equilibrium_distance_m);
    w.write(in.tabulated_tabor_tolerance);
    w.write(static_cast<std::uint64_t>(in.tabulated ? 1 : 0));
    if (in.tabulated) {
        const contact::TabulatedLaw& t = *in.tabulated;
        w.write(t.tabor_parameter());
        auto radius = [&](contact::Branch b, const std::vector<double>& x) {
            std::vector<double> a;
            for (double xi : x) a.push_back(t.on_branch(b, xi).contact_radius_bar);
            return a;
        };
        w.write_vector(t.approach_force().x());
        w.write_vector(t.approach_force().y());
        w.write_vector(radius(contact::Branch::approach, t.approach_force().x()));
        w.write_vector(t.contact_force().x());
        w.write_vector(t.contact_force().y());
        w.write_vector(radius(contact::Branch::contact, t.contact_force().x()));
    }
    w.write(static_cast<std::uint64_t>(in.slip_rule));  // checkpoint version 9
}
Interaction read_interaction(BinaryReader& r) {
    Interaction in;
    in.restitution = r.read<double>();
    in.sliding_friction = r.read<double>();
    in.rolling_friction = r.read<double>();
    in.work_of_adhesion_j_m2 = r.read<double>();
    in.normal = static_cast<NormalModel>(r.read<std::uint64_t>());
    in.rolling = static_cast<RollingModel>(r.read<std::uint64_t>());
    in.rolling_damping_ratio = r.read<double>();
    in.yield_pressure_pa = r.read<double>();
    in.eepa.k1 = r.read<double>();
    in.eepa.plasticity_ratio = r.read<double>();
    in.eepa.exponent = r.read<double>();
    in.eepa.constant_pull_off_n = r.read<double>();
    in.eepa.adhesion_stiffness = r.read<double>();
    in.eepa.adhesion_exponent = r.read<double>();
    in.tabulated_law_file = r.read<std::string>();
    in.equilibrium_distance_m = r.read<double>();
    in.tabulated_tabor_tolerance = r.read<double>();
    if (r.read<std::uint64_t>() != 0) {
        const double mu = r.read<double>();
        auto ax = r.read_vector<double>(), af = r.read_vector<double>(), aa = r.read_vector<double>();
        auto cx = r.read_vector<double>(), cf = r.read_vector<double>(), ca = r.read_vector<double>();
        auto law = std::make_shared<contact::TabulatedLaw>(mu, ax, af, aa, cx, cf, ca);
        law->source_file = in.tabulated_law_file;
        in.tabulated = std::move(law);
    }
    const std::uint64_t slip = r.read<std::uint64_t>();
    if (slip > static_cast<std::uint64_t>(SlipRule::spring_capped)) throw std::runtime_error("checkpoint: unknown slip rule " + std::to_string(slip));
    in.slip_rule = static_cast<SlipRule>(slip);
    return in;
}
}  // namespace

void Simulation::save_state(BinaryWriter& w) const {
    w.begin_section("clock");
    w.write(time);
    w.write(step);
    w.write(next_id);
    w.write(dt);
    w.write(skin_m);
    w.write(gravity.x);
    w.write(gravity.y);
    w.write(gravity.z);
    w.write(static_cast<std::uint64_t>(dirty_));
    // checkpoint version 10: the type A rolling rule (not in the hashed input when left at its
    // default, so a change of the default must not let a restart change the rule)
    w.write(static_cast<std::uint64_t>(type_a_rolling));
    w.end_section();
    w.begin_section("particles");
    const Particles& p = particles;
    w.write_vector(p.id); w.write_vector(p.species); w.write_vector(p.radius_m); w.write_vector(p.mass_kg);
    w.write_vector(p.inertia_kg_m2); w.write_vector(p.inv_mass); w.write_vector(p.inv_inertia);
    w.write_vector(p.x); w.write_vector(p.v); w.write_vector(p.omega); w.write_vector(p.force); w.write_vector(p.torque);
    w.end_section();
    w.begin_section("neighbors");
    const NeighborList& n = neighbors;
    w.write(n.skin_m());
    w.write(static_cast<std::uint64_t>(n.build_count()));
    w.write_vector(n.pi); w.write_vector(n.pj); w.write_vector(n.id_i); w.write_vector(n.id_j);
    if (inner_history_live_) {  // the list's histories with the inner pairs' current ones, on a copy (const)
        std::vector<ContactState> h = n.history;
        write_inner_histories(h);
        w.write_vector(h);
    } else {
        w.write_vector(n.history);
    }
    w.write_vector(n.offsets); w.write_vector(n.entries); w.write_vector(n.x_ref); w.write_vector(n.ids_ref);
    w.end_section();
    w.begin_section("walls");
    w.write_vector(wall_contacts);
    w.write(static_cast<std::uint64_t>(geometries.size()));
    for (const auto& g : geometries) w.write_vector(g->save_state());
    w.end_section();
    w.begin_section("table");
    for (std::size_t a = 0; a < table.species_count(); ++a) {
        for (std::size_t b = 0; b < table.species_count(); ++b) write_interaction(w, table.pair_interaction(a, b));
        for (std::size_t g = 0; g < table.geometry_count(); ++g) write_interaction(w, table.wall_interaction(a, g));
    }
    w.end_section();
    w.begin_section("clumps");
    w.write_vector(p.clump);
    w.write_vector(p.body_offset);
    w.write_vector(clumps);
    w.end_section();
    w.begin_section("stiffness_check");
    const StiffnessCheck& c = stiffness_check;
    w.write(c.max_omega_dt); w.write(c.max_at_time_s); w.write(c.max_at_step); w.write(c.max_particle_id);
    w.write(c.last_omega_dt); w.write(c.last_step); w.write(c.samples);
    w.end_section();
    w.begin_section("sleep");
    w.write_vector(p.asleep);
    w.write_vector(p.calm_steps);
    w.end_section();
}

void Simulation::load_state(BinaryReader& r) {
    inner_history_live_ = false;  // the histories come from the checkpoint's list
    drift_checked_step_ = kNoStep;
    inner_dirty_ = true;
    r.expect_section("clock");
    time = r.read<double>();
    step = r.read<std::uint64_t>();
    next_id = r.read<std::uint64_t>();
    dt = r.read<double>();
    skin_m = r.read<double>();
    gravity.x = r.read<double>();
    gravity.y = r.read<double>();
    gravity.z = r.read<double>();
    const bool dirty = r.read<std::uint64_t>() != 0;
    const std::uint64_t rule = r.read<std::uint64_t>();
    if (rule > static_cast<std::uint64_t>(TypeARolling::per_contact_cap))
        throw CheckpointError(fmt::format("checkpoint: unknown type A rolling rule {}", rule));
    type_a_rolling = static_cast<TypeARolling>(rule);
    r.end_section();
    r.expect_section("particles");
    Particles& p = particles;
    p.id = r.read_vector<std::uint64_t>(); p.species = r.read_vector<std::int32_t>(); p.radius_m = r.read_vector<double>();
    p.mass_kg = r.read_vector<double>(); p.inertia_kg_m2 = r.read_vector<double>(); p.inv_mass = r.read_vector<double>();
    p.inv_inertia = r.read_vector<double>(); p.x = r.read_vector<Vec3>(); p.v = r.read_vector<Vec3>();
    p.omega = r.read_vector<Vec3>(); p.force = r.read_vector<Vec3>(); p.torque = r.read_vector<Vec3>();
    r.end_section();
    r.expect_section("neighbors");
    NeighborList& n = neighbors;
    const double skin = r.read<double>();
    const std::uint64_t builds = r.read<std::uint64_t>();
    n.set_state(skin, builds);
    n.pi = r.read_vector<std::uint32_t>(); n.pj = r.read_vector<std::uint32_t>(); n.id_i = r.read_vector<std::uint64_t>();
    n.id_j = r.read_vector<std::uint64_t>(); n.history = r.read_vector<ContactState>(); n.offsets = r.read_vector<std::uint32_t>();
    n.entries = r.read_vector<std::int32_t>(); n.x_ref = r.read_vector<Vec3>(); n.ids_ref = r.read_vector<std::uint64_t>();
    r.end_section();
    r.expect_section("walls");
    wall_contacts = r.read_vector<WallContact>();
    const std::uint64_t ng = r.read<std::uint64_t>();
    if (ng != geometries.size())
        throw CheckpointError(fmt::format("checkpoint has {} geometries, the scenario {}", ng, geometries.size()));
    for (auto& g : geometries) g->restore_state(r.read_vector<double>());
    r.end_section();
    r.expect_section("table");
    for (std::size_t a = 0; a < table.species_count(); ++a) {
        for (std::size_t b = 0; b < table.species_count(); ++b) {
            const Interaction in = read_interaction(r);
            if (b >= a) table.set_pair(a, b, in);
        }
        for (std::size_t g = 0; g < table.geometry_count(); ++g) table.set_wall(a, g, read_interaction(r));
    }
    r.end_section();
    r.expect_section("clumps");
    p.clump = r.read_vector<std::int32_t>();
    p.body_offset = r.read_vector<Vec3>();
    clumps = r.read_vector<Clump>();
    r.end_section();
    r.expect_section("stiffness_check");
    StiffnessCheck& sc = stiffness_check;
    sc.max_omega_dt = r.read<double>(); sc.max_at_time_s = r.read<double>(); sc.max_at_step = r.read<std::uint64_t>();
    sc.max_particle_id = r.read<std::uint64_t>(); sc.last_omega_dt = r.read<double>(); sc.last_step = r.read<std::uint64_t>();
    sc.samples = r.read<std::uint64_t>();
    r.end_section();
    r.expect_section("sleep");
    p.asleep = r.read_vector<std::uint8_t>();
    p.calm_steps = r.read_vector<std::uint32_t>();
    r.end_section();
    const std::size_t np = particles.size();
    if (p.species.size() != np || p.x.size() != np || p.torque.size() != np || n.offsets.size() != n.ids_ref.size() + 1 ||
        p.clump.size() != np || p.body_offset.size() != np || p.asleep.size() != np || p.calm_steps.size() != np)
        throw CheckpointError("checkpoint: inconsistent array sizes");
    asleep_count_ = static_cast<std::size_t>(std::count(p.asleep.begin(), p.asleep.end(), std::uint8_t{1}));
    for (const Clump& c : clumps)
        if (c.count == 0 || static_cast<std::size_t>(c.first) + c.count > np)
            throw CheckpointError("checkpoint: a clump's members lie outside the particle arrays");
    initialize(false);
    dirty_ = dirty;
}

}  // namespace tabor::dem
