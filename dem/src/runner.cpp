// Executing a scenario: stages, outputs, checkpoints, restart, signals.
#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <algorithm>
#include <fstream>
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

#include "tabor/dem/binary_io.hpp"
#include "tabor/dem/config.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/dem/stderr_log.hpp"
#include "tabor/dem/verified_range.hpp"
#include "tabor/dem/vtk_output.hpp"

namespace tabor::dem {

namespace {

constexpr const char* kCheckpointFormat = "tabor-dem-checkpoint";
constexpr std::uint64_t kCheckpointVersion = 9;  ///< 2: plastic laws' parameters; 3: ContactState gained the JKR Newton start and δ_c; 4: clumps section; 5: ContactState.remembered (Thornton–Ning); 6: the tabulated law in the interaction table; 7: stiffness_check section; 8: sleep section, ContactState.sleep_active (was padding); 9: Interaction.slip_rule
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
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval_s / dt)));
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
    st.stage = r.read<std::uint64_t>();
    st.stage_started = r.read<std::uint64_t>() != 0;
    st.stage_start_time = r.read<double>();
    st.stage_start_step = r.read<std::uint64_t>();
    const std::uint64_t nrec = r.read<std::uint64_t>();
    st.records.resize(nrec);
    for (StageRecord& rec : st.records) {
        rec.name = r.read<std::string>(); rec.end_reason = r.read<std::string>(); rec.start_time_s = r.read<double>();
        rec.end_time_s = r.read<double>(); rec.start_step = r.read<std::uint64_t>(); rec.end_step = r.read<std::uint64_t>();
    }
    const std::uint64_t ncol = r.read<std::uint64_t>();
    const auto flat = r.read_vector<double>();
    st.rows.clear();
    for (std::size_t k = 0; ncol && k < flat.size(); k += ncol) st.rows.emplace_back(flat.begin() + static_cast<long>(k), flat.begin() + static_cast<long>(k + ncol));
    const std::uint64_t nv = r.read<std::uint64_t>();
    st.vtk_entries.resize(nv);
    for (auto& e : st.vtk_entries) { e.time = r.read<double>(); e.file = r.read<std::string>(); }
    st.vtk_index = r.read<std::uint64_t>();
    std::istringstream rng(r.read<std::string>());
    rng >> st.rng;
    r.end_section();
    r.expect_section("factories");
    if (r.read<std::uint64_t>() != sc.factories.size()) throw CheckpointError("checkpoint " + path.string() + ": factory count differs");
    for (Factory& f : sc.factories) {
        f.created = r.read<std::uint64_t>(); f.created_mass_kg = r.read<double>(); f.owed = r.read<double>();
        f.pending_diameter_m = r.read<double>(); f.done = r.read<std::uint64_t>() != 0;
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

nlohmann::json toml_to_json(const std::string& toml_text) {
    try {
        const toml::table t = toml::parse(toml_text);
        std::ostringstream os;
        os << toml::json_formatter{t};
        return nlohmann::json::parse(os.str());
    } catch (const std::exception&) {
        return toml_text;
    }
}

std::string format_duration(double s) {
    if (!std::isfinite(s)) return "?";
    if (s < 120) return fmt::format("{:.0f} s", s);
    if (s < 7200) return fmt::format("{:.1f} min", s / 60);
    return fmt::format("{:.1f} h", s / 3600);
}

/// force_rise_after_plateau: the lid travel and compressive force of the current stage's rows.
bool history_rise(const Simulation& sim, const RunnerState& st, const StopCondition& c) {
    const std::size_t base = 9 + 9 * static_cast<std::size_t>(c.geometry);
    std::size_t first = st.rows.size();
    while (first > 0 && st.rows[first - 1][2] == static_cast<double>(st.stage)) --first;
    std::vector<double> travel, force;
    travel.reserve(st.rows.size() - first);
    force.reserve(st.rows.size() - first);
    const auto& r0 = st.rows[first];
    const Vec3 p0{r0[base + 6], r0[base + 7], r0[base + 8]};
    for (std::size_t k = first; k < st.rows.size(); ++k) {
        const auto& r = st.rows[k];
        travel.push_back(dot(Vec3{r[base + 6], r[base + 7], r[base + 8]} - p0, c.direction));
        force.push_back(-dot(Vec3{r[base], r[base + 1], r[base + 2]}, c.direction));
    }
    (void)sim;
    return c.rise_after_plateau(travel, force);
}

}  // namespace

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

nlohmann::json aggregate_seed_summaries(const std::vector<nlohmann::json>& summaries) {
    static const std::set<std::string> bookkeeping = {"seed", "threads", "steps", "steps_this_invocation", "wall_time_s",
                                                      "particle_steps_per_second", "neighbour_list_builds", "neighbour_skin_m", "spatial_sorts",
                                                      "time_step_s", "rayleigh_time_step_s", "time_step_fraction_of_rayleigh"};
    std::map<std::string, std::vector<double>> values;
    std::vector<std::string> order;
    auto add = [&](const std::string& key, const nlohmann::json& v) {
        if (!v.is_number() || v.is_boolean()) return;
        const double x = v.get<double>();
        if (!std::isfinite(x)) return;
        if (!values.count(key)) order.push_back(key);
        values[key].push_back(x);
    };
    for (const nlohmann::json& s : summaries) {
        for (const auto& [k, v] : s.items()) {
            if (bookkeeping.count(k)) continue;
            add(k, v);
        }
        if (s.contains("final"))
            for (const auto& [k, v] : s["final"].items()) add("final." + k, v);
    }
    nlohmann::json obs = nlohmann::json::object();
    for (const std::string& k : order) {
        const std::vector<double>& x = values[k];
        double mean = 0.0;
        for (double v : x) mean += v;
        mean /= static_cast<double>(x.size());
        double ss = 0.0;
        for (double v : x) ss += (v - mean) * (v - mean);
        const double sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
        obs[k] = {{"mean", mean}, {"std", sd}, {"count", x.size()}, {"values", x}};
    }
    nlohmann::json j;
    j["seeds"] = nlohmann::json::array();
    for (const nlohmann::json& s : summaries) j["seeds"].push_back(s.value("seed", 0));
    j["observables"] = obs;
    return j;
}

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
    struct Restore {
        decltype(old_int) a, b, c;
        ~Restore() { std::signal(SIGINT, a); std::signal(SIGTERM, b); std::signal(SIGPIPE, c); }
    } restore{old_int, old_term, old_pipe};

    Simulation& sim = sc.sim;
    RunnerState st;
    st.rng.seed(sc.seed);
    const std::filesystem::path out = opt.out_dir;
    const std::filesystem::path ckp = out / "checkpoint.tabor";
    RunResult result;

    if (!opt.restart_file.empty()) {
        read_checkpoint(opt.restart_file, sc, st);
    } else {
        sim.initialize(false);
    }
    // ---- verified parameters: before anything is written ----------------------------------------
    std::vector<std::string> verification_warnings;
    const nlohmann::json verification = scenario_verification(sc, verification_warnings);
    for (const std::string& w : verification_warnings)
        eprint("tabor: WARNING: outside the verified range: {}\n", w);
    if (opt.strict && !verification_warnings.empty())
        throw ConfigError(fmt::format("{}: --strict: the run is outside the verified range ({}); lower run.timestep_fraction_of_rayleigh "
                                      "or use a verified law and slip rule, as the warnings say, or run without --strict",
                                      sc.file, fmt::join(verification_warnings, "; ")));
    const std::uint64_t ts_every = every_steps(sc.output.timeseries_interval_s, sim.dt, 1000);
    const std::uint64_t vtk_every = sc.output.vtk ? every_steps(sc.output.vtk_interval_s, sim.dt, 0) : 0;
    const std::uint64_t ckp_every = every_steps(sc.output.checkpoint_interval_s, sim.dt, 0);

    bool out_ready = false;
    std::ofstream csv;
    auto open_outputs = [&]() {
        if (out_ready) return;
        std::filesystem::create_directories(out);
        // (re)write the time series up to now, then append
        std::string text = csv_header(sim);
        for (const auto& r : st.rows) text += csv_line(r);
        write_text_file_atomic(out / "timeseries.csv", text);
        csv.open(out / "timeseries.csv", std::ios::app);
        if (st.vtk_entries.size()) {
            PvdSeries(out / "particles.pvd", st.vtk_entries).write();
        }
        out_ready = true;
    };
    auto add_row = [&]() {
        st.rows.push_back(timeseries_row(sim, st.stage));
        if (out_ready) csv << csv_line(st.rows.back());
    };
    auto checkpoint = [&](const std::filesystem::path& path) {
        open_outputs();
        csv.flush();
        write_checkpoint(path, sc, st);
        result.checkpoint = path;
    };

    const auto wall0 = std::chrono::steady_clock::now();
    auto wall_elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
    double last_progress = 0.0;
    double particle_steps = 0.0;
    std::uint64_t steps_this_run = 0;
    if (opt.strict) sim.stiffness_check.abort_above = Simulation::kStiffnessWarnAbove;
    bool stiffness_warned = sim.stiffness_check.max_omega_dt > Simulation::kStiffnessWarnAbove;

    while (st.stage < sc.stages.size()) {
        const Stage& S = sc.stages[st.stage];
        if (!st.stage_started) {
            if (S.gravity_m_s2) sim.gravity = *S.gravity_m_s2;
            for (auto& g : sim.geometries) {
                g->set_velocity({});
                g->set_angular_velocity({}, g->position());
            }
            for (const Motion& m : S.motions) {
                Geometry& g = *sim.geometries[static_cast<std::size_t>(m.geometry)];
                g.set_velocity(m.velocity_m_s);
                g.set_angular_velocity(m.angular_velocity_rad_s, m.rotation_centre_m.value_or(g.position()));
            }
            for (const InteractionChange& c : S.interactions) {
                if (c.wall) sim.table.set_wall(static_cast<std::size_t>(c.a), static_cast<std::size_t>(c.b), c.apply(sim.table.wall_interaction(static_cast<std::size_t>(c.a), static_cast<std::size_t>(c.b))));
                else sim.table.set_pair(static_cast<std::size_t>(c.a), static_cast<std::size_t>(c.b), c.apply(sim.table.pair_interaction(static_cast<std::size_t>(c.a), static_cast<std::size_t>(c.b))));
            }
            sim.refresh_interaction_ranges();
            if (!S.interactions.empty()) sim.invalidate_contact_law_caches();
            for (int fi : S.factories) {
                Factory& f = sc.factories[static_cast<std::size_t>(fi)];
                if (!f.dynamic && !f.done) run_static_factory(sim, f, st.rng);
            }
            sim.invalidate_neighbors();
            sim.compute_forces();
            st.stage_started = true;
            st.stage_start_time = sim.time;
            st.stage_start_step = sim.step;
            open_outputs();
            add_row();
            if (vtk_every || st.vtk_entries.empty()) write_snapshot(out, sim, st);
            if (!opt.quiet) eprint("tabor: stage {}/{} '{}' started at t = {:.6g} s with {} particles\n", st.stage + 1, sc.stages.size(), S.name, sim.time, sim.particles.size());
        }
        open_outputs();
        std::string reason;
        while (reason.empty()) {
            for (int fi : S.factories) {
                Factory& f = sc.factories[static_cast<std::size_t>(fi)];
                if (f.dynamic) run_dynamic_factory(sim, f, st.rng, sim.dt);
            }
            particle_steps += static_cast<double>(sim.particles.size());
            if (auto diag = sim.advance()) {
                add_row();
                csv.flush();
                write_snapshot(out, sim, st);
                write_checkpoint(out / "failed_state.tabor", sc, st);
                write_text_file_atomic(out / "diagnosis.txt", diag->message + "\n");
                result.status = RunStatus::failed;
                result.message = diag->message;
                return result;
            }
            ++steps_this_run;
            if (!stiffness_warned && sim.stiffness_check.last_step == sim.step &&
                sim.stiffness_check.last_omega_dt > Simulation::kStiffnessWarnAbove) {
                stiffness_warned = true;
                eprint(
                           "tabor: WARNING: stiffness check at t = {:.6g} s (stage '{}'): the contact springs bound ω_max Δt by {:.3g} "
                           "(particle {}), above {:g}; velocity Verlet is unstable above 2 (1.62 at e = 0.5). The Rayleigh step does "
                           "not bound this stiffness: lower run.timestep_fraction_of_rayleigh (--strict makes this an error)\n",
                           sim.time, S.name, sim.stiffness_check.last_omega_dt, sim.stiffness_check.max_particle_id,
                           Simulation::kStiffnessWarnAbove);
            }
            const double elapsed = sim.time - st.stage_start_time;
            const bool row_added = sim.step % ts_every == 0;
            if (row_added) add_row();
            if (vtk_every && sim.step % vtk_every == 0) write_snapshot(out, sim, st);
            for (const StopCondition& c : S.stop) {
                if (elapsed < c.after_s) continue;
                if (c.kind == StopCondition::Kind::force_rise_after_plateau) {
                    // judged on this stage's rows (checkpointed), only when a row was added
                    if (row_added && history_rise(sim, st, c)) { reason = c.label; break; }
                    continue;
                }
                const double q = c.kind == StopCondition::Kind::elapsed ? elapsed : c.measure(sim);
                if (c.above ? q >= c.value : q <= c.value) { reason = c.label; break; }
            }
            if (reason.empty() && elapsed >= S.max_duration_s * (1.0 - 1e-12)) reason = fmt::format("max_duration_s = {:g} s reached", S.max_duration_s);
            if (!reason.empty()) {
                st.records.push_back({S.name, reason, st.stage_start_time, sim.time, st.stage_start_step, sim.step});
                if (sim.step % ts_every != 0) add_row();
                if (!opt.quiet) eprint("tabor: stage '{}' ended at t = {:.6g} s: {}\n", S.name, sim.time, reason);
                ++st.stage;
                st.stage_started = false;
            }
            if (ckp_every && sim.step % ckp_every == 0) checkpoint(ckp);
            if (g_stop.load()) {
                checkpoint(ckp);
                result.status = RunStatus::interrupted;
                result.message = fmt::format("interrupted at t = {:.9g} s (step {}); continue with --restart {}", sim.time, sim.step, ckp.string());
                return result;
            }
            if (opt.max_steps && steps_this_run >= opt.max_steps) {
                checkpoint(ckp);
                result.status = RunStatus::step_limit;
                result.message = fmt::format("stopped after {} steps at t = {:.9g} s; continue with --restart {}", steps_this_run, sim.time, ckp.string());
                return result;
            }
            const double wall = wall_elapsed();
            if (opt.progress && !opt.quiet && wall - last_progress >= sc.output.progress_interval_wall_s) {
                last_progress = wall;
                const double frac = std::min(1.0, elapsed / S.max_duration_s);
                const double sps = steps_this_run / std::max(wall, 1e-9);
                const double eta = (S.max_duration_s - elapsed) / sim.dt / std::max(sps, 1e-9);
                const std::string asleep = sim.sleep.enabled ? fmt::format(" ({} asleep)", sim.asleep_count()) : std::string{};
                eprint("tabor: stage {}/{} '{}' {:5.1f}% t = {:.6g} s, {} particles{}, {:.0f} steps/s, stage ETA <= {}\n",
                           st.stage + 1, sc.stages.size(), S.name, 100.0 * frac, sim.time, sim.particles.size(), asleep, sps, format_duration(eta));
            }
        }
    }

    // ---- the end: final snapshot, series, checkpoint, summary ---------------------------------
    const double wall = wall_elapsed();
    if (!vtk_every || sim.step % vtk_every != 0) write_snapshot(out, sim, st);
    checkpoint(ckp);
    csv.close();

    nlohmann::json j;
    j["tabor_version"] = TABOR_VERSION;
    j["status"] = "finished";
    j["scenario"] = sc.name;
    j["input_file"] = sc.file;
    j["inputs"] = toml_to_json(sc.effective_config);
    j["restarted_from"] = opt.restart_file;
    j["threads"] = threads;
    j["seed"] = sc.seed;
    j["time_step_s"] = sim.dt;
    j["rayleigh_time_step_s"] = sim.rayleigh_time_step();
    j["time_step_fraction_of_rayleigh"] = sim.dt / sim.rayleigh_time_step();
    j["verification"] = verification;
    {
        const Simulation::StiffnessCheck& c = sim.stiffness_check;
        j["stiffness_check"] = {{"what", "Gershgorin bound of omega_max * dt over the normal contact springs (simulation.hpp)"},
                                {"interval_steps", c.interval_steps},
                                {"samples", c.samples},
                                {"max_omega_dt", c.max_omega_dt},
                                {"max_at_time_s", c.max_at_time_s},
                                {"max_at_particle", c.max_particle_id},
                                {"warn_above", Simulation::kStiffnessWarnAbove},
                                {"verlet_stability_limit_undamped", 2.0},
                                {"within_limit", c.max_omega_dt <= Simulation::kStiffnessWarnAbove}};
    }
    j["neighbour_skin_m"] = sim.skin_m;
    j["neighbour_list_builds"] = sim.neighbors.build_count();
    j["spatial_sort"] = sim.spatial_sort;
    j["spatial_sorts"] = sim.spatial_sorts();
    if (sim.sleep.enabled)  // an accelerator (simulation.hpp, Sleep)
        j["sleep"] = {{"enabled", true},
                      {"speed_m_s", sim.sleep.speed_m_s},
                      {"after_s", sim.sleep.after_s},
                      {"asleep_at_end", sim.asleep_count()},
                      {"asleep_fraction_of_particle_steps_this_invocation",
                       particle_steps > 0 ? sim.asleep_particle_steps() / particle_steps : 0.0}};
    j["steps"] = sim.step;
    j["steps_this_invocation"] = steps_this_run;
    j["simulated_time_s"] = sim.time;
    j["wall_time_s"] = wall;
    j["particle_steps_per_second"] = wall > 0 ? particle_steps / wall : 0.0;
    nlohmann::json stages = nlohmann::json::array();
    for (const StageRecord& r : st.records)
        stages.push_back({{"name", r.name}, {"end_reason", r.end_reason}, {"start_time_s", r.start_time_s}, {"end_time_s", r.end_time_s},
                          {"steps", r.end_step - r.start_step}});
    j["stages"] = stages;
    nlohmann::json fin;
    fin["particles"] = sim.particles.size();  // spheres, clump members included
    fin["clumps"] = sim.clumps.size();
    fin["total_mass_kg"] = sim.particles.total_mass();
    fin["kinetic_energy_j"] = sim.kinetic_energy();
    fin["max_speed_m_s"] = sim.max_speed();
    fin["pair_contacts"] = sim.pair_contacts();
    fin["wall_contacts"] = sim.wall_contact_count();
    fin["contacts_per_particle"] = sim.particles.size() ? 2.0 * static_cast<double>(sim.pair_contacts()) / static_cast<double>(sim.particles.size()) : 0.0;
    double zmax = -INFINITY;
    for (std::size_t i = 0; i < sim.particles.size(); ++i) zmax = std::max(zmax, sim.particles.x[i].z + sim.particles.radius_m[i]);
    fin["bed_top_z_m"] = sim.particles.size() ? zmax : 0.0;
    nlohmann::json geos = nlohmann::json::object();
    for (const auto& g : sim.geometries) {
        const Vec3 f = g->force(), m = g->torque(), x = g->position();
        geos[g->name()] = {{"force_n", {f.x, f.y, f.z}}, {"torque_nm", {m.x, m.y, m.z}}, {"position_m", {x.x, x.y, x.z}}};
    }
    fin["geometries"] = geos;
    j["final"] = fin;
    nlohmann::json factories = nlohmann::json::object();
    for (const Factory& f : sc.factories) factories[f.name] = {{"created", f.created}, {"created_mass_kg", f.created_mass_kg}};
    j["factories"] = factories;
    if (sc.driver) {
        const std::vector<std::string> columns = timeseries_columns(sim);
        const RunData data{sc, columns, st.rows, st.records, out};
        j["scenario_kind"] = sc.driver->kind();
        try {
            // keep the readout alive: a range-for over `readout(data).items()` would iterate a
            // destroyed temporary
            const nlohmann::json keys = sc.driver->readout(data);
            for (const auto& [k, v] : keys.items()) j[k] = v;
        } catch (const std::exception& e) {
            // the run itself is kept: its summary, series and checkpoint are still written
            j["readout_error"] = e.what();
            if (!opt.quiet) eprint("tabor: readout of the '{}' scenario failed: {}\n", sc.driver->kind(), e.what());
        }
    }
    j["files"] = {{"timeseries", "timeseries.csv"}, {"paraview", "particles.pvd"}, {"paraview_geometry", "geometry.pvd"}, {"checkpoint", "checkpoint.tabor"}};
    if (std::any_of(sim.species.begin(), sim.species.end(), [](const Species& s) { return s.shape.is_clump(); }))
        j["files"]["paraview_clumps"] = "clumps.pvd";
    write_text_file_atomic(out / "summary.json", j.dump(2) + "\n");
    result.status = RunStatus::finished;
    result.message = fmt::format("finished: {} stages, {} steps, t = {:.6g} s, {:.3g} particle-steps/s, wall {:.1f} s", st.records.size(), sim.step, sim.time,
                                 wall > 0 ? particle_steps / wall : 0.0, wall);
    return result;
}

}  // namespace tabor::dem
