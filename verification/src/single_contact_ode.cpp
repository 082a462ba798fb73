// Tabor verification — CVODE single-contact references. Equations and sources: single_contact_ode.hpp.
// Independent of dem/contact_force.hpp: only the pure law functions of contact_laws.hpp are used.
#include "tabor/verification/single_contact_ode.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "cvode_runner.hpp"
#include "tabor/laws/parameter_map.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"

namespace tabor::verification {

namespace ct = tabor::contact;
using detail::CvodeRunner;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

/// One CVODE step of a normal impact towards t_max, recording the samples the settings ask for:
/// dense output every o.sample_dt (next_sample: the next sample time), or every step
/// (o.record_steps). Returns whether a root was found at the new t.
template <class Record>
bool step_and_sample(CvodeRunner& cv, double t_max, double& t, std::array<double, 3>& y, std::vector<int>& found,
                     const OdeSettings& o, double& next_sample, Record& record) {
    const double t_prev = t;
    const bool root = cv.step(t_max, t, y.data(), found);
    if (o.sample_dt > 0.0) {
        std::array<double, 3> yt{};
        while (next_sample <= t && next_sample > t_prev) {
            cv.dense(next_sample, yt.data());
            record(next_sample, yt.data());
            next_sample += o.sample_dt;
        }
    } else if (o.record_steps) {
        record(t, y.data());
    }
    return root;
}
}  // namespace

bool Body::wall() const { return std::isinf(mass); }
Body sphere(double radius, double density) {
    const double m = 4.0 / 3.0 * pi * radius * radius * radius * density;
    return {radius, m, 0.4 * m * radius * radius};
}
Body wall() { return {inf, inf, inf}; }

ContactPair make_pair(const Body& i, double E_i, double nu_i, const Body& j, double E_j, double nu_j) {
    ContactPair p;
    p.i = i;
    p.j = j;
    p.e_star = ct::effective_modulus(E_i, nu_i, E_j, nu_j);
    p.g_star = ct::effective_shear_modulus(E_i, nu_i, E_j, nu_j);
    p.r_star = ct::effective_radius(i.radius, j.radius);
    p.m_star = ct::effective_mass(i.mass, j.mass);
    return p;
}

namespace {

// ---- the normal law, evaluated from the pure functions of contact_laws.hpp --------------------
struct LawEval {
    double a = 0.0;     // contact radius
    double F = 0.0;     // elastic normal force
    double dFda = 0.0;  // dF/da
    double D = 0.0;     // dδ/da (≥ 0 on the stable branch)
};

struct Law {
    NormalLaw law;
    double w, E, R, m;
    bool jkr = false;
    double dc = 0.0, ac = 0.0, Fc_at_dc = 0.0;  // JKR turning point
    double C = 0.0;       // normal damping: c = C √a
    double offset = 0.0;  // F_offset for the Coulomb load
    double d_start = 0.0, d_end = 0.0;

    Law(const ContactPair& p, const NormalModelSpec& s) : law(s.law), w(s.work_of_adhesion), E(p.e_star), R(p.r_star), m(p.m_star) {
        jkr = (law == NormalLaw::jkr_edem_v1 || law == NormalLaw::jkr_hysteretic) && w > 0.0;
        if (jkr) {
            dc = ct::jkr_critical_overlap(w, E, R);
            ac = ct::jkr_critical_contact_radius(w, E, R);
            Fc_at_dc = ct::jkr_force(ac, w, E, R);
            offset = 2.0 * ct::jkr_pull_off_force(w, R);
            d_end = dc;
            d_start = (law == NormalLaw::jkr_edem_v1) ? dc : 0.0;
        } else if (law == NormalLaw::dmt) {
            offset = ct::dmt_pull_off_force(w, R);
        }
        if (s.damping) C = -2.0 * std::sqrt(5.0 / 6.0) * ct::edem_damping_beta(s.restitution) * std::sqrt(2.0 * E * m);
    }

    LawEval eval(double d) const {
        LawEval r;
        if (jkr) {
            if (d <= dc) {  // beyond the turning point: frozen continuation (only trial steps get here)
                r.a = ac;
                r.F = Fc_at_dc;
            } else {
                double a = ct::jkr_contact_radius(d, w, E, R);
                if (!(a >= ac)) a = ac;
                r.a = a;
                r.F = ct::jkr_force(a, w, E, R);
            }
            r.dFda = 4.0 * E * r.a * r.a / R - 1.5 * std::sqrt(8.0 * pi * w * E * r.a);
            r.D = std::max(2.0 * r.a / R - 0.5 * std::sqrt(2.0 * pi * w / (E * r.a)), 0.0);
            return r;
        }
        const double dd = std::max(d, 0.0);
        r.a = ct::hertz_contact_radius(dd, R);
        r.F = ct::hertz_force(dd, E, R);
        if (law == NormalLaw::dmt) r.F -= ct::dmt_pull_off_force(w, R);  // continuous through δ = 0
        r.dFda = 4.0 * E * r.a * r.a / R;
        r.D = 2.0 * r.a / R;
        return r;
    }
    double damping(double a) const { return C * std::sqrt(a); }

    // Antiderivative G(a) of F(a) δ'(a) (JKR), so that U = G(a) − G(a_c).
    double jkr_G(double a) const {
        const double A = 4.0 * E / (3.0 * R), B = std::sqrt(8.0 * pi * w * E), Cc = 2.0 / R, Dd = 0.5 * std::sqrt(2.0 * pi * w / E);
        return A * Cc * std::pow(a, 5) / 5.0 - (A * Dd + B * Cc) * (2.0 / 7.0) * std::pow(a, 3.5) + B * Dd * a * a / 2.0;
    }
    double potential(double d) const {
        if (jkr) {
            if (d <= dc) return Fc_at_dc * (d - dc);
            return jkr_G(eval(d).a) - jkr_G(ac);
        }
        double U = 0.0;
        if (d > 0.0) U = (8.0 / 15.0) * E * std::sqrt(R) * std::pow(d, 2.5);
        if (law == NormalLaw::dmt) U -= ct::dmt_pull_off_force(w, R) * d;
        return U;
    }
};

double time_scale_overlap(const Law& L, double v) {
    const double alpha = hertz_impact(v, L.E, L.R, L.m).peak_overlap;
    return std::max(alpha, std::abs(L.dc));
}

}  // namespace

double interaction_start_overlap(const NormalModelSpec& s, const ContactPair& p) { return Law(p, s).d_start; }
double interaction_end_overlap(const NormalModelSpec& s, const ContactPair& p) { return Law(p, s).d_end; }
double elastic_potential(const ContactPair& p, const NormalModelSpec& s, double overlap) { return Law(p, s).potential(overlap); }

// =============================================================================================
// (a) normal impact
// =============================================================================================
NormalImpactResult normal_impact(const ContactPair& p, const NormalModelSpec& s, double v_in, const OdeSettings& o) {
    if (!(v_in > 0.0)) throw std::invalid_argument("normal_impact: impact speed must be > 0");
    const Law L(p, s);
    NormalImpactResult res;
    res.impact_speed = v_in;
    const double ds = time_scale_overlap(L, v_in);
    const double ts = ds / v_in;
    const double t_max = o.t_max > 0.0 ? o.t_max : 1000.0 * ts;
    const double U0 = L.potential(L.d_start);
    const double E0 = 0.5 * L.m * v_in * v_in + U0;
    const double Es = 0.5 * L.m * v_in * v_in + std::abs(U0);

    if (o.stop_on_energy_capture && E0 < 0.0) {  // cannot reach δ_end: stuck from the first touch
        res.captured = true;
        res.contact_duration = nan;
        res.dissipated_energy = 0.5 * L.m * v_in * v_in + U0;
        return res;
    }
    CvodeRunner cv(3, 4, o.rtol, {o.rtol * o.atol_scale * ds, o.rtol * o.atol_scale * v_in, o.rtol * o.atol_scale * Es});
    auto forces = [&](const double* y, LawEval& e, double& c, double& Fn) {
        e = L.eval(y[0]);
        c = L.damping(e.a);
        Fn = e.F + c * y[1];
    };
    cv.rhs = [&](double, const double* y, double* yd) {
        LawEval e; double c, Fn;
        forces(y, e, c, Fn);
        yd[0] = y[1];
        yd[1] = -Fn / L.m;
        yd[2] = c * y[1] * y[1];
    };
    cv.roots = [&](double, const double* y, double* g) {
        LawEval e; double c, Fn;
        forces(y, e, c, Fn);
        const double v = y[1];
        g[0] = (y[0] - L.d_end) / ds;
        g[1] = v / v_in;
        // regularised dF_n/dt: multiplied by √a · dδ/da > 0 (finite at a = 0 and at δ_c)
        g[2] = std::sqrt(e.a) * e.dFda * v + 0.5 * L.C * v * v + L.C * e.a * e.D * (-Fn / L.m);
        g[3] = o.stop_on_energy_capture ? (E0 - y[2]) / Es : 1.0;
    };
    cv.set_directions({-1, -1, -1, -1});
    std::array<double, 3> y{L.d_start, v_in, 0.0};
    cv.start(0.0, y.data());

    auto total_force = [&](const double* yy) {
        LawEval e; double c, Fn;
        forces(yy, e, c, Fn);
        return std::pair{Fn, e.F};
    };
    auto energy_err = [&](const double* yy) {
        return std::abs(0.5 * L.m * yy[1] * yy[1] + L.potential(yy[0]) + yy[2] - E0) / Es;
    };
    double t = 0.0, next_sample = 0.0;
    res.peak_force = total_force(y.data()).first;
    auto record = [&](double tt, const double* yy) {
        auto [Fn, Fe] = total_force(yy);
        res.samples.push_back({tt, yy[0], yy[1], Fn, Fe});
    };
    if (o.sample_dt > 0.0 || o.record_steps) { record(0.0, y.data()); next_sample = o.sample_dt; }
    std::vector<int> found;
    while (t < t_max) {
        const bool root = step_and_sample(cv, t_max, t, y, found, o, next_sample, record);
        res.max_energy_error = std::max(res.max_energy_error, energy_err(y.data()));
        if (!root) continue;
        if (found[1]) {  // peak overlap
            if (y[0] > res.peak_overlap) {
                res.peak_overlap = y[0];
                res.peak_elastic_force = total_force(y.data()).second;
            }
        }
        if (found[2]) res.peak_force = std::max(res.peak_force, total_force(y.data()).first);
        if (found[0] && y[1] < 0.0) {
            res.separated = true;
            break;
        }
        if (found[3]) { res.captured = true; break; }
    }
    res.steps = cv.steps;
    res.damping_work = y[2];
    if (res.separated) {
        res.rebound_speed = -y[1];
        res.restitution = res.rebound_speed / v_in;
        res.contact_duration = t;
        res.dissipated_energy = 0.5 * L.m * (v_in * v_in - y[1] * y[1]);
        res.peak_force = std::max(res.peak_force, total_force(y.data()).first);
    } else {
        res.captured = true;
        res.contact_duration = nan;
        res.dissipated_energy = E0;  // energy that must be lost for it to stay (relative to U(δ_end) = 0)
    }
    return res;
}

NormalImpactResult tabulated_normal_impact(const ContactPair& p, const TabulatedImpactSpec& s, double v_in, const OdeSettings& o) {
    if (!(v_in > 0.0)) throw std::invalid_argument("tabulated_normal_impact: impact speed must be > 0");
    if (!s.table) throw std::invalid_argument("tabulated_normal_impact: no table");
    const contact::TabulatedLaw& T = *s.table;
    const contact::MaugisScales sc = contact::maugis_scales({p.r_star, p.e_star, s.work_of_adhesion, s.equilibrium_distance});
    const double dsc = sc.approach_m, Fs = sc.force_n, as = std::sqrt(sc.approach_m * p.r_star), m = p.m_star;
    const double C = s.damping ? -2.0 * std::sqrt(5.0 / 6.0) * ct::edem_damping_beta(s.restitution) * std::sqrt(2.0 * p.e_star * m) : 0.0;
    const double d_min = T.delta_min() * dsc, d_in = T.jump_in_delta() * dsc, d_out = T.jump_out_delta() * dsc, d_max = T.delta_max() * dsc;
    contact::Branch branch = contact::Branch::approach;
    auto force = [&](double d, double v, double& a) {
        const contact::TablePoint tp = T.on_branch(branch, std::clamp(d / dsc, T.delta_min(), T.delta_max()));
        a = tp.contact_radius_bar * as;
        return tp.force_bar * Fs + C * std::sqrt(a) * v;
    };
    NormalImpactResult res;
    res.impact_speed = v_in;
    // time scale: the larger of the Hertz overlap and the table's range
    const double ds = std::max(hertz_impact(v_in, p.e_star, p.r_star, m).peak_overlap, std::abs(d_min));
    const double t_max = o.t_max > 0.0 ? o.t_max : 1000.0 * ds / v_in;
    const double Es = 0.5 * m * v_in * v_in;
    CvodeRunner cv(3, 5, o.rtol, {o.rtol * o.atol_scale * ds, o.rtol * o.atol_scale * v_in, o.rtol * o.atol_scale * Es});
    cv.rhs = [&](double, const double* y, double* yd) {
        double a;
        const double Fn = force(y[0], y[1], a);
        yd[0] = y[1];
        yd[1] = -Fn / m;
        yd[2] = C * std::sqrt(a) * y[1] * y[1];
    };
    cv.roots = [&](double, const double* y, double* g) {
        const bool app = branch == contact::Branch::approach;
        g[0] = app ? (y[0] - d_in) / ds : -1.0;   // jump-in (increasing)
        g[1] = app ? 1.0 : (y[0] - d_out) / ds;   // jump-out (decreasing)
        g[2] = app ? (y[0] - d_min) / ds : 1.0;   // separation (decreasing)
        g[3] = y[1] / v_in;                       // peak overlap (decreasing)
        g[4] = (y[0] - d_max) / ds;               // beyond the table (increasing)
    };
    cv.set_directions({+1, -1, -1, -1, +1});
    std::array<double, 3> y{d_min, v_in, 0.0};
    // a hair inside the table so that the separation root is not found at t = 0
    y[0] = d_min + 1e-12 * ds;
    cv.start(0.0, y.data());
    double t = 0.0, next_sample = 0.0;
    auto record = [&](double tt, const double* yy) {
        double a;
        const double Fn = force(yy[0], yy[1], a);
        res.samples.push_back({tt, yy[0], yy[1], Fn, Fn - C * std::sqrt(a) * yy[1]});
    };
    if (o.sample_dt > 0.0 || o.record_steps) { record(0.0, y.data()); next_sample = o.sample_dt; }
    std::vector<int> found;
    while (t < t_max) {
        const bool root = step_and_sample(cv, t_max, t, y, found, o, next_sample, record);
        {
            double a;
            res.peak_force = std::max(res.peak_force, force(y[0], y[1], a));
        }
        if (!root) continue;
        if (found[4]) throw std::runtime_error("tabulated_normal_impact: the overlap went beyond the table's delta_max");
        if (found[3] && y[0] > res.peak_overlap) {
            res.peak_overlap = y[0];
            double a;
            res.peak_elastic_force = force(y[0], 0.0, a);
        }
        if (found[0] && branch == contact::Branch::approach) { branch = contact::Branch::contact; cv.start(t, y.data()); continue; }
        if (found[1] && branch == contact::Branch::contact) { branch = contact::Branch::approach; cv.start(t, y.data()); continue; }
        if (found[2] && branch == contact::Branch::approach && y[1] < 0.0) { res.separated = true; break; }
    }
    res.steps = cv.steps;
    res.damping_work = y[2];
    res.finish(t, y[1], m);
    return res;
}

// =============================================================================================
// (b) oblique impact
// =============================================================================================
namespace {
enum class TMode { stick, slip, gross, layer, none };

const char* mode_name(TMode m) {
    switch (m) {
        case TMode::stick: return "stick";
        case TMode::slip: return "slip";
        case TMode::gross: return "gross slip";
        case TMode::layer: return "slip (singular start)";
        default: return "frictionless";
    }
}

/// The oblique-impact ODE: its right-hand side and root functions in the current tangential mode,
/// and the mode changes at its events. State: δ, δ̇, u_i, u_j, ω_i, ω_j, ξ, W_damp_n, W_damp_t.
class ObliqueOde {
public:
    enum { D = 0, DD, UI, UJ, WI, WJ, XI, WN, WT, NS };

    ObliqueOde(const ContactPair& p, const ObliqueSpec& s, double vn, double vt0, double omega_i, double omega_j)
        : p_(p), L(p, s.normal), wall_j(p.j.wall()), mu(s.friction),
          Ct((s.normal.damping && s.tangential_damping)
                 ? -2.0 * std::sqrt(5.0 / 6.0) * ct::edem_damping_beta(s.normal.restitution) * std::sqrt(8.0 * p.g_star * L.m)
                 : 0.0),
          inv_mi(1.0 / p.i.mass), inv_mj(wall_j ? 0.0 : 1.0 / p.j.mass), inv_Ii(1.0 / p.i.inertia), inv_Ij(wall_j ? 0.0 : 1.0 / p.j.inertia),
          lever_rate(s.lever_from_overlap ? (wall_j ? 1.0 : 0.5) : 0.0),  // l = R − k δ
          vn_(vn), ds(time_scale_overlap(L, vn)),
          vs(std::max({vn, std::abs(vt0), std::abs(omega_i * p.i.radius), wall_j ? 0.0 : std::abs(omega_j * p.j.radius)})),
          Fs(hertz_impact(vn, L.E, L.R, L.m).peak_force + L.offset),
          // The DEM's rule with tangential damping has a gross-slip mode of its own (spring at the
          // cap, sliding against the force, until v_t = 0); without damping both rules are the same
          // slip mode.
          dem_rule(s.slip_rule == SlipRule::spring_carries_cap && Ct > 0.0) {}

    struct Kin { LawEval e; double cn, Fn, N, li, lj, vt, St, ctt, Ft, Fstick; };

    Kin kin(const double* y) const {
        Kin k;
        k.e = L.eval(y[D]);
        k.cn = L.damping(k.e.a);
        k.Fn = k.e.F + k.cn * y[DD];
        k.N = std::max(k.Fn + L.offset, 0.0);
        k.li = lever_i(y[D]);
        k.lj = lever_j(y[D]);
        k.vt = (y[UI] - y[UJ]) - (k.li * y[WI] + (wall_j ? 0.0 : k.lj * y[WJ]));
        k.St = 8.0 * p_.g_star * k.e.a;
        k.ctt = Ct * std::sqrt(k.e.a);
        k.Fstick = -k.St * y[XI] - k.ctt * k.vt;
        if (mu <= 0.0 || k.e.a <= 0.0 || mode == TMode::none) k.Ft = 0.0;
        else if (mode == TMode::stick) k.Ft = k.Fstick;
        else k.Ft = sigma * mu * k.N;
        return k;
    }

    void rhs(const double* y, double* yd) const {
        const Kin k = kin(y);
        yd[D] = y[DD];
        yd[DD] = -k.Fn / L.m;
        yd[UI] = k.Ft * inv_mi;
        yd[UJ] = -k.Ft * inv_mj;
        yd[WI] = -k.li * k.Ft * inv_Ii;
        yd[WJ] = -k.lj * k.Ft * inv_Ij;
        yd[XI] = (mode == TMode::stick) ? k.vt : 0.0;
        yd[WN] = k.cn * y[DD] * y[DD];
        yd[WT] = (mode == TMode::stick) ? k.ctt * k.vt * k.vt : 0.0;
    }

    /// Regularised plastic slip rate a·D·S_t·σ(ξ̇_slaved − v_t) in slip with F_t = σμN (derivation in the header).
    double slip_rate(const double* y) const {
        const Kin k = kin(y);
        const double a = k.e.a, Dd = k.e.D, dd = y[DD];
        const double ddd = -k.Fn / L.m;
        const double Ft = sigma * mu * k.N;
        const double lidot = -lever_rate * dd, ljdot = wall_j ? 0.0 : -lever_rate * dd;
        const double vtdot = Ft * (inv_mi + inv_mj + k.li * k.li * inv_Ii + k.lj * k.lj * inv_Ij) - (lidot * y[WI] + (wall_j ? 0.0 : ljdot * y[WJ]));
        const double aDNdot = (k.Fn + L.offset > 0.0) ? (a * k.e.dFda * dd + 0.5 * k.cn * dd * dd + a * Dd * k.cn * ddd) : 0.0;
        const double aDPdot = sigma * mu * aDNdot + 0.5 * k.ctt * dd * k.vt + a * Dd * k.ctt * vtdot;
        const double P = sigma * mu * k.N + k.ctt * k.vt;
        return sigma * (-aDPdot + P * dd - a * Dd * k.St * k.vt);
    }

    /// g[0]: separation; g[1], g[2]: the current mode's end (stick → slip at the cap, slip → stick
    /// where the slip rate vanishes, gross slip → stick at v_t = 0, the singular layer's two exits).
    void roots(const double* y, double* g) const {
        g[0] = (y[D] - L.d_end) / ds;
        g[1] = 1.0;
        g[2] = 1.0;
        if (mode == TMode::none) return;
        const Kin k = kin(y);
        if (mode == TMode::stick) g[1] = (mu * k.N - std::abs(k.St * y[XI] + k.ctt * k.vt)) / Fs;
        else if (mode == TMode::slip) g[1] = slip_rate(y);
        else if (mode == TMode::gross) g[1] = -sigma * k.vt / vs;  // sliding against the force stops
        else {  // layer
            g[1] = (mu * k.N - k.ctt * std::abs(k.vt)) / Fs;
            g[2] = slip_rate(y);
        }
    }

    std::vector<int> directions() const {
        if (mode == TMode::layer) return {-1, +1, +1};
        return {-1, -1, -1};
    }

    /// The tangential mode at first touch: stick, slip (or the DEM rule's gross slip), or the
    /// singular layer where the slip rate starts negative.
    void initial_mode(const double* y, ObliqueImpactResult& res) {
        const Kin k = kin(y);
        const double vt = k.vt;
        if (mu <= 0.0) mode = TMode::none;
        else if (vt == 0.0) mode = TMode::stick;
        else {
            bool slip = false;
            if (k.e.a > 0.0) slip = std::abs(k.ctt * vt) > mu * k.N;
            else if (Ct > 0.0) slip = Ct * std::abs(vt) > mu * L.C * vn_;          // both ∝ √a as a → 0
            else slip = 6.0 * p_.g_star * std::abs(vt) > mu * L.E * vn_;            // both ∝ a δ as a → 0
            if (slip) {
                sigma = -sgn(vt);
                mode = dem_rule ? TMode::gross : TMode::slip;
                const bool damped_start = (k.e.a > 0.0) ? (k.ctt > 0.0) : (Ct > 0.0);
                if (damped_start) {
                    // sign of the slip rate at the start: leading term (δ̇/2)(μc_nδ̇ − c_t|v_t|) at a → 0
                    const double sr = (k.e.a > 0.0) ? slip_rate(y) : (mu * L.C * vn_ - Ct * std::abs(vt));
                    if (sr < 0.0) {
                        res.singular_start = true;
                        if (!dem_rule) mode = TMode::layer;  // the DEM's rule has no singular start
                    }
                }
            }
        }
    }

    /// The mode change at a root of g[1] or g[2] (the state y may be reset: the spring when stick
    /// is entered or cap-limited). Returns true when the integrator must restart from y.
    bool on_root(double t, double* y, const std::vector<int>& found, ObliqueImpactResult& res) {
        TMode next = mode;
        const Kin k = kin(y);
        // Enter stick with the spring a hair (1e-9 of the cap) inside the Coulomb cone: exactly on
        // it, the stick root function starts at 0 and a rounding dip re-triggers slip at once
        // (seen at rtol 1e-12 for Chung–Ooi test 4, Al alloy at 15°: a spurious slip reversal).
        auto enter_stick = [&] {
            y[XI] = (k.St > 0.0) ? -(sigma * mu * k.N * (1.0 - 1e-9) + k.ctt * k.vt) / k.St : 0.0;
            next = TMode::stick;
        };
        bool reset = false;
        if (mode == TMode::stick && found[1]) {
            sigma = sgn(k.Fstick);
            if (!dem_rule) next = TMode::slip;
            else if (sigma * k.vt < 0.0) next = TMode::gross;
            else if (k.ctt * std::abs(k.vt) >= 2.0 * mu * k.N) {
                // the reset spring's stick force σ(μN − c_t|v_t|) would exceed the cap the other way:
                // the DEM's next trial force is beyond −σμN, and it slides against v_t
                sigma = -sigma;
                next = TMode::gross;
            } else {
                // cap-limited stick: the spring is set back to carry the cap alone and stick goes on
                // (its margin is then min(c_t|v_t|, 2μN − c_t|v_t|) > 0); 1e-9 inside the cone as above
                y[XI] = (k.St > 0.0) ? -sigma * mu * k.N * (1.0 - 1e-9) / k.St : 0.0;
                reset = true;
            }
        } else if ((mode == TMode::slip && found[1]) || (mode == TMode::layer && found[1])) {
            enter_stick();
        } else if (mode == TMode::gross && found[1]) {
            enter_stick();  // v_t = 0: the spring carries the cap, F_t is continuous
        } else if (mode == TMode::layer && found[2]) {
            next = TMode::slip;
        }
        bool restart = false;
        if (reset) {
            ++res.spring_resets;
            if (res.spring_resets > 1000000) throw std::runtime_error("oblique_impact: too many cap-limited spring resets");
            restart = true;
        }
        if (next != mode) {
            if (mode != TMode::layer || next != TMode::slip) ++res.stick_slip_transitions;
            mode = next;
            res.events.push_back({t, mode_name(mode)});
            if (res.stick_slip_transitions > 100000) throw std::runtime_error("oblique_impact: too many stick-slip transitions");
            restart = true;
        }
        return restart;
    }

    /// Contact-point tangential velocity with the undeformed radii (before / after contact).
    double contact_vt(const double* y) const { return (y[UI] - y[UJ]) - (p_.i.radius * y[WI] + (wall_j ? 0.0 : p_.j.radius * y[WJ])); }

    double kinetic(const double* y) const {
        double K = 0.5 * L.m * y[DD] * y[DD] + 0.5 * p_.i.mass * y[UI] * y[UI] + 0.5 * p_.i.inertia * y[WI] * y[WI];
        if (!wall_j) K += 0.5 * p_.j.mass * y[UJ] * y[UJ] + 0.5 * p_.j.inertia * y[WJ] * y[WJ];
        return K;
    }

    TMode mode = TMode::stick;
    double sigma = 0.0;  ///< slip direction

private:
    double lever_i(double d) const { return p_.i.radius - lever_rate * d; }
    double lever_j(double d) const { return wall_j ? 0.0 : p_.j.radius - lever_rate * d; }

    const ContactPair& p_;

public:
    const Law L;
    const bool wall_j;
    const double mu, Ct, inv_mi, inv_mj, inv_Ii, inv_Ij, lever_rate, vn_;
    const double ds, vs, Fs;  ///< scales of overlap, velocity and force (tolerances, root functions)
    const bool dem_rule;
};
}  // namespace

ObliqueImpactResult oblique_impact(const ContactPair& p, const ObliqueSpec& s, const ObliqueInitial& init, const OdeSettings& o) {
    const double vn = init.normal_speed;
    if (!(vn > 0.0)) throw std::invalid_argument("oblique_impact: normal speed must be > 0");
    const double vt0 = init.tangential_velocity;
    ObliqueOde ode(p, s, vn, vt0, init.omega_i, init.omega_j);
    using O = ObliqueOde;
    const bool wall_j = ode.wall_j;
    const double ds = ode.ds, vs = ode.vs;
    const double ts = ds / vn;
    const double t_max = o.t_max > 0.0 ? o.t_max : 1000.0 * ts;

    // ---- the state at first touch and its tangential mode ------------------------------------
    std::array<double, O::NS> y{};
    y[O::D] = ode.L.d_start;
    y[O::DD] = vn;
    if (wall_j) { y[O::UI] = vt0; y[O::UJ] = 0.0; }
    else {
        const double mt = p.i.mass + p.j.mass;
        y[O::UI] = vt0 * p.j.mass / mt;
        y[O::UJ] = -vt0 * p.i.mass / mt;
    }
    y[O::WI] = init.omega_i;
    y[O::WJ] = wall_j ? 0.0 : init.omega_j;
    ObliqueImpactResult res;
    res.contact_vt_in = ode.contact_vt(y.data());
    const double K_in = ode.kinetic(y.data());
    ode.initial_mode(y.data(), res);

    // ---- integrate from event to event -------------------------------------------------------
    CvodeRunner cv(O::NS, 3, o.rtol,
                   {o.rtol * o.atol_scale * ds, o.rtol * o.atol_scale * vn, o.rtol * o.atol_scale * vs, o.rtol * o.atol_scale * vs,
                    o.rtol * o.atol_scale * vs / p.i.radius, o.rtol * o.atol_scale * vs / (wall_j ? p.i.radius : p.j.radius),
                    o.rtol * o.atol_scale * ds, o.rtol * o.atol_scale * K_in, o.rtol * o.atol_scale * K_in});
    cv.rhs = [&](double, const double* yy, double* yd) { ode.rhs(yy, yd); };
    cv.roots = [&](double, const double* yy, double* g) { ode.roots(yy, g); };
    cv.set_directions(ode.directions());
    cv.start(0.0, y.data());
    res.events.push_back({0.0, mode_name(ode.mode)});
    double t = 0.0;
    std::vector<int> found;
    while (t < t_max) {
        const bool root = cv.step(t_max, t, y.data(), found);
        if (!root) continue;
        if (found[0] && y[O::DD] < 0.0) { res.separated = true; break; }
        const TMode before = ode.mode;
        if (ode.on_root(t, y.data(), found, res)) {
            if (ode.mode != before) cv.set_directions(ode.directions());
            cv.start(t, y.data());
        }
    }

    // ---- the rebound -----------------------------------------------------------------------------
    res.steps = cv.steps;
    res.contact_duration = t;
    res.events.push_back({t, res.separated ? "separation" : "t_max"});
    const double vn_out = -y[O::DD];
    res.normal_restitution = vn_out / vn;
    res.vt_out = y[O::UI] - y[O::UJ];
    res.omega_i_out = y[O::WI];
    res.omega_j_out = y[O::WJ];
    res.contact_vt_out = ode.contact_vt(y.data());
    res.tangential_restitution = res.contact_vt_in != 0.0 ? res.contact_vt_out / res.contact_vt_in : nan;
    res.rebound_angle_deg = std::atan2(res.contact_vt_out, vn_out) * 180.0 / pi;
    res.rebound_angle_centre_deg = std::atan2(res.vt_out, vn_out) * 180.0 / pi;
    res.tangential_damping_work = y[O::WT];
    res.tangential_dissipated_energy = (K_in - ode.kinetic(y.data())) - 0.5 * ode.L.m * (vn * vn - vn_out * vn_out);
    return res;
}

// =============================================================================================
// (c) rolling, type A
// =============================================================================================
namespace {
struct AMode {
    int trans = 0;  // 0 roll, ±1 slide with sign of v_c
    int rot = 0;    // 0 locked, ±1 spin with sign of ω
};
struct AAcc { double udot, wdot, Ft, tau; };
}  // namespace

RollingAResult rolling_type_a(const RollingAInput& in, const OdeSettings& o) {
    const Body b = sphere(in.radius, in.density);
    const double m = b.mass, I = b.inertia, R = in.radius;
    const double N = m * in.g * std::cos(in.incline_rad);
    const double Gs = m * in.g * std::sin(in.incline_rad);  // down-slope gravity
    const double Fmax = in.friction * N, Tmax = in.rolling_friction * N * R;
    const double tol = 1e-12;

    auto acc = [&](const AMode& md) {
        AAcc a{};
        if (md.trans != 0) {
            a.Ft = -md.trans * Fmax;
            if (md.rot != 0) { a.tau = -md.rot * Tmax; a.wdot = (-R * a.Ft + a.tau) / I; }
            else { a.wdot = 0.0; a.tau = R * a.Ft; }
            a.udot = (Gs + a.Ft) / m;
        } else {
            if (md.rot != 0) {
                a.tau = -md.rot * Tmax;
                a.wdot = (Gs * R + a.tau) / (I + m * R * R);
                a.udot = R * a.wdot;
                a.Ft = m * a.udot - Gs;
            } else { a.udot = a.wdot = 0.0; a.Ft = -Gs; a.tau = R * a.Ft; }
        }
        return a;
    };
    // choose the consistent mode at (u, ω) (a tiny linear complementarity problem by enumeration)
    auto resolve = [&](double u, double w) {
        const double vc = u - R * w;
        const double vscale = std::max({std::abs(in.u0), std::abs(R * in.omega0), 1e-300});
        const bool vc0 = std::abs(vc) <= 1e-13 * vscale, w0 = std::abs(R * w) <= 1e-13 * vscale;
        std::vector<int> tr = vc0 ? std::vector<int>{0, 1, -1} : std::vector<int>{vc > 0 ? 1 : -1};
        std::vector<int> rt = w0 ? std::vector<int>{0, 1, -1} : std::vector<int>{w > 0 ? 1 : -1};
        for (int t1 : tr)
            for (int r1 : rt) {
                AMode md{t1, r1};
                if (t1 == 0 && !w0 && false) continue;
                const AAcc a = acc(md);
                if (t1 == 0 && std::abs(a.Ft) > Fmax * (1 + tol) + 1e-300) continue;
                if (r1 == 0 && std::abs(a.tau) > Tmax * (1 + tol) + 1e-300) continue;
                if (t1 != 0 && vc0 && (a.udot - R * a.wdot) * t1 <= 0.0) continue;
                if (r1 != 0 && w0 && a.wdot * r1 <= 0.0) continue;
                if (t1 == 0 && r1 == 0 && !(vc0 && w0)) continue;
                return md;
            }
        throw std::runtime_error("rolling_type_a: no consistent contact mode");
    };
    auto name = [](const AMode& md) {
        std::string s = md.trans == 0 ? "rolling" : "sliding";
        s += md.rot == 0 ? (md.trans == 0 ? "+rest" : "+spin locked") : "+spinning";
        return s;
    };

    RollingAResult res;
    double u = in.u0, w = in.omega0;
    AMode md = resolve(u, w);
    if (md.trans == 0) { u = R * w; }
    const double vscale = std::max({std::abs(in.u0), std::abs(R * in.omega0), in.g * in.t_end * 1e-6});
    CvodeRunner cv(2, 2, o.rtol, {o.rtol * o.atol_scale * vscale, o.rtol * o.atol_scale * vscale / R});
    cv.rhs = [&](double, const double* y, double* yd) {
        const AAcc a = acc(md);
        yd[0] = a.udot;
        yd[1] = a.wdot;
        (void)y;
    };
    cv.roots = [&](double, const double* y, double* g) {
        g[0] = md.trans != 0 ? (y[0] - R * y[1]) / vscale : 1.0;
        g[1] = md.rot != 0 ? R * y[1] / vscale : 1.0;
    };
    cv.set_directions({0, 0});
    std::array<double, 2> y{u, w};
    auto note = [&](double t) {
        res.events.push_back({t, y[0], y[1], name(md)});
        if (md.trans == 0 && res.t_rolling_start < 0.0) res.t_rolling_start = t;
        if (md.rot == 0 && res.t_spin_stop < 0.0) res.t_spin_stop = t;
        if (md.trans == 0 && md.rot == 0 && res.t_rest < 0.0) { res.t_rest = t; res.at_rest = true; }
    };
    note(0.0);
    double t = 0.0;
    if (!(md.trans == 0 && md.rot == 0)) {
        cv.start(0.0, y.data());
        std::vector<int> found;
        while (t < in.t_end) {
            const bool root = cv.step(in.t_end, t, y.data(), found);
            if (!root) continue;
            if (found[0]) y[0] = R * y[1];  // v_c = 0 exactly at the event
            if (found[1]) { y[0] -= R * y[1]; y[1] = 0.0; if (found[0]) y[0] = 0.0; }
            md = resolve(y[0], y[1]);
            if (md.trans == 0) y[0] = R * y[1];
            note(t);
            if (md.trans == 0 && md.rot == 0) break;
            cv.start(t, y.data());
        }
    }
    res.u_end = y[0];
    res.omega_end = y[1];
    return res;
}

// =============================================================================================
// (c) rolling, type C
// =============================================================================================
RollingCResult rolling_type_c(const RollingCInput& in, const OdeSettings& o) {
    const Body b = sphere(in.radius, in.density);
    const double R = in.radius;
    RollingCResult res;
    res.contact_radius = std::cbrt(3.0 * in.normal_load * R / (4.0 * in.E_star));
    const double Sn = ct::normal_contact_stiffness(res.contact_radius, in.E_star);
    res.k_r = ct::rolling_stiffness_type_c(Sn, in.rolling_friction, R);
    res.I_r = b.inertia + b.mass * R * R;
    res.omega_n = std::sqrt(res.k_r / res.I_r);
    res.moment_cap = in.rolling_friction * R * in.normal_load;
    const double Cr = in.damping_ratio * 2.0 * std::sqrt(res.I_r * res.k_r);
    const double t_end = in.t_end > 0.0 ? in.t_end : 20.0 * 2.0 * pi / res.omega_n;

    bool cap = false;
    double sgn_cap = 0.0;
    const double ws = std::max(std::abs(in.omega0), 1e-300);
    CvodeRunner cv(3, 3, o.rtol, {o.rtol * o.atol_scale * ws / res.omega_n, o.rtol * o.atol_scale * ws, o.rtol * o.atol_scale * res.moment_cap});
    cv.rhs = [&](double, const double* y, double* yd) {
        yd[0] = y[1];
        if (cap) { yd[1] = y[2] / res.I_r; yd[2] = 0.0; }
        else { yd[1] = (y[2] - Cr * y[1]) / res.I_r; yd[2] = -res.k_r * y[1]; }
    };
    cv.roots = [&](double, const double* y, double* g) {
        g[0] = cap ? 1.0 : (res.moment_cap - std::abs(y[2])) / res.moment_cap;
        g[1] = y[1] / ws;  // θ̇ = 0 (first stop; leaving the cap)
        g[2] = 1.0;
    };
    cv.set_directions({-1, 0, 0});
    std::array<double, 3> y{0.0, in.omega0, 0.0};
    cv.start(0.0, y.data());
    double t = 0.0, next_sample = 0.0;
    auto record = [&](double tt, const double* yy) {
        const double M = yy[2] - (cap ? 0.0 : Cr * yy[1]);
        res.samples.push_back({tt, yy[0], yy[1], M, yy[2]});
    };
    if (o.sample_dt > 0.0) { record(0.0, y.data()); next_sample = o.sample_dt; }
    std::vector<int> found;
    std::array<double, 3> yt{};
    while (t < t_end) {
        const double t_prev = t;
        const bool root = cv.step(t_end, t, y.data(), found);
        if (o.sample_dt > 0.0)
            while (next_sample <= t && next_sample > t_prev) { cv.dense(next_sample, yt.data()); record(next_sample, yt.data()); next_sample += o.sample_dt; }
        if (!root) continue;
        if (found[1] && res.t_first_stop < 0.0) { res.t_first_stop = t; res.theta_at_first_stop = y[0]; }
        if (!cap && found[0]) {
            cap = true;
            sgn_cap = sgn(y[2]);
            y[2] = sgn_cap * res.moment_cap;
            ++res.cap_events;
            cv.start(t, y.data());
        } else if (cap && found[1]) {
            cap = false;
            cv.start(t, y.data());
        }
    }
    res.theta_end = y[0];
    res.omega_end = y[1];
    return res;
}

// =============================================================================================
// (d) quasi-static pull-off
// =============================================================================================
namespace {
// 8-point Gauss–Legendre on [lo, hi], 16 panels.
template <class F>
double gauss_legendre(F f, double lo, double hi) {
    static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
    static const double wt[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
    const int panels = 16;
    const double h = (hi - lo) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        const double c = lo + (p + 0.5) * h, r = 0.5 * h;
        for (int k = 0; k < 4; ++k) sum += wt[k] * (f(c - r * x[k]) + f(c + r * x[k]));
    }
    return sum * 0.5 * h;
}
}  // namespace

PullOffResult pull_off_displacement_control(const ContactPair& p, const NormalModelSpec& s, double max_overlap, int n) {
    const Law L(p, s);
    if (!(max_overlap >= 0.0)) throw std::invalid_argument("pull_off_displacement_control: max_overlap must be >= 0");
    PullOffResult r;
    const double w = L.w, E = L.E, R = L.R;
    // F(a) and δ(a) on the law's branch; δ'(a) analytic
    auto Fa = [&](double a) {
        if (L.jkr) return ct::jkr_force(a, w, E, R);
        double F = 4.0 * E * a * a * a / (3.0 * R);
        if (L.law == NormalLaw::dmt) F -= ct::dmt_pull_off_force(w, R);
        return F;
    };
    auto da = [&](double a) { return L.jkr ? ct::jkr_overlap(a, w, E, R) : a * a / R; };
    auto Dp = [&](double a) { return L.jkr ? 2.0 * a / R - 0.5 * std::sqrt(2.0 * pi * w / (E * a)) : 2.0 * a / R; };
    auto work = [&](double a_lo, double a_hi) {  // ∫ F dδ along a ∈ [a_lo, a_hi], in s = √a
        return gauss_legendre([&](double sv) { const double a = sv * sv; return Fa(a) * Dp(a) * 2.0 * sv; }, std::sqrt(a_lo), std::sqrt(a_hi));
    };
    const double a_max = L.jkr ? ct::jkr_contact_radius(max_overlap, w, E, R) : std::sqrt(R * max_overlap);
    double a_load0, a_unload_end;
    if (L.jkr) {
        a_load0 = (L.law == NormalLaw::jkr_hysteretic) ? ct::jkr_first_touch_contact_radius(w, E, R) : L.ac;
        a_unload_end = L.ac;
    } else {
        a_load0 = 0.0;
        a_unload_end = 0.0;
    }
    r.loading_work = work(a_load0, a_max);
    r.unloading_work = work(a_unload_end, a_max);
    r.dissipated_energy = r.loading_work - r.unloading_work;
    r.separation_overlap = L.jkr ? L.dc : 0.0;
    r.force_before_break = Fa(a_unload_end);
    // max tension on the unloading branch a ∈ [a_unload_end, a_max]
    if (L.jkr) {
        const double a_po = ct::jkr_zero_load_contact_radius(w, E, R) / std::cbrt(4.0);
        const double a_min = std::clamp(a_po, a_unload_end, a_max);
        r.pull_off_force = -std::min(Fa(a_min), 0.0);
        r.overlap_at_pull_off = da(a_min);
    } else {
        r.pull_off_force = -std::min(Fa(0.0), 0.0);
        r.overlap_at_pull_off = 0.0;
    }
    for (int k = 0; k <= n; ++k) {
        const double al = a_load0 + (a_max - a_load0) * k / n;
        r.loading.push_back({double(k) / n, da(al), 0.0, Fa(al), Fa(al)});
        const double au = a_max - (a_max - a_unload_end) * k / n;
        r.unloading.push_back({double(k) / n, da(au), 0.0, Fa(au), Fa(au)});
    }
    return r;
}

}  // namespace tabor::verification
