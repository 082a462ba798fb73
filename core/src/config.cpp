#include "tabor/core/config.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

namespace tabor {

ConfigError::ConfigError(const std::string& f, int l, const std::string& k, const std::string& e, const std::string& g)
    : std::runtime_error(fmt::format("{}:{}: {}: expected {}, got {}", f, l > 0 ? std::to_string(l) : std::string("--set"), k, e, g)),
      file(f), key(k), expected(e), got(g), line(l) {}

std::string describe_node(const toml::node& n) {
    std::ostringstream os;
    if (n.is_string()) os << "the string \"" << n.value<std::string>().value_or("") << "\"";
    else if (n.is_integer()) os << "the integer " << n.value<std::int64_t>().value_or(0);
    else if (n.is_floating_point()) os << "the number " << fmt::format("{:g}", n.value<double>().value_or(0.0));
    else if (n.is_boolean()) os << "the boolean " << (n.value<bool>().value_or(false) ? "true" : "false");
    else if (n.is_array()) os << "an array of " << n.as_array()->size();
    else if (n.is_table()) os << "a table";
    else os << "a date/time";
    return os.str();
}

bool is_valid_utf8(std::string_view s) {
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        std::size_t len = 0;
        std::uint32_t cp = 0;
        if (c < 0x80) { ++i; continue; }
        if ((c & 0xE0) == 0xC0) { len = 2; cp = c & 0x1Fu; }
        else if ((c & 0xF0) == 0xE0) { len = 3; cp = c & 0x0Fu; }
        else if ((c & 0xF8) == 0xF0) { len = 4; cp = c & 0x07u; }
        else return false;
        if (i + len > s.size()) return false;
        for (std::size_t k = 1; k < len; ++k) {
            const auto b = static_cast<unsigned char>(s[i + k]);
            if ((b & 0xC0) != 0x80) return false;
            cp = (cp << 6) | (b & 0x3Fu);
        }
        // overlong forms, UTF-16 surrogates and code points above U+10FFFF are not UTF-8
        if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10FFFF ||
            (cp >= 0xD800 && cp <= 0xDFFF))
            return false;
        i += len;
    }
    return true;
}

namespace {

/// The value of a number node as a double. toml++'s value<double>() refuses an integer that a
/// double cannot hold exactly (above 2^53), so an integer is converted here, to the nearest double.
double number_value(const toml::node& n) {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    return n.as_floating_point()->get();
}

/// An array index: decimal digits only, and small enough for std::size_t (a longer digit string
/// is no index into any array and must not overflow the conversion).
std::optional<std::size_t> parse_index(const std::string& s) {
    if (s.empty() || s.size() > 18) return std::nullopt;
    std::size_t v = 0;
    for (char c : s) {
        if (c < '0' || c > '9') return std::nullopt;
        v = v * 10 + static_cast<std::size_t>(c - '0');
    }
    return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
        if (c == sep) { out.push_back(cur); cur.clear(); }
        else cur += c;
    }
    out.push_back(cur);
    return out;
}

void apply_override(toml::table& root, const std::string& file, const std::string& text) {
    // TOML text is UTF-8, and every string of the input ends up in summary.json
    if (!is_valid_utf8(text))
        throw ConfigError(file, 0, text.substr(0, text.find('=')), "an override in valid UTF-8", "bytes that are not UTF-8");
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ConfigError(file, 0, text, "an override of the form key.path=value", "'" + text + "'");
    const std::string key = text.substr(0, eq);
    const std::string value = text.substr(eq + 1);
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
        parsed = toml::table{};
        parsed.insert_or_assign("v", value);  // a bare word: a string
    }
    const toml::node* v = parsed.get("v");
    const auto parts = split(key, '.');
    auto bad_index = [&](const std::string& part, const toml::array& a) {
        const std::string expected = a.empty() ? std::string("an index into an array, but the array is empty")
                                               : fmt::format("an index from 0 to {} into an array of {}", a.size() - 1, a.size());
        return ConfigError(file, 0, key, expected, "'" + part + "'");
    };
    // cur is the node named by parts[0..k-1]; only tables and arrays can be descended into
    auto not_a_container = [&](std::size_t k, const toml::node& cur) {
        return ConfigError(file, 0, key, "a path through tables and arrays of tables",
                           fmt::format("'{}', which is {}", parts[k - 1], describe_node(cur)));
    };
    toml::node* cur = &root;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
        const std::string& part = parts[k];
        if (auto* t = cur->as_table()) {
            toml::node* next = t->get(part);
            if (!next) {
                t->insert_or_assign(part, toml::table{});
                next = t->get(part);
            }
            cur = next;
        } else if (auto* a = cur->as_array()) {
            const auto index = parse_index(part);
            if (!index || *index >= a->size()) throw bad_index(part, *a);
            cur = a->get(*index);
        } else {
            throw not_a_container(k, *cur);
        }
    }
    const std::string& last = parts.back();
    if (auto* t = cur->as_table()) {
        t->insert_or_assign(last, *v);
    } else if (auto* a = cur->as_array()) {
        const auto index = parse_index(last);
        if (!index || *index >= a->size()) throw bad_index(last, *a);
        a->replace(a->cbegin() + static_cast<long>(*index), *v);
    } else {
        throw not_a_container(parts.size() - 1, *cur);
    }
}

}  // namespace

toml::table parse_config_file(const std::string& path, const std::vector<std::string>& overrides) {
    // an input file is text of a human's size; a device (/dev/zero) or FIFO would be read without end
    constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{64} << 20;
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
        throw ConfigError(fmt::format("{}: cannot read the file: not a regular file", path));
    if (const std::uintmax_t bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMaxInputBytes)
        throw ConfigError(fmt::format("{}: cannot read the file: {} bytes, more than an input file may have ({})", path, bytes, kMaxInputBytes));
    toml::table root;
    try {
        root = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        const auto& src = e.source();
        if (src.begin.line == 0)
            throw ConfigError(fmt::format("{}: cannot read the file: {}", path, e.description()));
        ConfigError err(fmt::format("{}:{}:{}: TOML syntax error: {}", path, src.begin.line, src.begin.column, e.description()));
        err.file = path;
        err.line = static_cast<int>(src.begin.line);
        err.key = "(TOML syntax)";
        err.expected = "valid TOML";
        err.got = std::string(e.description());
        throw err;
    }
    for (const std::string& o : overrides) apply_override(root, path, o);
    return root;
}

TableReader::TableReader(const toml::table& table, std::string file, std::string path, int line)
    : table_(&table), file_(std::move(file)), path_(std::move(path)), line_(line) {}
TableReader::TableReader(const toml::table& table, std::string file) : TableReader(table, std::move(file), "", 1) {}

const toml::node* TableReader::get(const std::string& key) const {
    used_.insert(key);
    return table_->get(key);
}

bool TableReader::has(const std::string& key) const { return table_->get(key) != nullptr; }

std::vector<std::string> TableReader::keys() const {
    std::vector<std::string> k;
    for (const auto& [name, node] : *table_) k.emplace_back(name.str());
    return k;
}

int TableReader::line_of(const std::string& key) const {
    const toml::node* n = table_->get(key);
    if (n && n->source().begin.line > 0) return static_cast<int>(n->source().begin.line);
    return n ? 0 : line_;
}

void TableReader::fail(const std::string& key, const std::string& expected, const std::string& got) const {
    throw ConfigError(file_, line_of(key), key_path(key), expected, got);
}

double TableReader::number(const std::string& key) const {
    const toml::node* n = get(key);
    if (!n) fail(key, "a number (required key)", "nothing");
    if (!n->is_number()) fail(key, "a number", describe_node(*n));
    const double v = number_value(*n);
    if (!std::isfinite(v)) fail(key, "a finite number", describe_node(*n));
    return v;
}
double TableReader::number(const std::string& key, double fallback) const { return has(key) ? number(key) : (used_.insert(key), fallback); }
std::optional<double> TableReader::optional_number(const std::string& key) const {
    if (!has(key)) { used_.insert(key); return std::nullopt; }
    return number(key);
}
double TableReader::positive(const std::string& key) const {
    const double v = number(key);
    if (!(v > 0.0)) fail(key, "a number > 0", fmt::format("{:g}", v));
    return v;
}
double TableReader::positive(const std::string& key, double fallback) const { return has(key) ? positive(key) : (used_.insert(key), fallback); }
double TableReader::non_negative(const std::string& key) const {
    const double v = number(key);
    if (!(v >= 0.0)) fail(key, "a number >= 0", fmt::format("{:g}", v));
    return v;
}
double TableReader::non_negative(const std::string& key, double fallback) const { return has(key) ? non_negative(key) : (used_.insert(key), fallback); }
double TableReader::in_range(const std::string& key, double lo, bool lo_open, double hi, bool hi_open, std::optional<double> fallback) const {
    if (!has(key) && fallback) { used_.insert(key); return *fallback; }
    const double v = number(key);
    const bool ok_lo = lo_open ? v > lo : v >= lo;
    const bool ok_hi = hi_open ? v < hi : v <= hi;
    if (!ok_lo || !ok_hi)
        fail(key, fmt::format("a number in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]"), fmt::format("{:g}", v));
    return v;
}
std::int64_t TableReader::integer(const std::string& key) const {
    const toml::node* n = get(key);
    if (!n) fail(key, "an integer (required key)", "nothing");
    if (!n->is_integer()) fail(key, "an integer", describe_node(*n));
    return n->value<std::int64_t>().value();
}
std::int64_t TableReader::integer(const std::string& key, std::int64_t fallback) const { return has(key) ? integer(key) : (used_.insert(key), fallback); }
bool TableReader::boolean(const std::string& key, bool fallback) const {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(key, "true or false", describe_node(*n));
    return n->value<bool>().value();
}
std::string TableReader::string(const std::string& key) const {
    const toml::node* n = get(key);
    if (!n) fail(key, "a string (required key)", "nothing");
    if (!n->is_string()) fail(key, "a string", describe_node(*n));
    return n->value<std::string>().value();
}
std::string TableReader::string(const std::string& key, const std::string& fallback) const { return has(key) ? string(key) : (used_.insert(key), fallback); }
std::string TableReader::choice(const std::string& key, const std::vector<std::string>& choices, std::optional<std::string> fallback) const {
    if (!has(key) && fallback) { used_.insert(key); return *fallback; }
    const std::string v = string(key);
    for (const auto& c : choices)
        if (c == v) return v;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail(key, "one of: " + list, "\"" + v + "\"");
}
Vec3 TableReader::vec3(const std::string& key) const {
    const toml::node* n = get(key);
    if (!n) fail(key, "an array of 3 numbers (required key)", "nothing");
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) fail(key, "an array of 3 numbers", describe_node(*n));
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
        const toml::node* e = a->get(static_cast<std::size_t>(k));
        if (!e->is_number()) fail(key, "an array of 3 numbers", fmt::format("element {} is {}", k, describe_node(*e)));
        v[k] = number_value(*e);
        if (!std::isfinite(v[k])) fail(key, "finite numbers", describe_node(*e));
    }
    return v;
}
Vec3 TableReader::vec3(const std::string& key, const Vec3& fallback) const { return has(key) ? vec3(key) : (used_.insert(key), fallback); }
std::vector<std::string> TableReader::strings(const std::string& key, std::vector<std::string> fallback) const {
    const toml::node* n = get(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "an array of strings", describe_node(*n));
    std::vector<std::string> out;
    for (std::size_t k = 0; k < a->size(); ++k) {
        const toml::node* e = a->get(k);
        if (!e->is_string()) fail(key, "an array of strings", fmt::format("element {} is {}", k, describe_node(*e)));
        out.push_back(e->value<std::string>().value());
    }
    return out;
}
std::vector<double> TableReader::numbers(const std::string& key) const {
    const toml::node* n = get(key);
    if (!n) fail(key, "an array of numbers (required key)", "nothing");
    const toml::array* a = n->as_array();
    if (!a) fail(key, "an array of numbers", describe_node(*n));
    std::vector<double> out;
    for (std::size_t k = 0; k < a->size(); ++k) {
        const toml::node* e = a->get(k);
        if (!e->is_number()) fail(key, "an array of numbers", fmt::format("element {} is {}", k, describe_node(*e)));
        out.push_back(number_value(*e));
        if (!std::isfinite(out.back())) fail(key, "an array of finite numbers", fmt::format("element {} is {}", k, describe_node(*e)));
    }
    return out;
}
std::vector<bool> TableReader::booleans(const std::string& key, std::vector<bool> fallback) const {
    const toml::node* n = get(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "an array of booleans", describe_node(*n));
    std::vector<bool> out;
    for (std::size_t k = 0; k < a->size(); ++k) {
        const toml::node* e = a->get(k);
        if (!e->is_boolean()) fail(key, "an array of booleans", fmt::format("element {} is {}", k, describe_node(*e)));
        out.push_back(e->value<bool>().value());
    }
    return out;
}
TableReader TableReader::table(const std::string& key) const {
    const toml::node* n = get(key);
    if (!n) fail(key, "a table (required section)", "nothing");
    if (!n->is_table()) fail(key, "a table", describe_node(*n));
    return TableReader(*n->as_table(), file_, key_path(key), static_cast<int>(n->source().begin.line));
}
std::optional<TableReader> TableReader::optional_table(const std::string& key) const {
    if (!has(key)) { used_.insert(key); return std::nullopt; }
    return table(key);
}
std::vector<TableReader> TableReader::tables(const std::string& key) const {
    const toml::node* n = get(key);
    std::vector<TableReader> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "an array of tables", describe_node(*n));
    for (std::size_t k = 0; k < a->size(); ++k) {
        const toml::node* e = a->get(k);
        if (!e->is_table()) fail(key, "an array of tables", fmt::format("element {} is {}", k, describe_node(*e)));
        out.emplace_back(*e->as_table(), file_, fmt::format("{}[{}]", key_path(key), k), static_cast<int>(e->source().begin.line));
    }
    return out;
}
std::string TableReader::one_of(const std::vector<std::string>& keys) const {
    std::string found, list;
    for (const auto& k : keys) {
        list += (list.empty() ? "" : ", ") + k;
        if (has(k)) {
            if (!found.empty())
                throw ConfigError(file_, line_of(k), key_path(k), "exactly one of " + list, "both '" + found + "' and '" + k + "'");
            found = k;
        }
    }
    if (found.empty()) throw ConfigError(file_, line_, path_.empty() ? "(top level)" : path_, "exactly one of " + list, "none of them");
    return found;
}
void TableReader::finish() const {
    for (const auto& [k, v] : *table_) {
        const std::string key(k.str());
        if (!used_.count(key)) {
            const int l = v.source().begin.line > 0 ? static_cast<int>(v.source().begin.line) : 0;
            throw ConfigError(file_, l, key_path(key), "a known key (check the spelling; see docs/input_reference.md)",
                              "unknown key '" + key + "'");
        }
    }
}

}  // namespace tabor
