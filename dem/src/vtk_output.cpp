// Tabor DEM — ParaView output (.vtu, .pvd). Format choices: see vtk_output.hpp.
#include "tabor/dem/vtk_output.hpp"
#include "tabor/core/files.hpp"

#include <bit>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string_view>

#include <fcntl.h>
#include <unistd.h>

namespace tabor::dem {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

namespace {

constexpr std::uint8_t kVtkVertex = 1;
constexpr std::uint8_t kVtkTriangle = 5;

const char* byte_order() { return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian"; }

/// Escapes &, <, >, " and ' for an XML attribute value.
std::string xml_escape(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default: out += c;
        }
    }
    return out;
}

void append_ascii(std::string& out, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += buf;
}
void append_ascii(std::string& out, std::uint64_t v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%" PRIu64, v);
    out += buf;
}
void append_ascii(std::string& out, std::int64_t v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%" PRId64, v);
    out += buf;
}
void append_ascii(std::string& out, std::uint8_t v) { out += std::to_string(static_cast<unsigned>(v)); }

/// One <DataArray> element holding `values` (flattened, ncomp per tuple).
template <class T>
void append_data_array(std::string& out, const char* vtk_type, std::string_view name, int ncomp,
                       std::span<const T> values, VtkEncoding enc) {
    out += "        <DataArray type=\"";
    out += vtk_type;
    out += '"';
    if (!name.empty()) {
        out += " Name=\"";
        out += xml_escape(name);
        out += '"';
    }
    out += " NumberOfComponents=\"" + std::to_string(ncomp) + "\" format=\"";
    out += enc == VtkEncoding::base64 ? "binary" : "ascii";
    out += "\">\n          ";
    if (enc == VtkEncoding::base64) {
        // Header (UInt64 byte count) and data are base64-encoded separately.
        const std::uint64_t nbytes = values.size_bytes();
        out += base64_encode(std::as_bytes(std::span<const std::uint64_t>(&nbytes, 1)));
        out += base64_encode(std::as_bytes(values));
    } else {
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (i > 0) out += (i % 12 == 0) ? "\n          " : " ";
            append_ascii(out, values[i]);
        }
    }
    out += "\n        </DataArray>\n";
}

std::vector<double> flatten(std::span<const Vec3> v) {
    std::vector<double> out;
    out.reserve(3 * v.size());
    for (const Vec3& p : v) {
        out.push_back(p.x);
        out.push_back(p.y);
        out.push_back(p.z);
    }
    return out;
}

std::string file_header() {
    return std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"") +
           byte_order() + "\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n";
}

/// <Points> and <Cells> for n points and cells of `points_per_cell` consecutive points.
void append_points_and_cells(std::string& out, std::span<const Vec3> points, std::size_t points_per_cell,
                             std::uint8_t cell_type, VtkEncoding enc) {
    const std::size_t ncells = points.size() / points_per_cell;
    out += "      <Points>\n";
    const auto flat = flatten(points);
    append_data_array<double>(out, "Float64", "Points", 3, flat, enc);
    out += "      </Points>\n      <Cells>\n";
    std::vector<std::int64_t> conn(points.size()), offsets(ncells);
    for (std::size_t i = 0; i < conn.size(); ++i) conn[i] = static_cast<std::int64_t>(i);
    for (std::size_t c = 0; c < ncells; ++c) offsets[c] = static_cast<std::int64_t>((c + 1) * points_per_cell);
    const std::vector<std::uint8_t> types(ncells, cell_type);
    append_data_array<std::int64_t>(out, "Int64", "connectivity", 1, conn, enc);
    append_data_array<std::int64_t>(out, "Int64", "offsets", 1, offsets, enc);
    append_data_array<std::uint8_t>(out, "UInt8", "types", 1, types, enc);
    out += "      </Cells>\n";
}

std::string piece_open(std::size_t npoints, std::size_t ncells) {
    return "    <Piece NumberOfPoints=\"" + std::to_string(npoints) + "\" NumberOfCells=\"" + std::to_string(ncells) +
           "\">\n";
}

std::string file_footer() { return "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n"; }

}  // namespace

std::string base64_encode(std::span<const std::byte> bytes) {
    static constexpr char tbl[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 3 <= bytes.size(); i += 3) {
        const std::uint32_t v = (std::to_integer<std::uint32_t>(bytes[i]) << 16) |
                                (std::to_integer<std::uint32_t>(bytes[i + 1]) << 8) |
                                std::to_integer<std::uint32_t>(bytes[i + 2]);
        out += tbl[(v >> 18) & 63];
        out += tbl[(v >> 12) & 63];
        out += tbl[(v >> 6) & 63];
        out += tbl[v & 63];
    }
    const std::size_t rest = bytes.size() - i;
    if (rest > 0) {
        std::uint32_t v = std::to_integer<std::uint32_t>(bytes[i]) << 16;
        if (rest == 2) v |= std::to_integer<std::uint32_t>(bytes[i + 1]) << 8;
        out += tbl[(v >> 18) & 63];
        out += tbl[(v >> 12) & 63];
        out += rest == 2 ? tbl[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

void write_particles_vtu(const std::filesystem::path& path, const std::vector<Vec3>& positions,
                         const VtkPointData& point_data, VtkEncoding encoding) {
    const std::size_t n = positions.size();
    std::set<std::string> names;
    auto check = [&](const std::string& name, std::size_t size) {
        if (name.empty()) throw std::invalid_argument("write_particles_vtu: point-data array with an empty name");
        if (!names.insert(name).second)
            throw std::invalid_argument("write_particles_vtu: point-data array name '" + name + "' used twice");
        if (size != n)
            throw std::invalid_argument("write_particles_vtu: point-data array '" + name + "' has " +
                                        std::to_string(size) + " values for " + std::to_string(n) + " points");
    };
    for (const auto& f : point_data.scalars) check(f.name, f.values.size());
    for (const auto& f : point_data.vectors) check(f.name, f.values.size());
    for (const auto& f : point_data.ids) check(f.name, f.values.size());

    std::string out = file_header();
    out += piece_open(n, n);
    out += "      <PointData";
    if (!point_data.scalars.empty()) out += " Scalars=\"" + xml_escape(point_data.scalars.front().name) + "\"";
    if (!point_data.vectors.empty()) out += " Vectors=\"" + xml_escape(point_data.vectors.front().name) + "\"";
    out += ">\n";
    for (const auto& f : point_data.scalars) append_data_array<double>(out, "Float64", f.name, 1, f.values, encoding);
    for (const auto& f : point_data.vectors) {
        const auto flat = flatten(f.values);
        append_data_array<double>(out, "Float64", f.name, 3, flat, encoding);
    }
    for (const auto& f : point_data.ids) append_data_array<std::uint64_t>(out, "UInt64", f.name, 1, f.values, encoding);
    out += "      </PointData>\n      <CellData>\n      </CellData>\n";
    append_points_and_cells(out, positions, 1, kVtkVertex, encoding);
    out += file_footer();
    write_text_file_atomic(path, out);
}

void write_surface_vtu(const std::filesystem::path& path, const std::vector<std::array<Vec3, 3>>& triangles,
                       VtkEncoding encoding) {
    std::vector<Vec3> points;
    points.reserve(3 * triangles.size());
    for (const auto& t : triangles) points.insert(points.end(), t.begin(), t.end());
    std::string out = file_header();
    out += piece_open(points.size(), triangles.size());
    out += "      <PointData>\n      </PointData>\n      <CellData>\n      </CellData>\n";
    append_points_and_cells(out, points, 3, kVtkTriangle, encoding);
    out += file_footer();
    write_text_file_atomic(path, out);
}

// ---------------------------------------------------------------------------------------------
// PvdSeries

PvdSeries::PvdSeries(std::filesystem::path pvd_path, std::vector<Entry> entries)
    : path_(std::move(pvd_path)), entries_(std::move(entries)) {}

void PvdSeries::add(double time, const std::filesystem::path& file) {
    if (!std::isfinite(time)) throw std::invalid_argument("PvdSeries::add: time must be finite");
    if (!entries_.empty() && time < entries_.back().time) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "PvdSeries::add: time %.17g before the last entry's %.17g", time,
                      entries_.back().time);
        throw std::invalid_argument(buf);
    }
    std::filesystem::path dir = path_.parent_path();
    if (dir.empty()) dir = ".";
    const std::filesystem::path rel = std::filesystem::proximate(file, dir);
    entries_.push_back({time, rel.generic_string()});
    write();
}

void PvdSeries::truncate_after(double t) {
    const std::size_t before = entries_.size();
    std::erase_if(entries_, [t](const Entry& e) { return e.time > t; });
    if (entries_.size() != before) write();
}

void PvdSeries::write() const {
    std::string out = std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"") +
                      byte_order() + "\">\n  <Collection>\n";
    for (const Entry& e : entries_) {
        char t[32];
        std::snprintf(t, sizeof t, "%.17g", e.time);
        out += "    <DataSet timestep=\"";
        out += t;
        out += "\" group=\"\" part=\"0\" file=\"" + xml_escape(e.file) + "\"/>\n";
    }
    out += "  </Collection>\n</VTKFile>\n";
    write_text_file_atomic(path_, out);
}

}  // namespace tabor::dem
