// Tabor scenarios — readouts as pure functions (heap angle of repose, uniaxial unconfined
// yield strength, spreading layer metrics). They take plain arrays (SI units throughout) and
// return plain structs; nothing here touches a simulation, so every algorithm is testable on
// synthetic data (tests/scenarios/test_readouts.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tabor/core/vec3.hpp"

namespace tabor::scenarios {

// ================================================================================================
// 1. Heap: static angle of repose, measured automatically (no eye).
// ================================================================================================

/// Options of measure_heap(). Lengths in m, angles in rad.
struct HeapOptions {
    /// Number of azimuthal sectors around the heap axis. Sector s covers the azimuth
    /// [offset + s*2pi/S, offset + (s+1)*2pi/S), azimuth measured counter-clockwise from +x.
    int sectors = 8;
    double sector_offset_rad = 0.0;
    /// Radial bin width (m); <= 0 means one mean particle diameter (2 * mean radius).
    double radial_bin_m = 0.0;
    /// Surface cells: each (sector, radial bin) is split in azimuth into
    /// n = max(1, round(sector_angle * rho_bin_centre / arc)) equal sub-cells, arc = this value
    /// (0: three radial bin widths, cells of about 3 w^2; < 0: no split, one cell per sector and
    /// bin — the plain "max per radial bin per sector"). Near-equal-area cells matter: the
    /// maximum over a cell whose area grows with rho sits closer to the true surface at large
    /// rho, which flattens the fit. Measured on the tests' rough synthetic cones (fill 0.55,
    /// 6 seeds each, 20/37/45 deg): mean error -0.3 deg without the split, -0.1 to +0.05 deg with
    /// arc = w (worst 0.4), -0.03 to +0.02 deg with arc = 3w (worst 0.27).
    double surface_cell_arc_m = 0.0;
    /// Flank fit range, as fractions of the heap height H above the base level.
    double fit_low_fraction = 0.2;
    double fit_high_fraction = 0.8;
    /// Base-layer surface level (absolute z, m). When empty it is estimated: the median of the
    /// surface points (see measure_heap) whose radius is >= base_outer_fraction * rho_max, with
    /// rho_max the largest particle-centre radius. If fewer than 3 such points exist the floor
    /// height is used.
    std::optional<double> base_level_m;
    double base_outer_fraction = 0.85;
    /// Particles whose centre is above this absolute z are ignored (e.g. powder left in the
    /// hopper); also particles whose centre radius exceeds max_radius_m.
    double max_centre_z_m = 1e300;
    double max_radius_m = 1e300;
    /// A sector needs at least this many surface points in its fit range to be valid.
    int min_fit_points = 4;
    /// Ignore detached particles: those that touch no other particle (centre distance above
    /// (1 + touch_tolerance)(r_i + r_j) for every other one), such as a sphere rolling away on the
    /// floor. Otherwise a few of them beyond the base layer set rho_max, and with it the ring of
    /// the base-level estimate (measured: a dozen rollers moved the quick heap's estimated base
    /// from 53 um to the floor and its angle by 3.8 deg while the heap itself stood still).
    /// Periodic images are not searched: a particle whose only neighbours lie across a periodic
    /// face counts as detached. The heap driver turns this on (scenario key exclude_detached).
    bool exclude_detached = false;
    double touch_tolerance = 0.02;
};

/// Per-sector result. The fitted line is z_surface(rho) = intercept_m + slope * rho (absolute z).
struct HeapSector {
    double azimuth_start_rad = 0.0, azimuth_end_rad = 0.0;
    bool valid = false;
    std::string reason;          ///< why not valid (empty when valid)
    double angle_deg = 0.0;      ///< atan(-slope), degrees
    double slope = 0.0;          ///< dz/drho (dimensionless, negative on a heap)
    double intercept_m = 0.0;    ///< absolute z of the line at rho = 0
    double base_radius_m = 0.0;  ///< rho where the line meets the base level
    double rms_residual_m = 0.0; ///< RMS of (z_point - z_line) over the fitted points
    int fit_points = 0;
    double fit_rho_min_m = 0.0, fit_rho_max_m = 0.0;  ///< radial extent of the fitted points
};

struct HeapReadout {
    bool ok = false;             ///< at least 2 valid sectors
    std::string reason;          ///< why not ok
    std::size_t particles = 0;   ///< particles used (after the z / radius cut and, if on, the detached cut)
    std::size_t detached_particles = 0;  ///< within the z / radius cut, ignored as detached (HeapOptions::exclude_detached)
    double floor_z_m = 0.0;
    double base_level_m = 0.0;   ///< absolute z of the base-layer surface (given or estimated)
    bool base_level_estimated = false;
    double apex_z_m = 0.0;       ///< max(z + r) over the particles used (absolute)
    double heap_height_m = 0.0;  ///< apex_z_m - base_level_m
    double heap_base_radius_m = 0.0;  ///< mean of the valid sectors' base_radius_m
    double radial_bin_m = 0.0;   ///< bin width actually used
    double angle_of_repose_deg = 0.0;      ///< mean of the valid sectors' angles
    double angle_of_repose_std_deg = 0.0;  ///< sample standard deviation (n - 1) over sectors
    double fit_rms_residual_m = 0.0;       ///< RMS residual pooled over all fitted points
    int valid_sectors = 0;
    std::vector<HeapSector> sectors;
};

/// Angle of repose of a heap around the vertical axis through (axis_x_m, axis_y_m).
///
/// Algorithm:
///  1. Keep particles with centre z <= max_centre_z_m and centre radius <= max_radius_m (and,
///     with exclude_detached, that touch another particle; a uniform grid of cells one largest
///     diameter wide finds the touching pairs in O(n)).
///     rho = hypot(x - axis_x, y - axis_y); sector from the azimuth (HeapOptions::sectors);
///     radial bin b = floor(rho / w), w = radial_bin_m (default: mean diameter); azimuthal
///     sub-cell within the sector (HeapOptions::surface_cell_arc_m).
///  2. Top surface: in every surface cell (sector, bin, sub-cell) the particle with the largest
///     top z + r gives one surface point (rho_p, z_p + r_p) — the exact position of that
///     sphere's highest point. A sector's points are those of its cells.
///  3. Base level: given, or estimated (HeapOptions::base_level_m). apex = max(z + r) over the
///     particles used; H = apex - base.
///  4. Per sector, fit z = a + b rho by least squares. First pass: the sector's surface points
///     with base + lo*H <= z <= base + hi*H (lo, hi = fit fractions). Then two refinements select
///     the points by radius instead, rho in [(base + hi*H - a)/b, (base + lo*H - a)/b] from the
///     previous line (selection on the abscissa does not bias the slope the way a cut on the
///     noisy ordinate does). Valid if the slope is negative and >= min_fit_points points remain.
///     angle = atan(-b); base radius = (base - a)/b; RMS residual of the final fit.
///  5. Mean, sample standard deviation (n - 1) of the valid sectors' angles; mean base radius.
///  Failure (ok = false, reason): no particles, H <= 0, fewer than 2 valid sectors.
HeapReadout measure_heap(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                         double axis_x_m, double axis_y_m, double floor_z_m,
                         const HeapOptions& options = {});

// ================================================================================================
// 2. Uniaxial (unconfined compression): plateau force -> unconfined yield strength.
// ================================================================================================

struct UniaxialOptions {
    /// Moving-median window (points, made odd); <= 0 means max(5, n/20) rounded up to odd.
    int median_window = 0;
    /// Band: a plateau is an interval where the smoothed force satisfies max <= (1 + band) * min.
    /// 0.20 admits the stick-slip sawtooth of a bed whose spheres do not roll (type A
    /// static_kinetic), whose teeth span about +-15 % of the plateau force.
    double band_rel = 0.20;
    /// Minimum plateau length as a fraction of the loaded travel (from the first row with a
    /// compressive force to the last row).
    double min_length_fraction = 0.10;
    /// If > 0, the minimum plateau length in metres of travel instead (a stop rule's
    /// min_plateau_m); a loaded travel shorter than it has no plateau.
    double min_length_m = 0.0;
    /// Maximum relative change |dF/dx| (x_j - x_i) / F_mean of the least-squares line through the
    /// raw data across the plateau [x_i, x_j] and across each of its two halves. A band interval
    /// of a rise F ~ x^p ends at least (1 + band)^(1/p) apart, so the line changes there by about
    /// the band (0.18 for a linear rise at band 0.2): half the band rejects rises; the halves
    /// reject a rounded peak; a flat noisy plateau changes by its noise over its length only.
    double max_relative_change = 0.10;
    /// A peak is reported if the smoothed force before the plateau exceeds the plateau mean by
    /// more than this fraction (without a plateau: the global maximum of the smoothed force, if
    /// it is followed by a drop to max / (1 + this)).
    double peak_margin_rel = 0.15;
};

struct UniaxialReadout {
    bool plateau_found = false;
    std::string reason;                  ///< why no plateau (empty when found)
    std::size_t points = 0;
    int median_window = 0;               ///< window actually used
    double plateau_force_mean_n = 0.0;   ///< mean of the raw force over the plateau
    double plateau_force_std_n = 0.0;    ///< standard deviation (n - 1) of the raw force there
    double plateau_start_m = 0.0;        ///< displacement at the plateau start / end
    double plateau_end_m = 0.0;
    std::size_t plateau_first_index = 0, plateau_last_index = 0;  ///< inclusive
    double plateau_relative_change = 0.0; ///< max over the plateau and its halves (step 3)
    /// What ends the plateau: "rise" (late rise), "drop" or "end_of_data"; empty without plateau.
    std::string plateau_end_cause;
    std::optional<double> peak_force_n;        ///< smoothed peak, if one exists
    std::optional<double> peak_displacement_m;
    double unconfined_yield_strength_pa = 0.0; ///< plateau_force_mean_n / area (0 without plateau)
    std::optional<double> peak_strength_pa;    ///< peak_force_n / area
};

/// Plateau and peak of a lid force - lid displacement curve of the unconfined-compression stage.
/// displacement_m: lid travel into the sample (non-decreasing); force_n: compressive lid force
/// (positive); area_m2: bed cross-section.
///
/// Algorithm:
///  1. Validate (equal sizes, >= 10 points, finite, non-decreasing displacement, range > 0,
///     area > 0). Smooth the force with a centred moving median of `median_window` points
///     (truncated at the ends): Fs.
///  2. Candidates: for every end index j, the longest interval [i(j), j] on which
///     max(Fs) <= (1 + band_rel) * min(Fs) and min(Fs) > 0 (two pointers, monotone deques).
///  3. Keep candidates with x_j - x_i >= min_length_fraction * (loaded travel: x_{n-1} minus x
///     at the first row with Fs > 0) and relative change |s| (x_j - x_i) / mean(F) <=
///     max_relative_change, s the least-squares slope of the raw F on [i, j], and the same on
///     [i, m] and [m, j] with their own lengths, m = i + (j - i)/2; the plateau is the longest
///     kept one (ties: the first).
///  4. Trim both ends to the first/last rows whose Fs lies within ±band/2 of the median of Fs on
///     [i, j] (kept only if still >= the minimum length). Plateau mean and standard deviation of
///     the raw force on [i, j]; end cause from the first later Fs outside [min, max] of the plateau.
///  5. Peak: max of Fs before the plateau start, reported if > (1 + peak_margin_rel) * mean.
///     Without a plateau: the global maximum of Fs, if followed later by Fs <= max/(1 + margin).
///     The median flattens a sharp peak: a triangular peak 0.15 of the range wide reads ~4 % low
///     with the default window.
///  Strengths are forces divided by area_m2.
UniaxialReadout measure_uniaxial(const std::vector<double>& displacement_m,
                                 const std::vector<double>& force_n, double area_m2,
                                 const UniaxialOptions& options = {});

/// The centred moving median used above (window made odd, truncated at the ends: point i uses
/// [max(0, i - w/2), min(n - 1, i + w/2)], the mean of the two middle values for an even count).
/// Finite values only. O(n w) worst case with a small constant (sorted window). Exposed for
/// plotting the smoothed curve.
std::vector<double> moving_median(const std::vector<double>& values, int window);

// ================================================================================================
// 3. Spreading: layer metrics on a grid of cells over the build plate.
// ================================================================================================

struct SpreadingRegion {
    double x_min_m = 0.0, x_max_m = 0.0;  ///< build-plate region (m)
    double y_min_m = 0.0, y_max_m = 0.0;
    double z_plate_m = 0.0;               ///< plate surface height
    double layer_thickness_m = 0.0;       ///< nominal layer thickness (the blade gap)
};

struct SpreadingOptions {
    /// Requested cell size (m); nx = max(1, round(Lx / cell)), the actual cell is Lx / nx
    /// (same in y), so the cells tile the region exactly.
    double cell_size_m = 0.0;
    /// Periodic region: particles near an edge also contribute, shifted by the period, to the
    /// cells at the opposite edge; empty patches join across the edge.
    bool periodic_x = false;
    bool periodic_y = false;
    double solid_density_kg_m3 = 1140.0;
    /// Packing fraction of the nominal layer: nominal mass = density * Lx*Ly*thickness * this.
    double reference_packing_fraction = 0.46;
    /// A cell is covered when its packing fraction is >= this.
    double coverage_min_packing = 0.05;
    /// Gauss-Legendre points per smooth sub-interval of the height integration (1..16).
    int quadrature_points = 12;
};

struct SpreadingReadout {
    bool ok = false;
    std::string reason;
    int nx = 0, ny = 0;                   ///< cells; cell (ix, iy) is entry ix + nx * iy
    double cell_dx_m = 0.0, cell_dy_m = 0.0;
    std::vector<double> cell_solid_volume_m3;
    std::vector<double> cell_packing_fraction;
    /// Highest point of the powder in the cell column above the plate (m): max over spheres of
    /// z + sqrt(r^2 - d^2) - z_plate, d the horizontal distance from the centre to the cell
    /// rectangle; 0 for a cell no sphere reaches above the plate.
    std::vector<double> cell_surface_height_m;
    std::vector<std::uint8_t> cell_covered;
    double packing_fraction_mean = 0.0;   ///< over all cells
    double packing_fraction_std = 0.0;    ///< population standard deviation over all cells
    double packing_fraction_mean_covered = 0.0;  ///< over covered cells only
    double surface_height_mean_m = 0.0;   ///< over covered cells
    double roughness_ra_m = 0.0;          ///< mean |h - mean h| over covered cells
    double roughness_sq_m = 0.0;          ///< sqrt(mean (h - mean h)^2) over covered cells
    double coverage = 0.0;                ///< covered cells / all cells
    int empty_patch_count = 0;            ///< 4-connected components of uncovered cells
    double empty_patch_largest_area_m2 = 0.0;
    double empty_patch_mean_area_m2 = 0.0;
    std::vector<double> empty_patch_areas_m2;  ///< descending
    double layer_solid_volume_m3 = 0.0;   ///< sum of the cells' solid volumes
    double deposited_mass_kg = 0.0;       ///< density * layer_solid_volume_m3
    double nominal_layer_mass_kg = 0.0;   ///< density * Lx*Ly*thickness * reference packing
    double deposited_mass_ratio = 0.0;    ///< deposited / nominal
    std::size_t particles_touching = 0;   ///< spheres with some volume in the layer region
};

/// Layer metrics of the powder on the build plate.
///
/// Solid volume of a sphere in a cell: the exact volume of sphere ∩ (cell rectangle x
/// [z_plate, z_plate + thickness]) = integral over z of the area of (disc of radius
/// sqrt(r^2 - (z - zc)^2)) ∩ rectangle. The area is computed in closed form (chord integrals);
/// the z integral is split at the heights where the disc radius equals the distance from the
/// centre to a rectangle edge line or corner (where the area is not smooth), each piece is
/// mapped by z = a + (b - a)(3t^2 - 2t^3) (removes the (z - z_k)^(3/2) end behaviour) and
/// integrated with Gauss-Legendre in t (quadrature_points). Spheres whose disc lies inside one
/// cell use the closed-form slab formula (exact). Measured worst relative error of the sum over
/// a 16 x 16 partition (cell 0.37 r, 200 random spheres): 3e-8 (8 points), 2e-10 (12),
/// 2e-11 (16); with cells larger than the spheres the sums agree to ~1e-15.
/// Packing fraction = solid volume / (cell area * thickness). Coverage, roughness (over covered
/// cells), empty patches (4-connectivity, periodic where the region is) and masses as in the
/// field comments.
/// volume_weights (optional, one per sphere): multiplies each sphere's solid volume (clump
/// members: dem::solid_volume_weights, so that overlapping members count once).
SpreadingReadout measure_spreading(const std::vector<Vec3>& positions,
                                   const std::vector<double>& radii,
                                   const SpreadingRegion& region,
                                   const SpreadingOptions& options,
                                   const std::vector<double>* volume_weights = nullptr);

/// Exact area of the disc of radius rho centred at (cx, cy) intersected with the rectangle
/// [x0, x1] x [y0, y1] (m^2).
double disc_rectangle_area(double cx, double cy, double rho, double x0, double x1, double y0,
                           double y1);

/// Volume of the sphere (centre c, radius r) inside the box [x0,x1] x [y0,y1] x [z0,z1] (m^3),
/// by the method described at measure_spreading().
double sphere_box_volume(const Vec3& c, double r, double x0, double x1, double y0, double y1,
                         double z0, double z1, int quadrature_points = 12);

/// Volume of the sphere between the planes z0 < z1 (spherical segment, closed form).
double sphere_slab_volume(double zc, double r, double z0, double z1);


// ================================================================================================
// 4. Pull-off (a colloidal-probe test): a probe flat pressed onto a particle, then pulled away.
// ================================================================================================

/// The readout of one approach-and-retract cycle, from the probe's force along its normal
/// (compressive positive) at the rows of the load stage and of the pull stage.
struct PullOffReadout {
    double preload_force_n = 0.0;      ///< largest compressive force of the load stage
    bool separated = false;            ///< the contact broke: the pull ends at zero force after a tensile peak
    double pull_off_force_n = 0.0;     ///< largest tensile force of the pull stage (≥ 0), 0 without adhesion
    std::size_t pull_off_index = 0;    ///< its row in the pull stage
    std::string reason;                ///< why separated is false ("" otherwise)
};

/// Pull-off force as a colloidal-probe (AFM) test defines it: the largest tensile force on the
/// probe while it is withdrawn at constant speed (Butt, Cappella & Kappl, Surf. Sci. Rep. 59
/// (2005) 1, §2.4). For an elastic JKR contact this is 1.5πwR* whatever the preload (Johnson,
/// Kendall & Roberts 1971); a plastic adhesive contact (Thornton & Ning 1998) pulls off at
/// 1.5πwR_p with R_p growing with the largest load, so pull-offs after two preloads tell the
/// two apart. The readout is valid only when the contact broke within the pull stage, i.e. the
/// last force of the pull stage is zero (|f| ≤ 1e-9 × the larger of preload and pull-off: a
/// broken contact carries none); a non-adhesive contact has no tensile row and a pull-off of 0.
/// An empty stage or a preload that is not compressive: separated false, with the reason.
PullOffReadout measure_pull_off(const std::vector<double>& load_force_n, const std::vector<double>& pull_force_n);

}  // namespace tabor::scenarios
