// Equidistant fisheye projection (see fisheye_model.h).
#include "cotton_rover/common/fisheye_model.h"

#include <cmath>

namespace cotton_rover {
namespace common {

FisheyeModel::FisheyeModel(const FisheyeCameraParams& params) : params_(params) {
  const double cp = std::cos(params.pitch), sp = std::sin(params.pitch);
  const Eigen::Vector3d z(cp, 0.0, -sp);   // optical axis
  const Eigen::Vector3d x(0.0, -1.0, 0.0);  // image right = rover's right
  base_R_cam_.col(0) = x;
  base_R_cam_.col(1) = z.cross(x);          // image down
  base_R_cam_.col(2) = z;
  centre_ = params.position.size() == 3
                ? Eigen::Vector3d(params.position[0], params.position[1], params.position[2])
                : Eigen::Vector3d::Zero();
}

bool FisheyeModel::pixelToRay(double u, double v, Eigen::Vector3d& ray_base) const {
  const double du = u - params_.cx, dv = v - params_.cy;
  const double r = std::hypot(du, dv);
  const double theta = r / params_.focal;
  if (!(theta <= params_.max_angle)) return false;
  const double s = std::sin(theta);
  const Eigen::Vector3d ray_cam = r > 1e-12 ? Eigen::Vector3d(s * du / r, s * dv / r, std::cos(theta))
                                            : Eigen::Vector3d(0.0, 0.0, 1.0);
  ray_base = base_R_cam_ * ray_cam;
  return true;
}

bool FisheyeModel::rayToPixel(const Eigen::Vector3d& ray_base, double& u, double& v) const {
  const Eigen::Vector3d c = base_R_cam_.transpose() * ray_base;
  const double n = c.norm();
  if (!(n > 1e-12)) return false;
  const double theta = std::acos(std::max(-1.0, std::min(1.0, c.z() / n)));
  if (theta > params_.max_angle) return false;
  const double rho = std::hypot(c.x(), c.y());
  const double r = params_.focal * theta;
  u = params_.cx + (rho > 1e-12 ? r * c.x() / rho : 0.0);
  v = params_.cy + (rho > 1e-12 ? r * c.y() / rho : 0.0);
  return u >= 0.0 && v >= 0.0 && u <= params_.width - 1 && v <= params_.height - 1;
}

bool FisheyeModel::pointToPixel(const Eigen::Vector3d& point_base, double& u, double& v) const {
  return rayToPixel(point_base - centre_, u, v);
}

}  // namespace common
}  // namespace cotton_rover
