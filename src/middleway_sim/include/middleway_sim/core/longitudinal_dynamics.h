// Longitudinal dynamics of the virtual RAV4: the powertrain/brake follow the requested
// acceleration with a first-order lag, within the car's acceleration limits; drag the
// controller does not see (rolling + aerodynamic) acts on top; the car never reverses.
#pragma once

namespace middleway_sim {

struct DynamicsParams {
  double actuator_lag_s = 0.4;       // time constant from request to realised acceleration
  double accel_max_mps2 = 2.0;       // TSS2 ACC_CONTROL accepts [-3.5, 2.0]
  double accel_min_mps2 = -3.5;
  double driver_brake_min_mps2 = -8.0;  // the driver's own brake pedal (not through ACC_CONTROL)
  double rolling_drag_mps2 = 0.04;   // uncompensated rolling resistance (while moving)
  double aero_drag_per_m = 1.2e-4;   // uncompensated aero drag: a = aero * v^2
};

class LongitudinalDynamics {
 public:
  explicit LongitudinalDynamics(const DynamicsParams& params = {});

  void reset(double position_m, double speed_mps);
  // Advances by dt_s with the requested acceleration (clamped to the limits).
  void step(double accel_request_mps2, double dt_s);
  // The driver drives (cruise off): the brake pedal reaches driver_brake_min_mps2.
  void step_manual(double accel_request_mps2, double dt_s);

  double position_m() const { return position_m_; }
  double speed_mps() const { return speed_mps_; }
  // The realised (net) acceleration of the last step: actuator minus drag, 0 at standstill.
  double accel_mps2() const { return accel_mps2_; }
  // The actuator's acceleration (what the car reports as ACCEL_NET).
  double actuator_accel_mps2() const { return actuator_mps2_; }
  const DynamicsParams& params() const { return params_; }

  double drag_mps2(double speed_mps) const;

 private:
  void advance(double request_mps2, double min_mps2, double dt_s);
  DynamicsParams params_;
  double position_m_ = 0.0;
  double speed_mps_ = 0.0;
  double actuator_mps2_ = 0.0;
  double accel_mps2_ = 0.0;
};

}  // namespace middleway_sim
