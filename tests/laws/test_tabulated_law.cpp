// Tests of the `tabulated` normal law (laws/): the monotone interpolation, the table reader and
// its errors, branch switching at the jumps, the out-of-table error, the DEM ↔ FEM parameter map,
// and the law inside the DEM force loop (evaluate_contact, per-contact branch history).
//
// The synthetic table is the JKR curve in Maugis units (P̄ = Ā³ − √(6Ā³), Δ̄ = Ā² − (2/3)√(6Ā);
// Maugis 1992): its displacement-controlled separation is at Ā = 6^{−1/3}, Δ̄_c = −3·6^{−2/3} =
// −0.9086, and its pull-off P̄ = −1.5 at Ā³ = 3/2; with an approach branch P̄ = −0.2/(1 + Δ̄²) from
// Δ̄ = −3 to the jump-in at Δ̄ = 0 (made up: only its shape matters here).
#include "tabor/laws/parameter_map.hpp"
#include "tabor/laws/tabulated_law.hpp"
#include "tabor/dem/contact_force.hpp"
#include "tabor/core/binary_io.hpp"
#include "tabor/dem/simulation.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

using namespace tabor;
using contact::Branch;
using Status = contact::TabulatedEvaluation::Status;
namespace fs = std::filesystem;

namespace {

constexpr double pi = std::numbers::pi;

contact::TabulatedLaw jkr_table(int n = 120) {
    std::vector<double> ax, af, cx, cf, ca;
    for (int k = 0; k <= 30; ++k) {
        const double x = -3.0 + 3.0 * k / 30.0;
        ax.push_back(x);
        af.push_back(-0.2 / (1.0 + x * x));
    }
    const double a0 = std::pow(6.0, -1.0 / 3.0), a1 = 3.0;  // Δ̄_max = 9 − (2/3)√18 = 6.17
    for (int k = 0; k <= n; ++k) {
        const double A = a0 + (a1 - a0) * k / n;
        cx.push_back(A * A - 2.0 / 3.0 * std::sqrt(6.0 * A));
        cf.push_back(A * A * A - std::sqrt(6.0 * A * A * A));
        ca.push_back(A);
    }
    return contact::TabulatedLaw(5.0, ax, af, {}, cx, cf, ca, {{"note", "synthetic JKR"}});
}

fs::path temp_file(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("tabor_tab_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d / name;
}

std::string write_text(const std::string& name, const std::string& text) {
    const fs::path p = temp_file(name);
    std::ofstream(p) << text;
    return p.string();
}

std::string read_error(const std::string& path) {
    try {
        (void)contact::read_tabulated_law(path);
    } catch (const contact::TableError& e) {
        return e.what();
    }
    return "accepted";
}

bool contains(const std::string& s, const std::string& p) { return s.find(p) != std::string::npos; }

}  // namespace

TEST(MonotoneCubic, StaysBetweenNeighboursAndKeepsExtrema) {
    // non-monotone data with a sharp minimum: PCHIP must not overshoot any interval
    const std::vector<double> x{0, 0.1, 0.2, 0.5, 1.0, 1.05, 2.0}, y{0, -1, -1.5, -1.2, 0.3, 2.0, 2.1};
    const contact::MonotoneCubic f(x, y);
    for (std::size_t k = 0; k + 1 < x.size(); ++k)
        for (int s = 0; s <= 100; ++s) {
            const double xi = x[k] + (x[k + 1] - x[k]) * s / 100.0, v = f(xi);
            EXPECT_GE(v, std::min(y[k], y[k + 1]) - 1e-14) << xi;
            EXPECT_LE(v, std::max(y[k], y[k + 1]) + 1e-14) << xi;
        }
    for (std::size_t k = 0; k < x.size(); ++k) EXPECT_DOUBLE_EQ(f(x[k]), y[k]);
    EXPECT_EQ(f.slopes()[2], 0.0);  // local minimum of the data: zero slope (the pull-off is the data's)
    EXPECT_THROW(contact::MonotoneCubic({0, 0}, {1, 2}), std::invalid_argument);
    EXPECT_THROW(contact::MonotoneCubic({0}, {1}), std::invalid_argument);
}

TEST(MonotoneCubic, MonotoneDataGiveAMonotoneInterpolant) {
    std::vector<double> x, y;
    for (int k = 0; k < 12; ++k) { x.push_back(k * k * 0.1); y.push_back(std::tanh(k - 6.0) + 0.01 * k); }
    const contact::MonotoneCubic f(x, y);
    double prev = -1e300;
    for (int s = 0; s <= 5000; ++s) {
        const double v = f(x.back() * s / 5000.0);
        EXPECT_GE(v, prev - 1e-15);
        prev = v;
    }
}

TEST(TabulatedLaw, BranchSwitchingAtTheJumps) {
    const auto law = jkr_table();
    EXPECT_NEAR(law.jump_out_delta(), -3.0 * std::pow(6.0, -2.0 / 3.0), 1e-12);  // first contact row: Ā = 6^{-1/3}
    EXPECT_NEAR(law.jump_out_delta(), -0.9086, 1e-4);  // JKR separation under displacement control (Maugis 1992)
    EXPECT_NEAR(law.pull_off_force_bar(), -1.5, 2e-3);  // JKR pull-off 1.5πwR*, sampled
    // approach: no force beyond the table, the approach curve, then the jump-in to the contact branch at Δ̄ = 0
    EXPECT_EQ(law.evaluate(-3.5, Branch::approach).status, Status::no_interaction);
    auto e = law.evaluate(-1.0, Branch::approach);
    EXPECT_EQ(e.status, Status::active);
    EXPECT_EQ(e.branch, Branch::approach);
    EXPECT_NEAR(e.point.force_bar, -0.1, 1e-12);  // a data point: −0.2/(1+1)
    e = law.evaluate(0.0, Branch::approach);
    EXPECT_EQ(e.branch, Branch::contact);
    EXPECT_LT(e.point.force_bar, -1.0);  // jumped to the JKR branch (−1.5 … −0.9 near Δ̄ = 0)
    // on the contact branch the same Δ̄ = −0.5 gives the adhesive neck's force, on approach the tail's
    const auto c = law.evaluate(-0.5, Branch::contact), a = law.evaluate(-0.5, Branch::approach);
    EXPECT_EQ(c.branch, Branch::contact);
    EXPECT_EQ(a.branch, Branch::approach);
    EXPECT_LT(c.point.force_bar, -1.0);
    EXPECT_NEAR(a.point.force_bar, -0.16, 1e-3);
    EXPECT_GT(c.point.contact_radius_bar, 0.5);
    EXPECT_EQ(a.point.contact_radius_bar, 0.0);
    // jump-out below Δ̄_out: back on the approach branch
    e = law.evaluate(-0.95, Branch::contact);
    EXPECT_EQ(e.branch, Branch::approach);
    EXPECT_NEAR(e.point.force_bar, -0.2 / (1 + 0.95 * 0.95), 2e-3);
    // deeper than the FEM went: refused
    EXPECT_EQ(law.evaluate(law.delta_max() + 1e-9, Branch::contact).status, Status::above_table);
    EXPECT_EQ(law.evaluate(law.delta_max(), Branch::contact).status, Status::active);
}

TEST(TabulatedLaw, RoundTripThroughTheFile) {
    const auto law = jkr_table();
    const fs::path p = temp_file("roundtrip.csv");
    contact::write_tabulated_law(p, law);
    const auto back = contact::read_tabulated_law(p);
    EXPECT_DOUBLE_EQ(back.tabor_parameter(), 5.0);
    EXPECT_EQ(back.metadata().at("note"), "synthetic JKR");
    ASSERT_EQ(back.contact_force().x().size(), law.contact_force().x().size());
    for (double x : {-0.9, -0.5, 0.0, 0.2})
        EXPECT_NEAR(back.on_branch(Branch::contact, x).force_bar, law.on_branch(Branch::contact, x).force_bar, 1e-10);
    EXPECT_EQ(back.source_file, p.string());
}

TEST(TabulatedLaw, MalformedFilesNameFileLineAndExpectation) {
    const std::string hdr = "# tabor tabulated normal law v1\n# tabor_parameter = 1.0\nbranch,delta_bar,force_bar,contact_radius_bar\n";
    const std::string rows = "approach,-3,-0.01,0\napproach,-1,-0.2,0\ncontact,-1,-0.5,0.5\ncontact,0,-0.9,0.8\ncontact,1,0.5,1\n";
    EXPECT_EQ(read_error(write_text("ok.csv", hdr + rows)), "accepted");
    std::string m = read_error(temp_file("missing.csv").string());
    EXPECT_TRUE(contains(m, "missing.csv") && contains(m, "cannot open")) << m;
    m = read_error(write_text("first.csv", "delta,force\n" + rows));
    EXPECT_TRUE(contains(m, "first.csv:1: expected the first line")) << m;
    m = read_error(write_text("cols.csv", "# tabor tabulated normal law v1\n# tabor_parameter = 1\ndelta,force\n" + rows));
    EXPECT_TRUE(contains(m, "cols.csv:3: expected the column header")) << m;
    m = read_error(write_text("num.csv", hdr + "approach,-3,abc,0\n" + rows));
    EXPECT_TRUE(contains(m, "num.csv:4: expected a finite number in column 3, got 'abc'")) << m;
    m = read_error(write_text("order.csv", hdr + "approach,-3,-0.01,0\napproach,-3,-0.02,0\n" + rows));
    EXPECT_TRUE(contains(m, "order.csv:5: expected delta_bar strictly increasing")) << m;
    m = read_error(write_text("branch.csv", hdr + "loading,-3,-0.01,0\n" + rows));
    EXPECT_TRUE(contains(m, "branch.csv:4: expected branch 'approach' or 'contact', got 'loading'")) << m;
    m = read_error(write_text("mu.csv", "# tabor tabulated normal law v1\nbranch,delta_bar,force_bar,contact_radius_bar\n" + rows));
    EXPECT_TRUE(contains(m, "tabor_parameter")) << m;
    m = read_error(write_text("short.csv", hdr + "approach,-3,-0.01,0\napproach,-1,-0.2,0\ncontact,1,0.5,1\n"));
    EXPECT_TRUE(contains(m, "at least 2 'contact' rows")) << m;
    // the jump-out must land on the approach branch
    m = read_error(write_text("gap.csv", hdr + "approach,-0.5,-0.01,0\napproach,0,-0.2,0\ncontact,-1,-0.5,0.5\ncontact,1,0.5,1\n"));
    EXPECT_TRUE(contains(m, "gap.csv") && contains(m, "above the jump-out")) << m;
}

TEST(ParameterMap, MaugisScalesAndTheirInverse) {
    // PA6 pair of data/pa6_sls_powder.toml: R = 27.5 µm (R* = 13.75 µm), E = 3.4 GPa, ν = 0.35 → E* = E/(2(1−ν²))
    const double R = 13.75e-6, E = 3.4e9 / (2 * (1 - 0.35 * 0.35)), gamma = 2e-3;
    const double w = contact::work_of_adhesion_from_edem_gamma(gamma);
    EXPECT_DOUBLE_EQ(w, 4e-3);  // EDEM Γ = w/2
    const double z0 = contact::equilibrium_distance_for_tabor(R, E, w, 1.0);
    const auto s = contact::maugis_scales({R, E, w, z0});
    EXPECT_NEAR(s.tabor_parameter, 1.0, 1e-12);
    const double K = 4 * E / 3;
    EXPECT_NEAR(s.force_n, pi * w * R, 1e-20);
    EXPECT_NEAR(s.approach_m / std::cbrt(pi * pi * w * w * R / (K * K)), 1.0, 1e-14);
    EXPECT_NEAR(s.contact_radius_m * s.contact_radius_m / (s.approach_m * R), 1.0, 1e-12);  // a_s² = δ_s R*
    EXPECT_NEAR(s.z0_over_approach, std::cbrt(16.0 / (9.0 * pi * pi)), 1e-12);             // = 0.5647/μ
    // the JKR separation overlap in these units is −(3/4)(π²w²R*/E*²)^{1/3} / δ_s = −0.9086 (Johnson 1985 §5.5)
    const double dc = -0.75 * std::cbrt(pi * pi * w * w * R / (E * E));
    EXPECT_NEAR(contact::to_nondimensional(s, dc, 0).overlap_m, -0.75 * std::cbrt(16.0 / 9.0), 1e-12);
    const auto d = contact::to_dimensional(s, -0.5, -1.5);
    const auto nd = contact::to_nondimensional(s, d.overlap_m, d.force_n);
    EXPECT_NEAR(nd.overlap_m, -0.5, 1e-14);
    EXPECT_NEAR(nd.force_n, -1.5, 1e-14);
    // μ scales as R*^{1/3}: an 8× larger contact has twice the Tabor parameter at the same z0
    EXPECT_NEAR(contact::maugis_scales({8 * R, E, w, z0}).tabor_parameter, 2.0, 1e-12);
    EXPECT_THROW(contact::maugis_scales({R, E, w, 0.0}), std::invalid_argument);
}

TEST(TabulatedLaw, InTheDemForceLoopWithBranchHistory) {
    auto law = std::make_shared<const contact::TabulatedLaw>(jkr_table());
    dem::PairCoefficients c;
    c.e_star_pa = 1.94e9;
    c.in.normal = dem::NormalModel::tabulated;
    c.in.work_of_adhesion_j_m2 = 4e-3;
    c.in.tabulated = law;
    c.in.tabulated_law_file = "synthetic.csv";
    const double R = 13.75e-6;
    c.in.equilibrium_distance_m = contact::equilibrium_distance_for_tabor(R, c.e_star_pa, 4e-3, 5.0);
    const auto sc = contact::maugis_scales({R, c.e_star_pa, 4e-3, c.in.equilibrium_distance_m});
    EXPECT_NEAR(dem::interaction_range_m(c, R), 3.0 * sc.approach_m, 1e-18);
    dem::ContactInput q;
    q.r_star_m = R;
    q.m_star_kg = 1e-10;
    q.normal = {1, 0, 0};
    dem::ContactState h;
    auto at = [&](double xbar) {
        q.overlap_m = xbar * sc.approach_m;
        return dem::evaluate_contact(c, q, h, 1e-9);
    };
    auto r = at(-3.5);
    EXPECT_FALSE(r.active);
    r = at(-1.0);
    ASSERT_TRUE(r.active);
    EXPECT_NEAR(r.normal_force_n, -0.1 * sc.force_n, 1e-12 * sc.force_n);
    EXPECT_EQ(h.touching, 0u);
    r = at(0.01);
    EXPECT_EQ(h.touching, 1u);  // jumped in
    r = at(-0.5);
    EXPECT_EQ(h.touching, 1u);  // stays on the contact branch while withdrawing
    EXPECT_NEAR(r.normal_force_n, law->on_branch(Branch::contact, -0.5).force_bar * sc.force_n, 1e-9 * sc.force_n);
    EXPECT_NEAR(r.contact_radius_m, law->on_branch(Branch::contact, -0.5).contact_radius_bar * sc.contact_radius_m, 1e-12 * sc.contact_radius_m);
    r = at(-0.95);
    EXPECT_EQ(h.touching, 0u);  // jumped out
    // deeper than the table: an error, reported to the caller
    r = at(law->delta_max() * 1.01);
    EXPECT_EQ(r.law_error, dem::ContactResult::LawError::above_table);
    // a contact whose μ is not the table's (8× larger R*: μ doubles) is refused at its first evaluation
    dem::ContactState fresh;
    q.r_star_m = 8 * R;
    q.overlap_m = -1.0 * sc.approach_m;
    r = dem::evaluate_contact(c, q, fresh, 1e-9);
    EXPECT_EQ(r.law_error, dem::ContactResult::LawError::tabor_parameter);
    EXPECT_NEAR(r.law_error_value, 10.0, 1e-9);
}

namespace {
/// An empty engine for two 55 µm PA6 spheres ("powder") whose contact is the tabulated `law`
/// (w = 4e-3 J/m², file name "synthetic.csv") with the rest of `in` (damping, friction, z0) as given;
/// 10 % of the Rayleigh step. The caller adds the particles.
std::unique_ptr<dem::Simulation> tabulated_pa6_pair(std::shared_ptr<const contact::TabulatedLaw> law, dem::Interaction in) {
    auto sim = std::make_unique<dem::Simulation>();
    const dem::Material pa6{"pa6", 3.4e9, 0.35, 1140.0};
    sim->species.push_back({"powder", pa6, dem::SizeDistribution::mono(55e-6)});
    sim->domain.lo = {-1e-3, -1e-3, -1e-3};
    sim->domain.hi = {1e-3, 1e-3, 1e-3};
    sim->table = dem::InteractionTable({pa6}, {});
    in.normal = dem::NormalModel::tabulated;
    in.work_of_adhesion_j_m2 = 4e-3;
    in.tabulated = std::move(law);
    in.tabulated_law_file = "synthetic.csv";
    sim->table.set_pair(0, 0, in);
    sim->timestep_fraction = 0.1;
    return sim;
}
}  // namespace

TEST(TabulatedLaw, ForceLoopNamesTheContactThatLeavesTheTable) {
    // two PA6 spheres through the real engine: a contact whose μ differs from the table's is an
    // error naming the particles, the species, μ and the file; so is an overlap above Δ̄_max
    auto law = std::make_shared<const contact::TabulatedLaw>(jkr_table());
    auto run = [&](double z0, double speed) -> std::string {
        dem::Interaction in;
        in.sliding_friction = 0.0;
        in.equilibrium_distance_m = z0;
        auto made = tabulated_pa6_pair(law, in);
        dem::Simulation& sim = *made;
        const double R = 27.5e-6;
        sim.add_particle(0, R, {-R - 0.25e-9, 0, 0}, {speed, 0, 0});  // gap 0.5 nm: inside the range 3δ_s = 2.1 nm
        sim.add_particle(0, R, {R + 0.25e-9, 0, 0}, {-speed, 0, 0});
        try {
            sim.initialize();
            for (int k = 0; k < 20000; ++k) sim.advance();
        } catch (const std::runtime_error& e) {
            return e.what();
        }
        return "no error";
    };
    const double Rs = 13.75e-6, Es = 3.4e9 / (2 * (1 - 0.35 * 0.35));
    const double z0_ok = contact::equilibrium_distance_for_tabor(Rs, Es, 4e-3, 5.0);
    // μ = 2.5 instead of 5 (z0 twice as large): refused at the first evaluation
    std::string m = run(2.0 * z0_ok, 0.0);
    EXPECT_TRUE(contains(m, "synthetic.csv") && contains(m, "species 'powder' and 'powder'") && contains(m, "Tabor parameter 2.5") &&
                contains(m, "table is for 5"))
        << m;
    // the right μ, driven into each other at 1 m/s: deeper than Δ̄_max = 6.17 of the synthetic table
    m = run(z0_ok, 1.0);
    EXPECT_TRUE(contains(m, "above the table's deepest state") && contains(m, "between particles")) << m;
}

TEST(TabulatedLaw, CheckpointCarriesTheTableAndTheBranch) {
    // checkpoint version 6: the table travels in the interaction table (a restart needs no file),
    // the branch in ContactState.touching; a restored run continues bit for bit
    auto law = std::make_shared<const contact::TabulatedLaw>(jkr_table());
    auto make = [&] {
        dem::Interaction in;
        in.restitution = 0.9;
        const double Rs = 13.75e-6, Es = 3.4e9 / (2 * (1 - 0.35 * 0.35));
        in.equilibrium_distance_m = contact::equilibrium_distance_for_tabor(Rs, Es, 4e-3, 5.0);
        return tabulated_pa6_pair(law, in);
    };
    auto a = make();
    const double R = 27.5e-6;
    a->add_particle(0, R, {-R - 0.25e-9, 0, 0}, {1e-3, 0, 0});
    a->add_particle(0, R, {R + 0.25e-9, 0, 0}, {-1e-3, 0, 0});
    a->initialize();
    for (int k = 0; k < 200; ++k) a->advance();
    ASSERT_EQ(a->pair_contacts(), 1u);
    tabor::BinaryWriter w;
    a->save_state(w);
    auto b = make();
    b->table.set_pair(0, 0, dem::Interaction{});  // load_state must bring the tabulated law back
    tabor::BinaryReader r = tabor::BinaryReader::from_image(w.file_image("t", 1), "memory", "t", 1);
    b->load_state(r);
    const dem::Interaction& in = b->table.pair_interaction(0, 0);
    ASSERT_EQ(in.normal, dem::NormalModel::tabulated);
    ASSERT_TRUE(in.tabulated);
    EXPECT_EQ(in.tabulated_law_file, "synthetic.csv");
    EXPECT_EQ(in.tabulated->contact_force().y(), law->contact_force().y());
    for (int k = 0; k < 300; ++k) {
        a->advance();
        b->advance();
    }
    EXPECT_EQ(a->particles.x[0].x, b->particles.x[0].x);
    EXPECT_EQ(a->particles.v[1].x, b->particles.v[1].x);
}

// The shipped FEM tables (data/fem_tables/pa6_mu*/, made by `tabor fem examples/fem/tabulated_pa6_mu*.toml`):
// each is read by the DEM reader, carries the Tabor parameter its folder names, and their pull-offs
// follow the Lennard-Jones/Maugis trend: between the JKR (1.5 πwR*) and DMT (2 πwR*) limits and
// falling as μ grows (Maugis 1992; Greenwood 1997; the FEM's own trend is checked by fem_maugis).
TEST(ShippedTables, PullOffLiesBetweenJkrAndDmtAndFallsWithTheTaborParameter) {
    const std::vector<std::pair<std::string, double>> tables = {{"pa6_mu0.75", 0.75}, {"pa6_mu1", 1.0}, {"pa6_mu1.2", 1.2}};
    double previous = 2.0;
    for (const auto& [dir, mu] : tables) {
        const contact::TabulatedLaw law =
            contact::read_tabulated_law(fs::path(TABOR_SOURCE_DIR) / "data" / "fem_tables" / dir / "tabulated_law.csv");
        EXPECT_NEAR(law.tabor_parameter(), mu, 1e-6 * mu) << dir;
        const double p = std::abs(law.pull_off_force_bar());
        EXPECT_GT(p, 1.5) << dir;
        EXPECT_LT(p, 2.0) << dir;
        EXPECT_LT(p, previous) << dir;
        previous = p;
        EXPECT_LT(law.jump_in_delta(), 0.0) << dir;   // the jump-in happens before contact (negative approach)
        EXPECT_GT(law.delta_max(), 5.0) << dir;       // deep enough for the impacts of tabulated_impact (Δ̄ ≤ 5.4)
    }
}
