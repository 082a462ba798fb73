// Tabor DEM — the simulation: set-up, particles, neighbour list and spatial sort, the time step
// (velocity Verlet), energies and the state check. The force loop is force_loop.cpp, clump
// dynamics clump_dynamics.cpp, sleeping sleep.cpp, checkpoints simulation_state.cpp.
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

double Simulation::rayleigh_time_step() const {
    double t = kInf;
    for (const Species& s : species) {
        // smallest sphere: for a clump, its smallest member at the smallest volume-equivalent diameter
        const double r = s.size.min_diameter() * s.shape.min_radius_ratio();
        t = std::min(t, contact::rayleigh_time_step(r, s.material.density_kg_m3, s.material.youngs_modulus_pa,
                                                    s.material.poisson_ratio));
    }
    return t;
}

double Simulation::max_radius() const {
    double r = 0.0;
    for (const Species& s : species) r = std::max(r, s.size.max_diameter() * s.shape.max_radius_ratio());
    for (double ri : particles.radius_m) r = std::max(r, ri);
    return r;
}

void Simulation::initialize(bool recompute_forces) {
    if (species.empty()) throw std::invalid_argument("simulation has no particle species");
    if (table.species_count() != species.size() || table.geometry_count() != geometries.size()) {
        std::vector<Material> sm, gm;
        for (const Species& s : species) sm.push_back(s.material);
        for (const auto& g : geometries) gm.push_back(Material{g->name(), kInf, 0.0, 0.0});
        table = InteractionTable(sm, gm);
    }
    if (dt <= 0.0) dt = timestep_fraction * rayleigh_time_step();
    const double rmax = max_radius();
    if (skin_m <= 0.0) skin_m = 0.2 * rmax;
    refresh_interaction_ranges();
    initialized_ = true;
    dirty_ = true;
    inner_dirty_ = true;
    if (recompute_forces) {
        compute_forces();
    }
}

void Simulation::refresh_interaction_ranges() {
    // Largest range beyond touching over the table (R* at most rmax/2 between particles, rmax at a wall).
    const double rmax = max_radius();
    const double old = range_pp_;
    range_pp_ = range_pw_ = 0.0;
    for (std::size_t a = 0; a < species.size(); ++a) {
        for (std::size_t b = 0; b < species.size(); ++b)
            range_pp_ = std::max(range_pp_, interaction_range_m(table.pair(a, b), 0.5 * rmax));
        for (std::size_t g = 0; g < geometries.size(); ++g)
            range_pw_ = std::max(range_pw_, interaction_range_m(table.wall(a, g), rmax));
    }
    if (range_pp_ != old) dirty_ = true;
}

void Simulation::invalidate_contact_law_caches() {
    for (ContactState& h : neighbors.history) h.jkr_sqrt_radius = h.jkr_critical_overlap_m = 0.0;
    for (ContactState& h : inner_history_) h.jkr_sqrt_radius = h.jkr_critical_overlap_m = 0.0;
    for (WallContact& c : wall_contacts) c.state.jkr_sqrt_radius = c.state.jkr_critical_overlap_m = 0.0;
}

std::uint64_t Simulation::add_particle(int s, double radius_m, const Vec3& x, const Vec3& v) {
    const std::uint64_t id = next_id++;
    particles.add(id, s, radius_m, species.at(static_cast<std::size_t>(s)).material.density_kg_m3, x, v);
    dirty_ = true;
    return id;
}

void Simulation::remove_particles(const std::vector<char>& keep_in) {
    wake_all();  // a sleeper may have rested on a particle that goes
    if (clumps.empty()) {
        particles.compact(keep_in);
        dirty_ = true;
        return;
    }
    // a clump goes as a whole when any member goes
    std::vector<char> keep = keep_in;
    std::vector<char> keep_clump(clumps.size(), 1);
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (!keep[i] && particles.clump[i] >= 0) keep_clump[static_cast<std::size_t>(particles.clump[i])] = 0;
    std::vector<std::int32_t> new_index(clumps.size(), -1);
    std::vector<Clump> kept;
    for (std::size_t k = 0; k < clumps.size(); ++k)
        if (keep_clump[k]) {
            new_index[k] = static_cast<std::int32_t>(kept.size());
            kept.push_back(clumps[k]);
        }
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.clump[i] >= 0) {
            if (!keep_clump[static_cast<std::size_t>(particles.clump[i])]) keep[i] = 0;
            else particles.clump[i] = new_index[static_cast<std::size_t>(particles.clump[i])];
        }
    particles.compact(keep);
    for (Clump& c : kept) c.count = 0;
    for (std::size_t i = particles.size(); i-- > 0;)
        if (particles.clump[i] >= 0) {
            Clump& c = kept[static_cast<std::size_t>(particles.clump[i])];
            c.first = static_cast<std::uint32_t>(i);
            ++c.count;
        }
    clumps = std::move(kept);
    dirty_ = true;
}

void Simulation::ensure_neighbors() {
    // The neighbour list is rebuilt on the same steps as without inner pairs (its check is
    // skipped only where it cannot fire), so its checkpointed state does not depend on them.
    bool inner_stale = dirty_ || inner_dirty_ || inner_pairs_stale();
    // A stage may have switched to a law with a longer range: recompute ranges cheaply.
    if (dirty_ || ((inner_stale || !list_safe_while_inner_valid_) && neighbors.needs_rebuild(particles, domain))) {
        store_inner_histories();  // the build carries the histories over from neighbors.history
        inner_history_live_ = false;
        if (spatial_sort) sort_spatially();
        neighbors.build(particles, domain, range_pp_, skin_m);
        dirty_ = false;
        inner_stale = true;
    }
    if (inner_stale) build_inner_pairs();
}

void Simulation::sort_spatially() {
    Particles& p = particles;
    const std::size_t n = p.size();
    if (n < 2) return;
    double rmax = 0.0;
    for (double r : p.radius_m) rmax = std::max(rmax, r);
    const double cell = 2.0 * rmax;
    if (!(cell > 0.0)) return;
    constexpr double kMaxCell = (1u << 21) - 1;
    auto coord = [&](double v, double lo) {
        const double c = std::floor((v - lo) / cell);
        return static_cast<std::uint32_t>(c > 0.0 ? std::min(c, kMaxCell) : 0.0);  // (NaN: 0)
    };
    // bodies: a free sphere, or a clump's contiguous members (keyed by its first member)
    struct Body {
        std::uint64_t key;
        std::uint32_t first, count;
    };
    std::vector<Body> bodies;
    bodies.reserve(n);
    for (std::size_t i = 0; i < n;) {
        std::uint32_t count = 1;
        if (p.clump[i] >= 0) count = clumps[static_cast<std::size_t>(p.clump[i])].count;
        const Vec3& x = p.x[i];
        bodies.push_back({morton_key(coord(x.x, domain.lo.x), coord(x.y, domain.lo.y), coord(x.z, domain.lo.z)),
                          static_cast<std::uint32_t>(i), count});
        i += count;
    }
    if (std::is_sorted(bodies.begin(), bodies.end(), [](const Body& a, const Body& b) { return a.key < b.key; })) return;
    std::stable_sort(bodies.begin(), bodies.end(), [](const Body& a, const Body& b) { return a.key < b.key; });
    std::vector<std::uint32_t> order;  // new index → old index
    order.reserve(n);
    for (const Body& b : bodies)
        for (std::uint32_t k = 0; k < b.count; ++k) order.push_back(b.first + k);
    p.permute(order);
    if (v_pred_.size() == n) permute_array(v_pred_, order);
    if (omega_pred_.size() == n) permute_array(omega_pred_, order);
    for (std::size_t k = 0; k < n; ++k) {  // a clump's first member moved to k
        const std::int32_t c = p.clump[k];
        if (c >= 0 && (k == 0 || p.clump[k - 1] != c)) clumps[static_cast<std::size_t>(c)].first = static_cast<std::uint32_t>(k);
    }
    wall_stiffness_.clear();
    inner_dirty_ = true;
    ++spatial_sorts_;
    // wall_contacts stay in the old order: compute_wall_forces finds them by id (locate_old_wall_contacts)
}

void Simulation::write_inner_histories(std::vector<ContactState>& list_history) const {
    for (std::size_t sl = 0; sl < inner_pairs_.size(); ++sl) list_history[inner_pairs_[sl]] = inner_history_[sl];
}

void Simulation::store_inner_histories() {
    if (inner_history_live_) write_inner_histories(neighbors.history);
}

void Simulation::build_inner_pairs() {
    store_inner_histories();
    inner_history_live_ = false;
    // A pair outside range + inner skin is out of range now: the force loop would drop its
    // history and give it no force, and so it stays while no particle moves inner_skin/2.
    const std::size_t np = neighbors.pair_count();
    const Particles& p = particles;
    {
        const double lo = kInnerSkinMin * neighbors.skin_m(), hi = kInnerSkinMax * neighbors.skin_m();
        const double s = 2.0 * kInnerSkinSteps * max_speed() * dt;
        inner_skin_m_ = s >= lo ? std::min(s, hi) : lo;  // (a non-finite speed: the minimum)
    }
    inner_pairs_.clear();
    for (std::size_t k = 0; k < np; ++k) {
        const std::uint32_t i = neighbors.pi[k], j = neighbors.pj[k];
        const double reach = p.radius_m[i] + p.radius_m[j] + range_pp_ + inner_skin_m_;
        if (norm2(domain.min_image(p.x[i] - p.x[j])) < reach * reach) {
            inner_pairs_.push_back(static_cast<std::uint32_t>(k));
        } else {
            neighbors.history[k] = ContactState{};
        }
    }
    inner_i_.resize(inner_pairs_.size());
    inner_j_.resize(inner_pairs_.size());
    inner_history_.resize(inner_pairs_.size());
    for (std::size_t sl = 0; sl < inner_pairs_.size(); ++sl) {
        inner_i_[sl] = neighbors.pi[inner_pairs_[sl]];
        inner_j_[sl] = neighbors.pj[inner_pairs_[sl]];
        inner_history_[sl] = neighbors.history[inner_pairs_[sl]];
    }
    inner_history_live_ = true;
    plan_chunks_ = 0;
    inner_x_ref_ = p.x;
    drift_checked_step_ = kNoStep;  // the drift's answer was about the old reference positions
    inner_dirty_ = false;
    // While no particle moves inner_skin/2 from here, none is farther than D + inner_skin/2 from
    // its position at the list build (D: the largest distance now); if that stays below skin/2
    // (with a 1 % margin for rounding), the list's own displacement check cannot fire.
    double d2 = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) d2 = std::max(d2, norm2(domain.min_image(p.x[i] - neighbors.x_ref[i])));
    list_safe_while_inner_valid_ = std::sqrt(d2) + 0.5 * inner_skin_m_ <= 0.99 * 0.5 * neighbors.skin_m();
}

bool Simulation::inner_pairs_stale() const {
    const Particles& p = particles;
    const std::size_t n = p.size();
    if (inner_x_ref_.size() != n || inner_i_.size() != inner_pairs_.size() || neighbors.x_ref.size() != n ||
        neighbors.ids_ref.size() != n)
        return true;
    if (n && (p.id.front() != neighbors.ids_ref.front() || p.id.back() != neighbors.ids_ref.back())) return true;
    if (drift_checked_step_ == step) return drift_moved_;  // answered by this step's drift (advance)
    const double lim2 = 0.25 * inner_skin_m_ * inner_skin_m_;
    return parallel_any(static_cast<long>(n), [&](long i) {
        return norm2(domain.min_image(p.x[static_cast<std::size_t>(i)] - inner_x_ref_[static_cast<std::size_t>(i)])) > lim2;
    });
}

std::optional<Diagnosis> Simulation::advance() {
    if (!initialized_) initialize();
    const std::size_t n = particles.size();
    const double h = dt, hh = 0.5 * dt;
    Particles& p = particles;
    v_pred_.resize(n);
    omega_pred_.resize(n);
    // The drift also answers inner_pairs_stale's question (has a particle moved half the inner
    // skin?), saving it a pass over the positions; only without clumps (members move later).
    const bool check = clumps.empty() && inner_x_ref_.size() == n;
    const double lim2 = 0.25 * inner_skin_m_ * inner_skin_m_;
    const bool moved = parallel_any(static_cast<long>(n), [&](long ii) {
        const std::size_t i = static_cast<std::size_t>(ii);
        if (p.clump[i] >= 0) return false;  // moved with its clump below
        if (p.asleep[i]) {                  // at rest, not integrated (Sleep)
            v_pred_[i] = Vec3{};
            omega_pred_[i] = Vec3{};
            return false;
        }
        const Vec3 dv = (hh * p.inv_mass[i]) * p.force[i];
        const Vec3 dw = (hh * p.inv_inertia[i]) * p.torque[i];
        p.v[i] += dv;
        p.omega[i] += dw;
        p.x[i] += h * p.v[i];
        domain.wrap(p.x[i]);
        // velocities at the new time predicted with the old acceleration: used only by the
        // velocity-dependent terms (damping), which makes them second order as well
        v_pred_[i] = p.v[i] + dv;
        omega_pred_[i] = p.omega[i] + dw;
        return check && norm2(domain.min_image(p.x[i] - inner_x_ref_[i])) > lim2;
    });
    kick_drift_clumps();
    for (auto& g : geometries) g->advance(h);
    time += h;
    ++step;
    drift_checked_step_ = check ? step : kNoStep;
    drift_moved_ = moved;
    monitor_ = stiffness_check.interval_steps > 0 && step % stiffness_check.interval_steps == 0;
    compute_forces_at(true);
    monitor_ = false;
    kick_clumps();
    const bool bad = parallel_any(static_cast<long>(n), [&](long ii) {
        const std::size_t i = static_cast<std::size_t>(ii);
        if (p.clump[i] < 0 && !p.asleep[i]) {
            p.v[i] += (hh * p.inv_mass[i]) * p.force[i];
            p.omega[i] += (hh * p.inv_inertia[i]) * p.torque[i];
        }
        return !is_finite(p.x[i]) || !is_finite(p.v[i]) || !is_finite(p.force[i]) || !is_finite(p.omega[i]) || !domain.contains(p.x[i]);
    });
    if (sleep.enabled && !bad) update_sleep();
    const StiffnessCheck& sc = stiffness_check;
    if (bad) {
        std::optional<Diagnosis> d = check_state();
        if (d && sc.samples)
            d->message += fmt::format(" The stiffness check last bounded ω_max Δt by {:.3g} (step {}; largest {:.3g} at step {}): "
                                      "velocity Verlet is unstable above 2 (undamped), lower with damping.",
                                      sc.last_omega_dt, sc.last_step, sc.max_omega_dt, sc.max_at_step);
        return d;
    }
    if (sc.abort_above > 0.0 && sc.last_step == step && sc.last_omega_dt > sc.abort_above) {
        Diagnosis d;
        d.particle_id = sc.max_particle_id;
        d.message = fmt::format("stiffness check at t = {:.9g} s (step {}): the contact springs bound ω_max Δt by {:.3g} > {:.3g} "
                                "(particle {}): the time step is too large for the contact stiffness (the Rayleigh step does not "
                                "bound EEPA's k1/k2, nor Hertz-type springs at large overlap); lower run.timestep_fraction_of_rayleigh "
                                "or run.timestep_s",
                                time, step, sc.last_omega_dt, sc.abort_above, sc.max_particle_id);
        return d;
    }
    return std::nullopt;
}

std::string Simulation::describe_contacts(std::size_t i) const {
    std::ostringstream os;
    int count = 0;
    for (std::uint32_t k = neighbors.offsets.size() > i + 1 ? neighbors.offsets[i] : 0;
         neighbors.offsets.size() > i + 1 && k < neighbors.offsets[i + 1]; ++k) {
        const std::int32_t e = neighbors.entries[k];
        const std::size_t pair = static_cast<std::size_t>(std::abs(e) - 1);
        const std::uint32_t other = e > 0 ? neighbors.pj[pair] : neighbors.pi[pair];
        if (other >= particles.size()) continue;
        const double gap = norm(domain.min_image(particles.x[i] - particles.x[other])) - particles.radius_m[i] - particles.radius_m[other];
        if (std::isnan(gap)) os << (count++ ? ", " : "") << fmt::format("particle {} (non-finite position)", particles.id[other]);
        else if (gap < range_pp_) os << (count++ ? ", " : "") << fmt::format("particle {} (overlap {:.3g} m)", particles.id[other], -gap);
    }
    for (const WallContact& w : wall_contacts)
        if (w.particle_id == particles.id[i])
            os << (count++ ? ", " : "") << "geometry '" << geometries[static_cast<std::size_t>(w.geometry)]->name() << "'";
    return count ? os.str() : std::string("nothing");
}

std::optional<Diagnosis> Simulation::check_state() const {
    const Particles& p = particles;
    // Report the most primary symptom first: a non-finite position (usually the origin) before
    // velocities, spins and forces it then contaminates, and those before leaving the domain.
    auto find = [&](auto bad) -> std::optional<std::size_t> {
        for (std::size_t i = 0; i < p.size(); ++i)
            if (bad(i)) return i;
        return std::nullopt;
    };
    const std::pair<const char*, std::function<bool(std::size_t)>> checks[] = {
        {"non-finite position", [&](std::size_t i) { return !is_finite(p.x[i]); }},
        {"non-finite velocity", [&](std::size_t i) { return !is_finite(p.v[i]); }},
        {"non-finite angular velocity", [&](std::size_t i) { return !is_finite(p.omega[i]); }},
        {"non-finite force", [&](std::size_t i) { return !is_finite(p.force[i]) || !is_finite(p.torque[i]); }},
        {"particle left the domain", [&](std::size_t i) { return !domain.contains(p.x[i]); }},
    };
    for (const auto& [what, bad] : checks) {
        const auto found = find(bad);
        if (!found) continue;
        const std::size_t i = *found;
        Diagnosis d;
        d.particle_id = p.id[i];
        d.message = fmt::format(
            "{} at t = {:.9g} s (step {}): particle {} (species '{}', radius {:.4g} m) at ({:.6g}, {:.6g}, {:.6g}) m, "
            "velocity ({:.4g}, {:.4g}, {:.4g}) m/s, force ({:.4g}, {:.4g}, {:.4g}) N; domain [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] x "
            "[{:.6g}, {:.6g}] m; in contact with: {}. Typical causes: time step too large for the stiffness "
            "(timestep_fraction), a wall that moves through the particles, or an open container.",
            what, time, step, p.id[i], species[static_cast<std::size_t>(p.species[i])].name, p.radius_m[i], p.x[i].x, p.x[i].y,
            p.x[i].z, p.v[i].x, p.v[i].y, p.v[i].z, p.force[i].x, p.force[i].y, p.force[i].z, domain.lo.x, domain.hi.x,
            domain.lo.y, domain.hi.y, domain.lo.z, domain.hi.z, describe_contacts(i));
        return d;
    }
    return std::nullopt;
}

double Simulation::kinetic_energy() const {
    const Particles& p = particles;
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.clump[i] < 0) e += 0.5 * (p.mass_kg[i] * norm2(p.v[i]) + p.inertia_kg_m2[i] * norm2(p.omega[i]));
    for (const Clump& c : clumps) e += clump_translational_energy(c) + clump_rotational_energy(c);
    return e;
}

double Simulation::translational_kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.clump[i] < 0) e += 0.5 * particles.mass_kg[i] * norm2(particles.v[i]);
    for (const Clump& c : clumps) e += clump_translational_energy(c);
    return e;
}

double Simulation::rotational_kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.clump[i] < 0) e += 0.5 * particles.inertia_kg_m2[i] * norm2(particles.omega[i]);
    for (const Clump& c : clumps) e += clump_rotational_energy(c);
    return e;
}

double Simulation::max_speed() const {
    double v2 = 0.0;
    for (const Vec3& v : particles.v) v2 = std::max(v2, norm2(v));
    return std::sqrt(v2);
}

double Simulation::speed_quantile(double q) const {
    if (!(q > 0.0 && q <= 1.0)) throw std::invalid_argument(fmt::format("speed_quantile: q = {} (expected 0 < q <= 1)", q));
    const std::size_t n = particles.size();
    if (n == 0) return 0.0;
    std::vector<double> v2(n);
    for (std::size_t i = 0; i < n; ++i) v2[i] = norm2(particles.v[i]);
    // ⌈q n⌉-th smallest, 1-based (the rounding guard keeps q n = 98.0000000001 at 98)
    const double qn = q * static_cast<double>(n);
    std::size_t k = static_cast<std::size_t>(std::ceil(qn - 1e-9 * qn));
    k = std::clamp<std::size_t>(k, 1, n);
    std::nth_element(v2.begin(), v2.begin() + static_cast<std::ptrdiff_t>(k - 1), v2.end());
    return std::sqrt(v2[k - 1]);
}

std::vector<double> solid_volume_weights(const Simulation& sim) {
    const Particles& p = sim.particles;
    std::vector<double> w(p.size(), 1.0);
    for (const Clump& c : sim.clumps) {
        double members = 0.0;
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) members += p.radius_m[i] * p.radius_m[i] * p.radius_m[i];
        members *= 4.0 / 3.0 * std::numbers::pi;
        const double body = std::numbers::pi / 6.0 * c.diameter_m * c.diameter_m * c.diameter_m;
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) w[i] = members > 0.0 ? body / members : 0.0;
    }
    return w;
}

double solid_volume_m3(const Simulation& sim) {
    const std::vector<double> w = solid_volume_weights(sim);
    double v = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
        const double r = sim.particles.radius_m[i];
        v += w[i] * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
    return v;
}

}  // namespace tabor::dem
