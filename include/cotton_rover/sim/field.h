#pragma once
/// @file field.h
/// The simulated cotton field: rows, plants, leaves, bolls, ground zones (traction), GPS-degraded
/// zones and the terrain undulation.  Everything is generated deterministically from a seed.
///
/// Coordinates are in the `map` frame: ENU (x east, y north, z up) with its origin at the geodetic
/// origin of the field (FieldParams::latitude/longitude/altitude).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace sim {

using common::validateParams;

/// Traction of the ground under the wheels.
struct GroundParams {
  double slip_longitudinal = 0.02;  ///< wheel surface travel lost [fraction]: ground = wheel*(1-s)
  double slip_lateral = 0.0;        ///< sideways skid per unit speed x yaw rate [1/(rad/s)]
  double slip_yaw = 0.0;            ///< fraction of the kinematic yaw rate lost (understeer)

  template <class V>
  void visit(V& v) {
    v.number("slip_longitudinal", slip_longitudinal, 0.0, 0.9, "1",
             "longitudinal slip: ground distance = wheel distance x (1 - s) (estimate)");
    v.number("slip_lateral", slip_lateral, 0.0, 2.0, "1/(rad/s)",
             "outward lateral skid velocity per unit of speed x yaw rate (estimate)");
    v.number("slip_yaw", slip_yaw, 0.0, 0.9, "1",
             "fraction of the kinematic yaw rate lost to tyre scrub (estimate)");
  }
  std::vector<std::string> validate() const { return validateParams(*this); }
};

/// A ground zone with its own traction.  `polygon` is [x_min, y_min, x_max, y_max] (a rectangle)
/// or x0, y0, x1, y1, ... (>= 3 vertices) in the map frame [m].
struct GroundZone {
  std::string name = "zone";
  std::vector<double> polygon;
  GroundParams ground;

  template <class V>
  void visit(V& v) {
    v.text("name", name, {}, "zone name (for logs)");
    v.numbers("polygon", polygon, 0, -1e5, 1e5, "m",
              "[x_min, y_min, x_max, y_max] or x0, y0, x1, y1, ... in map");
    v.group("ground", ground);
  }
  std::vector<std::string> validate() const;
};

/// A zone where the GPS degrades.
struct GpsZone {
  std::string name = "gps_zone";
  std::vector<double> polygon;
  std::string fix = "rtk_float";     ///< best fix mode available inside
  double dropout_probability = 0.0;  ///< probability that a fix is not delivered
  double multipath_std = 0.0;        ///< extra correlated horizontal error under canopy [m]
  double multipath_time_constant = 5.0;  ///< its correlation time [s]

  template <class V>
  void visit(V& v) {
    v.text("name", name, {}, "zone name (for logs)");
    v.numbers("polygon", polygon, 0, -1e5, 1e5, "m",
              "[x_min, y_min, x_max, y_max] or x0, y0, x1, y1, ... in map");
    v.text("fix", fix, {"rtk_fixed", "rtk_float", "single", "none"},
           "best fix mode inside the zone");
    v.number("dropout_probability", dropout_probability, 0.0, 1.0, "1",
             "probability that a fix is lost inside the zone (estimate)");
    v.number("multipath_std", multipath_std, 0.0, 10.0, "m",
             "multipath under canopy: extra Gauss-Markov horizontal error std inside (estimate)");
    v.number("multipath_time_constant", multipath_time_constant, 0.1, 3600.0, "s",
             "correlation time of the multipath error (estimate)");
  }
  std::vector<std::string> validate() const;
};

/// Gentle ground undulation: height h(x, y) = A * sum of 3 seeded plane waves.
struct TerrainParams {
  double amplitude = 0.02;  ///< [m]
  double wavelength = 4.0;  ///< [m]

  template <class V>
  void visit(V& v) {
    v.number("amplitude", amplitude, 0.0, 0.5, "m",
             "ground height undulation amplitude (per wave, 3 waves) (estimate)");
    v.number("wavelength", wavelength, 0.5, 100.0, "m", "undulation wavelength (estimate)");
  }
};

/// Side slope across the rows (a plane added to the undulation), and the downhill drift it causes.
/// The drift is a tyre slip angle: lateral force / cornering stiffness, so the rover creeps
/// downhill at v_lat = drift_gain x |v| x sin(roll) while it drives and holds still when standing.
struct SlopeParams {
  double cross_slope = 0.0;  ///< [rad] + = ground rises to the rows' left (downhill to the right)
  double drift_gain = 0.0;   ///< [1] lateral drift per unit of |v| x sin(roll)

  template <class V>
  void visit(V& v) {
    v.number("cross_slope", cross_slope, -0.35, 0.35, "rad",
             "side slope across the rows, + = ground rises to the rows' left; 0 = flat (estimate)");
    v.number("drift_gain", drift_gain, 0.0, 2.0, "1",
             "downhill drift: v_lat = gain x |v| x sin(roll); 1 / normalised cornering stiffness "
             "[1/rad], estimate 0.15 on soft soil; 0 = off");
  }
};

/// Ruts and clods along the rows: short heading and lateral kicks at random distances.
struct RutParams {
  double rate = 0.0;           ///< events per metre driven [1/m]; 0 = off
  double heading_std = 0.0;    ///< heading kick std per event [rad]
  double lateral_std = 0.0;    ///< lateral shift std per event [m]
  double length = 0.3;         ///< distance over which a kick is applied [m]

  template <class V>
  void visit(V& v) {
    v.number("rate", rate, 0.0, 20.0, "1/m", "ruts and clods per metre driven (Poisson); 0 = off (estimate)");
    v.number("heading_std", heading_std, 0.0, 0.3, "rad", "heading kick std per event (estimate)");
    v.number("lateral_std", lateral_std, 0.0, 0.3, "m", "lateral shift std per event (estimate)");
    v.number("length", length, 0.02, 5.0, "m", "distance over which one kick is spread (estimate)");
  }
};

/// Field layout and crop.
struct FieldParams {
  double latitude = 31.472985;    ///< [deg] paper: Entomology farm, Tifton GA
  double longitude = -83.531228;  ///< [deg]
  double altitude = 110.0;        ///< [m] ellipsoidal height of the origin (estimate)
  int row_count = 2;
  double row_length = 18.5;      ///< [m] paper
  double row_spacing = 0.91;     ///< [m] paper
  double row_heading = 0.0;      ///< [rad] ENU yaw of the rows (0 = east)
  std::vector<double> row_start{0.0, 0.0};  ///< [m] map position of the first row's start
  double headland_width = 6.0;   ///< [m]
  double plant_spacing = 0.25;   ///< [m]
  double plant_height = 1.2;     ///< [m]
  double plant_height_std = 0.1;  ///< [m]
  double canopy_radius = 0.35;   ///< [m]
  int leaves_per_plant = 16;
  double leaf_size = 0.06;       ///< [m]
  double bolls_per_plant = 4.0;
  double open_fraction = 0.9;
  double boll_height_min = 0.25;  ///< fraction of plant height
  double boll_height_max = 1.0;   ///< fraction of plant height
  double boll_lateral_std = 0.14;  ///< [m]
  double boll_along_std = 0.05;    ///< [m]
  double boll_diameter = 0.065;    ///< [m]
  double boll_diameter_std = 0.01;  ///< [m]
  GroundParams ground;             ///< traction outside every zone
  TerrainParams terrain;
  SlopeParams slope;
  RutParams ruts;
  double row_slip_std = 0.0;       ///< per-row offset of slip_longitudinal, std [1]

  template <class V>
  void visit(V& v) {
    v.number("latitude", latitude, -89.0, 89.0, "deg", "geodetic origin of map (paper field)");
    v.number("longitude", longitude, -180.0, 180.0, "deg", "geodetic origin of map (paper field)");
    v.number("altitude", altitude, -500.0, 9000.0, "m", "ellipsoidal height of the origin (estimate)");
    v.integer("row_count", row_count, 0, 200, "rows", "number of crop rows (paper: 2)");
    v.number("row_length", row_length, 0.5, 2000.0, "m", "row length (paper: 18.5)");
    v.number("row_spacing", row_spacing, 0.3, 3.0, "m", "row centre spacing (paper: 0.91)");
    v.number("row_heading", row_heading, -M_PI, M_PI, "rad", "ENU yaw of the rows, 0 = east");
    v.numbers("row_start", row_start, 2, -1e5, 1e5, "m",
              "map [x, y] of the first row's start; further rows lie to its right");
    v.number("headland_width", headland_width, 0.0, 100.0, "m",
             "headland beyond both row ends (turning space) (estimate)");
    v.number("plant_spacing", plant_spacing, 0.05, 2.0, "m", "plant spacing along a row (estimate)");
    v.number("plant_height", plant_height, 0.2, 2.5, "m", "mean plant height (estimate)");
    v.number("plant_height_std", plant_height_std, 0.0, 1.0, "m", "plant height spread (estimate)");
    v.number("canopy_radius", canopy_radius, 0.05, 1.0, "m", "foliage radius around the row (estimate)");
    v.integer("leaves_per_plant", leaves_per_plant, 0, 500, "leaves", "leaves drawn per plant (estimate)");
    v.number("leaf_size", leaf_size, 0.01, 0.3, "m", "leaf half-length (estimate)");
    v.number("bolls_per_plant", bolls_per_plant, 0.0, 50.0, "bolls",
             "mean bolls per plant, Poisson (estimate, ~16-22 bolls/m as in the paper's tests)");
    v.number("open_fraction", open_fraction, 0.0, 1.0, "1", "probability a boll is open (estimate)");
    v.number("boll_height_min", boll_height_min, 0.0, 1.2, "1", "lowest boll, fraction of plant height");
    v.number("boll_height_max", boll_height_max, 0.0, 1.2, "1", "highest boll, fraction of plant height");
    v.number("boll_lateral_std", boll_lateral_std, 0.0, 1.0, "m",
             "boll offset across the row, std (estimate; some fall outside the 0.60 m reach)");
    v.number("boll_along_std", boll_along_std, 0.0, 1.0, "m", "boll offset along the row, std (estimate)");
    v.number("boll_diameter", boll_diameter, 0.01, 0.2, "m", "mean open-boll diameter (estimate)");
    v.number("boll_diameter_std", boll_diameter_std, 0.0, 0.1, "m", "boll diameter std (estimate)");
    v.group("ground", ground);
    v.group("terrain", terrain);
    v.group("slope", slope);
    v.group("ruts", ruts);
    v.number("row_slip_std", row_slip_std, 0.0, 0.3, "1",
             "each row's slip_longitudinal = the zone's + N(0, std), drawn per row from the seed; "
             "0 = off (estimate)");
  }
  std::vector<std::string> validate() const { return validateParams(*this); }
};

/// Boll states, numbered as cotton_rover/BollTruth.
enum class BollState : uint8_t { kClosed = 0, kOpen = 1, kPicked = 2, kReached = 3, kDropped = 4 };

/// One boll (ground truth).
struct Boll {
  uint32_t id = 0;
  BollState state = BollState::kOpen;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< centroid in map [m]
  double diameter = 0.065;                              ///< [m]
  double adhesion = 0.0;   ///< 0 = lint comes free easily .. 1 = firmly held in the bur
  int plant = 0;           ///< index into Field::plants()
  int attempts = 0;        ///< pick attempts made on this boll
  bool reached = false;    ///< reached by the end-effector at least once
  bool present = false;    ///< open at the start (counts towards ASR/MRR)
};

/// One leaf (for rendering and occlusion).
struct Leaf {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< map [m]
  double length = 0.07;  ///< half-length [m]
  double width = 0.05;   ///< half-width [m]
  double yaw = 0.0;      ///< [rad]
  uint8_t shade = 0;     ///< colour variant
};

/// One plant.
struct Plant {
  int row = 0;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< stem base in map [m]
  double height = 1.2;                             ///< [m]
  int leaf_begin = 0, leaf_end = 0;                ///< range in Field::leaves()
  int boll_begin = 0, boll_end = 0;                ///< range in Field::bolls()
};

/// Counts of boll fates (ASR = picked / present, MRR = reached / present).
struct BollCounts {
  int total = 0, present = 0, closed = 0, open = 0, picked = 0, reached_not_picked = 0,
      dropped = 0, reached_any = 0;
  double asr() const { return present ? static_cast<double>(picked) / present : 0.0; }
  double mrr() const { return present ? static_cast<double>(reached_any) / present : 0.0; }
};

/// Point in polygon (rectangle form when 4 numbers), even-odd rule.
bool insidePolygon(const std::vector<double>& polygon, double x, double y);

/// The field, generated from FieldParams and a seed.
class Field {
 public:
  Field(const FieldParams& params, const std::vector<GroundZone>& ground_zones,
        const std::vector<GpsZone>& gps_zones, uint64_t seed);

  const FieldParams& params() const { return params_; }
  const std::vector<Plant>& plants() const { return plants_; }
  const std::vector<Leaf>& leaves() const { return leaves_; }
  const std::vector<Boll>& bolls() const { return bolls_; }
  std::vector<Boll>& bolls() { return bolls_; }
  const std::vector<GroundZone>& groundZones() const { return ground_zones_; }
  const std::vector<GpsZone>& gpsZones() const { return gps_zones_; }

  /// Start and end of row `i` in map [m].
  Eigen::Vector2d rowStart(int i) const;
  Eigen::Vector2d rowEnd(int i) const;
  /// Unit vector along the rows, and to their left.
  Eigen::Vector2d rowDirection() const;
  Eigen::Vector2d rowLeft() const;

  /// Field outline in map [m]: the rows plus `headland_width` beyond both ends and both outer
  /// rows, as 4 corners x0, y0, ..., x3, y3 (usable as a zone polygon).
  std::vector<double> outline() const;

  /// Traction at a map point: the last listed ground zone containing it, else the default.
  const GroundParams& groundAt(double x, double y) const;
  /// groundAt() with the row's slip offset (field/row_slip_std) when the point is on a row.
  GroundParams tractionAt(double x, double y) const;
  /// Index of the row whose strip (row_spacing wide, row_length long) contains the point, or -1.
  int rowAt(double x, double y) const;
  /// Per-row slip offsets (row_slip_std), one per row.
  const std::vector<double>& rowSlipOffsets() const { return row_slip_; }
  /// Name of the ground zone at a point ("" = default ground).
  std::string groundZoneName(double x, double y) const;
  /// GPS zone at a point, or nullptr.
  const GpsZone* gpsZoneAt(double x, double y) const;

  /// Ground height [m] and its gradient at a map point.
  double height(double x, double y) const;
  Eigen::Vector2d heightGradient(double x, double y) const;
  /// Roll and pitch [rad] (REP-103) of a vehicle at (x, y) heading `yaw`.
  void attitude(double x, double y, double yaw, double& roll, double& pitch) const;

  /// Fates of every boll.
  BollCounts counts() const;

  /// Replace the generated crop by a custom scene (tests, offline rendering).  Plant ranges must
  /// index into `leaves` and `bolls`.
  void setScene(std::vector<Plant> plants, std::vector<Leaf> leaves, std::vector<Boll> bolls);

 private:
  void generate(uint64_t seed);
  FieldParams params_;
  std::vector<GroundZone> ground_zones_;
  std::vector<GpsZone> gps_zones_;
  std::vector<Plant> plants_;
  std::vector<Leaf> leaves_;
  std::vector<Boll> bolls_;
  std::vector<double> row_slip_;
  Eigen::Vector2d wave_k_[3];
  double wave_phase_[3] = {0, 0, 0};
};

}  // namespace sim
}  // namespace cotton_rover
