#pragma once
/// @file field_path.h
/// Generate a serpentine path over a field of straight parallel rows, with headland turns the
/// articulated rover can drive, for a user who has no recorded drive yet.
///
/// Rows are driven alternately (row 0 along `heading`, row 1 back, ...); row k starts
/// k * row_spacing to the `first_turn` side of row 0.  A turn is a U-turn of radius R when
/// row_spacing >= 2R, otherwise a bulb ("omega") turn of three arcs of radius R: away from the
/// next row by alpha, towards it by pi + 2 alpha, away by alpha, with
/// cos(alpha) = (row_spacing / (2R) + 1) / 2.  Every arc has radius R >= r_min, so the path's
/// curvature never exceeds the articulation limit.

#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"
#include "cotton_rover/control/path.h"

namespace cotton_rover {
namespace control {

/// A field of parallel rows in map coordinates (group "field" of config/navigation.yaml).
struct FieldDescription {
  int row_count = 2;              ///< rows to drive
  double row_length = 18.5;       ///< [m] (paper: 18.5 m rows)
  double row_spacing = 0.91;      ///< centre to centre [m] (paper: 91 cm)
  double heading = 0.0;           ///< direction of row 0 [rad], map frame
  double origin_x = 0.0;          ///< start of row 0, map [m]
  double origin_y = 0.0;          ///< start of row 0, map [m]
  std::string first_turn = "left";  ///< side of row 0 the next rows lie on: left | right
  double turn_radius = 2.6;       ///< headland arc radius [m], >= r_min (2.20 m)
  double headland_straight = 1.0; ///< straight run out of and back into a row [m]
  double point_spacing = 0.1;     ///< distance between generated points [m]

  template <class V>
  void visit(V& v) {
    v.integer("row_count", row_count, 1, 1000, "rows", "number of rows to drive");
    v.number("row_length", row_length, 0.5, 2000.0, "m", "row length (paper: 18.5)");
    v.number("row_spacing", row_spacing, 0.1, 50.0, "m", "row centre spacing (paper: 0.91)");
    v.number("heading", heading, -M_PI, M_PI, "rad", "direction of the first row, map frame");
    v.number("origin_x", origin_x, -1e6, 1e6, "m", "start of the first row, map x");
    v.number("origin_y", origin_y, -1e6, 1e6, "m", "start of the first row, map y");
    v.text("first_turn", first_turn, {"left", "right"}, "side the following rows lie on");
    v.number("turn_radius", turn_radius, 0.5, 50.0, "m",
             "headland arc radius; must be >= r_min = Lf cot(max_articulation / 2)");
    v.number("headland_straight", headland_straight, 0.0, 50.0, "m",
             "straight run out of and into each row, part of the headland segment");
    v.number("point_spacing", point_spacing, 0.02, 2.0, "m", "distance between path points");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Serpentine path over the field: segments row 0, headland 1, row 2, ... (indices in path
/// order).  Throws PathError when the description is invalid or turn_radius < r_min of `g`.
Path generateFieldPath(const FieldDescription& field, const common::ArticulatedGeometry& g,
                       double curvature_window = 1.0);

/// Bulb-turn angle alpha [rad] for a lateral offset `spacing` and radius R (0 for a U-turn,
/// spacing >= 2R).
double bulbTurnAngle(double spacing, double radius);

}  // namespace control
}  // namespace cotton_rover
