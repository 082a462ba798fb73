// Tabor DEM — STL reader (ASCII and binary, auto-detected) and writers.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tabor/dem/geometry.hpp"

namespace tabor::dem {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& msg) {
    throw std::runtime_error("STL file '" + path + "': " + msg);
}

bool iequals(std::string_view a, std::string_view b) {
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
           });
}

bool starts_with_solid(const std::string& data) {
    std::size_t i = 0;
    while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
    return data.size() - i >= 5 && iequals(std::string_view(data).substr(i, 5), "solid") &&
           (data.size() - i == 5 || std::isspace(static_cast<unsigned char>(data[i + 5])));
}

std::uint32_t read_u32_le(const char* p) {
    unsigned char b[4];
    std::memcpy(b, p, 4);
    return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
           (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

float read_f32_le(const char* p) {
    const std::uint32_t u = read_u32_le(p);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

void put_u32_le(std::string& s, std::uint32_t u) {
    for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((u >> (8 * i)) & 0xffu));
}

void put_f32_le(std::string& s, double v) {
    const float f = static_cast<float>(v);
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    put_u32_le(s, u);
}

std::vector<Triangle> parse_binary(const std::string& path, const std::string& data) {
    const std::uint32_t n = read_u32_le(data.data() + 80);
    if (n == 0) fail(path, "binary STL with no triangles");
    std::vector<Triangle> tris;
    tris.reserve(n);
    for (std::uint32_t t = 0; t < n; ++t) {
        const char* rec = data.data() + 84 + 50 * static_cast<std::size_t>(t);
        Vec3 v[3];
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) v[j][k] = read_f32_le(rec + 12 + 12 * j + 4 * k);
        for (int j = 0; j < 3; ++j)
            if (!is_finite(v[j]))
                fail(path, "binary triangle " + std::to_string(t) + " (0-based) has a non-finite vertex " +
                               std::to_string(j));
        tris.push_back({v[0], v[1], v[2]});
    }
    return tris;
}

struct Token {
    std::string_view text;
    std::size_t line;
};

std::vector<Triangle> parse_ascii(const std::string& path, const std::string& data) {
    // Tokenise, keeping line numbers (1-based).
    std::vector<Token> tok;
    std::size_t line = 1;
    for (std::size_t i = 0; i < data.size();) {
        const unsigned char ch = static_cast<unsigned char>(data[i]);
        if (ch == '\n') {
            ++line;
            ++i;
        } else if (std::isspace(ch)) {
            ++i;
        } else {
            const std::size_t j0 = i;
            while (i < data.size() && !std::isspace(static_cast<unsigned char>(data[i]))) ++i;
            tok.push_back({std::string_view(data).substr(j0, i - j0), line});
        }
    }
    std::vector<Triangle> tris;
    std::size_t i = 0;
    auto where = [&](std::size_t ln) {
        return "line " + std::to_string(ln) + " (triangle " + std::to_string(tris.size()) + ", 0-based)";
    };
    const std::size_t last_line = line;
    auto expect = [&](std::string_view kw) {
        if (i >= tok.size())
            fail(path, "unexpected end of file at line " + std::to_string(last_line) + " (triangle " +
                           std::to_string(tris.size()) + ", 0-based): expected '" + std::string(kw) + "'");
        if (!iequals(tok[i].text, kw))
            fail(path, where(tok[i].line) + ": expected '" + std::string(kw) + "', got '" + std::string(tok[i].text) + "'");
        ++i;
    };
    auto number = [&](const char* what) {
        if (i >= tok.size())
            fail(path, "unexpected end of file at line " + std::to_string(last_line) + ": expected " + what);
        std::string_view s = tok[i].text;
        const std::size_t ln = tok[i].line;
        if (!s.empty() && s.front() == '+') s.remove_prefix(1);
        double v = 0.0;
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || p != s.data() + s.size())
            fail(path, where(ln) + ": expected " + what + ", got '" + std::string(tok[i].text) + "'");
        ++i;
        return std::pair<double, std::size_t>{v, ln};
    };
    auto skip_rest_of_line = [&](std::size_t ln) {
        while (i < tok.size() && tok[i].line == ln) ++i;
    };
    if (tok.empty()) fail(path, "empty file");
    while (i < tok.size()) {
        // solid [name]
        const std::size_t solid_line = tok[i].line;
        expect("solid");
        skip_rest_of_line(solid_line);
        for (;;) {
            if (i >= tok.size())
                fail(path, "unexpected end of file: 'solid' at line " + std::to_string(solid_line) +
                               " has no 'endsolid'");
            if (iequals(tok[i].text, "endsolid")) {
                const std::size_t ln = tok[i].line;
                ++i;
                skip_rest_of_line(ln);
                break;
            }
            expect("facet");
            expect("normal");
            for (int k = 0; k < 3; ++k) number("a facet normal component");  // ignored
            expect("outer");
            expect("loop");
            Vec3 v[3];
            for (int j = 0; j < 3; ++j) {
                expect("vertex");
                std::size_t ln = 0;
                for (int k = 0; k < 3; ++k) {
                    const auto [x, l] = number("a vertex coordinate");
                    v[j][k] = x;
                    ln = l;
                }
                if (!is_finite(v[j])) fail(path, where(ln) + ": non-finite vertex coordinate");
            }
            if (i < tok.size() && iequals(tok[i].text, "vertex"))
                fail(path, where(tok[i].line) + ": more than 3 vertices in a facet (only triangles are allowed)");
            expect("endloop");
            expect("endfacet");
            tris.push_back({v[0], v[1], v[2]});
        }
    }
    if (tris.empty()) fail(path, "ASCII STL with no triangles");
    return tris;
}

}  // namespace

std::vector<Triangle> read_stl(const std::string& path) {
    // a device (/dev/zero), FIFO or directory would be read without end, and a wall mesh of more
    // than kMaxStlBytes (10 million binary triangles) is no wall a DEM run can afford
    constexpr std::uintmax_t kMaxStlBytes = std::uintmax_t{512} << 20;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail(path, "cannot open for reading");
    if (!std::filesystem::is_regular_file(path, ec)) fail(path, "not a regular file");
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (ec) fail(path, "cannot read its size");
    if (bytes > kMaxStlBytes)
        fail(path, std::to_string(bytes) + " bytes, more than a wall mesh may have (" + std::to_string(kMaxStlBytes) + ")");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open for reading");
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) fail(path, "read error");
    const std::size_t size = data.size();
    if (size >= 84) {
        const std::uint64_t n = read_u32_le(data.data() + 80);
        if (84 + 50 * n == size) return parse_binary(path, data);
    }
    const bool has_nul = data.find('\0') != std::string::npos;
    if (starts_with_solid(data) && !has_nul) return parse_ascii(path, data);
    if (size < 84)
        fail(path, "not an STL file: " + std::to_string(size) +
                       " bytes is too short for binary STL and it does not start with 'solid'");
    const std::uint64_t n = read_u32_le(data.data() + 80);
    fail(path, "binary STL header declares " + std::to_string(n) + " triangles (" + std::to_string(84 + 50 * n) +
                   " bytes) but the file has " + std::to_string(size) + " bytes (truncated or corrupt; triangle " +
                   std::to_string(size >= 84 ? (size - 84) / 50 : 0) + " is the first incomplete one)");
}

namespace {

Vec3 facet_normal(const Triangle& t) { return normalized(cross(t.b - t.a, t.c - t.a)); }

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) fail(path, "write error");
}

}  // namespace

void write_stl_ascii(const std::string& path, const std::vector<Triangle>& triangles, const std::string& solid_name) {
    std::ostringstream s;
    s.precision(17);
    s << "solid " << solid_name << '\n';
    for (const Triangle& t : triangles) {
        const Vec3 n = facet_normal(t);
        s << "  facet normal " << n.x << ' ' << n.y << ' ' << n.z << "\n    outer loop\n";
        for (const Vec3* v : {&t.a, &t.b, &t.c}) s << "      vertex " << v->x << ' ' << v->y << ' ' << v->z << '\n';
        s << "    endloop\n  endfacet\n";
    }
    s << "endsolid " << solid_name << '\n';
    write_file(path, s.str());
}

void write_stl_binary(const std::string& path, const std::vector<Triangle>& triangles) {
    if (triangles.size() > 0xffffffffu) fail(path, "too many triangles for binary STL");
    std::string b(80, '\0');
    const char header[] = "Tabor binary STL";
    std::memcpy(b.data(), header, sizeof header - 1);
    b.reserve(84 + 50 * triangles.size());
    put_u32_le(b, static_cast<std::uint32_t>(triangles.size()));
    for (const Triangle& t : triangles) {
        const Vec3 n = facet_normal(t);
        for (const Vec3* v : {&n, &t.a, &t.b, &t.c}) {
            put_f32_le(b, v->x);
            put_f32_le(b, v->y);
            put_f32_le(b, v->z);
        }
        b.push_back('\0');
        b.push_back('\0');
    }
    write_file(path, b);
}

}  // namespace tabor::dem
