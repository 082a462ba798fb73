// bench_settle — particle-steps per second of Tabor's DEM on a settled, dense, polydisperse PA6
// bed (JKR EDEM V1 between particles, Hertz–Mindlin with the floor, Mindlin tangential spring
// and type A rolling resistance on, 40 % of the Rayleigh step), for N particles and 1..T threads.
//
//   bench_settle [--n 2000,20000] [--threads 1,2] [--steps 2000] [--repeats 3] [--cache DIR]
//                [--export DIR] [--shape sphere|pair] [--aspect 1.5] [--pack-steps 300000] [--ramp-steps 30000]
//                [--tiles 1,2,3,5,7] [--warmup STEPS] [--sort on|off|both]
//
// --tiles K1,K2,... (with one --n): the cost against N. The settled N bed is repeated K × K times
// across its periodic footprint (N K² particles, each tile an exact image, so the contacts and list
// pairs per particle are the same at every K); the contact history is not copied, so every K (1
// included) runs the same untimed warm-up (--warmup, default 2000 steps) before the timed steps.
// --sort on|off|both: Simulation::spatial_sort in the timed runs (default: on, as in `tabor run`).
// Every timed run, sorted or not, starts with one untimed step after the bed is restored; with the
// sort on, that step rebuilds the neighbour list and so sorts the particles (a settled bed may not
// rebuild again during the timed steps). `both` prints each case twice, the sorted one marked.
//
// --shape pair makes the bed of rigid pair clumps (aspect ratio --aspect) with N member spheres
// (N/2 clumps) whose member spheres have the sphere bed's size distribution (the volume-
// equivalent diameters are scaled up accordingly), so that the two rates compare the cost per
// sphere at the same sphere count and size; the rate is printed per member sphere and per clump.
//
// --export DIR additionally writes, for each N after the bed is loaded or prepared, DIR/bed_N.data
// (LAMMPS data file, atom_style sphere, with a Velocities section) and DIR/bed_N.json (time step,
// material, floor, gravity) so bench/peers/run_peers.py can run the same bed in LAMMPS/LIGGGHTS.
//
// The bed is prepared once per N (RSA fill of a periodic box, settled under a temporarily raised
// gravity, then relaxed at 9.81 m/s²) and cached as a state file; preparation is not timed. Each
// measurement restores that state and times `steps` steps; the median of `repeats` runs is printed
// with the contacts per particle, because a speed figure means nothing without it. A cache that
// cannot be read (older checkpoint layout) is replaced by a freshly prepared bed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tabor/core/binary_io.hpp"
#include "tabor/dem/factory.hpp"
#include "tabor/dem/simulation.hpp"

using namespace tabor;
using namespace tabor::dem;

namespace {

/// Resident memory of this process (bytes), from /proc/self/statm.
double resident_bytes() {
    long pages = 0, resident = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
        std::fclose(f);
    }
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::vector<long> parse_list(const std::string& s) {
    std::vector<long> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(std::stol(item));
    return out;
}

/// The benchmark system without particles: PA6 (data/pa6_sls_powder.toml), JKR with EDEM Γ = 2e-3
/// J/m² (Rumpf estimate, w = 4e-3), μ = 0.57, μ_r = 0.1 (type A), e = 0.5; aluminium floor
/// μ = 0.33; a footprint side_x × side_y periodic in x and y, open up to `top` (m).
std::unique_ptr<Simulation> make_system(double side_x, double side_y, double top, const ClumpShape& shape) {
    auto sim = std::make_unique<Simulation>();
    Material pa6{"pa6", 3.4e9, 0.35, 1140.0}, al{"aluminium", 69e9, 0.33, 0.0};
    // clumps: volume-equivalent diameters scaled so that member spheres have the sphere bed's sizes
    const double sc = shape.is_clump() ? 0.5 / shape.max_radius_ratio() : 1.0;
    sim->species.push_back({"powder", pa6, SizeDistribution::truncated_gaussian(55e-6 * sc, 10e-6 * sc, 25e-6 * sc, 95e-6 * sc), shape});
    sim->domain.lo = {0, 0, -0.1e-3};
    sim->domain.hi = {side_x, side_y, top};
    sim->domain.periodic[0] = sim->domain.periodic[1] = true;
    sim->geometries.push_back(std::make_unique<Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "floor", 0));
    sim->table = InteractionTable({pa6}, {al});
    Interaction pp;
    pp.normal = NormalModel::jkr_edem_v1;
    pp.restitution = 0.5;
    pp.sliding_friction = 0.57;
    pp.rolling_friction = 0.1;
    pp.rolling = RollingModel::type_a;
    pp.work_of_adhesion_j_m2 = 4e-3;
    Interaction pw = pp;
    pw.normal = NormalModel::hertz;
    pw.work_of_adhesion_j_m2 = 0.0;
    pw.sliding_friction = 0.33;
    sim->table.set_pair(0, 0, pp);
    sim->table.set_wall(0, 0, pw);
    sim->timestep_fraction = 0.4;
    return sim;
}

/// The benchmark bed: the study PSD (truncated Gaussian, 55 ± 10 µm, 25–95 µm) RSA-filled into
/// the system above, before preparation.
std::unique_ptr<Simulation> make_bed(std::size_t n, const ClumpShape& shape = {}) {
    const double sc = shape.is_clump() ? 0.5 / shape.max_radius_ratio() : 1.0;
    const std::size_t bodies = shape.is_clump() ? n / shape.members.size() : n;
    // square periodic footprint holding a bed ~12 mean sphere diameters deep at solid fraction ~0.55
    // (E[d³] = μ³ + 3μσ² for the untruncated Gaussian)
    const double vp = M_PI / 6.0 * sc * sc * sc * (55e-6 * 55e-6 * 55e-6 + 3 * 55e-6 * 10e-6 * 10e-6);
    const double solid = bodies * vp;
    const double depth = 12 * 55e-6;
    const double side = std::max(std::sqrt(solid / 0.55 / depth), 6 * 95e-6);
    const double fill_h = solid / (0.18 * side * side);
    auto sim = make_system(side, side, fill_h + 0.3e-3, shape);
    Factory f;
    f.name = "fill";
    f.species = 0;
    f.region.kind = Region::Kind::box;
    f.region.lo = {0, 0, 0};
    f.region.hi = {side, side, fill_h};
    f.region.wraps[0] = f.region.wraps[1] = true;
    f.target_count = bodies;
    f.max_attempts = 20000;
    std::mt19937_64 rng(2024);
    run_static_factory(*sim, f, rng);
    sim->initialize();
    return sim;
}

/// The sphere bed `src` repeated k × k times across its periodic footprint: every particle's
/// position (shifted by whole periods), velocity and spin are copied, so each tile is an exact
/// periodic image of the settled bed and the local structure (contacts per particle, list pairs
/// per particle) is the same at every N = k² N_src. The contact history (tangential springs, JKR
/// radius caches) is not copied; the caller runs the same untimed warm-up for every k.
/// Particles are created tile by tile in the source's order (the RSA fill's: random in space
/// within a tile); the spatial sort (--sort) reorders them over the whole tiled box.
std::unique_ptr<Simulation> tile_bed(const Simulation& src, int k) {
    const double lx = src.domain.length(0), ly = src.domain.length(1);
    auto t = make_system(k * lx, k * ly, src.domain.hi.z, {});
    const Particles& p = src.particles;
    for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b)
            for (std::size_t i = 0; i < p.size(); ++i) {
                Vec3 x = p.x[i];
                src.domain.wrap(x);
                x += Vec3{a * lx, b * ly, 0.0};
                t->add_particle(0, p.radius_m[i], x, p.v[i]);
                t->particles.omega.back() = p.omega[i];
            }
    t->gravity = src.gravity;
    t->initialize();
    return t;
}

/// Write the bed as a LAMMPS data file (atom_style sphere: id type diameter density x y z, then
/// Velocities: id vx vy vz wx wy wz) plus a JSON side file with the run parameters.
void export_bed(const Simulation& sim, const std::filesystem::path& dir, long n) {
    std::filesystem::create_directories(dir);
    const auto& p = sim.particles;
    const auto& d = sim.domain;
    const auto data = dir / ("bed_" + std::to_string(n) + ".data");
    FILE* f = std::fopen(data.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + data.string());
    std::fprintf(f, "Tabor bench_settle bed N=%zu (PA6, settled), SI units\n\n", p.size());
    std::fprintf(f, "%zu atoms\n1 atom types\n\n", p.size());
    std::fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", d.lo.x, d.hi.x, d.lo.y,
                 d.hi.y, d.lo.z, d.hi.z);
    std::fprintf(f, "Atoms # sphere\n\n");
    for (std::size_t i = 0; i < p.size(); ++i) {
        Vec3 x = p.x[i];
        // wrap periodic coordinates into [lo, hi) so read_data accepts every atom
        double* c[3] = {&x.x, &x.y, &x.z};
        for (int k = 0; k < 3; ++k)
            if (d.periodic[k]) {
                const double L = d.length(k);
                *c[k] -= L * std::floor((*c[k] - d.lo[k]) / L);
                if (*c[k] >= d.hi[k]) *c[k] = d.lo[k];
            }
        const double r = p.radius_m[i];
        const double rho = p.mass_kg[i] / (4.0 / 3.0 * M_PI * r * r * r);
        std::fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2.0 * r, rho, x.x, x.y, x.z);
    }
    std::fprintf(f, "\nVelocities\n\n");
    for (std::size_t i = 0; i < p.size(); ++i)
        std::fprintf(f, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, p.v[i].x, p.v[i].y, p.v[i].z, p.omega[i].x,
                     p.omega[i].y, p.omega[i].z);
    std::fclose(f);

    double rmin = 1e300, rmax = 0.0;
    for (double r : p.radius_m) rmin = std::min(rmin, r), rmax = std::max(rmax, r);
    const auto js = dir / ("bed_" + std::to_string(n) + ".json");
    FILE* g = std::fopen(js.c_str(), "w");
    if (!g) throw std::runtime_error("cannot write " + js.string());
    std::fprintf(g,
                 "{\n  \"n\": %zu,\n  \"data_file\": \"%s\",\n  \"dt\": %.17g,\n"
                 "  \"radius_min\": %.17g,\n  \"radius_max\": %.17g,\n"
                 "  \"box\": {\"lo\": [%.17g, %.17g, %.17g], \"hi\": [%.17g, %.17g, %.17g], \"periodic\": [%s, %s, %s]},\n"
                 "  \"material\": {\"E\": 3.4e9, \"nu\": 0.35, \"rho\": 1140.0, \"restitution\": 0.5, \"mu\": 0.57,\n"
                 "               \"rolling_friction\": 0.1, \"work_of_adhesion\": 4e-3, \"edem_gamma\": 2e-3},\n"
                 "  \"wall\": {\"E\": 69e9, \"nu\": 0.33, \"mu\": 0.33, \"restitution\": 0.5, \"work_of_adhesion\": 0.0},\n"
                 "  \"floor\": {\"point\": [0, 0, 0], \"normal\": [0, 0, 1]},\n"
                 "  \"gravity\": [%.17g, %.17g, %.17g]\n}\n",
                 p.size(), data.filename().c_str(), sim.dt, rmin, rmax, d.lo.x, d.lo.y, d.lo.z, d.hi.x, d.hi.y, d.hi.z,
                 d.periodic[0] ? "true" : "false", d.periodic[1] ? "true" : "false", d.periodic[2] ? "true" : "false",
                 sim.gravity.x, sim.gravity.y, sim.gravity.z);
    std::fclose(g);
    std::fprintf(stderr, "bench_settle: exported %s and %s (dt %.4g s)\n", data.c_str(), js.c_str(), sim.dt);
}

/// Steps of the preparation (defaults: the sphere bed's; --pack-steps / --ramp-steps shorten them).
long g_pack_steps = 300000, g_ramp_steps = 30000;

void prepare(Simulation& sim) {
    // Pack frictionless (μ = μ_r = 0, e = 0.1, no adhesion) under 1000 g: frictionless spheres jam
    // dense with ~6 contacts each; then switch the benchmark's friction, rolling resistance and
    // adhesion back on and relax at 1 g.
    const Interaction keep_pp = sim.table.pair_interaction(0, 0), keep_pw = sim.table.wall_interaction(0, 0);
    Interaction pp = keep_pp, pw = keep_pw;
    pp.restitution = pw.restitution = 0.1;
    pp.sliding_friction = pw.sliding_friction = 0.0;
    pp.rolling_friction = pw.rolling_friction = 0.0;
    pp.work_of_adhesion_j_m2 = 0.0;
    sim.table.set_pair(0, 0, pp);
    sim.table.set_wall(0, 0, pw);
    sim.refresh_interaction_ranges();
    sim.gravity = {0, 0, -1000 * 9.81};
    const auto t0 = std::chrono::steady_clock::now();
    const double n = static_cast<double>(sim.particles.size());
    int s = 1;
    for (; s <= g_pack_steps; ++s) {
        sim.advance();
        if (s % 2000 == 0 && 2.0 * sim.pair_contacts() / n > 5.2) break;
    }
    // friction, rolling resistance and adhesion on while still compressed; then lower gravity
    // geometrically to 1 g so the stored elastic energy is released slowly
    sim.table.set_pair(0, 0, keep_pp);
    sim.table.set_wall(0, 0, keep_pw);
    sim.refresh_interaction_ranges();
    for (int k = 0; k < 5000; ++k) sim.advance();
    const int ramp = static_cast<int>(g_ramp_steps);
    for (int k = 0; k <= ramp; ++k) {
        sim.gravity = {0, 0, -9.81 * std::pow(1000.0, 1.0 - double(k) / ramp)};
        sim.advance();
    }
    sim.gravity = {0, 0, -9.81};
    for (int k = 0; k < 5000; ++k) sim.advance();
    std::fprintf(stderr, "bench_settle: prepared N=%zu in %d + %ld steps, %.1f s (contacts/particle %.2f, max speed %.3g m/s)\n",
                 sim.particles.size(), s, 10001 + g_ramp_steps, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 2.0 * sim.pair_contacts() / n, sim.max_speed());
}


/// Time `steps` steps of the bed in `image` (after `warmup` untimed steps) `repeats` times for
/// each thread count and print the median rate with contacts and list pairs per particle; returns
/// the median rate at the first thread count.
double measure(const std::vector<std::byte>& image, const std::function<std::unique_ptr<Simulation>()>& make, long n,
             const std::vector<long>& threads, long steps, long repeats, long warmup, const std::string& what,
             const ClumpShape& shape, const std::string& shape_name, std::size_t bodies, bool sort) {
    double base_rate = 0.0;
    double bytes_per_particle = 0.0;  // growth of the resident set for one bed (first runs; later ones reuse freed memory)
    for (long t : threads) {
#ifdef _OPENMP
        omp_set_num_threads(static_cast<int>(t));
#endif
        std::vector<double> rates;
        double contacts = 0.0, list_pairs = 0.0, inner_pairs = 0.0;
        for (long r = 0; r < repeats; ++r) {
            const double rss0 = resident_bytes();
            auto s = make();
            BinaryReader rd = BinaryReader::from_image(image, "bed", "tabor-bench-bed", 1);
            s->load_state(rd);
            if (sort) {
                s->spatial_sort = true;
                s->invalidate_neighbors();  // the next step's list build sorts
            }
            s->advance();
            for (long k = 0; k < warmup; ++k) s->advance();
            const auto t0 = std::chrono::steady_clock::now();
            for (long k = 0; k < steps; ++k) s->advance();
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            rates.push_back(static_cast<double>(n) * steps / wall);
            contacts = 2.0 * s->pair_contacts() / n;
            list_pairs = 2.0 * s->neighbors.pair_count() / n;
            inner_pairs = 2.0 * s->inner_pair_count() / n;
            bytes_per_particle = std::max(bytes_per_particle, (resident_bytes() - rss0) / n);  // upper bound: allocator slack
        }
        std::sort(rates.begin(), rates.end());
        const double med = rates[rates.size() / 2];
        if (t == threads.front()) base_rate = med;
        const std::string clump_rate =
            shape.is_clump() ? " (" + shape_name + " clumps: " + std::to_string(static_cast<long>(bodies)) + " bodies, clump-steps/s=" +
                                   std::to_string(med / static_cast<double>(shape.members.size())) + ")"
                             : "";
        std::printf("tabor settle N=%ld threads=%ld contacts/particle=%.2f list-pairs/particle=%.2f particle-steps/s=%.4g "
                    "ns/particle-step=%.1f memory<=%.0fB/particle inner-pairs/particle=%.2f (median of %ld x %ld steps%s%s)%s%s\n",
                    n, t, contacts, list_pairs, med, 1e9 / med, bytes_per_particle, inner_pairs, repeats, steps, what.c_str(),
                    sort ? ", spatial sort" : ", unsorted",
                    t == threads.front() ? "" : (" speed-up " + std::to_string(med / base_rate)).c_str(), clump_rate.c_str());
        std::fflush(stdout);
    }
    return base_rate;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<long> ns = {2000, 20000}, threads = {1, 2}, tiles;
    long steps = 2000, repeats = 3, warmup = -1;
    std::string sort_mode = "on";
    std::filesystem::path cache = "bench_cache";
    std::filesystem::path export_dir;
    std::string shape_name = "sphere";
    double aspect = 1.5;
    const char* usage =
        "usage: bench_settle [--n 2000,20000] [--threads 1,2] [--steps 2000] [--repeats 3] [--cache DIR] [--export DIR] "
        "[--shape sphere|pair] [--aspect 1.5] [--pack-steps 300000] [--ramp-steps 30000] [--tiles 1,2,3,5,7] [--warmup STEPS] [--sort on|off|both]\n";
    for (int a = 1; a < argc; ++a) {
        const std::string k = argv[a];
        const std::string v = a + 1 < argc ? argv[a + 1] : "";
        if (k == "--n") ns = parse_list(v), ++a;
        else if (k == "--threads") threads = parse_list(v), ++a;
        else if (k == "--steps") steps = std::stol(v), ++a;
        else if (k == "--repeats") repeats = std::stol(v), ++a;
        else if (k == "--cache") cache = v, ++a;
        else if (k == "--export") export_dir = v, ++a;
        else if (k == "--shape" && (v == "sphere" || v == "pair")) shape_name = v, ++a;
        else if (k == "--aspect") aspect = std::stod(v), ++a;
        else if (k == "--pack-steps") g_pack_steps = std::stol(v), ++a;
        else if (k == "--ramp-steps") g_ramp_steps = std::stol(v), ++a;
        else if (k == "--tiles") tiles = parse_list(v), ++a;
        else if (k == "--warmup") warmup = std::stol(v), ++a;
        else if (k == "--sort" && (v == "on" || v == "off" || v == "both")) sort_mode = v, ++a;
        else {
            std::fprintf(stderr, "%s", usage);
            return 2;
        }
    }
    if (!tiles.empty() && (shape_name != "sphere" || ns.size() != 1)) {
        std::fprintf(stderr, "bench_settle: --tiles repeats one sphere bed (give one --n, no --shape pair)\n%s", usage);
        return 2;
    }
    std::filesystem::create_directories(cache);
    const ClumpShape shape = shape_name == "pair" ? make_clump_shape("pair", pair_template(aspect)) : ClumpShape{};
    const std::string tag = shape_name == "pair" ? "pair" + std::to_string(aspect).substr(0, 4) + "_" : "";
    for (long n : ns) {
        const auto file = cache / ("bed_" + tag + std::to_string(n) + ".state");
        auto sim = make_bed(static_cast<std::size_t>(n), shape);
        bool loaded = false;
        if (std::filesystem::exists(file)) {
            try {
                BinaryReader r = BinaryReader::load(file, "tabor-bench-bed", 1);
                sim->load_state(r);
                loaded = true;
            } catch (const std::exception& e) {
                std::fprintf(stderr, "bench_settle: ignoring cache %s: %s\n", file.c_str(), e.what());
                sim = make_bed(static_cast<std::size_t>(n), shape);  // a failed load may have overwritten part of the state
            }
        }
        if (!loaded) {
            prepare(*sim);
            BinaryWriter w;
            sim->save_state(w);
            w.save(file, "tabor-bench-bed", 1);
        }
        if (!export_dir.empty()) export_bed(*sim, export_dir, n);
        std::vector<bool> sorts;
        if (sort_mode != "on") sorts.push_back(false);
        if (sort_mode != "off") sorts.push_back(true);
        if (tiles.empty()) {
            BinaryWriter w0;
            sim->save_state(w0);
            const std::vector<std::byte> image = w0.file_image("tabor-bench-bed", 1);
            // the restored state replaces every particle: an empty system of the same box suffices (no RSA fill per run)
            const double lx = sim->domain.length(0), ly = sim->domain.length(1), top = sim->domain.hi.z;
            for (bool sorted : sorts)
                measure(image, [&] { return make_system(lx, ly, top, shape); }, n, threads, steps, repeats,
                        std::max(warmup, 0L), "", shape, shape_name, sim->clumps.size(), sorted);
            continue;
        }
        // N sweep: the same settled bed tiled k × k; every k (k = 1 too) goes through the same
        // copy without contact history and the same untimed warm-up
        const long wu = warmup >= 0 ? warmup : 2000;
        for (bool sorted : sorts) {
            std::vector<std::pair<long, double>> sweep;  // (N, particle-steps/s at the first thread count)
            for (long k : tiles) {
                auto big = tile_bed(*sim, static_cast<int>(k));
                const long nk = static_cast<long>(big->particles.size());
                BinaryWriter w0;
                big->save_state(w0);
                const std::vector<std::byte> image = w0.file_image("tabor-bench-bed", 1);
                big.reset();
                const double lx = sim->domain.length(0), ly = sim->domain.length(1), top = sim->domain.hi.z;
                const double rate = measure(image, [&] { return make_system(k * lx, k * ly, top, {}); }, nk, threads, steps, repeats, wu,
                                            ", bed_" + std::to_string(n) + " tiled " + std::to_string(k) + "x" + std::to_string(k) + ", " +
                                                std::to_string(wu) + " warm-up steps",
                                            shape, shape_name, 0, sorted);
                sweep.emplace_back(nk, rate);
            }
            // the cost per particle-step against N: its spread around the mean of the sweep
            double mean = 0.0, lo = 1e300, hi = 0.0;
            for (const auto& [nk, rate] : sweep)
                mean += 1e9 / rate / sweep.size(), lo = std::min(lo, 1e9 / rate), hi = std::max(hi, 1e9 / rate);
            std::printf("N sweep threads=%ld%s N=%ld..%ld: ns/particle-step %.1f..%.1f, within %+.1f/%+.1f %% of the mean %.1f\n",
                        threads.front(), sorted ? " spatial sort" : " unsorted", sweep.front().first, sweep.back().first, lo, hi,
                        100.0 * (lo / mean - 1.0), 100.0 * (hi / mean - 1.0), mean);
        }
    }
    return 0;
}
