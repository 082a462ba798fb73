// Tabor FEM reference — Cattaneo–Mindlin partial slip on the condensed patch model (see
// partial_slip.hpp for the problem, the method and the sources). No deal.II here: the closed forms
// and the nodal active-set history on the dense compliance matrix.
#include "tabor/fem/partial_slip.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tabor::fem {

double hertz_peak_pressure(double normal_force_n, double radius_m) {
    return 3.0 * normal_force_n / (2.0 * std::numbers::pi * radius_m * radius_m);
}

double cattaneo_mindlin_stick_radius(double radius_m, double load_ratio) { return radius_m * std::cbrt(1.0 - load_ratio); }

double cattaneo_mindlin_displacement(double mu_p_n, double one_body_modulus_pa, double radius_m, double load_ratio) {
    const double s = 3.0 * mu_p_n / (16.0 * one_body_modulus_pa * radius_m);
    const double sign = load_ratio < 0.0 ? -1.0 : 1.0;  // odd in Q
    return sign * s * (1.0 - std::pow(1.0 - std::fabs(load_ratio), 2.0 / 3.0));
}

double mindlin_deresiewicz_unloading_displacement(double mu_p_n, double G1, double a, double amplitude_ratio, double load_ratio) {
    return cattaneo_mindlin_displacement(mu_p_n, G1, a, amplitude_ratio) -
           2.0 * cattaneo_mindlin_displacement(mu_p_n, G1, a, 0.5 * (amplitude_ratio - load_ratio));
}

double mindlin_deresiewicz_dissipation(double mu_p_n, double G1, double a, double x) {
    const double b = 1.0 - std::pow(1.0 - x, 5.0 / 3.0) - (5.0 * x / 6.0) * (1.0 + std::pow(1.0 - x, 2.0 / 3.0));
    return 9.0 * mu_p_n * mu_p_n / (10.0 * a * G1) * b;
}

namespace {

/// Dense symmetric positive definite solve by Cholesky (row-major n × n), in place of a library:
/// the stick sets are a few hundred nodes.
class Cholesky {
public:
    explicit Cholesky(std::vector<double> A, std::size_t n) : L_(std::move(A)), n_(n) {
        for (std::size_t j = 0; j < n_; ++j) {
            double d = L_[j * n_ + j];
            for (std::size_t k = 0; k < j; ++k) d -= L_[j * n_ + k] * L_[j * n_ + k];
            if (!(d > 0.0)) throw std::runtime_error("partial slip: the stick-set compliance is not positive definite");
            const double ljj = std::sqrt(d);
            L_[j * n_ + j] = ljj;
            for (std::size_t i = j + 1; i < n_; ++i) {
                double s = L_[i * n_ + j];
                for (std::size_t k = 0; k < j; ++k) s -= L_[i * n_ + k] * L_[j * n_ + k];
                L_[i * n_ + j] = s / ljj;
            }
        }
    }
    std::vector<double> solve(std::vector<double> b) const {
        for (std::size_t i = 0; i < n_; ++i) {
            double s = b[i];
            for (std::size_t k = 0; k < i; ++k) s -= L_[i * n_ + k] * b[k];
            b[i] = s / L_[i * n_ + i];
        }
        for (std::size_t i = n_; i-- > 0;) {
            double s = b[i];
            for (std::size_t k = i + 1; k < n_; ++k) s -= L_[k * n_ + i] * b[k];
            b[i] = s / L_[i * n_ + i];
        }
        return b;
    }

private:
    std::vector<double> L_;
    std::size_t n_;
};

enum class Node : int { stick = 0, slip = 1 };

}  // namespace

PartialSlipResult run_partial_slip(const PatchCompliance& M, const PartialSlipLoading& ld, double E, double nu) {
    const std::size_t n = M.size();
    if (n == 0 || M.compliance_m_per_n.size() != n * n || M.area_m2.size() != n || M.hertz_weight_m2.size() != n)
        throw std::invalid_argument("partial slip: the condensed model is empty or inconsistent");
    if (!(ld.normal_force_n > 0.0)) throw std::invalid_argument("partial slip: normal force > 0");
    if (!(ld.friction_coefficient > 0.0)) throw std::invalid_argument("partial slip: friction coefficient > 0");
    if (ld.amplitudes_over_mu_p.empty()) throw std::invalid_argument("partial slip: no cycle amplitude");
    for (std::size_t k = 0; k < ld.amplitudes_over_mu_p.size(); ++k) {
        const double x = ld.amplitudes_over_mu_p[k];
        if (!(x > 0.0 && x < 1.0)) throw std::invalid_argument("partial slip: cycle amplitudes Q*/(mu P) in (0, 1)");
        if (k > 0 && !(x > ld.amplitudes_over_mu_p[k - 1])) throw std::invalid_argument("partial slip: cycle amplitudes increasing");
    }
    if (ld.steps_per_branch < 1) throw std::invalid_argument("partial slip: steps per branch >= 1");
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<double>& C = M.compliance_m_per_n;
    const double a = M.radius_m, mu = ld.friction_coefficient;

    PartialSlipResult R;
    R.patch_nodes = static_cast<int>(n);
    R.one_body_modulus_pa = one_body_tangential_modulus(E, nu);
    R.closed_form_stiffness_n_m = patch_tangential_stiffness(E, nu, a);
    const double p0 = hertz_peak_pressure(ld.normal_force_n, a);
    std::vector<double> limit(n);  // μ f_i: the Coulomb limit of each node's x-force
    double P_h = 0.0, area = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        P_h += p0 * M.hertz_weight_m2[i];
        area += M.area_m2[i];
        limit[i] = mu * p0 * M.hertz_weight_m2[i];
    }
    R.mu_p_n = mu * P_h;
    R.normal_force_over_p = P_h / ld.normal_force_n;
    {
        const std::vector<double> y = Cholesky(C, n).solve(std::vector<double>(n, 1.0));
        for (double v : y) R.no_slip_stiffness_n_m += v;
    }
    // scales for the sign tests: forces against μP_h/n, displacements against μP_h/k
    const double f_tol = 1e-12 * R.mu_p_n / static_cast<double>(n);
    const double u_scale = R.mu_p_n / R.no_slip_stiffness_n_m, u_tol = 1e-10 * u_scale;

    std::vector<Node> state(n, Node::stick);
    std::vector<double> dir(n, 0.0), slip(n, 0.0), f(n, 0.0), u(n, 0.0), ds(n, 0.0);
    double delta = 0.0, Q_prev = 0.0;

    // one load step to Q: the nodal active set, then the slip update
    auto step = [&](double Q, int cycle, int branch) {
        int it = 0;
        for (;; ++it) {
            if (it >= ld.max_active_set_iterations)
                throw std::runtime_error("partial slip: the stick/slip sets did not settle in " + std::to_string(ld.max_active_set_iterations) +
                                         " iterations at Q/(mu P) = " + std::to_string(Q / R.mu_p_n));
            std::vector<std::size_t> S, L;
            for (std::size_t i = 0; i < n; ++i) (state[i] == Node::stick ? S : L).push_back(i);
            if (S.empty()) throw std::runtime_error("partial slip: every node slips (gross slip) at Q/(mu P) = " + std::to_string(Q / R.mu_p_n));
            double sum_L = 0.0;
            for (std::size_t j : L) {
                f[j] = dir[j] * limit[j];
                sum_L += f[j];
            }
            const std::size_t m = S.size();
            std::vector<double> Css(m * m), b0(m), b1(m, 1.0);
            for (std::size_t p = 0; p < m; ++p) {
                for (std::size_t q = 0; q < m; ++q) Css[p * m + q] = C[S[p] * n + S[q]];
                double r = -slip[S[p]];
                for (std::size_t j : L) r -= C[S[p] * n + j] * f[j];
                b0[p] = r;
            }
            const Cholesky chol(std::move(Css), m);
            const std::vector<double> y0 = chol.solve(b0), y1 = chol.solve(b1);
            double s0 = 0.0, s1 = 0.0;
            for (std::size_t p = 0; p < m; ++p) { s0 += y0[p]; s1 += y1[p]; }
            delta = (Q - sum_L - s0) / s1;  // Σ f = Q
            for (std::size_t p = 0; p < m; ++p) f[S[p]] = y0[p] + delta * y1[p];
            for (std::size_t i = 0; i < n; ++i) {
                double s = 0.0;
                for (std::size_t j = 0; j < n; ++j) s += C[i * n + j] * f[j];
                u[i] = s;
                ds[i] = state[i] == Node::slip ? delta - slip[i] - u[i] : 0.0;
            }
            // violations, normalised: stick force beyond its limit, slip increment against its direction
            std::vector<std::pair<double, std::size_t>> bad;
            for (std::size_t i = 0; i < n; ++i) {
                if (state[i] == Node::stick && std::fabs(f[i]) > limit[i] + f_tol)
                    bad.emplace_back((std::fabs(f[i]) - limit[i]) / (limit[i] + f_tol), i);
                else if (state[i] == Node::slip && dir[i] * ds[i] < -u_tol)
                    bad.emplace_back(-dir[i] * ds[i] / u_scale, i);
            }
            if (bad.empty()) break;
            // All violators change at once; should that cycle (it has not been seen), only the
            // worst one per iteration after the first 50 iterations.
            if (it >= 50) {
                const auto worst = *std::max_element(bad.begin(), bad.end());
                bad.assign(1, worst);
            }
            for (const auto& [v, i] : bad) {
                if (state[i] == Node::stick) {
                    state[i] = Node::slip;
                    dir[i] = f[i] > 0.0 ? 1.0 : -1.0;
                } else {
                    state[i] = Node::stick;
                    dir[i] = 0.0;
                }
            }
        }
        PartialSlipPoint pt;
        pt.cycle = cycle;
        pt.branch = branch;
        pt.tangential_force_n = Q;
        pt.displacement_m = delta;
        double stick_area = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            if (state[i] == Node::stick) {
                ++pt.stick_nodes;
                stick_area += M.area_m2[i];
            } else {
                ++pt.slip_nodes;
                pt.frictional_work_j += f[i] * ds[i];
                slip[i] += ds[i];
            }
        }
        pt.stick_radius_m = a * std::sqrt(stick_area / area);
        pt.active_set_iterations = it + 1;
        R.active_set_iterations_total += it + 1;
        R.active_set_iterations_max = std::max(R.active_set_iterations_max, it + 1);
        R.points.push_back(pt);
        Q_prev = Q;
    };
    auto branch_to = [&](double Q_end, int cycle, int branch) {
        const double Q_start = Q_prev;
        for (int k = 1; k <= ld.steps_per_branch; ++k) step(Q_start + (Q_end - Q_start) * k / ld.steps_per_branch, cycle, branch);
    };

    {
        PartialSlipPoint start;  // the unloaded start: every node sticks
        start.stick_radius_m = a;
        start.stick_nodes = static_cast<int>(n);
        R.points.push_back(start);
    }
    for (std::size_t k = 0; k < ld.amplitudes_over_mu_p.size(); ++k) {
        const double x = ld.amplitudes_over_mu_p[k], Qs = x * R.mu_p_n;
        const int cycle = static_cast<int>(k);
        branch_to(Qs, cycle, 0);
        PartialSlipCycle cy;
        cy.amplitude_over_mu_p = x;
        cy.amplitude_n = Qs;
        cy.displacement_at_amplitude_m = R.points.back().displacement_m;
        cy.stick_radius_at_amplitude_m = R.points.back().stick_radius_m;
        const std::size_t first = R.points.size() - 1;  // the loop starts at (Q*, δ*)
        branch_to(-Qs, cycle, 1);
        branch_to(Qs, cycle, 2);
        for (std::size_t p = first + 1; p < R.points.size(); ++p) {
            const auto &A = R.points[p - 1], &B = R.points[p];
            cy.loop_area_j += 0.5 * (A.tangential_force_n + B.tangential_force_n) * (B.displacement_m - A.displacement_m);
            cy.frictional_work_j += B.frictional_work_j;
        }
        cy.closure_error_m = R.points.back().displacement_m - cy.displacement_at_amplitude_m;
        cy.closed_form_displacement_m = cattaneo_mindlin_displacement(R.mu_p_n, R.one_body_modulus_pa, a, x);
        cy.closed_form_stick_radius_m = cattaneo_mindlin_stick_radius(a, x);
        cy.closed_form_dissipation_j = mindlin_deresiewicz_dissipation(R.mu_p_n, R.one_body_modulus_pa, a, x);
        R.cycles.push_back(cy);
    }
    R.history_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return R;
}

}  // namespace tabor::fem
