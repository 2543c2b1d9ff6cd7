#pragma once
/// @file ekf.h
/// robot_localization-style extended Kalman filter on the 15-state omnidirectional model.
///
/// Prediction: position += R(rpy) (v dt + a dt^2 / 2), Euler angles += T(roll, pitch) w dt,
/// v += a dt, a constant; P = J P J' + Q dt.  Correction: linear subset update (H selects the
/// masked variables), angle-wrapped innovation, Mahalanobis gate, Joseph-form covariance.
/// Time always comes from the measurement stamps or the caller (never a wall clock).

#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/localization/state.h"

namespace cotton_rover {
namespace localization {

/// Parameters of one state filter.
struct FilterParams {
  /// Planar mode: z, roll, pitch and their rates and az held at 0.
  bool two_d_mode = false;
  /// Diagonal of the process noise Q (per second: P += Q dt), robot_localization's defaults.
  std::vector<double> process_noise{0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025,
                                    0.04, 0.01, 0.01, 0.02, 0.01, 0.01, 0.015};
  /// Diagonal of the initial estimate covariance.
  std::vector<double> initial_covariance = std::vector<double>(kStateSize, 1e-9);
  /// Scale the pose block of Q by the speed (robot_localization's dynamic process noise).
  bool dynamic_process_noise = false;
  /// A measurement up to this much older than the filter time is fused without prediction;
  /// older ones are rejected as out of order [s].
  double out_of_order_tolerance = 0.0;
  /// Smallest variance used for a fused value (smaller ones are raised to it).
  double min_variance = 1e-9;

  template <class V>
  void visit(V& v) {
    v.flag("two_d_mode", two_d_mode, "planar mode: z, roll, pitch, their rates and az held at 0");
    v.numbers("process_noise", process_noise, kStateSize, 0.0, 1e6, "unit^2/s",
              "diagonal of the process noise (x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az)");
    v.numbers("initial_covariance", initial_covariance, kStateSize, 1e-12, 1e6, "unit^2",
              "diagonal of the initial estimate covariance");
    v.flag("dynamic_process_noise", dynamic_process_noise,
           "scale the pose process noise by the speed");
    v.number("out_of_order_tolerance", out_of_order_tolerance, 0.0, 10.0, "s",
             "late measurements within this are fused without prediction, older rejected");
    v.number("min_variance", min_variance, 1e-15, 1.0, "unit^2",
             "floor on the variance of a fused value");
  }
  std::vector<std::string> validate() const;
};

/// The state filter.
class Ekf {
 public:
  explicit Ekf(const FilterParams& params = FilterParams());

  /// Forget everything; the next measurement initialises the filter.
  void reset();
  bool initialized() const { return initialized_; }
  /// Time of the state [s] (stamp of the last prediction or measurement).
  double time() const { return time_; }

  /// Predict forward to `stamp`; does nothing if not initialised or `stamp <= time()`.
  void predictTo(double stamp);
  /// Predict to the measurement stamp (if newer) and correct.  The first accepted measurement
  /// initialises the masked variables (state and covariance) as robot_localization does.
  RejectReason process(const Measurement& m);
  /// Check a measurement without fusing it (finite values, positive variances, non-empty mask).
  RejectReason check(const Measurement& m) const;

  const StateVector& state() const { return x_; }
  const StateMatrix& covariance() const { return P_; }
  /// Squared Mahalanobis distance of the last correction attempt.
  double lastMahalanobis2() const { return last_mahalanobis2_; }
  /// The state and covariance just before the last correction (after its prediction).
  const StateVector& priorState() const { return prior_x_; }
  const StateMatrix& priorCovariance() const { return prior_P_; }

  /// Overwrite state/covariance/time (e.g. to set an initial pose); marks the filter initialised.
  void setState(const StateVector& x, const StateMatrix& P, double stamp);
  const FilterParams& params() const { return params_; }

 private:
  void predict(double dt);
  void correct(const Measurement& m, const UpdateMask& mask);
  void enforcePlanar();
  void wrapAngles();

  FilterParams params_;
  StateMatrix Q_;
  StateVector x_;
  StateMatrix P_;
  StateVector prior_x_;
  StateMatrix prior_P_;
  double time_ = 0.0;
  bool initialized_ = false;
  double last_mahalanobis2_ = 0.0;
  UpdateMask planar_mask_{};  ///< variables held at 0 in 2-D mode
};

}  // namespace localization
}  // namespace cotton_rover
