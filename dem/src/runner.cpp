// Executing a scenario: stages, outputs, checkpoints, restart, signals.
#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tabor/core/binary_io.hpp"
#include "tabor/core/files.hpp"
#include "tabor/core/config.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/core/stderr_log.hpp"
#include "tabor/dem/verified_range.hpp"
#include "tabor/dem/vtk_output.hpp"

namespace tabor::dem {

namespace {

constexpr const char* kCheckpointFormat = "tabor-dem-checkpoint";
constexpr std::uint64_t kCheckpointVersion = 11;  ///< 2: plastic laws' parameters; 3: ContactState gained the JKR Newton start and δ_c; 4: clumps section; 5: ContactState.remembered (Thornton–Ning); 6: the tabulated law in the interaction table; 7: stiffness_check section; 8: sleep section, ContactState.sleep_active (was padding); 9: Interaction.slip_rule; 10: Simulation::type_a_rolling (clock section); 11: the spatial-sort count (clock section)
// Contact histories are written byte for byte: a change of their layout must bump the version.
static_assert(sizeof(ContactState) == 88, "ContactState changed: bump kCheckpointVersion and update this size");

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

/// Everything of the run besides the simulation itself that a checkpoint must carry.
struct RunnerState {
    std::uint64_t stage = 0;
    bool stage_started = false;
    double stage_start_time = 0.0;
    std::uint64_t stage_start_step = 0;
    std::vector<StageRecord> records;
    std::vector<std::vector<double>> rows;  // time series
    std::vector<PvdSeries::Entry> vtk_entries;
    std::uint64_t vtk_index = 0;
    std::mt19937_64 rng;
};

std::uint64_t every_steps(double interval_s, double dt, std::uint64_t fallback) {
    if (interval_s <= 0.0) return fallback;
    // An interval longer than any run (e.g. 1e300 s) means "never": llround is undefined past 2^63.
    const double n = std::round(interval_s / dt);
    if (!(n < 9.2e18)) return std::numeric_limits<std::uint64_t>::max();
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(n));
}

std::vector<std::string> timeseries_columns(const Simulation& sim) {
    std::vector<std::string> c = {"time_s", "step", "stage", "particles", "kinetic_energy_j", "translational_kinetic_energy_j", "max_speed_m_s", "pair_contacts",
                                  "wall_contacts"};
    for (const auto& g : sim.geometries)
        for (const char* k : {"force_x_n", "force_y_n", "force_z_n", "torque_x_nm", "torque_y_nm", "torque_z_nm", "position_x_m",
                              "position_y_m", "position_z_m"})
            c.push_back(g->name() + "_" + k);
    if (sim.sleep.enabled) c.push_back("asleep");  // (last: the geometry columns keep their indices)
    return c;
}

std::vector<double> timeseries_row(const Simulation& sim, std::uint64_t stage) {
    std::vector<double> r = {sim.time,
                             static_cast<double>(sim.step),
                             static_cast<double>(stage),
                             static_cast<double>(sim.particles.size()),
                             sim.kinetic_energy(),
                             sim.translational_kinetic_energy(),
                             sim.max_speed(),
                             static_cast<double>(sim.pair_contacts()),
                             static_cast<double>(sim.wall_contact_count())};
    for (const auto& g : sim.geometries) {
        const Vec3 f = g->force(), m = g->torque(), x = g->position();
        for (double v : {f.x, f.y, f.z, m.x, m.y, m.z, x.x, x.y, x.z}) r.push_back(v);
    }
    if (sim.sleep.enabled) r.push_back(static_cast<double>(sim.asleep_count()));
    return r;
}

std::string csv_line(const std::vector<double>& r) {
    std::string s;
    for (std::size_t k = 0; k < r.size(); ++k) {
        if (k) s.push_back(',');
        s.append(fmt::format("{:.17g}", r[k]));
    }
    s.push_back('\n');
    return s;
}

std::string csv_header(const Simulation& sim) {
    std::string s;
    const auto cols = timeseries_columns(sim);
    for (std::size_t k = 0; k < cols.size(); ++k) {
        if (k) s.push_back(',');
        s.append(cols[k]);
    }
    s.push_back('\n');
    return s;
}

void write_checkpoint(const std::filesystem::path& path, const Scenario& sc, const RunnerState& st) {
    BinaryWriter w;
    w.begin_section("meta");
    w.write(fnv1a64(std::as_bytes(std::span(sc.effective_config.data(), sc.effective_config.size()))));
    w.write(sc.name);
    w.end_section();
    w.begin_section("runner");
    w.write(st.stage);
    w.write(static_cast<std::uint64_t>(st.stage_started));
    w.write(st.stage_start_time);
    w.write(st.stage_start_step);
    w.write(static_cast<std::uint64_t>(st.records.size()));
    for (const StageRecord& r : st.records) {
        w.write(r.name); w.write(r.end_reason); w.write(r.start_time_s); w.write(r.end_time_s); w.write(r.start_step); w.write(r.end_step);
    }
    const std::uint64_t ncol = st.rows.empty() ? 0 : st.rows.front().size();
    w.write(ncol);
    std::vector<double> flat;
    flat.reserve(st.rows.size() * ncol);
    for (const auto& r : st.rows) flat.insert(flat.end(), r.begin(), r.end());
    w.write_vector(flat);
    w.write(static_cast<std::uint64_t>(st.vtk_entries.size()));
    for (const auto& e : st.vtk_entries) { w.write(e.time); w.write(e.file); }
    w.write(st.vtk_index);
    std::ostringstream rng;
    rng << st.rng;
    w.write(rng.str());
    w.end_section();
    w.begin_section("factories");
    w.write(static_cast<std::uint64_t>(sc.factories.size()));
    for (const Factory& f : sc.factories) {
        w.write(f.created); w.write(f.created_mass_kg); w.write(f.owed); w.write(f.pending_diameter_m); w.write(static_cast<std::uint64_t>(f.done));
    }
    w.end_section();
    w.begin_section("simulation");
    sc.sim.save_state(w);
    w.end_section();
    w.save(path, kCheckpointFormat, kCheckpointVersion);
}

void read_checkpoint(const std::filesystem::path& path, Scenario& sc, RunnerState& st) {
    BinaryReader r = BinaryReader::load(path, kCheckpointFormat, kCheckpointVersion);
    r.expect_section("meta");
    const std::uint64_t hash = r.read<std::uint64_t>();
    const std::string name = r.read<std::string>();
    r.end_section();
    if (hash != fnv1a64(std::as_bytes(std::span(sc.effective_config.data(), sc.effective_config.size()))))
        throw CheckpointError(fmt::format("checkpoint {}: written by a run of different input (scenario '{}'); restart with the "
                                          "same file and the same --set options",
                                          path.string(), name));
    r.expect_section("runner");
    // every count and index is checked against the input before it is used (or allocated)
    auto bad = [&](const std::string& what) { throw CheckpointError("checkpoint " + path.string() + ": " + what); };
    st.stage = r.read<std::uint64_t>();
    st.stage_started = r.read<std::uint64_t>() != 0;
    st.stage_start_time = r.read<double>();
    st.stage_start_step = r.read<std::uint64_t>();
    if (st.stage > sc.stages.size() || (st.stage_started && st.stage == sc.stages.size()))
        bad(fmt::format("stage {} (started: {}), the input has {} stages", st.stage, st.stage_started, sc.stages.size()));
    if (!std::isfinite(st.stage_start_time)) bad("non-finite stage start time");
    const std::uint64_t nrec = r.read<std::uint64_t>();
    if (nrec != st.stage) bad(fmt::format("{} stage records for stage {}", nrec, st.stage));
    st.records.resize(nrec);
    for (StageRecord& rec : st.records) {
        rec.name = r.read<std::string>(); rec.end_reason = r.read<std::string>(); rec.start_time_s = r.read<double>();
        rec.end_time_s = r.read<double>(); rec.start_step = r.read<std::uint64_t>(); rec.end_step = r.read<std::uint64_t>();
        if (rec.end_step < rec.start_step) bad("a stage record ends before it starts");
    }
    const std::uint64_t ncol = r.read<std::uint64_t>();
    const auto flat = r.read_vector<double>();
    const std::size_t columns = timeseries_columns(sc.sim).size();
    if ((ncol != columns && !(ncol == 0 && flat.empty())) || (ncol && flat.size() % ncol != 0))
        bad(fmt::format("time series of {} values in rows of {}, the input gives rows of {}", flat.size(), ncol, columns));
    st.rows.clear();
    for (std::size_t k = 0; ncol && k < flat.size(); k += ncol) st.rows.emplace_back(flat.begin() + static_cast<long>(k), flat.begin() + static_cast<long>(k + ncol));
    if (st.stage_started && st.rows.empty()) bad("a started stage without time-series rows");
    const std::uint64_t nv = r.read<std::uint64_t>();
    if (nv > r.remaining() / 16) bad(fmt::format("{} snapshot entries run past the end of the section", nv));
    st.vtk_entries.resize(nv);
    for (auto& e : st.vtk_entries) { e.time = r.read<double>(); e.file = r.read<std::string>(); }
    st.vtk_index = r.read<std::uint64_t>();
    if (st.vtk_index < nv) bad(fmt::format("snapshot index {} below its {} entries", st.vtk_index, nv));
    std::istringstream rng(r.read<std::string>());
    rng >> st.rng;
    if (!rng) bad("unreadable random-number state");
    r.end_section();
    r.expect_section("factories");
    if (r.read<std::uint64_t>() != sc.factories.size()) throw CheckpointError("checkpoint " + path.string() + ": factory count differs");
    for (Factory& f : sc.factories) {
        f.created = r.read<std::uint64_t>(); f.created_mass_kg = r.read<double>(); f.owed = r.read<double>();
        f.pending_diameter_m = r.read<double>(); f.done = r.read<std::uint64_t>() != 0;
        if (!(std::isfinite(f.created_mass_kg) && f.created_mass_kg >= 0.0) || !(std::isfinite(f.owed) && f.owed >= 0.0) ||
            !(std::isfinite(f.pending_diameter_m) && f.pending_diameter_m >= 0.0))
            bad(fmt::format("factory '{}': invalid state", f.name));
    }
    r.end_section();
    r.expect_section("simulation");
    sc.sim.load_state(r);
    r.end_section();
    if (!r.at_end()) throw CheckpointError("checkpoint " + path.string() + ": trailing data");
}

void write_snapshot(const std::filesystem::path& out, const Simulation& sim, RunnerState& st) {
    std::filesystem::create_directories(out / "vtk");
    const std::string rel = fmt::format("vtk/particles_{:06d}.vtu", st.vtk_index++);
    const Particles& p = sim.particles;
    std::vector<double> radius = p.radius_m, species(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) species[i] = p.species[i];
    VtkPointData pd;
    pd.scalars = {{"radius_m", radius}, {"species", species}};
    pd.vectors = {{"velocity_m_s", p.v}, {"angular_velocity_rad_s", p.omega}, {"force_n", p.force}};
    // the rigid body a sphere belongs to: its clump's id for a member, its own id for a free sphere
    std::vector<std::uint64_t> body(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) body[i] = p.clump[i] < 0 ? p.id[i] : sim.clumps[static_cast<std::size_t>(p.clump[i])].id;
    pd.ids = {{"id", p.id}, {"body_id", body}};
    write_particles_vtu(out / rel, p.x, pd);
    st.vtk_entries.push_back({sim.time, rel});
    PvdSeries(out / "particles.pvd", st.vtk_entries).write();
    const bool has_clump_species =
        std::any_of(sim.species.begin(), sim.species.end(), [](const Species& s) { return s.shape.is_clump(); });
    if (has_clump_species) {
        // clump poses (written for every snapshot of a run with a clump species, so the series has no gaps): one point per clump at its centre of mass, with the orientation quaternion
        // (body → lab) and the principal axes in the lab frame (axis_1: smallest moment)
        const std::size_t nc = sim.clumps.size();
        std::vector<Vec3> xc(nc), vc(nc), wc(nc), a1(nc), a2(nc), a3(nc);
        std::vector<double> dc(nc), qw(nc), qx(nc), qy(nc), qz(nc);
        std::vector<std::uint64_t> idc(nc);
        for (std::size_t k = 0; k < nc; ++k) {
            const Clump& c = sim.clumps[k];
            xc[k] = c.x;
            vc[k] = c.v;
            wc[k] = c.angular_velocity();
            a1[k] = rotate(c.q, {1, 0, 0});
            a2[k] = rotate(c.q, {0, 1, 0});
            a3[k] = rotate(c.q, {0, 0, 1});
            dc[k] = c.diameter_m;
            qw[k] = c.q.w;
            qx[k] = c.q.x;
            qy[k] = c.q.y;
            qz[k] = c.q.z;
            idc[k] = c.id;
        }
        VtkPointData cd;
        cd.scalars = {{"volume_equivalent_diameter_m", dc}, {"q_w", qw}, {"q_x", qx}, {"q_y", qy}, {"q_z", qz}};
        cd.vectors = {{"velocity_m_s", vc}, {"angular_velocity_rad_s", wc}, {"axis_1", a1}, {"axis_2", a2}, {"axis_3", a3}};
        cd.ids = {{"id", idc}};
        const std::string crel = fmt::format("vtk/clumps_{:06d}.vtu", st.vtk_index - 1);
        write_particles_vtu(out / crel, xc, cd);
        std::vector<PvdSeries::Entry> centries;
        for (const auto& e : st.vtk_entries) centries.push_back({e.time, fmt::format("vtk/clumps_{}", e.file.substr(e.file.find('_') + 1))});
        PvdSeries(out / "clumps.pvd", centries).write();
    }
    if (!sim.geometries.empty()) {
        // walls in their current pose; an infinite plane is drawn as a square of the domain's size
        const double extent = std::max({sim.domain.length(0), sim.domain.length(1), sim.domain.length(2)});
        std::vector<std::array<Vec3, 3>> tris;
        for (const auto& g : sim.geometries)
            for (const Triangle& t : g->surface_triangles(48, extent)) tris.push_back({t.a, t.b, t.c});
        const std::string grel = fmt::format("vtk/geometry_{:06d}.vtu", st.vtk_index - 1);
        write_surface_vtu(out / grel, tris);
        std::vector<PvdSeries::Entry> gentries;
        for (const auto& e : st.vtk_entries) gentries.push_back({e.time, fmt::format("vtk/geometry_{}", e.file.substr(e.file.find('_') + 1))});
        PvdSeries(out / "geometry.pvd", gentries).write();
    }
}


std::string format_duration(double s) {
    if (!std::isfinite(s)) return "?";
    if (s < 120) return fmt::format("{:.0f} s", s);
    if (s < 7200) return fmt::format("{:.1f} min", s / 60);
    return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace

nlohmann::json config_as_json(const std::string& toml_text) {
    try {
        const toml::table t = toml::parse(toml_text);
        std::ostringstream os;
        os << toml::json_formatter{t};
        return nlohmann::json::parse(os.str());
    } catch (const std::exception&) {
        return toml_text;
    }
}

void request_stop() { g_stop.store(true); }

std::vector<std::byte> state_bytes(const Scenario& sc) {
    BinaryWriter w;
    sc.sim.save_state(w);
    return {w.bytes().begin(), w.bytes().end()};
}

nlohmann::json scenario_verification(const Scenario& sc, std::vector<std::string>& warnings) {
    const Simulation& sim = sc.sim;
    const InteractionTable& t = sim.table;
    // every interaction the run can use: the table, then each stage's switches applied in order
    std::vector<Interaction> pp, pw;
    for (std::size_t a = 0; a < t.species_count(); ++a) {
        for (std::size_t b = 0; b < t.species_count(); ++b) pp.push_back(t.pair_interaction(a, b));
        for (std::size_t g = 0; g < t.geometry_count(); ++g) pw.push_back(t.wall_interaction(a, g));
    }
    std::vector<Interaction> used = pp;
    used.insert(used.end(), pw.begin(), pw.end());
    for (const Stage& stage : sc.stages)
        for (const InteractionChange& c : stage.interactions) {
            std::vector<Interaction>& v = c.wall ? pw : pp;
            const std::size_t stride = c.wall ? t.geometry_count() : t.species_count();
            const std::size_t k = static_cast<std::size_t>(c.a) * stride + static_cast<std::size_t>(c.b);
            if (k >= v.size()) continue;
            v[k] = c.apply(v[k]);
            used.push_back(v[k]);
            if (!c.wall) {  // symmetric
                const std::size_t k2 = static_cast<std::size_t>(c.b) * stride + static_cast<std::size_t>(c.a);
                if (k2 < v.size()) v[k2] = v[k];
            }
        }
    const double rayleigh = sim.rayleigh_time_step();
    const double fraction = sim.dt > 0.0 ? sim.dt / rayleigh : sim.timestep_fraction;
    return verification_block(used, fraction, warnings);
}

namespace {

/// One execution of a scenario's stages: the algorithm of `run_scenario`, in named steps. The
/// outputs (time series, snapshots, checkpoints) are opened lazily, so bad input found before
/// the first stage starts writes nothing.
class Runner {
public:
    Runner(Scenario& sc, const RunOptions& opt, int threads)
        : sc_(sc), sim_(sc.sim), opt_(opt), threads_(threads), out_(opt.out_dir), ckp_(out_ / "checkpoint.tabor") {
        st_.rng.seed(sc.seed);
    }

    RunResult run() {
        if (!opt_.restart_file.empty()) read_checkpoint(opt_.restart_file, sc_, st_);
        else sim_.initialize(false);
        check_verified_range();
        ts_every_ = every_steps(sc_.output.timeseries_interval_s, sim_.dt, 1000);
        vtk_every_ = sc_.output.vtk ? every_steps(sc_.output.vtk_interval_s, sim_.dt, 0) : 0;
        ckp_every_ = every_steps(sc_.output.checkpoint_interval_s, sim_.dt, 0);
        wall0_ = std::chrono::steady_clock::now();
        if (opt_.strict) sim_.stiffness_check.abort_above = Simulation::kStiffnessWarnAbove;
        stiffness_warned_ = sim_.stiffness_check.max_omega_dt > Simulation::kStiffnessWarnAbove;

        try {
            while (st_.stage < sc_.stages.size()) {
                const Stage& S = sc_.stages[st_.stage];
                if (!st_.stage_started) start_stage(S);
                open_outputs();
                std::string reason;
                while (reason.empty()) {
                    if (!advance(S)) return result_;
                    const double elapsed = sim_.time - st_.stage_start_time;
                    const bool row_added = sim_.step % ts_every_ == 0;
                    if (row_added) add_row();
                    if (vtk_every_ && sim_.step % vtk_every_ == 0) write_snapshot(out_, sim_, st_);
                    reason = stop_reason(S, elapsed, row_added);
                    if (!reason.empty()) end_stage(S, reason);
                    if (ckp_every_ && sim_.step % ckp_every_ == 0) checkpoint(ckp_);
                    if (paused()) return result_;
                    progress(S, elapsed);
                }
            }
            return finish();
        } catch (const std::exception& e) {
            // Nothing on disk yet: the input could not be run at all (bad input, exit 2, nothing
            // written). Once OUT was touched, it is a failure of the run (exit 1) with a diagnosis.
            if (!touched_disk_) throw;
            return fail_after_start(e.what());
        }
    }

private:
    double wall_elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count(); }

    /// The laws' verified range at this time step: warnings, or (--strict) refusal before anything is written.
    void check_verified_range() {
        std::vector<std::string> warnings;
        verification_ = scenario_verification(sc_, warnings);
        for (const std::string& w : warnings) eprint("tabor: WARNING: outside the verified range: {}\n", w);
        if (opt_.strict && !warnings.empty())
            throw ConfigError(fmt::format("{}: --strict: the run is outside the verified range ({}); lower run.timestep_fraction_of_rayleigh "
                                          "or use a verified law and slip rule, as the warnings say, or run without --strict",
                                          sc_.file, fmt::join(warnings, "; ")));
    }

    void open_outputs() {
        if (out_ready_) return;
        touched_disk_ = true;
        std::filesystem::create_directories(out_);
        // temporary files of a process killed while writing them (NAME.tmp.PID) are garbage
        remove_stale_temporaries(out_);
        remove_stale_temporaries(out_ / "vtk");
        // (re)write the time series up to now, then append
        std::string text = csv_header(sim_);
        for (const auto& r : st_.rows) text += csv_line(r);
        write_text_file_atomic(out_ / "timeseries.csv", text);
        csv_.open(out_ / "timeseries.csv");
        if (st_.vtk_entries.size()) PvdSeries(out_ / "particles.pvd", st_.vtk_entries).write();
        out_ready_ = true;
    }

    void add_row() {
        st_.rows.push_back(timeseries_row(sim_, st_.stage));
        if (out_ready_) csv_.append(csv_line(st_.rows.back()));
    }

    /// A failure after the outputs were started (a write error, a full disk, a later stage that
    /// cannot be set up): exit code 1 with its reason in OUT/diagnosis.txt. What was written
    /// stays consistent: each file is complete (atomic renames; the series has whole rows only),
    /// and the last checkpoint is the last good one.
    RunResult fail_after_start(const std::string& what) {
        const std::string stage = st_.stage < sc_.stages.size() ? fmt::format(" in stage '{}'", sc_.stages[st_.stage].name) : std::string();
        result_.status = RunStatus::failed;
        result_.message = fmt::format("{}{} at t = {:.9g} s (step {}): {}", sc_.file, stage, sim_.time, sim_.step, what);
        try {
            write_text_file_atomic(out_ / "diagnosis.txt", result_.message + "\n");
        } catch (const std::exception& e) {
            result_.message += fmt::format(" (diagnosis.txt could not be written either: {})", e.what());
        }
        csv_.close();
        return result_;
    }

    void checkpoint(const std::filesystem::path& path) {
        open_outputs();
        write_checkpoint(path, sc_, st_);
        result_.checkpoint = path;
    }

    /// A stage's start: gravity, prescribed motions (geometries not listed stand still), its
    /// interaction switches, its static factories; then fresh neighbours and forces.
    void start_stage(const Stage& S) {
        if (S.gravity_m_s2) sim_.gravity = *S.gravity_m_s2;
        for (auto& g : sim_.geometries) {
            g->set_velocity({});
            g->set_angular_velocity({}, g->position());
        }
        for (const Motion& m : S.motions) {
            Geometry& g = *sim_.geometries[static_cast<std::size_t>(m.geometry)];
            g.set_velocity(m.velocity_m_s);
            g.set_angular_velocity(m.angular_velocity_rad_s, m.rotation_centre_m.value_or(g.position()));
        }
        for (const InteractionChange& c : S.interactions) {
            const auto a = static_cast<std::size_t>(c.a), b = static_cast<std::size_t>(c.b);
            if (c.wall) sim_.table.set_wall(a, b, c.apply(sim_.table.wall_interaction(a, b)));
            else sim_.table.set_pair(a, b, c.apply(sim_.table.pair_interaction(a, b)));
        }
        sim_.refresh_interaction_ranges();
        if (!S.interactions.empty()) sim_.invalidate_contact_law_caches();
        for (int fi : S.factories) {
            Factory& f = sc_.factories[static_cast<std::size_t>(fi)];
            if (f.dynamic || f.done) continue;
            try {
                run_static_factory(sim_, f, st_.rng);
            } catch (const std::runtime_error& e) {
                // the fill the input asks for cannot be made: name the input and the factory
                throw ConfigError(fmt::format("{}: factories[{}] ('{}'), started by stage '{}': {}", sc_.file, fi, f.name, S.name, e.what()));
            }
        }
        sim_.invalidate_neighbors();
        sim_.compute_forces();
        st_.stage_started = true;
        st_.stage_start_time = sim_.time;
        st_.stage_start_step = sim_.step;
        open_outputs();
        add_row();
        if (sc_.output.vtk && (vtk_every_ || st_.vtk_entries.empty())) write_snapshot(out_, sim_, st_);
        if (!opt_.quiet)
            eprint("tabor: stage {}/{} '{}' started at t = {:.6g} s with {} particles\n", st_.stage + 1, sc_.stages.size(), S.name, sim_.time,
                   sim_.particles.size());
    }

    /// One time step of stage S (its dynamic factories first). False when the state became
    /// invalid: the failed state and its diagnosis are written and result_ says why.
    bool advance(const Stage& S) {
        for (int fi : S.factories) {
            Factory& f = sc_.factories[static_cast<std::size_t>(fi)];
            if (f.dynamic) run_dynamic_factory(sim_, f, st_.rng, sim_.dt);
        }
        particle_steps_ += static_cast<double>(sim_.particles.size());
        if (auto diag = sim_.advance()) {
            add_row();
            if (sc_.output.vtk) write_snapshot(out_, sim_, st_);
            write_checkpoint(out_ / "failed_state.tabor", sc_, st_);
            result_.failed_state = out_ / "failed_state.tabor";
            write_text_file_atomic(out_ / "diagnosis.txt", diag->message + "\n");
            result_.status = RunStatus::failed;
            result_.message = diag->message;
            return false;
        }
        ++steps_this_run_;
        warn_stiffness(S);
        return true;
    }

    /// The first time the stiffness check bounds ω_max Δt above the warning level: say so once.
    void warn_stiffness(const Stage& S) {
        const Simulation::StiffnessCheck& c = sim_.stiffness_check;
        if (stiffness_warned_ || c.last_step != sim_.step || c.last_omega_dt <= Simulation::kStiffnessWarnAbove) return;
        stiffness_warned_ = true;
        eprint("tabor: WARNING: stiffness check at t = {:.6g} s (stage '{}'): the contact springs bound ω_max Δt by {:.3g} "
               "(particle {}), above {:g}; velocity Verlet is unstable above 2 (1.62 at e = 0.5). The Rayleigh step does "
               "not bound this stiffness: lower run.timestep_fraction_of_rayleigh (--strict makes this an error)\n",
               sim_.time, S.name, c.last_omega_dt, c.max_particle_id, Simulation::kStiffnessWarnAbove);
    }

    /// The label of the first of S's stop conditions that holds, else its guard, else "".
    std::string stop_reason(const Stage& S, double elapsed, bool row_added) const {
        for (const StopCondition& c : S.stop) {
            if (elapsed < c.after_s) continue;
            if (c.kind == StopCondition::Kind::history) {
                // judged on this stage's rows (checkpointed), only when a row was added
                if (row_added && history_holds(c)) return c.label;
                continue;
            }
            const double q = c.kind == StopCondition::Kind::elapsed ? elapsed : c.measure(sim_);
            if (c.above ? q >= c.value : q <= c.value) return c.label;
        }
        if (elapsed >= S.max_duration_s * (1.0 - 1e-12)) return fmt::format("max_duration_s = {:g} s reached", S.max_duration_s);
        return {};
    }

    /// A history stop condition on the travel and compressive force of its geometry at this stage's rows.
    bool history_holds(const StopCondition& c) const {
        const std::size_t base = 9 + 9 * static_cast<std::size_t>(c.geometry);
        std::size_t first = st_.rows.size();
        while (first > 0 && st_.rows[first - 1][2] == static_cast<double>(st_.stage)) --first;
        std::vector<double> travel, force;
        travel.reserve(st_.rows.size() - first);
        force.reserve(st_.rows.size() - first);
        const auto& r0 = st_.rows[first];
        const Vec3 p0{r0[base + 6], r0[base + 7], r0[base + 8]};
        for (std::size_t k = first; k < st_.rows.size(); ++k) {
            const auto& r = st_.rows[k];
            travel.push_back(dot(Vec3{r[base + 6], r[base + 7], r[base + 8]} - p0, c.direction));
            force.push_back(-dot(Vec3{r[base], r[base + 1], r[base + 2]}, c.direction));
        }
        return c.judge(travel, force);
    }

    void end_stage(const Stage& S, const std::string& reason) {
        st_.records.push_back({S.name, reason, st_.stage_start_time, sim_.time, st_.stage_start_step, sim_.step});
        if (sim_.step % ts_every_ != 0) add_row();
        if (!opt_.quiet) eprint("tabor: stage '{}' ended at t = {:.6g} s: {}\n", S.name, sim_.time, reason);
        ++st_.stage;
        st_.stage_started = false;
    }

    /// A signal or --max-steps: checkpoint and stop (true), with result_ saying how to continue.
    bool paused() {
        if (g_stop.load()) {
            checkpoint(ckp_);
            result_.status = RunStatus::interrupted;
            result_.message = fmt::format("interrupted at t = {:.9g} s (step {}); continue with --restart {}", sim_.time, sim_.step, ckp_.string());
            return true;
        }
        if (opt_.max_steps && steps_this_run_ >= opt_.max_steps) {
            checkpoint(ckp_);
            result_.status = RunStatus::step_limit;
            result_.message =
                fmt::format("stopped after {} steps at t = {:.9g} s; continue with --restart {}", steps_this_run_, sim_.time, ckp_.string());
            return true;
        }
        return false;
    }

    /// The progress line on stderr, every output.progress_interval_s of wall time. `S` and
    /// `elapsed` are of the stage that ran this step (st_.stage may already name the next one).
    void progress(const Stage& S, double elapsed) {
        const double wall = wall_elapsed();
        if (!opt_.progress || opt_.quiet || wall - last_progress_ < sc_.output.progress_interval_wall_s) return;
        last_progress_ = wall;
        const double frac = std::min(1.0, elapsed / S.max_duration_s);
        const double sps = steps_this_run_ / std::max(wall, 1e-9);
        const double eta = (S.max_duration_s - elapsed) / sim_.dt / std::max(sps, 1e-9);
        const std::string asleep = sim_.sleep.enabled ? fmt::format(" ({} asleep)", sim_.asleep_count()) : std::string{};
        eprint("tabor: stage {}/{} '{}' {:5.1f}% t = {:.6g} s, {} particles{}, {:.0f} steps/s, stage ETA <= {}\n", st_.stage + 1,
               sc_.stages.size(), S.name, 100.0 * frac, sim_.time, sim_.particles.size(), asleep, sps, format_duration(eta));
    }

    /// The end of the last stage: final snapshot, series, checkpoint, the readout and summary.json.
    RunResult finish() {
        const double wall = wall_elapsed();
        // the final state, unless it is the last snapshot already (a restart from a finished run)
        const bool have_final = !st_.vtk_entries.empty() && st_.vtk_entries.back().time == sim_.time;
        if (sc_.output.vtk && !have_final && (!vtk_every_ || sim_.step % vtk_every_ != 0)) write_snapshot(out_, sim_, st_);
        checkpoint(ckp_);
        csv_.close();
        nlohmann::json j = summary(wall);
        result_.readout = nlohmann::json::object();
        if (sc_.driver) {
            const std::vector<std::string> columns = timeseries_columns(sim_);
            const RunData data{sc_, columns, st_.rows, st_.records, out_};
            j["scenario_kind"] = sc_.driver->kind();
            try {
                result_.readout = sc_.driver->readout(data);
                for (const auto& [k, v] : result_.readout.items()) j[k] = v;
            } catch (const std::exception& e) {
                // the run itself is kept: its summary, series and checkpoint are still written
                j["readout_error"] = e.what();
                if (!opt_.quiet) eprint("tabor: readout of the '{}' scenario failed: {}\n", sc_.driver->kind(), e.what());
            }
        }
        j["files"] = {{"timeseries", "timeseries.csv"}, {"paraview", "particles.pvd"}, {"paraview_geometry", "geometry.pvd"}, {"checkpoint", "checkpoint.tabor"}};
        if (std::any_of(sim_.species.begin(), sim_.species.end(), [](const Species& s) { return s.shape.is_clump(); }))
            j["files"]["paraview_clumps"] = "clumps.pvd";
        write_text_file_atomic(out_ / "summary.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
        result_.summary = std::move(j);
        result_.status = RunStatus::finished;
        result_.message = fmt::format("finished: {} stages, {} steps, t = {:.6g} s, {:.3g} particle-steps/s, wall {:.1f} s", st_.records.size(),
                                      sim_.step, sim_.time, wall > 0 ? particle_steps_ / wall : 0.0, wall);
        return result_;
    }

    /// summary.json without the driver's readout: inputs, time step, checks, cost, stages, final state.
    nlohmann::json summary(double wall) const {
        nlohmann::json j;
        j["tabor_version"] = TABOR_VERSION;
        j["status"] = "finished";
        j["scenario"] = sc_.name;
        j["input_file"] = sc_.file;
        j["inputs"] = config_as_json(sc_.effective_config);
        j["restarted_from"] = opt_.restart_file;
        j["threads"] = threads_;
        j["seed"] = sc_.seed;
        j["time_step_s"] = sim_.dt;
        j["rayleigh_time_step_s"] = sim_.rayleigh_time_step();
        j["time_step_fraction_of_rayleigh"] = sim_.dt / sim_.rayleigh_time_step();
        j["verification"] = verification_;
        const Simulation::StiffnessCheck& c = sim_.stiffness_check;
        j["stiffness_check"] = {{"what", "Gershgorin bound of omega_max * dt over the normal contact springs (simulation.hpp)"},
                                {"interval_steps", c.interval_steps},
                                {"samples", c.samples},
                                {"max_omega_dt", c.max_omega_dt},
                                {"max_at_time_s", c.max_at_time_s},
                                {"max_at_particle", c.max_particle_id},
                                {"warn_above", Simulation::kStiffnessWarnAbove},
                                {"verlet_stability_limit_undamped", 2.0},
                                {"within_limit", c.max_omega_dt <= Simulation::kStiffnessWarnAbove}};
        j["neighbour_skin_m"] = sim_.skin_m;
        j["neighbour_list_builds"] = sim_.neighbors.build_count();
        j["spatial_sort"] = sim_.spatial_sort;
        j["spatial_sorts"] = sim_.spatial_sorts();
        if (sim_.sleep.enabled)  // an accelerator (simulation.hpp, Sleep)
            j["sleep"] = {{"enabled", true},
                          {"speed_m_s", sim_.sleep.speed_m_s},
                          {"after_s", sim_.sleep.after_s},
                          {"asleep_at_end", sim_.asleep_count()},
                          {"asleep_fraction_of_particle_steps_this_invocation",
                           particle_steps_ > 0 ? sim_.asleep_particle_steps() / particle_steps_ : 0.0}};
        j["steps"] = sim_.step;
        j["steps_this_invocation"] = steps_this_run_;
        j["simulated_time_s"] = sim_.time;
        j["wall_time_s"] = wall;
        j["particle_steps_per_second"] = wall > 0 ? particle_steps_ / wall : 0.0;
        nlohmann::json stages = nlohmann::json::array();
        for (const StageRecord& r : st_.records)
            stages.push_back({{"name", r.name}, {"end_reason", r.end_reason}, {"start_time_s", r.start_time_s}, {"end_time_s", r.end_time_s},
                              {"steps", r.end_step - r.start_step}});
        j["stages"] = stages;
        j["final"] = final_state();
        nlohmann::json factories = nlohmann::json::object();
        for (const Factory& f : sc_.factories) factories[f.name] = {{"created", f.created}, {"created_mass_kg", f.created_mass_kg}};
        j["factories"] = factories;
        return j;
    }

    /// The `final` block of summary.json: counts, energies, contacts, bed top, geometry loads.
    nlohmann::json final_state() const {
        nlohmann::json fin;
        fin["particles"] = sim_.particles.size();  // spheres, clump members included
        fin["clumps"] = sim_.clumps.size();
        fin["total_mass_kg"] = sim_.particles.total_mass();
        fin["kinetic_energy_j"] = sim_.kinetic_energy();
        fin["max_speed_m_s"] = sim_.max_speed();
        fin["pair_contacts"] = sim_.pair_contacts();
        fin["wall_contacts"] = sim_.wall_contact_count();
        fin["contacts_per_particle"] =
            sim_.particles.size() ? 2.0 * static_cast<double>(sim_.pair_contacts()) / static_cast<double>(sim_.particles.size()) : 0.0;
        double zmax = -INFINITY;
        for (std::size_t i = 0; i < sim_.particles.size(); ++i) zmax = std::max(zmax, sim_.particles.x[i].z + sim_.particles.radius_m[i]);
        fin["bed_top_z_m"] = sim_.particles.size() ? zmax : 0.0;
        nlohmann::json geos = nlohmann::json::object();
        for (const auto& g : sim_.geometries) {
            const Vec3 f = g->force(), m = g->torque(), x = g->position();
            geos[g->name()] = {{"force_n", {f.x, f.y, f.z}}, {"torque_nm", {m.x, m.y, m.z}}, {"position_m", {x.x, x.y, x.z}}};
        }
        fin["geometries"] = geos;
        return fin;
    }

    Scenario& sc_;
    Simulation& sim_;
    const RunOptions& opt_;
    const int threads_;
    const std::filesystem::path out_, ckp_;
    RunnerState st_;
    RunResult result_;
    nlohmann::json verification_;
    std::uint64_t ts_every_ = 1000, vtk_every_ = 0, ckp_every_ = 0;
    bool out_ready_ = false, touched_disk_ = false;
    AppendFile csv_;
    std::chrono::steady_clock::time_point wall0_;
    double last_progress_ = 0.0;
    double particle_steps_ = 0.0;
    std::uint64_t steps_this_run_ = 0;
    bool stiffness_warned_ = false;
};

}  // namespace

RunResult run_scenario(Scenario& sc, const RunOptions& opt) {
#ifdef _OPENMP
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    const int threads = omp_get_max_threads();
#else
    const int threads = 1;
#endif
    g_stop.store(false);
    auto old_int = std::signal(SIGINT, on_signal);
    auto old_term = std::signal(SIGTERM, on_signal);
    // A reader of stderr that goes away (a closed pipe) must not kill the run: the write fails
    // with EPIPE instead, and eprint drops the message (stderr_log.hpp).
    auto old_pipe = std::signal(SIGPIPE, SIG_IGN);
    // A file-size limit (ulimit -f) must fail the write (EFBIG), like a full disk, not kill the run.
    auto old_xfsz = std::signal(SIGXFSZ, SIG_IGN);
    struct Restore {
        decltype(old_int) a, b, c, d;
        ~Restore() { std::signal(SIGINT, a); std::signal(SIGTERM, b); std::signal(SIGPIPE, c); std::signal(SIGXFSZ, d); }
    } restore{old_int, old_term, old_pipe, old_xfsz};
    return Runner(sc, opt, threads).run();
}

std::size_t RunData::column(const std::string& name) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
        if (columns[k] == name) return k;
    throw std::out_of_range("timeseries has no column '" + name + "'");
}

}  // namespace tabor::dem
