// Verification cases for rigid multi-sphere clumps (dem/include/tabor/dem/clump.hpp), run through
// the real DEM engine where an engine is involved:
//   clump_mass_properties  — union of spheres (column integration) vs the closed-form sphere and
//                            two-sphere union (rigid_body.hpp), and its convergence;
//   clump_free_rotation    — a torque-free asymmetric clump: energy and angular momentum kept,
//                            ω(t) against the Jacobi-elliptic solution and CVODE on Euler's equations;
//   clump_rest_on_plane    — a pair and a flat triplet dropped tilted onto a plane come to rest in
//                            the stable orientation, at the Hertz static overlap;
//   clump_rayleigh_step    — the time step is set by the smallest member sphere.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tabor/dem/clump.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/dem/simulation.hpp"
#include "tabor/verification/harness.hpp"
#include "tabor/verification/rigid_body.hpp"

namespace tabor::verification {

namespace {

/// Tolerances, stated once.
struct ClumpTolerances {
    double mass_properties = 1e-5;  ///< clump.hpp's accuracy statement at n = 800
    double energy = 1e-6;           ///< relative, over many periods at a small step
    double angular_momentum = 1e-6; ///< relative, likewise
    /// ω(t) over the whole run (20 periods) on the scale |ω(0)|: NO_SQUISH is second order, its
    /// phase error grows linearly in time; at ω h = 1e-3 rad per step it is ~1e-5 per period
    double omega = 1e-3;
    double references_agree = 1e-8;  ///< Jacobi closed form vs CVODE (rtol 1e-12)
    double rest_overlap = 0.01;      ///< 1 % of the Hertz static overlap
    double rest_tilt = 0.01;         ///< tilt angle on the scale δ_static / L (rad)
    double rayleigh = 1e-14;         ///< the same formula: round-off
};
constexpr ClumpTolerances kClumpTol{};

const char* kClosedUnion = "formula: union of two spheres as a solid of revolution, exact piecewise-polynomial quadrature "
                           "(verification/src/rigid_body.cpp); volume cross-checked against the lens formula";
const char* kSphere = "formula: solid sphere V = 4πr³/3, I = (2/5) V r² (unit density)";

dem::Material pa6() { return {"pa6", 3.4e9, 0.35, 1140.0}; }

/// A one-species simulation of clumps of `shape`, PA6, Hertz–Mindlin, no walls.
std::unique_ptr<dem::Simulation> clump_simulation(const dem::ClumpShape& shape, double d, double half_box) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"clump", pa6(), dem::SizeDistribution::mono(d), shape});
    sim->domain.lo = {-half_box, -half_box, -half_box};
    sim->domain.hi = {half_box, half_box, half_box};
    return sim;
}

CaseResult mass_properties_case(bool quick) {
    CaseResult r;
    const std::string name = "clump_mass_properties";
    // single sphere, off the origin
    {
        const double rr = 0.7;
        const tabor::Vec3 c{0.3, -0.2, 1.1};
        const dem::MassProperties mp = dem::union_mass_properties({{c, rr}});
        const double v = 4.0 / 3.0 * M_PI * rr * rr * rr, i = 0.4 * v * rr * rr;
        r.checks.push_back(make_check(name, "sphere_volume", mp.volume_m3, v, kClumpTol.mass_properties, kSphere));
        r.checks.push_back(make_check_on_scale(name, "sphere_centroid_x", mp.centroid_m.x, c.x, 2 * rr, kClumpTol.mass_properties, kSphere, 0.0,
                                               "error on the scale of the diameter"));
        r.checks.push_back(make_check(name, "sphere_inertia_xx", mp.inertia_m5[0][0], i, kClumpTol.mass_properties, kSphere));
        r.checks.push_back(make_check(name, "sphere_inertia_zz", mp.inertia_m5[2][2], i, kClumpTol.mass_properties, kSphere));
    }
    // two-sphere unions: equal (a pair of aspect ratio 1.5) and unequal, along an oblique axis
    struct Pair { const char* label; double r1, r2, d; };
    for (const Pair& p : {Pair{"equal_pair", 1.0, 1.0, 1.0}, Pair{"unequal_pair", 1.0, 0.6, 1.1}}) {
        const tabor::Vec3 axis = tabor::normalized(tabor::Vec3{1.0, 2.0, -0.5});
        const tabor::Vec3 c1{0.2, 0.1, -0.3};
        const dem::MassProperties mp = dem::union_mass_properties({{c1, p.r1}, {c1 + p.d * axis, p.r2}});
        const AxialUnion u = two_sphere_union(p.r1, p.r2, p.d);
        const double v_lens = 4.0 / 3.0 * M_PI * (std::pow(p.r1, 3) + std::pow(p.r2, 3)) - sphere_lens_volume(p.r1, p.r2, p.d);
        const std::string l = p.label;
        r.checks.push_back(make_check(name, l + "_volume", mp.volume_m3, u.volume, kClumpTol.mass_properties, kClosedUnion));
        r.checks.push_back(make_check(name, l + "_volume_by_lens_formula", u.volume, v_lens, 1e-12,
                                      "formula: V1 + V2 − π(r1+r2−d)²(d²+2d(r1+r2)−3(r1−r2)²)/(12d) (the two closed forms agree)"));
        const double zc = tabor::dot(mp.centroid_m - c1, axis);
        r.checks.push_back(make_check_on_scale(name, l + "_centroid_along_axis", zc, u.centroid_z, p.d + p.r1 + p.r2,
                                               kClumpTol.mass_properties, kClosedUnion, 0.0, "error on the scale of the clump's length"));
        // moments about the axis and across it, from the tensor: a·I·a and (tr I − a·I·a)/2
        double aia = 0.0, tr = 0.0;
        for (int a = 0; a < 3; ++a) {
            tr += mp.inertia_m5[a][a];
            for (int b = 0; b < 3; ++b) aia += axis[a] * mp.inertia_m5[a][b] * axis[b];
        }
        r.checks.push_back(make_check(name, l + "_axial_moment", aia, u.axial_moment, kClumpTol.mass_properties, kClosedUnion));
        r.checks.push_back(make_check(name, l + "_transverse_moment", 0.5 * (tr - aia), u.transverse_moment, kClumpTol.mass_properties,
                                      kClosedUnion));
    }
    // convergence of the column integration (reported, not checked)
    std::vector<double> ns, ev, ea, et;
    const AxialUnion u = two_sphere_union(1.0, 0.6, 1.1);
    for (int n : quick ? std::vector<int>{100, 200, 400, 800} : std::vector<int>{50, 100, 200, 400, 800, 1600, 3200}) {
        const dem::MassProperties mp = dem::union_mass_properties({{{0, 0, 0}, 1.0}, {{0, 0, 1.1}, 0.6}}, n);
        ns.push_back(n);
        ev.push_back(std::abs(mp.volume_m3 / u.volume - 1.0));
        ea.push_back(std::abs(mp.inertia_m5[2][2] / u.axial_moment - 1.0));
        et.push_back(std::abs(mp.inertia_m5[0][0] / u.transverse_moment - 1.0));
    }
    Curve cv{name, "error_vs_resolution", "columns per side n", "relative error", {"volume", "axial_moment", "transverse_moment"}, ns, {ev, ea, et}};
    cv.log_x = cv.log_y = true;
    r.curves.push_back(cv);
    return r;
}

/// The asymmetric clump of the free-rotation case: four unequal spheres, no symmetry axis.
dem::ClumpShape asymmetric_shape() {
    return dem::make_clump_shape("spheres", {{{0, 0, 0}, 1.0}, {{1.3, 0, 0}, 0.7}, {{0, 0.9, 0}, 0.6}, {{0.4, 0.3, 0.8}, 0.45}});
}

struct FreeRotationRun {
    double energy_drift = 0.0, momentum_drift = 0.0, omega_error_jacobi = 0.0, omega_error_cvode = 0.0, refs_disagree = 0.0;
    double periods = 0.0, omega_h = 0.0, fraction = 0.0, parameter_m = 0.0;
    std::array<double, 3> inertia{};
    std::vector<double> t, w1, w2, w3, w1_ref, w2_ref, w3_ref;
};

/// One torque-free clump through the DEM engine at `fraction` of the Rayleigh step; |ω|·h = omega_h
/// at that fraction for 0.2 (so the rotation per step scales with the fraction).
FreeRotationRun free_rotation(double fraction, double periods, bool record) {
    const double d = 100e-6;
    auto sim = clump_simulation(asymmetric_shape(), d, 1e-3);
    sim->timestep_fraction = fraction;
    sim->initialize();
    const dem::ClumpShape& s = sim->species[0].shape;
    const double rho = 1140.0, d5 = std::pow(d, 5);
    const std::array<double, 3> inertia{rho * s.principal_m5[0] * d5, rho * s.principal_m5[1] * d5, rho * s.principal_m5[2] * d5};
    // start (ω1, 0, ω3) in the body frame, tumbling about axis 3 (M² > 2EI2) with a large nutation:
    // ω1² = 0.7 × the separatrix value I3(I3 − I2)ω3² / (I1(I2 − I1))
    const double h20 = 0.2 * sim->rayleigh_time_step();
    const double wmag = 1e-3 / h20;  // 1e-3 rad per step at 20 % of the Rayleigh step
    const double ratio = std::sqrt(0.7 * inertia[2] * (inertia[2] - inertia[1]) / (inertia[0] * (inertia[1] - inertia[0])));
    const double w3 = wmag / std::sqrt(1.0 + ratio * ratio), w1 = ratio * w3;
    const EulerTop top(inertia, w1, w3);
    const tabor::Vec3 w0{w1, 0.0, w3};  // q = identity: body = lab
    sim->add_clump(0, d, {0, 0, 0}, {}, {}, w0);
    sim->initialize();
    const dem::Clump& c0 = sim->clumps[0];
    const double e0 = sim->rotational_kinetic_energy();
    const tabor::Vec3 l0 = dem::rotate(c0.q, c0.angular_momentum_body);
    FreeRotationRun out;
    out.fraction = fraction;
    out.parameter_m = top.parameter();
    out.inertia = inertia;
    out.omega_h = wmag * sim->dt;
    const double t_end = periods * top.period();
    const std::size_t steps = static_cast<std::size_t>(std::ceil(t_end / sim->dt));
    const std::size_t every = std::max<std::size_t>(1, steps / 400);
    std::vector<double> times;
    std::vector<tabor::Vec3> w_dem;
    for (std::size_t k = 1; k <= steps; ++k) {
        if (sim->advance()) throw std::runtime_error("clump_free_rotation: the DEM run failed");
        const dem::Clump& c = sim->clumps[0];
        const double e = sim->rotational_kinetic_energy();
        out.energy_drift = std::max(out.energy_drift, std::abs(e / e0 - 1.0));
        out.momentum_drift = std::max(out.momentum_drift, tabor::norm(dem::rotate(c.q, c.angular_momentum_body) - l0) / tabor::norm(l0));
        if (k % every == 0 || k == steps) {
            times.push_back(sim->time);
            const tabor::Vec3& L = c.angular_momentum_body;
            w_dem.push_back({L.x / inertia[0], L.y / inertia[1], L.z / inertia[2]});
        }
    }
    out.periods = sim->time / top.period();
    const auto w_cv = euler_equations_cvode(inertia, {w1, 0.0, w3}, times);
    const double scale = std::hypot(w1, w3);
    for (std::size_t k = 0; k < times.size(); ++k) {
        const auto wj = top.omega(times[k]);
        double ej = 0, ec = 0, er = 0;
        for (int a = 0; a < 3; ++a) {
            ej = std::max(ej, std::abs(w_dem[k][a] - wj[a]));
            ec = std::max(ec, std::abs(w_dem[k][a] - w_cv[k][a]));
            er = std::max(er, std::abs(wj[a] - w_cv[k][a]));
        }
        out.omega_error_jacobi = std::max(out.omega_error_jacobi, ej / scale);
        out.omega_error_cvode = std::max(out.omega_error_cvode, ec / scale);
        out.refs_disagree = std::max(out.refs_disagree, er / scale);
        if (record) {
            out.t.push_back(times[k]);
            out.w1.push_back(w_dem[k][0]);
            out.w2.push_back(w_dem[k][1]);
            out.w3.push_back(w_dem[k][2]);
            out.w1_ref.push_back(wj[0]);
            out.w2_ref.push_back(wj[1]);
            out.w3_ref.push_back(wj[2]);
        }
    }
    return out;
}

CaseResult free_rotation_case(bool quick) {
    CaseResult r;
    const std::string name = "clump_free_rotation";
    const char* src_e = "law: the energy of a torque-free body is constant (its value at t = 0)";
    const char* src_l = "law: the lab-frame angular momentum of a torque-free body is constant (its value at t = 0)";
    const char* src_j = "formula: Jacobi-elliptic solution of Euler's equations, Landau & Lifshitz §37 (verification/src/rigid_body.cpp)";
    const char* src_c = "solver: SUNDIALS CVODE (Adams, rtol 1e-12) on Euler's equations (verification/src/rigid_body.cpp)";
    const double periods = quick ? 3.0 : 20.0;
    const FreeRotationRun main = free_rotation(0.2, periods, true);
    const std::string note = fmt::format("{:.1f} periods of ω, |ω|h = {:.2g} rad per step, NO_SQUISH", main.periods, main.omega_h);
    r.checks.push_back(make_check_on_scale(name, "max_energy_drift", main.energy_drift, 0.0, 1.0, kClumpTol.energy, src_e, 0.2, note));
    r.checks.push_back(
        make_check_on_scale(name, "max_angular_momentum_drift", main.momentum_drift, 0.0, 1.0, kClumpTol.angular_momentum, src_l, 0.2, note));
    r.checks.push_back(make_check_on_scale(name, "max_omega_error_vs_jacobi", main.omega_error_jacobi, 0.0, 1.0, kClumpTol.omega, src_j, 0.2,
                                           note + "; max |Δω_k| / |ω(0)|"));
    r.checks.push_back(make_check_on_scale(name, "max_omega_error_vs_cvode", main.omega_error_cvode, 0.0, 1.0, kClumpTol.omega, src_c, 0.2,
                                           note + "; max |Δω_k| / |ω(0)|"));
    r.checks.push_back(make_check_on_scale(name, "jacobi_vs_cvode", main.refs_disagree, 0.0, 1.0, kClumpTol.references_agree, src_c, 0.0,
                                           "the two references agree (max |Δω_k| / |ω(0)|)"));
    r.curves.push_back(Curve{name, "omega_body", "t_s", "omega_rad_s", {"dem_w1", "dem_w2", "dem_w3", "jacobi_w1", "jacobi_w2", "jacobi_w3"},
                             main.t, {main.w1, main.w2, main.w3, main.w1_ref, main.w2_ref, main.w3_ref}});
    // time-step sweep: errors and observed order (reported)
    std::vector<double> fr, ee, eo;
    for (double f : quick ? std::vector<double>{0.1, 0.4} : std::vector<double>{0.05, 0.1, 0.2, 0.4, 1.0}) {
        const FreeRotationRun run = f == 0.2 ? main : free_rotation(f, quick ? 1.0 : 5.0, false);
        fr.push_back(f);
        ee.push_back(run.energy_drift);
        eo.push_back(run.omega_error_jacobi);
    }
    Curve conv{name, "error_vs_timestep", "timestep_fraction_of_rayleigh", "relative error", {"max_energy_drift", "max_omega_error"}, fr, {ee, eo}};
    conv.log_x = conv.log_y = true;
    r.curves.push_back(conv);
    auto order = [](const std::vector<double>& x, const std::vector<double>& y) {
        return std::log(y.back() / y.front()) / std::log(x.back() / x.front());
    };
    r.extra["observed_order"] = {{"max_energy_drift", order(fr, ee)}, {"max_omega_error", order(fr, eo)}};
    r.extra["periods"] = main.periods;
    r.extra["jacobi_parameter_m"] = main.parameter_m;
    r.extra["principal_moments_kg_m2"] = main.inertia;
    r.extra["omega_h_rad"] = main.omega_h;
    r.extra["integrator"] = "NO_SQUISH (Miller et al. 2002), body-frame angular momentum, splitting R3(h/2) R2(h/2) R1(h) R2(h/2) R3(h/2)";
    return r;
}

struct RestResult {
    double tilt_scaled = 0.0, time_s = 0.0, ke_ratio = 0.0;
    std::vector<double> overlap, overlap_ref;  ///< per member
};

/// Drop one clump, tilted, onto a steel plane under gravity; run until it is at rest. `axis`: the
/// body axis that must end vertical (pair: axis 1 horizontal is checked as a1·z → 0; triplet: a3 vertical).
RestResult rest_on_plane(const dem::ClumpShape& shape, const dem::Quat& q0, bool pair, bool quick) {
    const double d = 2e-3;
    auto sim = clump_simulation(shape, d, 10e-3);
    dem::Material steel{"steel", 210e9, 0.3, 0.0};
    sim->geometries.push_back(std::make_unique<dem::Plane>(tabor::Vec3{0, 0, 0}, tabor::Vec3{0, 0, 1}, "floor", 0));
    sim->table = dem::InteractionTable({pa6()}, {steel});
    dem::Interaction in;
    in.normal = dem::NormalModel::hertz;
    in.restitution = 0.3;
    in.sliding_friction = 0.5;
    // no rolling resistance: its couples (type A: μ_r N R at any residual spin) would shift the
    // member loads away from the rigid-body statics the reference uses
    in.rolling = dem::RollingModel::none;
    in.rolling_friction = 0.0;
    sim->table.set_pair(0, 0, in);
    sim->table.set_wall(0, 0, in);
    sim->gravity = {0, 0, -9.81};
    sim->timestep_fraction = 0.2;
    // lowest member surface just above the plane
    double zlow = 1e300;
    for (const dem::ClumpSphere& m : shape.members) zlow = std::min(zlow, dem::rotate(q0, d * m.offset_m).z - d * m.radius_m);
    sim->add_clump(0, d, {0, 0, -zlow + 0.02 * d}, q0);
    sim->initialize();
    const dem::Clump& c = sim->clumps[0];
    const double mg = c.mass_kg * 9.81;
    const double t_max = quick ? 0.3 : 0.6;
    // at rest: kinetic energy below 1e-9 of m g d, checked over the last 1000 steps
    std::size_t quiet = 0;
    while (sim->time < t_max && quiet < 1000) {
        if (sim->advance()) throw std::runtime_error("clump_rest_on_plane: the DEM run failed");
        quiet = sim->kinetic_energy() < 1e-9 * mg * d ? quiet + 1 : 0;
    }
    RestResult out;
    out.time_s = sim->time;
    out.ke_ratio = sim->kinetic_energy() / (mg * d);
    // every member rests on the plane with an equal share of the weight (pair: by symmetry; flat
    // triplet: the three loads follow from the moment balance, here computed from the geometry)
    const std::size_t nm = shape.members.size();
    const double r = d * shape.members[0].radius_m;
    const double es = contact::effective_modulus(3.4e9, 0.35, 210e9, 0.3);
    // Hertz static overlap of one member under load N: δ = (3N/(4E*√r))^(2/3)
    double max_member_len = 0.0;
    for (const dem::ClumpSphere& m : shape.members) max_member_len = std::max(max_member_len, 2.0 * d * tabor::norm(m.offset_m));
    const tabor::Vec3 axis = dem::rotate(c.q, pair ? tabor::Vec3{1, 0, 0} : tabor::Vec3{0, 0, 1});
    const double tilt = pair ? std::asin(std::min(1.0, std::abs(axis.z))) : std::acos(std::min(1.0, std::abs(axis.z)));
    // loads per member: pair (nm = 2) equal halves; the flat triplet's are found from the member
    // positions in the plane by the rigid-plate statics ΣN = mg, Σ N x = Σ N y = 0 (3 unknowns)
    std::vector<double> loads(nm, mg / static_cast<double>(nm));
    if (nm == 3) {
        double a[3][4];
        for (std::size_t i = 0; i < 3; ++i) {
            const tabor::Vec3 p = dem::rotate(c.q, d * shape.members[i].offset_m);
            a[0][i] = 1.0;
            a[1][i] = p.x;
            a[2][i] = p.y;
        }
        a[0][3] = mg;
        a[1][3] = a[2][3] = 0.0;
        // Gaussian elimination with partial pivoting
        for (int k = 0; k < 3; ++k) {
            int piv = k;
            for (int i = k + 1; i < 3; ++i)
                if (std::abs(a[i][k]) > std::abs(a[piv][k])) piv = i;
            for (int j = 0; j < 4; ++j) std::swap(a[k][j], a[piv][j]);
            for (int i = k + 1; i < 3; ++i) {
                const double f = a[i][k] / a[k][k];
                for (int j = k; j < 4; ++j) a[i][j] -= f * a[k][j];
            }
        }
        for (int k = 2; k >= 0; --k) {
            double s = a[k][3];
            for (int j = k + 1; j < 3; ++j) s -= a[k][j] * loads[static_cast<std::size_t>(j)];
            loads[static_cast<std::size_t>(k)] = s / a[k][k];
        }
    }
    // every member's overlap (all members have equal radii in these shapes)
    for (std::size_t i = 0; i < nm; ++i) {
        out.overlap_ref.push_back(std::pow(3.0 * loads[i] / (4.0 * es * std::sqrt(r)), 2.0 / 3.0));
        out.overlap.push_back(r - sim->particles.x[c.first + i].z);
    }
    out.tilt_scaled = tilt * max_member_len / out.overlap_ref[0];
    return out;
}

CaseResult rest_on_plane_case(bool quick) {
    CaseResult r;
    const std::string name = "clump_rest_on_plane";
    const char* src_o = "formula: Hertz static overlap δ = (3N/(4E*√r))^(2/3) of a member under its share N of the weight (rigid-body statics)";
    const char* src_t = "law: statics: the stable rest state has every member on the plane (pair: long axis horizontal; flat triplet: its normal vertical)";
    const dem::ClumpShape pair = dem::make_clump_shape("pair", dem::pair_template(1.6));
    // a flat, asymmetric triplet: three equal spheres at the corners of a scalene triangle
    const dem::ClumpShape tri = dem::make_clump_shape("spheres", {{{0, 0, 0}, 1.0}, {{1.4, 0, 0}, 1.0}, {{0.5, 1.2, 0}, 1.0}});
    struct Run { const char* label; const dem::ClumpShape* shape; dem::Quat q; bool is_pair; };
    // pair: long axis 60° from horizontal (30° from the unstable upright); triplet: normal 50° from vertical
    for (const Run& run : {Run{"pair", &pair, dem::axis_angle({0, 1, 0}, -M_PI / 3.0), true},
                           Run{"flat_triplet", &tri, dem::axis_angle(tabor::normalized(tabor::Vec3{1, 1, 0}), 50.0 * M_PI / 180.0), false}}) {
        const RestResult res = rest_on_plane(*run.shape, run.q, run.is_pair, quick);
        const std::string note = fmt::format("at rest after {:.3g} s (kinetic energy {:.2g} m g d)", res.time_s, res.ke_ratio);
        // every member on the plane at its static overlap: the stable orientation
        for (std::size_t i = 0; i < res.overlap.size(); ++i)
            r.checks.push_back(make_check(name, fmt::format("{}_member_{}_overlap_m", run.label, i), res.overlap[i], res.overlap_ref[i],
                                          kClumpTol.rest_overlap, src_o, 0.2, note));
        // the pair's two loads are equal, so its long axis is level to far below δ/L (the flat
        // triplet's unequal loads tilt it by design, by (δ_i − δ_j)/L: its overlaps are the check)
        if (run.is_pair)
            r.checks.push_back(make_check_on_scale(name, "pair_tilt_over_overlap_scale", res.tilt_scaled, 0.0, 1.0, kClumpTol.rest_tilt, src_t,
                                                   0.2, note + "; tilt angle × member span / δ_static (0: exactly level)"));
        r.extra[std::string(run.label) + "_rest_time_s"] = res.time_s;
    }
    return r;
}

CaseResult rayleigh_case(bool) {
    CaseResult r;
    const std::string name = "clump_rayleigh_step";
    const dem::ClumpShape shape = dem::make_clump_shape("spheres", {{{0, 0, 0}, 1.0}, {{1.0, 0, 0}, 0.5}, {{0, 0.9, 0}, 0.3}});
    auto sim = clump_simulation(shape, 80e-6, 1e-3);
    sim->species[0].size = dem::SizeDistribution::truncated_gaussian(80e-6, 10e-6, 60e-6, 100e-6);
    double rmin = 1e300;
    for (const dem::ClumpSphere& m : shape.members) rmin = std::min(rmin, 60e-6 * m.radius_m);
    r.checks.push_back(make_check(name, "rayleigh_time_step_s", sim->rayleigh_time_step(), contact::rayleigh_time_step(rmin, 1140.0, 3.4e9, 0.35),
                                  kClumpTol.rayleigh,
                                  "formula: Δt_R = πR√(ρ/G)/(0.1631ν + 0.8766) at R = the smallest member radius at the smallest "
                                  "volume-equivalent diameter"));
    return r;
}

}  // namespace

std::vector<Case> clump_cases() {
    return {
        {"clump_mass_properties", "Clumps: mass, centroid and inertia of a union of spheres vs closed forms (sphere, two-sphere union)", true,
         [](bool q) { return mass_properties_case(q); }},
        {"clump_free_rotation", "Clumps: torque-free asymmetric clump (NO_SQUISH) vs the Jacobi-elliptic Euler top and CVODE", true,
         [](bool q) { return free_rotation_case(q); }},
        {"clump_rest_on_plane", "Clumps: a pair and a flat triplet dropped tilted onto a plane rest level at the Hertz static overlap", true,
         [](bool q) { return rest_on_plane_case(q); }},
        {"clump_rayleigh_step", "Clumps: the time step uses the smallest member sphere", true, [](bool q) { return rayleigh_case(q); }},
    };
}

}  // namespace tabor::verification
