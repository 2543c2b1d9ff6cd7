// Serpentine field path with U or bulb headland turns (see field_path.h).
#include "cotton_rover/control/field_path.h"

#include <cmath>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace control {

namespace {

/// Emits path points like a turtle: straight runs and arcs, sampled at a fixed spacing.
class Turtle {
 public:
  Turtle(double x, double y, double yaw, double spacing)
      : x_(x), y_(y), yaw_(yaw), spacing_(spacing) {}

  void begin(SegmentType type, int index) {
    type_ = type;
    index_ = index;
    if (points_.empty()) emit();
  }
  void straight(double length) {
    if (length <= 0.0) return;
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing_ - 1e-9)));
    const double x0 = x_, y0 = y_;
    for (int i = 1; i <= n; ++i) {
      const double d = length * i / n;
      x_ = x0 + d * std::cos(yaw_);
      y_ = y0 + d * std::sin(yaw_);
      emit();
    }
  }
  /// Arc of radius r turning by `angle` (+ left).
  void arc(double r, double angle) {
    if (angle == 0.0) return;
    const double side = angle > 0.0 ? 1.0 : -1.0;
    const double cx = x_ - side * r * std::sin(yaw_), cy = y_ + side * r * std::cos(yaw_);
    const double yaw0 = yaw_;
    const int n = std::max(1, static_cast<int>(std::ceil(r * std::fabs(angle) / spacing_ - 1e-9)));
    for (int i = 1; i <= n; ++i) {
      yaw_ = yaw0 + angle * i / n;
      x_ = cx + side * r * std::sin(yaw_);
      y_ = cy - side * r * std::cos(yaw_);
      emit();
    }
  }
  std::vector<PathPoint>& points() { return points_; }

 private:
  void emit() {
    PathPoint p;
    p.x = x_;
    p.y = y_;
    p.segment_type = type_;
    p.segment_index = index_;
    points_.push_back(p);
  }
  double x_, y_, yaw_, spacing_;
  SegmentType type_ = SegmentType::kRow;
  int index_ = 0;
  std::vector<PathPoint> points_;
};

}  // namespace

double bulbTurnAngle(double spacing, double radius) {
  if (spacing >= 2.0 * radius) return 0.0;
  return std::acos(0.5 * (spacing / (2.0 * radius) + 1.0));
}

Path generateFieldPath(const FieldDescription& field, const common::ArticulatedGeometry& g,
                       double curvature_window) {
  const auto errors = field.validate();
  if (!errors.empty()) throw PathError("invalid field description:\n" + common::joinErrors(errors));
  const double r_min = minTurningRadius(g);
  if (field.turn_radius < r_min)
    throw PathError("field turn_radius " + std::to_string(field.turn_radius) +
                    " m is below the rover's minimum turning radius " + std::to_string(r_min) +
                    " m (Lf cot(max_articulation / 2))");
  const double side = field.first_turn == "right" ? -1.0 : 1.0;  // + = next rows to the left
  const double r = field.turn_radius;
  const double d = field.row_spacing;
  const double alpha = bulbTurnAngle(d, r);

  Turtle t(field.origin_x, field.origin_y, field.heading, field.point_spacing);
  int segment = 0;
  for (int row = 0; row < field.row_count; ++row) {
    t.begin(SegmentType::kRow, segment++);
    t.straight(field.row_length);
    if (row + 1 == field.row_count) break;
    // Rows alternate direction, so the turn towards the next row alternates side.
    const double turn = (row % 2 == 0) ? side : -side;
    t.begin(SegmentType::kHeadland, segment++);
    t.straight(field.headland_straight);
    if (alpha > 0.0) {
      t.arc(r, -turn * alpha);
      t.arc(r, turn * (M_PI + 2.0 * alpha));
      t.arc(r, -turn * alpha);
    } else {
      t.arc(r, turn * M_PI_2);
      t.straight(d - 2.0 * r);
      t.arc(r, turn * M_PI_2);
    }
    t.straight(field.headland_straight);
  }
  Path path(std::move(t.points()), curvature_window);
  path.metadata["source"] = "generated from a field description";
  return path;
}

}  // namespace control
}  // namespace cotton_rover
