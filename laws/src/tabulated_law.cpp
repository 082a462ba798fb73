#include "tabor/laws/tabulated_law.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace tabor::contact {

std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
    const std::size_t n = x.size();
    std::vector<double> d(n, 0.0);
    if (n < 2) return d;
    std::vector<double> h(n - 1), del(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        h[k] = x[k + 1] - x[k];
        del[k] = (y[k + 1] - y[k]) / h[k];
    }
    if (n == 2) {
        d[0] = d[1] = del[0];
        return d;
    }
    for (std::size_t k = 1; k + 1 < n; ++k) {
        if (del[k - 1] * del[k] <= 0.0) {
            d[k] = 0.0;
        } else {
            const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
        }
    }
    auto end_slope = [](double h0, double h1, double d0, double d1) {
        double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if (s * d0 <= 0.0) s = 0.0;
        else if (d0 * d1 < 0.0 && std::abs(s) > std::abs(3.0 * d0)) s = 3.0 * d0;
        return s;
    };
    d[0] = end_slope(h[0], h[1], del[0], del[1]);
    d[n - 1] = end_slope(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
    return d;
}

MonotoneCubic::MonotoneCubic(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
    if (x_.size() != y_.size()) throw std::invalid_argument("monotone cubic: x and y differ in length");
    if (x_.size() < 2) throw std::invalid_argument("monotone cubic: needs at least 2 points");
    for (std::size_t k = 0; k < x_.size(); ++k) {
        if (!std::isfinite(x_[k]) || !std::isfinite(y_[k])) throw std::invalid_argument("monotone cubic: non-finite value");
        if (k > 0 && !(x_[k] > x_[k - 1]))
            throw std::invalid_argument(fmt::format("monotone cubic: x not strictly increasing at point {} ({} after {})", k, x_[k], x_[k - 1]));
    }
    d_ = pchip_slopes(x_, y_);
}

double MonotoneCubic::operator()(double x) const {
    if (x <= x_.front()) return y_.front();
    if (x >= x_.back()) return y_.back();
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
    const double h = x_[k + 1] - x_[k], t = (x - x_[k]) / h, t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    return h00 * y_[k] + h10 * h * d_[k] + h01 * y_[k + 1] + h11 * h * d_[k + 1];
}

TabulatedLaw::TabulatedLaw(double mu, std::vector<double> ax, std::vector<double> af, std::vector<double> aa, std::vector<double> cx,
                           std::vector<double> cf, std::vector<double> ca, std::map<std::string, std::string> metadata)
    : mu_(mu), meta_(std::move(metadata)) {
    if (!(std::isfinite(mu) && mu > 0.0)) throw std::invalid_argument(fmt::format("tabulated law: tabor_parameter must be > 0 (got {})", mu));
    if (aa.empty()) aa.assign(ax.size(), 0.0);
    if (ca.empty()) ca.assign(cx.size(), 0.0);
    try {
        approach_a_ = MonotoneCubic(ax, aa);
        approach_f_ = MonotoneCubic(std::move(ax), std::move(af));
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("tabulated law, approach branch: ") + e.what());
    }
    try {
        contact_a_ = MonotoneCubic(cx, ca);
        contact_f_ = MonotoneCubic(std::move(cx), std::move(cf));
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("tabulated law, contact branch: ") + e.what());
    }
    // the jumps must land inside the other branch
    if (approach_f_.x_min() > contact_f_.x_min())
        throw std::invalid_argument(fmt::format("tabulated law: the approach branch starts at delta_bar = {} above the jump-out "
                                                "(contact branch start) {}: a contact that jumps out would have no force",
                                                approach_f_.x_min(), contact_f_.x_min()));
    if (approach_f_.x_max() < contact_f_.x_min() || approach_f_.x_max() > contact_f_.x_max())
        throw std::invalid_argument(fmt::format("tabulated law: the jump-in (approach branch end) delta_bar = {} lies outside the "
                                                "contact branch [{}, {}]",
                                                approach_f_.x_max(), contact_f_.x_min(), contact_f_.x_max()));
    pull_off_ = *std::min_element(contact_f_.y().begin(), contact_f_.y().end());
}

TablePoint TabulatedLaw::on_branch(Branch b, double x) const {
    if (b == Branch::approach) return {approach_f_(x), std::max(approach_a_(x), 0.0)};
    return {contact_f_(x), std::max(contact_a_(x), 0.0)};
}

TabulatedEvaluation TabulatedLaw::evaluate(double x, Branch b) const {
    TabulatedEvaluation e;
    if (x > delta_max()) {
        e.status = TabulatedEvaluation::Status::above_table;
        e.branch = b;
        return e;
    }
    if (b == Branch::approach && x >= jump_in_delta()) b = Branch::contact;
    if (b == Branch::contact && x < jump_out_delta()) b = Branch::approach;
    if (b == Branch::approach && x < delta_min()) {
        e.status = TabulatedEvaluation::Status::no_interaction;
        e.branch = Branch::approach;
        return e;
    }
    e.status = TabulatedEvaluation::Status::active;
    e.branch = b;
    e.point = on_branch(b, x);
    return e;
}

TabulatedLaw tabulated_law_from_path(double mu, const std::vector<PathPoint>& path, std::map<std::string, std::string> metadata) {
    std::vector<double> ax, af, aa, cx, cf, ca;
    std::size_t k = 0;
    for (; k < path.size() && path[k].branch > 0; ++k) {
        if (path[k].after_jump) break;
        if (!ax.empty() && !(path[k].delta_bar > ax.back())) continue;
        ax.push_back(path[k].delta_bar);
        af.push_back(path[k].force_bar);
        aa.push_back(path[k].contact_radius_bar);
    }
    // the deepest state: the last loading state
    std::size_t first_unload = 0;
    while (first_unload < path.size() && path[first_unload].branch > 0) ++first_unload;
    if (first_unload == 0 || first_unload == path.size())
        throw std::invalid_argument("tabulated law from a path: the path needs loading and unloading states");
    std::vector<const PathPoint*> c{&path[first_unload - 1]};
    for (std::size_t u = first_unload; u < path.size(); ++u) {
        if (path[u].after_jump) break;
        if (!(path[u].delta_bar < c.back()->delta_bar)) continue;
        c.push_back(&path[u]);
    }
    for (auto it = c.rbegin(); it != c.rend(); ++it) {
        cx.push_back((*it)->delta_bar);
        cf.push_back((*it)->force_bar);
        ca.push_back((*it)->contact_radius_bar);
    }
    return TabulatedLaw(mu, ax, af, aa, cx, cf, ca, std::move(metadata));
}

namespace {
std::string trim(std::string s) {
    const auto a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return {};
    const auto b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
}
}  // namespace

TabulatedLaw read_tabulated_law(const std::filesystem::path& file) {
    const std::string fn = file.string();
    // a device or FIFO (/dev/zero) would be read without end; a table is a few hundred kB
    std::error_code ec;
    if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec))
        throw TableError(fmt::format("{}: not a regular file (expected a CSV written by `tabor fem`, tabulated_law.csv)", fn));
    if (const auto bytes = std::filesystem::file_size(file, ec); !ec && bytes > (std::uintmax_t{64} << 20))
        throw TableError(fmt::format("{}: more than 64 MiB, no tabulated law written by `tabor fem` is that large", fn));
    std::ifstream in(file);
    if (!in) throw TableError(fmt::format("{}: cannot open the tabulated law file (expected a CSV written by `tabor fem`, tabulated_law.csv)", fn));
    auto fail = [&](int line, const std::string& expected, const std::string& got) {
        throw TableError(fmt::format("{}:{}: expected {}, got {}", fn, line, expected, got));
    };
    std::string line;
    int ln = 0;
    if (!std::getline(in, line)) fail(1, "the first line '# tabor tabulated normal law v1'", "an empty file");
    ++ln;
    if (trim(line) != "# tabor tabulated normal law v1") fail(1, "the first line '# tabor tabulated normal law v1'", fmt::format("'{}'", trim(line)));
    std::map<std::string, std::string> meta;
    bool header = false;
    std::vector<double> ax, af, aa, cx, cf, ca;
    int last_branch = -1;
    while (std::getline(in, line)) {
        ++ln;
        const std::string t = trim(line);
        if (t.empty()) continue;
        if (t[0] == '#') {
            if (header) continue;
            const auto eq = t.find('=');
            if (eq != std::string::npos) meta[trim(t.substr(1, eq - 1))] = trim(t.substr(eq + 1));
            continue;
        }
        if (!header) {
            if (t != "branch,delta_bar,force_bar,contact_radius_bar")
                fail(ln, "the column header 'branch,delta_bar,force_bar,contact_radius_bar'", fmt::format("'{}'", t));
            header = true;
            continue;
        }
        std::vector<std::string> f;
        std::stringstream ss(t);
        for (std::string c; std::getline(ss, c, ',');) f.push_back(trim(c));
        if (f.size() != 4) fail(ln, "4 comma-separated fields (branch,delta_bar,force_bar,contact_radius_bar)", fmt::format("{} fields", f.size()));
        int br;
        if (f[0] == "approach") br = 0;
        else if (f[0] == "contact") br = 1;
        else fail(ln, "branch 'approach' or 'contact'", fmt::format("'{}'", f[0]));
        if (br < last_branch) fail(ln, "all 'approach' rows before the 'contact' rows", "an 'approach' row after 'contact'");
        last_branch = br;
        double v[3];
        for (int k = 0; k < 3; ++k) {
            std::size_t used = 0;
            try {
                v[k] = std::stod(f[static_cast<std::size_t>(k) + 1], &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != f[static_cast<std::size_t>(k) + 1].size() || !std::isfinite(v[k]))
                fail(ln, "a finite number in column " + std::to_string(k + 2), fmt::format("'{}'", f[static_cast<std::size_t>(k) + 1]));
        }
        auto& X = br == 0 ? ax : cx;
        if (!X.empty() && !(v[0] > X.back()))
            fail(ln, fmt::format("delta_bar strictly increasing within the '{}' branch (previous {})", f[0], X.back()), f[1]);
        X.push_back(v[0]);
        (br == 0 ? af : cf).push_back(v[1]);
        (br == 0 ? aa : ca).push_back(v[2]);
    }
    if (!header) fail(ln, "the column header 'branch,delta_bar,force_bar,contact_radius_bar'", "end of file");
    if (!meta.count("tabor_parameter")) fail(2, "a metadata line '# tabor_parameter = <mu>'", "none in the header");
    double mu = 0;
    try {
        mu = std::stod(meta["tabor_parameter"]);
    } catch (const std::exception&) {
        fail(2, "a number for tabor_parameter", fmt::format("'{}'", meta["tabor_parameter"]));
    }
    if (ax.size() < 2) fail(ln, "at least 2 'approach' rows", fmt::format("{}", ax.size()));
    if (cx.size() < 2) fail(ln, "at least 2 'contact' rows", fmt::format("{}", cx.size()));
    try {
        TabulatedLaw law(mu, ax, af, aa, cx, cf, ca, meta);
        law.source_file = fn;
        return law;
    } catch (const std::invalid_argument& e) {
        throw TableError(fn + ": " + e.what());
    }
}

void write_tabulated_law(const std::filesystem::path& file, const TabulatedLaw& law) {
    const std::filesystem::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp);
        if (!out) throw std::runtime_error("cannot write " + tmp.string());
        out << "# tabor tabulated normal law v1\n";
        out << fmt::format("# tabor_parameter = {:.17g}\n", law.tabor_parameter());
        for (const auto& [k, v] : law.metadata())
            if (k != "tabor_parameter") out << "# " << k << " = " << v << "\n";
        out << "branch,delta_bar,force_bar,contact_radius_bar\n";
        auto rows = [&](const char* name, const MonotoneCubic& f, Branch b) {
            for (std::size_t k = 0; k < f.x().size(); ++k)
                out << fmt::format("{},{:.12g},{:.12g},{:.12g}\n", name, f.x()[k], f.y()[k], law.on_branch(b, f.x()[k]).contact_radius_bar);
        };
        rows("approach", law.approach_force(), Branch::approach);
        rows("contact", law.contact_force(), Branch::contact);
        if (!out) throw std::runtime_error("error writing " + tmp.string());
    }
    std::filesystem::rename(tmp, file);
}

}  // namespace tabor::contact
