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
    const std::uint64_t normal = r.read<std::uint64_t>(), rolling = r.read<std::uint64_t>();
    if (normal > static_cast<std::uint64_t>(NormalModel::tabulated))
        throw CheckpointError(fmt::format("checkpoint: unknown normal model {}", normal));
    if (rolling > static_cast<std::uint64_t>(RollingModel::type_c))
        throw CheckpointError(fmt::format("checkpoint: unknown rolling model {}", rolling));
    in.normal = static_cast<NormalModel>(normal);
    in.rolling = static_cast<RollingModel>(rolling);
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
        std::shared_ptr<contact::TabulatedLaw> law;
        try {
            law = std::make_shared<contact::TabulatedLaw>(mu, ax, af, aa, cx, cf, ca);
        } catch (const std::exception& e) {
            throw CheckpointError(std::string("checkpoint: invalid tabulated law: ") + e.what());
        }
        law->source_file = in.tabulated_law_file;
        in.tabulated = std::move(law);
    }
    const std::uint64_t slip = r.read<std::uint64_t>();
    if (slip > static_cast<std::uint64_t>(SlipRule::spring_capped)) throw CheckpointError("checkpoint: unknown slip rule " + std::to_string(slip));
    in.slip_rule = static_cast<SlipRule>(slip);
    if ((in.normal == NormalModel::tabulated) != static_cast<bool>(in.tabulated))
        throw CheckpointError("checkpoint: an interaction's tabulated law and its normal model disagree");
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
    w.write(static_cast<std::uint64_t>(spatial_sorts_));  // checkpoint version 11: a restarted run counts every sort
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

/// A checksum only says the file is as written; a crafted or buggy file can still hold any
/// numbers. Every size, index and enum the engine later trusts is checked here against the input
/// (species, geometries) and against the other arrays, so that a bad checkpoint is refused with a
/// message instead of being read out of bounds.
void Simulation::validate_loaded_state() {
    const Particles& p = particles;
    const std::size_t np = p.id.size();
    auto bad = [](const std::string& what) { throw CheckpointError("checkpoint: " + what); };
    if (np >= std::numeric_limits<std::int32_t>::max()) bad("too many particles");
    for (std::size_t size : {p.species.size(), p.radius_m.size(), p.mass_kg.size(), p.inertia_kg_m2.size(), p.inv_mass.size(),
                             p.inv_inertia.size(), p.x.size(), p.v.size(), p.omega.size(), p.force.size(), p.torque.size(),
                             p.clump.size(), p.body_offset.size(), p.asleep.size(), p.calm_steps.size()})
        if (size != np) bad(fmt::format("inconsistent array sizes ({} particle ids, an array of {})", np, size));
    if (!(std::isfinite(time) && time >= 0.0) || !(std::isfinite(dt) && dt > 0.0) || !(std::isfinite(skin_m) && skin_m >= 0.0) ||
        !std::isfinite(gravity.x) || !std::isfinite(gravity.y) || !std::isfinite(gravity.z))
        bad("invalid clock (time, time step, skin or gravity)");
    // ids: unique and below the id counter; the counter is bounded because the neighbour list
    // keeps an index per id (in a run, particles are never removed, so it equals the count)
    if (next_id > np + (std::uint64_t{1} << 20)) bad(fmt::format("id counter {} for {} particles", next_id, np));
    std::vector<char> seen(static_cast<std::size_t>(next_id), 0);
    for (std::size_t i = 0; i < np; ++i) {
        if (p.id[i] >= next_id || seen[p.id[i]]) bad(fmt::format("particle {}: id {} repeated or not below the id counter", i, p.id[i]));
        seen[p.id[i]] = 1;
        if (p.species[i] < 0 || static_cast<std::size_t>(p.species[i]) >= species.size())
            bad(fmt::format("particle {}: species index {}, the input has {} species", i, p.species[i], species.size()));
        const bool finite = std::isfinite(p.radius_m[i]) && std::isfinite(p.mass_kg[i]) && std::isfinite(p.inertia_kg_m2[i]) &&
                            std::isfinite(p.inv_mass[i]) && std::isfinite(p.inv_inertia[i]);
        if (!finite || !(p.radius_m[i] > 0.0) || p.mass_kg[i] < 0.0 || p.inertia_kg_m2[i] < 0.0)
            bad(fmt::format("particle {}: invalid radius, mass or inertia", i));
        for (const Vec3* v : {&p.x[i], &p.v[i], &p.omega[i], &p.force[i], &p.torque[i], &p.body_offset[i]})
            if (!std::isfinite(v->x) || !std::isfinite(v->y) || !std::isfinite(v->z)) bad(fmt::format("particle {}: a non-finite vector", i));
        if (p.clump[i] < -1 || (p.clump[i] >= 0 && static_cast<std::size_t>(p.clump[i]) >= clumps.size()))
            bad(fmt::format("particle {}: clump index {}, {} clumps", i, p.clump[i], clumps.size()));
        if (p.asleep[i] > 1) bad(fmt::format("particle {}: sleep flag {}", i, p.asleep[i]));
    }
    for (const Clump& c : clumps)
        if (c.count == 0 || static_cast<std::size_t>(c.first) + c.count > np || c.species < 0 ||
            static_cast<std::size_t>(c.species) >= species.size())
            bad("a clump's members or species lie outside the particle arrays or the input");
    const NeighborList& n = neighbors;
    const std::size_t npairs = n.pi.size();
    if (n.pj.size() != npairs || n.id_i.size() != npairs || n.id_j.size() != npairs || n.history.size() != npairs)
        bad("inconsistent neighbour-list pair arrays");
    const std::size_t nref = n.ids_ref.size();
    if (nref > np || n.x_ref.size() != nref || n.offsets.size() != nref + 1) bad("inconsistent neighbour-list reference arrays");
    for (std::size_t k = 0; k < npairs; ++k)
        if (n.pi[k] >= nref || n.pj[k] >= nref) bad(fmt::format("neighbour pair {}: particle index {} or {} of {}", k, n.pi[k], n.pj[k], nref));
    if (n.offsets.front() != 0 || n.offsets.back() != n.entries.size()) bad("neighbour-list offsets do not span its entries");
    for (std::size_t k = 0; k + 1 < n.offsets.size(); ++k)
        if (n.offsets[k] > n.offsets[k + 1]) bad("neighbour-list offsets decrease");
    for (std::int32_t e : n.entries)
        if (e == 0 || e == std::numeric_limits<std::int32_t>::min() || static_cast<std::size_t>(e < 0 ? -e : e) > npairs)
            bad(fmt::format("neighbour-list entry {} of {} pairs", e, npairs));
    for (const WallContact& c : wall_contacts)
        if (c.geometry < 0 || static_cast<std::size_t>(c.geometry) >= geometries.size())
            bad(fmt::format("wall contact with geometry index {}, the input has {} geometries", c.geometry, geometries.size()));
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
    spatial_sorts_ = static_cast<std::size_t>(r.read<std::uint64_t>());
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
    for (auto& g : geometries) {
        try {
            g->restore_state(r.read_vector<double>());
        } catch (const std::invalid_argument& e) {
            throw CheckpointError(std::string("checkpoint: ") + e.what());
        }
    }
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
    validate_loaded_state();
    asleep_count_ = static_cast<std::size_t>(std::count(p.asleep.begin(), p.asleep.end(), std::uint8_t{1}));
    initialize(false);
    dirty_ = dirty;
}

}  // namespace tabor::dem
