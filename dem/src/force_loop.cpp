// Tabor DEM — the force loop: pair and wall contacts in deterministic chunks, the stiffness check.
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

void Simulation::compute_forces() {
    wake_all();  // an outside evaluation: positions, gravity or the laws may have changed
    drift_checked_step_ = kNoStep;  // positions may have been set from outside since the last drift
    v_pred_ = particles.v;
    omega_pred_ = particles.omega;
    compute_forces_at(false);
}

void Simulation::compute_forces_at(bool) {
    ensure_neighbors();
    compute_pair_forces();  // gravity and the pair forces
    compute_wall_forces();
    apply_type_a_rolling();  // free spheres (clumps: sum_clump_forces)
    sum_clump_forces();
    if (monitor_) measure_stiffness();
}

void Simulation::plan_force_chunks(int chunks) {
    const std::size_t n = particles.size(), ninner = inner_pairs_.size();
    const std::size_t T = static_cast<std::size_t>(std::max(chunks, 1));
    auto lower = [&](std::size_t sl) { return std::min(inner_i_[sl], inner_j_[sl]); };
    auto higher = [&](std::size_t sl) { return std::max(inner_i_[sl], inner_j_[sl]); };
    // boundary u at the particle that holds slot target[u] (the slots are ordered by lower index)
    auto split = [&](const std::vector<std::size_t>& target) {
        chunk_slot_.assign(T + 1, 0);
        chunk_particle_.assign(T + 1, 0);
        chunk_slot_[T] = static_cast<std::uint32_t>(ninner);
        chunk_particle_[T] = static_cast<std::uint32_t>(n);
        for (std::size_t u = 1; u < T; ++u) {
            std::uint32_t pu = ninner ? lower(std::min(target[u], ninner - 1)) : static_cast<std::uint32_t>(u * n / T);
            pu = std::max(pu, chunk_particle_[u - 1]);
            chunk_particle_[u] = pu;
            std::size_t a = chunk_slot_[u - 1], b = ninner;  // first slot with lower index ≥ pu
            while (a < b) {
                const std::size_t mid = a + (b - a) / 2;
                if (lower(mid) < pu) a = mid + 1;
                else b = mid;
            }
            chunk_slot_[u] = static_cast<std::uint32_t>(a);
        }
        cross_slots_.clear();
        chunk_cross_.assign(T + 1, 0);
        for (std::size_t u = 0; u < T; ++u) {
            chunk_cross_[u] = static_cast<std::uint32_t>(cross_slots_.size());
            for (std::size_t sl = chunk_slot_[u]; sl < chunk_slot_[u + 1]; ++sl)
                if (higher(sl) >= chunk_particle_[u + 1]) cross_slots_.push_back(static_cast<std::uint32_t>(sl));
        }
        chunk_cross_[T] = static_cast<std::uint32_t>(cross_slots_.size());
    };
    // First an equal share of slots per chunk. The cross pairs are shared out evenly in a phase
    // of their own, so the second split gives each chunk an equal share of the other pairs
    // (slots_u − cross_u ≈ (ninner − X)/T, with each chunk's cross count from the first split).
    std::vector<std::size_t> target(T, 0);
    for (std::size_t u = 1; u < T; ++u) target[u] = u * ninner / T;
    split(target);
    if (T > 1 && !cross_slots_.empty()) {
        const std::size_t x = cross_slots_.size();
        std::size_t before = 0;
        for (std::size_t u = 1; u < T; ++u) {
            before += chunk_cross_[u] - chunk_cross_[u - 1];
            target[u] = u * (ninner - x) / T + before;
        }
        split(target);
    }
    cross_wrench_.resize(cross_slots_.size());
    cross_active_.assign(cross_slots_.size(), 0);
    incoming_offsets_.assign(n + 1, 0);
    for (std::uint32_t sl : cross_slots_) ++incoming_offsets_[higher(sl) + 1];
    for (std::size_t i = 0; i < n; ++i) incoming_offsets_[i + 1] += incoming_offsets_[i];
    incoming_entries_.resize(cross_slots_.size());
    std::vector<std::uint32_t> fill(incoming_offsets_.begin(), incoming_offsets_.end() - 1);
    for (std::size_t c = 0; c < cross_slots_.size(); ++c) {
        const std::size_t sl = cross_slots_[c];
        const std::uint32_t m = higher(sl);
        incoming_entries_[fill[m]++] = m == inner_i_[sl] ? static_cast<std::int32_t>(c + 1) : -static_cast<std::int32_t>(c + 1);
    }
    plan_chunks_ = static_cast<int>(T);
}

void Simulation::measure_stiffness() {
    // Gershgorin row sums of M^{-1/2} K M^{-1/2} over the normal springs (simulation.hpp)
    const std::size_t n = particles.size();
    const auto& off = neighbors.offsets;
    const auto& ent = neighbors.entries;
    const std::vector<double>& m = particles.mass_kg;
    double worst = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double s = wall_stiffness_.size() == n ? wall_stiffness_[i] / m[i] : 0.0;
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::int32_t e = ent[k];
            const std::size_t pair = static_cast<std::size_t>(e > 0 ? e - 1 : -e - 1);
            const double kc = pair_stiffness_[pair];
            if (kc <= 0.0) continue;
            const std::uint32_t j = e > 0 ? neighbors.pj[pair] : neighbors.pi[pair];
            s += kc * (1.0 / m[i] + 1.0 / std::sqrt(m[i] * m[j]));
        }
        if (s > worst) {
            worst = s;
            at = i;
        }
    }
    StiffnessCheck& c = stiffness_check;
    c.last_omega_dt = std::sqrt(worst) * dt;
    c.last_step = step;
    ++c.samples;
    if (c.last_omega_dt > c.max_omega_dt) {
        c.max_omega_dt = c.last_omega_dt;
        c.max_at_time_s = time;
        c.max_at_step = step;
        c.max_particle_id = n ? particles.id[at] : 0;
    }
}

namespace {
/// The message for a contact that left the validity of the tabulated law (thrown after the force
/// loop: exceptions do not cross the OpenMP region).
std::string tabulated_law_error(const ContactResult& r, const PairCoefficients& c, const std::string& who, double rstar, double overlap) {
    const auto& law = *c.in.tabulated;
    if (r.law_error == ContactResult::LawError::above_table)
        return fmt::format("tabulated law '{}': contact {} (R* = {:.4g} m, overlap {:.4g} m) reached delta_bar = {:.4g}, above the table's "
                           "deepest state delta_max_bar = {:.4g} (table range [{:.4g}, {:.4g}]): extend the FEM path "
                           "(tabor fem, [path] delta_max_maugis) or use another law",
                           c.in.tabulated_law_file, who, rstar, overlap, r.law_error_value, law.delta_max(), law.delta_min(), law.delta_max());
    return fmt::format("tabulated law '{}': contact {} (R* = {:.4g} m, E* = {:.4g} Pa, w = {:.4g} J/m², z0 = {:.4g} m) has Tabor "
                       "parameter {:.4g}, but the table is for {:.4g} (allowed relative difference {:.3g}): a table serves one μ; "
                       "make one for this μ with tabor fem",
                       c.in.tabulated_law_file, who, rstar, c.e_star_pa, c.in.work_of_adhesion_j_m2, c.in.equilibrium_distance_m,
                       r.law_error_value, law.tabor_parameter(), c.in.tabulated_tabor_tolerance);
}
}  // namespace

void Simulation::compute_pair_forces() {
    // Forces are accumulated in place, each particle's pairs in ascending list order: the same
    // floating-point sums whatever the thread count (plan_force_chunks), and the same as a
    // per-pair scratch array with a CSR gather would give.
    const std::size_t np = neighbors.pair_count();
    const std::size_t ninner = inner_pairs_.size();
    Particles& p = particles;
    const double range = range_pp_;
    const double h = dt;
    std::size_t active = 0;
    const bool monitor = monitor_;
    if (monitor) pair_stiffness_.assign(np, 0.0);
    const int chunks = static_cast<long>(ninner) > kParallelMin ? thread_count() : 1;
    if (plan_chunks_ != chunks) plan_force_chunks(chunks);
    const bool sleeping = sleep.enabled;
    const bool skip_sleepers = sleeping && asleep_count_ > 0;
    const std::uint8_t* asleep = p.asleep.data();
    const bool defer_type_a = type_a_rolling == TypeARolling::static_kinetic;
    rolling_a_sum_.resize(p.size());

    // one pair's wrench; false (and its history reset) where it carries no force
    auto evaluate = [&](std::size_t sl, PairWrench& w) __attribute__((always_inline)) -> bool {
        const std::size_t k = inner_pairs_[sl];
        const std::uint32_t i = inner_i_[sl], j = inner_j_[sl];
        if (skip_sleepers && (asleep[i] & asleep[j])) return false;  // two sleepers: frozen (Sleep)
        const Vec3 dx = domain.min_image(p.x[i] - p.x[j]);
        const double ri = p.radius_m[i], rj = p.radius_m[j];
        const double dist2 = norm2(dx);
        const double reach = ri + rj + range;
        ContactState& hist = inner_history_[sl];
        if (dist2 >= reach * reach) {
            if (!is_blank(hist)) hist = ContactState{};  // (a blank history has sleep_active = 0)
            return false;
        }
        const double dist = std::sqrt(dist2);
        ContactInput q;
        q.overlap_m = ri + rj - dist;
        q.normal = dx / dist;
        q.r_star_m = ri * rj / (ri + rj);
        q.mass_i = p.mass_kg[i];
        q.mass_j = p.mass_kg[j];
        q.m_star_kg = q.mass_i * q.mass_j / (q.mass_i + q.mass_j);
        q.radius_i_m = ri;
        q.radius_j_m = rj;
        q.lever_i_m = ri - 0.5 * q.overlap_m;
        q.lever_j_m = rj - 0.5 * q.overlap_m;
        q.inertia_i = p.inertia_kg_m2[i];
        q.inertia_j = p.inertia_kg_m2[j];
        q.omega_i = omega_pred_[i];
        q.omega_j = omega_pred_[j];
        q.v_rel_contact = (v_pred_[i] + cross(omega_pred_[i], -q.lever_i_m * q.normal)) -
                          (v_pred_[j] + cross(omega_pred_[j], q.lever_j_m * q.normal));
        q.v_rel_increment = (p.v[i] + cross(p.omega[i], -q.lever_i_m * q.normal)) -
                            (p.v[j] + cross(p.omega[j], q.lever_j_m * q.normal));
        q.omega_rel_increment = p.omega[i] - p.omega[j];
        q.defer_type_a = defer_type_a;
        const PairCoefficients& c = table.pair(static_cast<std::size_t>(p.species[i]), static_cast<std::size_t>(p.species[j]));
        const ContactResult r = evaluate_contact(c, q, hist, h);
        if (r.law_error != ContactResult::LawError::none) {
#pragma omp critical(tabor_law_error)
            if (law_error_.empty())
                law_error_ = tabulated_law_error(r, c,
                                                 fmt::format("between particles {} and {} (species '{}' and '{}')", p.id[i], p.id[j],
                                                             species[static_cast<std::size_t>(p.species[i])].name,
                                                             species[static_cast<std::size_t>(p.species[j])].name),
                                                 q.r_star_m, q.overlap_m);
        }
        if (!r.active) {
            if (!hist.remembered && !is_blank(hist)) hist = ContactState{};
            if (sleeping) hist.sleep_active = 0;
            return false;
        }
        if (sleeping) hist.sleep_active = 1;
        if (monitor) pair_stiffness_[k] = r.normal_stiffness_n_m;
        w = {r.force_on_i, r.torque_i, r.torque_j, r.rolling_a_i, r.rolling_a_j};
        return true;
    };
    // (the type A sizes go the same way: S of each particle is the same sum for any thread count)
    auto add_to_i = [&](std::uint32_t i, const PairWrench& w) {
        p.force[i] += w.force_on_i;
        p.torque[i] += w.torque_i;
        rolling_a_sum_[i] += w.rolling_a_i;
    };
    auto add_to_j = [&](std::uint32_t j, const PairWrench& w) {
        p.force[j] -= w.force_on_i;
        p.torque[j] += w.torque_j;
        rolling_a_sum_[j] += w.rolling_a_j;
    };

    auto pair_pass = [&](std::size_t& counted) {
        const int team = chunks > 1 ? thread_count_in_team() : 1;
        const int first = chunks > 1 ? thread_id() : 0;
        // 1: the cross pairs of all chunks, shared out evenly (each writes only its own wrench and history)
#pragma omp for schedule(static)
        for (long cc = 0; cc < static_cast<long>(cross_slots_.size()); ++cc) {
            const std::size_t c = static_cast<std::size_t>(cc);
            cross_active_[c] = evaluate(cross_slots_[c], cross_wrench_[c]) ? 1 : 0;
            counted += cross_active_[c];
        }
        // 2: per chunk, its particles' gravity and incoming cross pairs (all lower in the list
        // than the chunk's own), then its own pairs in list order
        for (int u = first; u < chunks; u += team) {
            for (std::uint32_t i = chunk_particle_[u]; i < chunk_particle_[u + 1]; ++i) {
                // a clump member carries the body's mass: gravity goes onto the clump once (sum_clump_forces)
                p.force[i] = p.clump[i] < 0 ? p.mass_kg[i] * gravity : Vec3{};
                p.torque[i] = Vec3{};
                rolling_a_sum_[i] = 0.0;
                for (std::uint32_t e = incoming_offsets_[i]; e < incoming_offsets_[i + 1]; ++e) {
                    const std::int32_t ce = incoming_entries_[e];
                    const std::size_t c = static_cast<std::size_t>(ce > 0 ? ce - 1 : -ce - 1);
                    if (!cross_active_[c]) continue;
                    if (ce > 0) add_to_i(i, cross_wrench_[c]);
                    else add_to_j(i, cross_wrench_[c]);
                }
            }
            std::uint32_t c = chunk_cross_[u];
            const std::uint32_t c_end = chunk_cross_[u + 1];
            for (std::uint32_t sl = chunk_slot_[u]; sl < chunk_slot_[u + 1]; ++sl) {
                const std::uint32_t i = inner_i_[sl], j = inner_j_[sl];
                if (c < c_end && cross_slots_[c] == sl) {  // evaluated in 1: add it to the side in this chunk
                    if (cross_active_[c]) {
                        if (i < j) add_to_i(i, cross_wrench_[c]);
                        else add_to_j(j, cross_wrench_[c]);
                    }
                    ++c;
                    continue;
                }
                PairWrench w;
                if (!evaluate(sl, w)) continue;
                ++counted;
                add_to_i(i, w);
                add_to_j(j, w);
            }
        }
    };
    // No team of one: libgomp wakes even a lone thread through a futex system call at every
    // barrier (about ten a step, ~5 us each on a VM), more than a small system's whole step.
    // Outside a parallel region the orphaned worksharing loop runs every iteration itself.
    if (chunks > 1) {
#pragma omp parallel num_threads(chunks) reduction(+ : active)
        pair_pass(active);
    } else {
        pair_pass(active);
    }
    pair_contacts_ = active;
    if (!law_error_.empty()) throw std::runtime_error(std::exchange(law_error_, std::string{}));
}

void Simulation::compute_wall_forces() {
    const std::size_t n = particles.size();
    const std::size_t ng = geometries.size();
    for (auto& g : geometries) g->reset_load();
    if (ng == 0) {
        wall_contacts.clear();
        return;
    }
    // Locate each particle's previous wall contacts: the list of the last evaluation is in the
    // index order of then, which is today's unless particles were removed or sorted since.
    wall_old_.swap(wall_contacts);
    wall_offsets_.assign(n + 1, 0);
    {
        std::size_t o = 0;
        for (std::size_t i = 0; i < n; ++i) {
            wall_offsets_[i] = static_cast<std::uint32_t>(o);
            while (o < wall_old_.size() && wall_old_[o].particle_id == particles.id[i]) ++o;
        }
        wall_offsets_[n] = static_cast<std::uint32_t>(o);
        if (o != wall_old_.size()) locate_old_wall_contacts();
    }
    const int nt = static_cast<long>(n) > kParallelMin ? thread_count() : 1;
    wall_scratch_.resize(nt);
    geo_force_scratch_.resize(nt);
    geo_torque_scratch_.resize(nt);
    geo_lo_.resize(ng);
    geo_hi_.resize(ng);
    for (std::size_t g = 0; g < ng; ++g) geometries[g]->bounding_box(geo_lo_[g], geo_hi_[g]);
    const std::vector<Vec3>& lo = geo_lo_;
    const std::vector<Vec3>& hi = geo_hi_;
    const double range = range_pw_;
    const double h = dt;
    const bool monitor = monitor_;
    if (monitor) wall_stiffness_.assign(n, 0.0);
    const bool sleeping = sleep.enabled;
    if (sleeping) wall_touch_.assign(n, 0);
    const bool defer_type_a = type_a_rolling == TypeARolling::static_kinetic;
    auto wall_pass = [&] {
        const int t = thread_id();
        auto& out = wall_scratch_[t];
        auto& gf = geo_force_scratch_[t];
        auto& gt = geo_torque_scratch_[t];
        out.clear();
        gf.assign(ng, Vec3{});
        gt.assign(ng, Vec3{});
        // per-thread scratch that is neither reallocated each step nor shares a cache line with
        // another thread's (a vector of vectors would put both headers on one line)
        static thread_local std::vector<SurfaceContact> sc;
#pragma omp for schedule(static)
        for (long ii = 0; ii < static_cast<long>(n); ++ii) {
            const std::size_t i = static_cast<std::size_t>(ii);
            const Vec3 x = particles.x[i];
            const double ri = particles.radius_m[i];
            const double cutoff = ri + range;
            const std::int32_t sp = particles.species[i];
            for (std::size_t g = 0; g < ng; ++g) {
                if (x.x < lo[g].x - cutoff || x.y < lo[g].y - cutoff || x.z < lo[g].z - cutoff ||
                    x.x > hi[g].x + cutoff || x.y > hi[g].y + cutoff || x.z > hi[g].z + cutoff)
                    continue;
                sc.clear();
                geometries[g]->contacts(x, cutoff, sc);
                const PairCoefficients& c = table.wall(static_cast<std::size_t>(sp), g);
                for (const SurfaceContact& s : sc) {
                    WallContact wc;
                    wc.particle_id = particles.id[i];
                    wc.geometry = static_cast<std::int32_t>(g);
                    wc.element = s.element;
                    for (std::uint32_t o = wall_offsets_[i]; o < wall_offsets_[i + 1]; ++o)
                        if (wall_old_[o].geometry == wc.geometry && wall_old_[o].element == wc.element) {
                            wc.state = wall_old_[o].state;
                            break;
                        }
                    ContactInput q;
                    q.overlap_m = ri - s.distance;
                    q.normal = s.normal;
                    q.r_star_m = ri;
                    q.mass_i = particles.mass_kg[i];
                    q.mass_j = kInf;
                    q.m_star_kg = q.mass_i;
                    q.radius_i_m = ri;
                    q.radius_j_m = kInf;
                    q.lever_i_m = s.distance;
                    q.lever_j_m = 0.0;
                    q.inertia_i = particles.inertia_kg_m2[i];
                    q.inertia_j = kInf;
                    q.omega_i = omega_pred_[i];
                    q.omega_j = geometries[g]->angular_velocity();
                    const Vec3 vw = geometries[g]->velocity_at(s.point);
                    q.v_rel_contact = v_pred_[i] + cross(omega_pred_[i], -s.distance * s.normal) - vw;
                    q.v_rel_increment = particles.v[i] + cross(particles.omega[i], -s.distance * s.normal) - vw;
                    q.omega_rel_increment = particles.omega[i] - q.omega_j;
                    q.defer_type_a = defer_type_a;
                    const ContactResult r = evaluate_contact(c, q, wc.state, h);
                    if (r.law_error != ContactResult::LawError::none) {
#pragma omp critical(tabor_law_error)
                        if (law_error_.empty())
                            law_error_ = tabulated_law_error(r, c,
                                                             fmt::format("of particle {} (species '{}') with geometry '{}'", particles.id[i],
                                                                         species[static_cast<std::size_t>(sp)].name, geometries[g]->name()),
                                                             q.r_star_m, q.overlap_m);
                    }
                    if (!r.active) {
                        if (wc.state.remembered) out.push_back(wc);  // no force, but the record is kept
                        continue;
                    }
                    particles.force[i] += r.force_on_i;
                    particles.torque[i] += r.torque_i;
                    rolling_a_sum_[i] += r.rolling_a_i;  // after its pairs, walls and elements in order (one thread per particle)
                    if (sleeping) wall_touch_[i] |= (norm2(vw) > 0.0 || norm2(q.omega_j) > 0.0) ? 3 : 1;  // 2: a moving wall
                    if (monitor) wall_stiffness_[i] += r.normal_stiffness_n_m;
                    gf[g] -= r.force_on_i;
                    gt[g] += cross(s.point - geometries[g]->position(), -r.force_on_i);
                    out.push_back(wc);
                }
            }
        }
    };
    if (nt > 1) {  // no team of one (see compute_pair_forces)
#pragma omp parallel num_threads(nt)
        wall_pass();
    } else {
        wall_pass();
    }
    wall_contacts.clear();
    for (int t = 0; t < nt; ++t) {
        wall_contacts.insert(wall_contacts.end(), wall_scratch_[t].begin(), wall_scratch_[t].end());
        for (std::size_t g = 0; g < ng; ++g) geometries[g]->add_wrench(geo_force_scratch_[t][g], geo_torque_scratch_[t][g]);
    }
    if (!law_error_.empty()) throw std::runtime_error(std::exchange(law_error_, std::string{}));
}

void Simulation::apply_type_a_rolling() {
    // Type A rolling resistance as a static/kinetic friction of each free sphere's spin
    // (contact::type_a_rolling_torque; Simulation::TypeARolling). At this point p.torque holds
    // every other torque of the step (pairs and walls: T_other) and p.omega the half-step spin
    // ω_{n+1/2}; rolling_a_sum_ the sum S of the contacts' μ_r N R. A sleeper (ω = 0) gets the
    // static part, so that a complete torque sum is there if it wakes with the half kick it missed.
    // Clump members are left to sum_clump_forces: the clump is the body that spins.
    if (type_a_rolling != TypeARolling::static_kinetic) return;
    Particles& p = particles;
    const std::size_t n = p.size();
    if (rolling_a_sum_.size() != n) return;  // no force loop has run over these particles
    const double h = dt;
    parallel_each(static_cast<long>(n), [&](long ii) {
        const std::size_t i = static_cast<std::size_t>(ii);
        const double s = rolling_a_sum_[i];
        if (!(s > 0.0) || p.clump[i] >= 0) return;
        p.torque[i] += contact::type_a_rolling_torque(s, p.inertia_kg_m2[i], p.omega[i], h, p.torque[i]);
    });
}

void Simulation::locate_old_wall_contacts() {
    // The slow path of compute_wall_forces: reorder wall_old_ into today's index order (a stable
    // counting sort by the index of its particle id; records of particles gone are dropped) and
    // set wall_offsets_.
    const std::size_t n = particles.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_id(n);
    for (std::size_t i = 0; i < n; ++i) by_id[i] = {particles.id[i], static_cast<std::uint32_t>(i)};
    std::sort(by_id.begin(), by_id.end());
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> at(wall_old_.size(), none);
    wall_offsets_.assign(n + 1, 0);
    for (std::size_t o = 0; o < wall_old_.size(); ++o) {
        const auto it = std::lower_bound(by_id.begin(), by_id.end(), std::make_pair(wall_old_[o].particle_id, std::uint32_t{0}));
        if (it == by_id.end() || it->first != wall_old_[o].particle_id) continue;
        at[o] = it->second;
        ++wall_offsets_[it->second + 1];
    }
    for (std::size_t i = 0; i < n; ++i) wall_offsets_[i + 1] += wall_offsets_[i];
    std::vector<WallContact> sorted(wall_offsets_[n]);
    std::vector<std::uint32_t> fill(wall_offsets_.begin(), wall_offsets_.end() - 1);
    for (std::size_t o = 0; o < wall_old_.size(); ++o)
        if (at[o] != none) sorted[fill[at[o]]++] = wall_old_[o];
    wall_old_.swap(sorted);
}

}  // namespace tabor::dem
