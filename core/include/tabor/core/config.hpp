// Tabor DEM — reading TOML input with validation that names file, line, key, expected and got.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "tabor/core/vec3.hpp"

namespace tabor {

/// Bad input. The message reads "FILE:LINE: KEY: expected EXPECTED, got GOT".
class ConfigError : public std::runtime_error {
public:
    ConfigError(const std::string& file, int line, const std::string& key, const std::string& expected, const std::string& got);
    explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
    std::string file, key, expected, got;
    int line = 0;
};

/// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF).
bool is_valid_utf8(std::string_view s);

/// Parse a TOML file (throws ConfigError with the parser's line on a syntax error) and apply
/// `--set key.path=value` overrides. A value is parsed as TOML (numbers, strings in quotes,
/// arrays, booleans); a bare word that is not valid TOML is taken as a string. A path component
/// that is a number indexes an array (`stages.1.max_duration_s=0.1`).
toml::table parse_config_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// Read one table of the input. Every key read is remembered; `finish()` refuses any key that was
/// never read (a typo must not be silently ignored).
class TableReader {
public:
    TableReader(const toml::table& table, std::string file, std::string path, int line);
    TableReader(const toml::table& table, std::string file);  ///< the root table

    bool has(const std::string& key) const;
    /// The table's keys, in the file's order (a key is marked read only when read).
    std::vector<std::string> keys() const;

    double number(const std::string& key) const;  ///< required
    double number(const std::string& key, double fallback) const;
    std::optional<double> optional_number(const std::string& key) const;
    /// required positive / non-negative / in a range; `what` describes the range in the message
    double positive(const std::string& key) const;
    double positive(const std::string& key, double fallback) const;
    double non_negative(const std::string& key) const;
    double non_negative(const std::string& key, double fallback) const;
    double in_range(const std::string& key, double lo, bool lo_open, double hi, bool hi_open,
                    std::optional<double> fallback = std::nullopt) const;
    std::int64_t integer(const std::string& key) const;
    std::int64_t integer(const std::string& key, std::int64_t fallback) const;
    bool boolean(const std::string& key, bool fallback) const;
    std::string string(const std::string& key) const;
    std::string string(const std::string& key, const std::string& fallback) const;
    /// a string that must be one of `choices`
    std::string choice(const std::string& key, const std::vector<std::string>& choices,
                       std::optional<std::string> fallback = std::nullopt) const;
    Vec3 vec3(const std::string& key) const;
    Vec3 vec3(const std::string& key, const Vec3& fallback) const;
    std::vector<std::string> strings(const std::string& key, std::vector<std::string> fallback) const;
    std::vector<double> numbers(const std::string& key) const;
    std::vector<bool> booleans(const std::string& key, std::vector<bool> fallback) const;

    /// Sub-table (required, or nullopt when absent).
    TableReader table(const std::string& key) const;
    std::optional<TableReader> optional_table(const std::string& key) const;
    /// Array of tables (`[[key]]` or `key = [{...}, ...]`); empty when absent.
    std::vector<TableReader> tables(const std::string& key) const;

    /// Refuse unknown keys.
    void finish() const;

    /// Exactly one of `keys` must be present: returns its name.
    std::string one_of(const std::vector<std::string>& keys) const;

    [[noreturn]] void fail(const std::string& key, const std::string& expected, const std::string& got) const;
    std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }
    int line_of(const std::string& key) const;

private:
    const toml::node* get(const std::string& key) const;
    const toml::table* table_;
    std::string file_, path_;
    int line_ = 0;
    mutable std::set<std::string> used_;
};

/// Describe a TOML node for error messages ("the string \"abc\"", "an array of 2", ...).
std::string describe_node(const toml::node& node);

}  // namespace tabor
