// Tabor DEM — ParaView output: VTK XML UnstructuredGrid (.vtu) files and .pvd time series.
//
// Encoding: by default every DataArray is format="binary" inline base64 (VTK file version 1.0,
// header_type="UInt64", no compression): each array is the base64 of its 8-byte byte count,
// followed by the base64 of the raw native-endian data, the two encoded separately as VTK's
// own writer does. Float64 for reals, UInt64 for ids, Int64 connectivity/offsets, UInt8 types.
// Exact (bit for bit) and about 2.3 times smaller than 17-digit ASCII. VtkEncoding::ascii
// writes the same file with format="ascii" and %.17g numbers (also exact) for reading by eye.
//
// Every file is written atomically: to "<path>.tmp.<pid>" in the same directory, then renamed
// over path, so a killed run never leaves a half-written file (no fsync: these are outputs
// that can be regenerated, not checkpoints; a power loss may lose the newest ones).
#pragma once

#include "tabor/core/vec3.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace tabor::dem {

/// How DataArrays are encoded (see the file comment).
enum class VtkEncoding { base64, ascii };

/// A named per-point real array (non-owning view: the data must outlive the write call).
struct VtkScalarField {
    std::string name;
    std::span<const double> values;
};
/// A named per-point 3-vector array (written as Float64, NumberOfComponents="3").
struct VtkVectorField {
    std::string name;
    std::span<const Vec3> values;
};
/// A named per-point unsigned integer array, e.g. particle ids (written as UInt64).
struct VtkIdField {
    std::string name;
    std::span<const std::uint64_t> values;
};

/// The point-data arrays of a particle snapshot. Names must be non-empty and unique across
/// all three lists; every array must have one value per point.
struct VtkPointData {
    std::vector<VtkScalarField> scalars{};
    std::vector<VtkVectorField> vectors{};
    std::vector<VtkIdField> ids{};
};

/// Writes particles as a VTK UnstructuredGrid: one point per particle and one VTK_VERTEX (1)
/// cell per point, with the given point data (render with ParaView's "Point Gaussian" or a
/// Glyph filter scaled by a radius array). The first scalar and vector arrays are flagged as
/// the active Scalars / Vectors. Throws std::invalid_argument on a size or name mismatch and
/// std::runtime_error on I/O failure.
void write_particles_vtu(const std::filesystem::path& path, const std::vector<Vec3>& positions,
                         const VtkPointData& point_data = {}, VtkEncoding encoding = VtkEncoding::base64);

/// Writes a triangulated surface (walls, moving geometry) as an UnstructuredGrid of
/// VTK_TRIANGLE (5) cells. Each triangle gets its own three points (no vertex merging), so
/// point count = 3 x triangle count. Throws std::runtime_error on I/O failure.
void write_surface_vtu(const std::filesystem::path& path, const std::vector<std::array<Vec3, 3>>& triangles,
                       VtkEncoding encoding = VtkEncoding::base64);

/// Base64 (RFC 4648, with '=' padding) of bytes.
std::string base64_encode(std::span<const std::byte> bytes);

/// A ParaView collection (.pvd) that lists snapshots with their times. After each add() the
/// whole .pvd is rewritten atomically, so it is always complete and lists every snapshot so
/// far — open it in ParaView while the run is going.
class PvdSeries {
public:
    struct Entry {
        double time = 0.0;  ///< simulation time [s]
        std::string file;   ///< path of the data file as written in the .pvd (relative to it)
    };

    /// A series written to pvd_path; `entries` restores a series after a restart (e.g. from a
    /// checkpoint). Nothing is written until the first add().
    explicit PvdSeries(std::filesystem::path pvd_path, std::vector<Entry> entries = {});

    /// Records a snapshot and rewrites the .pvd. `file` is the path the data file was written
    /// to (absolute, or relative to the current directory); it is stored relative to the
    /// .pvd's directory so the output folder can be moved. Times must not decrease
    /// (std::invalid_argument otherwise; use truncate_after on restart).
    void add(double time, const std::filesystem::path& file);

    /// Drops entries with time > t (restart from a checkpoint at time t) and rewrites the .pvd
    /// if anything was dropped.
    void truncate_after(double t);

    /// Rewrites the .pvd now (atomic).
    void write() const;

    const std::vector<Entry>& entries() const { return entries_; }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
    std::vector<Entry> entries_;
};

}  // namespace tabor::dem
