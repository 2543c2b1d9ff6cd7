// Cotton field generation, zones and terrain (see field.h).
#include "cotton_rover/sim/field.h"

#include <algorithm>
#include <cmath>

#include "cotton_rover/sim/rng.h"

namespace cotton_rover {
namespace sim {

namespace {
std::vector<std::string> polygonErrors(const std::string& name, const std::vector<double>& p) {
  std::vector<std::string> errors;
  if (p.size() == 4) {
    if (!(p[0] < p[2] && p[1] < p[3]))
      errors.push_back(name + "/polygon: rectangle needs x_min < x_max and y_min < y_max");
  } else if (p.size() < 6 || p.size() % 2 != 0) {
    errors.push_back(name + "/polygon: needs 4 numbers (rectangle) or >= 3 x,y vertices");
  }
  return errors;
}
}  // namespace

std::vector<std::string> GroundZone::validate() const {
  auto errors = validateParams(*this);
  auto more = polygonErrors(name, polygon);
  errors.insert(errors.end(), more.begin(), more.end());
  return errors;
}

std::vector<std::string> GpsZone::validate() const {
  auto errors = validateParams(*this);
  auto more = polygonErrors(name, polygon);
  errors.insert(errors.end(), more.begin(), more.end());
  return errors;
}

bool insidePolygon(const std::vector<double>& p, double x, double y) {
  if (p.size() == 4) return x >= p[0] && x <= p[2] && y >= p[1] && y <= p[3];
  const size_t n = p.size() / 2;
  if (n < 3) return false;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = p[2 * i], yi = p[2 * i + 1], xj = p[2 * j], yj = p[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

Field::Field(const FieldParams& params, const std::vector<GroundZone>& ground_zones,
             const std::vector<GpsZone>& gps_zones, uint64_t seed)
    : params_(params), ground_zones_(ground_zones), gps_zones_(gps_zones) {
  generate(seed);
}

Eigen::Vector2d Field::rowDirection() const {
  return {std::cos(params_.row_heading), std::sin(params_.row_heading)};
}

Eigen::Vector2d Field::rowLeft() const {
  return {-std::sin(params_.row_heading), std::cos(params_.row_heading)};
}

Eigen::Vector2d Field::rowStart(int i) const {
  const Eigen::Vector2d start(params_.row_start.size() > 0 ? params_.row_start[0] : 0.0,
                              params_.row_start.size() > 1 ? params_.row_start[1] : 0.0);
  return start - rowLeft() * (i * params_.row_spacing);
}

Eigen::Vector2d Field::rowEnd(int i) const {
  return rowStart(i) + rowDirection() * params_.row_length;
}

void Field::generate(uint64_t seed) {
  Rng rng(seed, kStreamField);
  const FieldParams& p = params_;
  // Per-row slip offsets from their own stream: the crop stays the same whatever the std.
  Rng row_rng(seed, kStreamTerrain);
  row_slip_.assign(static_cast<size_t>(std::max(0, p.row_count)), 0.0);
  for (auto& s : row_slip_) s = p.row_slip_std * row_rng.normal();
  // Terrain waves: three plane waves with seeded directions and phases.
  for (int i = 0; i < 3; ++i) {
    const double dir = rng.uniform(0.0, 2.0 * M_PI);
    const double lambda = p.terrain.wavelength * (0.7 + 0.3 * i);
    wave_k_[i] = Eigen::Vector2d(std::cos(dir), std::sin(dir)) * (2.0 * M_PI / lambda);
    wave_phase_[i] = rng.uniform(0.0, 2.0 * M_PI);
  }
  const Eigen::Vector2d along = rowDirection();
  const Eigen::Vector2d left = rowLeft();
  const int plants_per_row =
      std::max(0, static_cast<int>(std::floor(p.row_length / p.plant_spacing + 1e-9)) + 1);
  uint32_t next_id = 1;
  for (int r = 0; r < p.row_count; ++r) {
    for (int k = 0; k < plants_per_row; ++k) {
      Plant plant;
      plant.row = r;
      const double s = std::min(p.row_length, k * p.plant_spacing + rng.normal(0.0, 0.02));
      const Eigen::Vector2d xy = rowStart(r) + along * std::max(0.0, s) + left * rng.normal(0.0, 0.02);
      plant.base = Eigen::Vector3d(xy.x(), xy.y(), height(xy.x(), xy.y()));
      plant.height = std::max(0.3, rng.normal(p.plant_height, p.plant_height_std));
      plant.leaf_begin = static_cast<int>(leaves_.size());
      for (int l = 0; l < p.leaves_per_plant; ++l) {
        Leaf leaf;
        // Leaves fill a dome: more spread near mid height, denser towards the top.
        const double h = plant.height * std::sqrt(rng.uniform(0.15, 1.0));
        const double radius = p.canopy_radius * std::sqrt(rng.uniform()) *
                              (1.0 - 0.5 * std::pow(h / plant.height, 4.0));
        const double ang = rng.uniform(0.0, 2.0 * M_PI);
        leaf.position = plant.base + Eigen::Vector3d(radius * std::cos(ang), radius * std::sin(ang), h);
        leaf.length = p.leaf_size * rng.uniform(0.7, 1.3);
        leaf.width = leaf.length * rng.uniform(0.6, 0.9);
        leaf.yaw = rng.uniform(0.0, M_PI);
        leaf.shade = static_cast<uint8_t>(rng.uniform(0.0, 4.0));
        leaves_.push_back(leaf);
      }
      plant.leaf_end = static_cast<int>(leaves_.size());
      plant.boll_begin = static_cast<int>(bolls_.size());
      const int n_bolls = rng.poisson(p.bolls_per_plant);
      for (int b = 0; b < n_bolls; ++b) {
        Boll boll;
        boll.id = next_id++;
        boll.plant = static_cast<int>(plants_.size());
        const double frac = rng.uniform(p.boll_height_min, std::max(p.boll_height_min, p.boll_height_max));
        const Eigen::Vector2d off =
            along * rng.normal(0.0, p.boll_along_std) + left * rng.normal(0.0, p.boll_lateral_std);
        boll.position = plant.base + Eigen::Vector3d(off.x(), off.y(), frac * plant.height);
        boll.diameter = std::max(0.02, rng.normal(p.boll_diameter, p.boll_diameter_std));
        boll.adhesion = rng.uniform();
        const bool open = rng.bernoulli(p.open_fraction);
        boll.state = open ? BollState::kOpen : BollState::kClosed;
        if (!open) boll.diameter *= 0.6;  // a closed boll is a small green capsule
        boll.present = open;
        bolls_.push_back(boll);
      }
      plant.boll_end = static_cast<int>(bolls_.size());
      plants_.push_back(plant);
    }
  }
}

std::vector<double> Field::outline() const {
  const double h = params_.headland_width;
  const int last = std::max(0, params_.row_count - 1);
  const Eigen::Vector2d a = rowStart(0) - rowDirection() * h + rowLeft() * h;
  const Eigen::Vector2d b = rowEnd(0) + rowDirection() * h + rowLeft() * h;
  const Eigen::Vector2d c = rowEnd(last) + rowDirection() * h - rowLeft() * h;
  const Eigen::Vector2d d = rowStart(last) - rowDirection() * h - rowLeft() * h;
  return {a.x(), a.y(), b.x(), b.y(), c.x(), c.y(), d.x(), d.y()};
}

const GroundParams& Field::groundAt(double x, double y) const {
  for (auto it = ground_zones_.rbegin(); it != ground_zones_.rend(); ++it)
    if (insidePolygon(it->polygon, x, y)) return it->ground;
  return params_.ground;
}

int Field::rowAt(double x, double y) const {
  if (params_.row_count <= 0) return -1;
  const Eigen::Vector2d d = Eigen::Vector2d(x, y) - rowStart(0);
  const double along = d.dot(rowDirection());
  if (along < 0.0 || along > params_.row_length) return -1;
  const int i = static_cast<int>(std::lround(-d.dot(rowLeft()) / params_.row_spacing));
  return i >= 0 && i < params_.row_count ? i : -1;
}

GroundParams Field::tractionAt(double x, double y) const {
  GroundParams g = groundAt(x, y);
  const int r = rowAt(x, y);
  if (r >= 0 && static_cast<size_t>(r) < row_slip_.size())
    g.slip_longitudinal = std::min(0.9, std::max(0.0, g.slip_longitudinal + row_slip_[r]));
  return g;
}

std::string Field::groundZoneName(double x, double y) const {
  for (auto it = ground_zones_.rbegin(); it != ground_zones_.rend(); ++it)
    if (insidePolygon(it->polygon, x, y)) return it->name;
  return "";
}

const GpsZone* Field::gpsZoneAt(double x, double y) const {
  for (auto it = gps_zones_.rbegin(); it != gps_zones_.rend(); ++it)
    if (insidePolygon(it->polygon, x, y)) return &*it;
  return nullptr;
}

double Field::height(double x, double y) const {
  double h = 0.0;
  for (int i = 0; i < 3; ++i) h += std::sin(wave_k_[i].x() * x + wave_k_[i].y() * y + wave_phase_[i]);
  h *= params_.terrain.amplitude;
  if (params_.slope.cross_slope != 0.0) {
    const Eigen::Vector2d d = Eigen::Vector2d(x, y) - rowStart(0);
    h += std::tan(params_.slope.cross_slope) * d.dot(rowLeft());
  }
  return h;
}

Eigen::Vector2d Field::heightGradient(double x, double y) const {
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (int i = 0; i < 3; ++i)
    g += wave_k_[i] * std::cos(wave_k_[i].x() * x + wave_k_[i].y() * y + wave_phase_[i]);
  g *= params_.terrain.amplitude;
  if (params_.slope.cross_slope != 0.0) g += std::tan(params_.slope.cross_slope) * rowLeft();
  return g;
}

void Field::attitude(double x, double y, double yaw, double& roll, double& pitch) const {
  const Eigen::Vector2d g = heightGradient(x, y);
  const Eigen::Vector2d fwd(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d left(-std::sin(yaw), std::cos(yaw));
  pitch = -std::atan(g.dot(fwd));  // climbing = nose up = negative pitch (REP-103)
  roll = std::atan(g.dot(left));   // ground higher on the left = positive roll
}

void Field::setScene(std::vector<Plant> plants, std::vector<Leaf> leaves, std::vector<Boll> bolls) {
  plants_ = std::move(plants);
  leaves_ = std::move(leaves);
  bolls_ = std::move(bolls);
}

BollCounts Field::counts() const {
  BollCounts c;
  for (const auto& b : bolls_) {
    ++c.total;
    if (b.present) ++c.present;
    if (b.present && b.reached) ++c.reached_any;
    switch (b.state) {
      case BollState::kClosed: ++c.closed; break;
      case BollState::kOpen: ++c.open; break;
      case BollState::kPicked: ++c.picked; break;
      case BollState::kReached: ++c.reached_not_picked; break;
      case BollState::kDropped: ++c.dropped; break;
    }
  }
  return c;
}

}  // namespace sim
}  // namespace cotton_rover
