// Tabor DEM — the simulation state and one velocity-Verlet step.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tabor/dem/clump.hpp"
#include "tabor/dem/contact_force.hpp"
#include "tabor/dem/domain.hpp"
#include "tabor/dem/geometry.hpp"
#include "tabor/dem/interaction.hpp"
#include "tabor/dem/neighbor_list.hpp"
#include "tabor/dem/particles.hpp"
#include "tabor/dem/size_distribution.hpp"

namespace tabor {
class BinaryWriter;
class BinaryReader;
}  // namespace tabor

namespace tabor::dem {

/// A particle species: a material, a size distribution and a shape. For a clump shape the size
/// distribution is that of the volume-equivalent diameter.
struct Species {
    std::string name;
    Material material;
    SizeDistribution size = SizeDistribution::mono(1e-4);
    ClumpShape shape{};  ///< no members: a plain sphere
};

/// A rigid clump of member spheres (clump.hpp), integrated as one body: translation by velocity
/// Verlet, rotation by NO_SQUISH [MI02] with the body-frame angular momentum. Trivially copyable
/// (checkpoints write it byte for byte).
struct Clump {
    std::uint64_t id = 0;        ///< the id of its first member sphere
    std::int32_t species = 0;
    std::uint32_t first = 0;     ///< index of the first member in Particles (members are contiguous)
    std::uint32_t count = 0;
    double diameter_m = 0.0;     ///< volume-equivalent diameter
    double mass_kg = 0.0;
    std::array<double, 3> inertia_kg_m2{};  ///< principal moments, ascending (body axes 1, 2, 3)
    Vec3 x{};                    ///< centre of mass
    Vec3 v{};
    Quat q{};                    ///< orientation: body (principal) frame → lab
    Vec3 angular_momentum_body{};  ///< L in the body frame (kg m²/s)
    Vec3 force{}, torque{};      ///< total on the body (lab frame; torque about the centre of mass)

    Vec3 angular_velocity() const { return lab_angular_velocity(q, angular_momentum_body, inertia_kg_m2); }
};

/// A particle–wall contact with its history. The list is kept in particle (index) order.
struct WallContact {
    std::uint64_t particle_id = 0;
    std::int32_t geometry = 0;
    std::int32_t element = 0;
    ContactState state{};
};

/// What went wrong when a run must stop: which particle, where, touching what.
struct Diagnosis {
    std::string message;
    std::uint64_t particle_id = 0;
};

class Simulation {
public:
    // ---- set-up (filled by the scenario reader or by tests), then call initialize() -------
    Domain domain;
    std::vector<Species> species;
    InteractionTable table;  ///< built by initialize() if empty; stages may change entries
    std::vector<std::unique_ptr<Geometry>> geometries;
    Vec3 gravity{};
    double dt = 0.0;                 ///< time step (s); 0 → timestep_fraction × Rayleigh step
    double timestep_fraction = 0.2;  ///< of the Rayleigh step of the smallest particle
    double skin_m = 0.0;             ///< Verlet skin; 0 → 0.2 × largest radius
    /// How the type A rolling torques −μ_r N_k R_i ω̂_i of a body's contacts are applied
    /// (run.type_a_rolling; kept in checkpoints):
    ///  static_kinetic (default): as a static/kinetic friction of the body's spin. The force loop
    ///    sums the sizes S_i = Σ_k μ_r N_k R_i per particle in its deterministic order; after the
    ///    pair and wall forces, contact::type_a_rolling_torque(S_i, I, ω_{n+1/2}, Δt, T_other)
    ///    stops the spin within the step if S_i can (stick), else applies S_i along the stopping
    ///    torque (roll; −S_i ω̂ once I|ω|/Δt ≫ |T_other|). A clump is one body: S is summed over
    ///    all its members' contacts and the rule acts on the clump's lab angular momentum and
    ///    total torque (sum_clump_forces).
    ///  per_contact_cap: each contact capped at I|ω|/Δt in the contact law, as EDEM does. A
    ///    numerical artefact, kept for comparison: below the threshold its torque is the viscous
    ///    I ω/Δt, so a body under a driving torque T < S does not stick but rolls on at
    ///    ω ≈ T Δt/I, a creep proportional to the time step (tests/dem/test_rolling.cpp).
    enum class TypeARolling : std::uint8_t { static_kinetic, per_contact_cap };
    TypeARolling type_a_rolling = TypeARolling::static_kinetic;
    /// Sort the particle arrays in space at every neighbour-list build: bodies (a free sphere, or a
    /// clump's contiguous members) in the Z-order (Morton) of cells one largest diameter wide,
    /// ties in their previous order. Neighbours then lie close in memory, which the force loop's
    /// gathers need once the particles have mixed (a factory's fill, a flowing heap) or no longer
    /// fit in the caches. Changes no physics: histories are keyed by id and every pair's law sees
    /// the same inputs; a particle's force sum runs over its contacts in another order, so results
    /// differ from an unsorted run in the last bits (while 1 and 2 threads agree bitwise, sorted or
    /// not). Deterministic (a restarted run continues bitwise identically). Particle indices change
    /// at each build: hold ids.
    bool spatial_sort = false;

    /// Stiffness time-step check. The Rayleigh step bounds the time step by the elastic wave speed
    /// of the material (E, ν, ρ). It bounds the contact springs only while their stiffness scales
    /// with E at small overlaps; it does not bound laws whose stiffness is an input of its own
    /// (EEPA's k1, k2 = k1/(1 − λ_p)), nor Hertz-type springs at large overlap in a dense,
    /// highly coordinated packing (k = 2E*a grows as √δ). Every `interval_steps` steps the check
    /// bounds the largest natural frequency of the normal contact springs by Gershgorin's theorem
    /// on M^{-1/2} K M^{-1/2}: for particle i with contact tangent stiffnesses k_c (partner j, or a
    /// wall of infinite mass),
    ///     ω_i² ≤ Σ_c k_c (1/m_i + 1/√(m_i m_j))      (wall: k_c/m_i),
    /// and records ω_max Δt = max_i ω_i Δt. Velocity Verlet is stable for a linear undamped
    /// oscillator iff ωΔt < 2, and damping lowers that bound: 2(√(1+ζ²) − ζ) for damping ratio ζ
    /// (1.62 at e = 0.5). The bound is ≥ the true ω_max (exact for one contact between two free
    /// bodies). It covers the normal springs only: the tangential spring 8G*a scales with the
    /// material's G as the Rayleigh step does. Clump members count with their body's mass (a lower
    /// bound for the body's true row sum).
    /// Runs warn (and --strict runs stop) once the bound exceeds this: half the undamped Verlet
    /// limit, 0.62 of the limit at e = 0.5; a single contact at δ/R* = 1e-3 sits at ωΔt ≈ 0.13
    /// at 20 % of the Rayleigh step (the verified fraction), ≈ 0.3 with six such contacts.
    static constexpr double kStiffnessWarnAbove = 1.0;
    struct StiffnessCheck {
        std::uint64_t interval_steps = 50;  ///< 0: off
        double abort_above = 0.0;           ///< > 0: advance() stops with a diagnosis when ω_max Δt exceeds it
        // measured (over the whole run; kept in checkpoints)
        double max_omega_dt = 0.0;          ///< the largest bound seen
        double max_at_time_s = 0.0;
        std::uint64_t max_at_step = 0;
        std::uint64_t max_particle_id = 0;
        double last_omega_dt = 0.0;         ///< the bound at the latest check
        std::uint64_t last_step = 0;
        std::uint64_t samples = 0;
    } stiffness_check;

    /// Sleeping settled particles: an ACCELERATOR, OFF by default (run.sleep). A free sphere falls
    /// asleep once its speed |v| + |ω| r stayed below `speed_m_s` for `after_s` without a break
    /// while it touched a particle or a wall, or once it sat exactly at rest (v = ω = F = τ = 0:
    /// the skip then leaves it bitwise as integration would). Staying that slow for the window
    /// bounds its mean acceleration by 2 speed_m_s / after_s; under gravity g a free particle
    /// cannot pass when g after_s > 2 speed_m_s (defaults: 4.9e-4 > 2e-4 m/s). There is no force
    /// criterion: a particle at rest in a bed still vibrates in its contacts (acceleration ω_c v
    /// at the contact frequency ω_c), and type A rolling resistance with the per-contact cap chatters
    /// at rest (TypeARolling).
    /// Asleep it keeps its position with v = ω = 0 and is not integrated; the pairs of two
    /// sleepers are not evaluated (their histories and contact status stay as they were); a pair
    /// with one sleeper, and every wall contact, are evaluated as usual (so wall loads stay
    /// complete), the sleeper acting as a fixed body. It wakes when a particle faster than
    /// `speed_m_s` or a moving geometry touches it: if it had frozen sleeper pairs its force and
    /// torque are zeroed (a body at rest is in equilibrium, and the sum lacked them), otherwise
    /// the sum is complete and it gets the half kick it missed (so a particle that slept exactly
    /// at rest goes on bitwise as without sleeping: tests/dem/test_sleep.cpp); and
    /// everybody wakes at compute_forces() (a stage start, positions set from outside) and
    /// remove_particles(). Clump members never sleep. What it costs in physics: motion slower
    /// than speed_m_s of a particle whose neighbours are all that slow stops (creep), and a
    /// sleeper's contact forces with other sleepers are frozen. Validation: docs/performance.md.
    struct Sleep {
        bool enabled = false;
        double speed_m_s = 1e-4;
        double after_s = 5e-5;
    } sleep;
    /// Particles asleep now (0 when sleep is off).
    std::size_t asleep_count() const { return asleep_count_; }
    /// Particle-steps skipped so far by sleeping (in this process).
    double asleep_particle_steps() const { return asleep_particle_steps_; }
    /// Wake every sleeper (force and torque zeroed).
    void wake_all();

    // ---- state -------------------------------------------------------------------------------
    Particles particles;
    double time = 0.0;
    std::uint64_t step = 0;
    std::uint64_t next_id = 0;
    /// The neighbour list. While the force loop runs, the histories of the inner pairs live in a
    /// compact copy (Simulation::inner_history_), so `neighbors.history` may be behind: read it
    /// through neighbor_list(), which writes them back first.
    NeighborList neighbors;
    std::vector<WallContact> wall_contacts;
    std::vector<Clump> clumps;

    /// Compute the time step, skin and ranges, build the neighbour list, evaluate the forces.
    /// Call once after set-up (and after restoring a checkpoint, with `recompute_forces = false`).
    void initialize(bool recompute_forces = true);

    /// Smallest Rayleigh time step over the species (at their smallest diameter; for a clump
    /// species, of its smallest member sphere at the smallest volume-equivalent diameter).
    double rayleigh_time_step() const;
    /// Largest particle radius any species can produce.
    double max_radius() const;

    /// Append a particle; returns its id. The neighbour list is rebuilt before the next force evaluation.
    std::uint64_t add_particle(int species_index, double radius_m, const Vec3& x, const Vec3& v = {});
    /// Append a rigid clump of species `species_index` (whose shape must be a clump) with
    /// volume-equivalent diameter d, centre of mass x, orientation q, velocity v and lab angular
    /// velocity omega; its members become particles. Returns the clump's index in `clumps`.
    std::size_t add_clump(int species_index, double diameter_m, const Vec3& x, const Quat& q, const Vec3& v = {},
                          const Vec3& omega = {});
    /// Remove particles where keep[i] == 0 (order preserved). Removing one member of a clump
    /// removes the whole clump.
    void remove_particles(const std::vector<char>& keep);

    /// One velocity-Verlet step (translation and rotation). Returns a diagnosis if the state became
    /// non-finite or a particle left the domain; the state is then that of the failed step.
    std::optional<Diagnosis> advance();

    /// Evaluate all forces and torques at the current positions (updates contact histories).
    void compute_forces();
    /// Force the neighbour list to be rebuilt before the next force evaluation.
    void invalidate_neighbors() { dirty_ = true; }

    // ---- observables ---------------------------------------------------------------------------
    // (free spheres, plus each clump once as a body: ½ M V² and Σ_k L_k²/(2 I_k))
    double kinetic_energy() const;  ///< translational + rotational (J)
    double translational_kinetic_energy() const;  ///< Σ ½ m v² (J)
    double rotational_kinetic_energy() const;     ///< Σ ½ I ω² (J)
    double max_speed() const;       ///< m/s
    /// The q-quantile of the particle speeds |v| (m/s), 0 < q ≤ 1: the smallest speed that at least
    /// a fraction q of the particles do not exceed, i.e. the ⌈q n⌉-th smallest (q = 1: max_speed).
    /// Clump members count as particles, as in max_speed. 0 without particles. O(n) (nth_element).
    double speed_quantile(double q) const;
    std::size_t pair_contacts() const { return pair_contacts_; }
    /// Pairs the force loop visits (the inner pairs); it runs on several threads above kParallelMin.
    std::size_t inner_pair_count() const { return inner_pairs_.size(); }
    /// Below this many inner pairs (or particles) a loop runs on one thread (simulation.cpp).
    static constexpr long kParallelMin = 512;
    /// Wall contacts that act (records kept without force, ContactState::remembered, not counted).
    std::size_t wall_contact_count() const {
        std::size_t k = 0;
        for (const WallContact& w : wall_contacts) k += w.state.remembered ? 0u : 1u;
        return k;
    }
    /// Neighbour-list builds at which the spatial sort changed the index order (in this process:
    /// not kept in checkpoints).
    std::size_t spatial_sorts() const { return spatial_sorts_; }
    double interaction_range_pp() const { return range_pp_; }
    double interaction_range_pw() const { return range_pw_; }
    /// Full check of every particle (finite state, inside the domain).
    std::optional<Diagnosis> check_state() const;

    /// Recompute the interaction ranges after the table changed (a stage switched a law).
    void refresh_interaction_ranges();
    /// Forget what contact histories cache from the table (the JKR δ_c and Newton start), after a
    /// stage changed it: a cached δ_c belongs to the old work of adhesion.
    void invalidate_contact_law_caches();

    /// Write / read the complete dynamic state (particles, histories, neighbour list, geometries,
    /// interaction table, clock) so that a restarted run continues bitwise identically.
    /// load_state reads in place: when it throws (CheckpointError: another layout, truncated file)
    /// the simulation is left partly overwritten and must be discarded, not run or saved.
    void save_state(BinaryWriter& w) const;

    /// The neighbour list with every contact history current (the inner pairs' compact copies
    /// written back first).
    const NeighborList& neighbor_list() {
        store_inner_histories();
        return neighbors;
    }
    void load_state(BinaryReader& r);

private:
    void validate_loaded_state();
    void ensure_neighbors();
    void sort_spatially();
    void locate_old_wall_contacts();
    void build_inner_pairs();
    void store_inner_histories();
    void write_inner_histories(std::vector<ContactState>& list_history) const;  ///< inner_history_ into a list-indexed array
    bool inner_pairs_stale() const;
    void sum_clump_forces();
    void kick_drift_clumps();
    void kick_clumps();
    void compute_forces_at(bool predicted);
    void plan_force_chunks(int chunks);
    void compute_pair_forces();
    void compute_wall_forces();
    std::string describe_contacts(std::size_t i) const;
    void measure_stiffness();
    void update_sleep();

    bool dirty_ = true;
    bool initialized_ = false;
    double range_pp_ = 0.0, range_pw_ = 0.0;
    std::string law_error_;  ///< first tabulated-law error of a force evaluation (thrown after the loop)
    std::size_t pair_contacts_ = 0;
    std::size_t spatial_sorts_ = 0;
    std::size_t asleep_count_ = 0;
    double asleep_particle_steps_ = 0.0;
    std::vector<std::uint8_t> wake_;        ///< per particle: touched by a mover this step (sleep)
    std::vector<std::uint8_t> touching_;    ///< per particle: 1 if a pair touched it this step (sleep)
    std::vector<std::uint8_t> wall_touch_;  ///< per particle: 1 a wall touched it, 3 a moving one (sleep)
    // scratch (kept between steps: no allocation in the step loop once sizes settle)
    /// force and the torques on i and j of one pair (i = the pair's i, the lower id)
    struct PairWrench {
        Vec3 force_on_i, torque_i, torque_j;
        double rolling_a_i = 0.0, rolling_a_j = 0.0;  ///< type A sizes (ContactResult::rolling_a_i/j)
    };
    /// per particle: S = Σ of its contacts' type A rolling torque sizes μ_r N R (N m), summed in
    /// the force loop's order (static_kinetic only; apply_type_a_rolling, sum_clump_forces)
    std::vector<double> rolling_a_sum_;
    void apply_type_a_rolling();
    /// Inner pairs: the neighbour pairs (indices into the list) whose surfaces were closer than
    /// range + inner skin at inner_x_ref_. Until some particle has moved more than half the inner
    /// skin from there, no other pair can come within range, so the force loop visits only these;
    /// the others keep no history and no force, as the loop would have left them. Remade after
    /// every neighbour-list build; derived state, not in checkpoints. The inner skin is chosen at
    /// each remake so that the fastest particle needs kInnerSkinSteps steps to cross half of it,
    /// within [kInnerSkinMin, kInnerSkinMax] × the list's skin (a bed at rest: the minimum).
    static constexpr double kInnerSkinMin = 0.01, kInnerSkinMax = 0.1;
    static constexpr double kInnerSkinSteps = 100.0;
    std::vector<std::uint32_t> inner_pairs_;
    std::vector<std::uint32_t> inner_i_, inner_j_;  ///< per inner pair: the list's pi and pj (a copy, read in order)
    /// Per inner pair: its contact history, copied in by build_inner_pairs and written back to
    /// neighbors.history by store_inner_histories (before any list build, inner remake, checkpoint
    /// or neighbor_list()). The force loop streams this array instead of picking ~1 in 4 entries
    /// out of the list's (88 B each, 9.3 list pairs per particle in a settled bed).
    std::vector<ContactState> inner_history_;
    bool inner_history_live_ = false;  ///< inner_history_ is the current state of the inner pairs
    /// How the force loop splits the inner pairs over T chunks (plan_force_chunks). Chunk u owns
    /// the particles [chunk_particle_[u], chunk_particle_[u+1]) and the inner pairs whose lower
    /// index lies there (slots [chunk_slot_[u], chunk_slot_[u+1]); the list is ordered by lower
    /// index). A pair whose higher index lies in a later chunk is a cross pair: its wrench is
    /// evaluated first and kept (cross_wrench_), and the later chunk adds it before its own
    /// pairs. Every particle thus receives its pair forces in ascending list order, the same
    /// sums for any T (1 thread: no cross pairs, every force is accumulated directly).
    int plan_chunks_ = 0;  ///< T of the current plan (0: to be made)
    std::vector<std::uint32_t> chunk_slot_, chunk_particle_, chunk_cross_;
    std::vector<std::uint32_t> cross_slots_;   ///< inner slots of the cross pairs, ascending
    std::vector<PairWrench> cross_wrench_;
    std::vector<std::uint8_t> cross_active_;   ///< per cross pair: 1 if it carried a force this evaluation
    /// per particle, the cross pairs in which it is the higher index (CSR, ascending): cross index
    /// + 1, negated where the particle is the pair's j
    std::vector<std::uint32_t> incoming_offsets_;
    std::vector<std::int32_t> incoming_entries_;
    std::vector<Vec3> inner_x_ref_;
    /// advance's drift checks the inner-skin displacement on the way (free spheres only):
    /// the answer holds for the step it was taken at, until anything else moves a particle
    static constexpr std::uint64_t kNoStep = ~std::uint64_t{0};
    std::uint64_t drift_checked_step_ = kNoStep;
    bool drift_moved_ = true;
    double inner_skin_m_ = 0.0;
    bool inner_dirty_ = true;
    bool list_safe_while_inner_valid_ = false;  ///< the neighbour list's check cannot fire before the inner pairs' (build_inner_pairs)
    bool monitor_ = false;                 ///< this force evaluation feeds the stiffness check
    std::vector<double> pair_stiffness_;   ///< per neighbour pair: normal tangent stiffness (N/m)
    std::vector<double> wall_stiffness_;   ///< per particle: Σ of its wall contacts' stiffness (N/m)
    std::vector<Vec3> v_pred_, omega_pred_;  ///< velocities predicted at the force time (damping)
    std::vector<std::vector<WallContact>> wall_scratch_;
    std::vector<std::vector<Vec3>> geo_force_scratch_, geo_torque_scratch_;
    std::vector<Vec3> geo_lo_, geo_hi_;
    std::vector<std::uint32_t> wall_offsets_;
    std::vector<WallContact> wall_old_;
};

/// Per-particle weight of its sphere volume in a solid-volume sum: 1 for a free sphere; for a clump
/// member, (clump volume π d³/6) / (Σ of its members' sphere volumes), so that Σ_i w_i (4/3)π r_i³
/// counts each clump's union volume once (the members overlap). Used by the uniaxial porosity and
/// the spreading packing fraction; within one clump the overlap is spread evenly over the members.
std::vector<double> solid_volume_weights(const Simulation& sim);

/// Σ_i w_i (4/3)π r_i³ with the weights above: the solid volume of all bodies (m³).
double solid_volume_m3(const Simulation& sim);

}  // namespace tabor::dem
