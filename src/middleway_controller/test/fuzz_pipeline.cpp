// libFuzzer target: arbitrary radar cycles (NaN, Inf, huge values, time going back) into the
// estimator, and arbitrary finite inputs through selector and controller. Checks the
// invariants the ROS layer relies on: v_pr, when present, is finite; an engaged setpoint
// never exceeds the cap or the set speed; every command is finite and inside the clamp.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdlib>

#include "middleway_controller/core/prevailing_speed_estimator.h"
#include "middleway_controller/core/speed_controller.h"
#include "middleway_controller/core/speed_selector.h"

using namespace middleway_controller;

namespace {
double anyDouble(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: return std::nan("");
    case 1: return INFINITY;
    case 2: return -INFINITY;
    default: return in.ConsumeFloatingPointInRange<double>(-400.0, 400.0);
  }
}
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  PrevailingSpeedConfig pcfg;
  pcfg.min_observations = in.ConsumeIntegralInRange<std::size_t>(0, 20);
  PrevailingSpeedEstimator est(pcfg);
  SpeedSelector sel;
  SpeedController ctl;
  double t = 0.0;
  while (in.remaining_bytes() > 0) {
    t += in.ConsumeFloatingPointInRange<double>(-0.5, 2.0);
    std::vector<RadarTrackObservation> tracks(in.ConsumeIntegralInRange<int>(0, 16));
    for (auto& tr : tracks) {
      tr.index = in.ConsumeIntegral<uint8_t>();
      tr.valid_flag = in.ConsumeBool();
      tr.new_track = in.ConsumeBool();
      tr.long_dist_m = anyDouble(in);
      tr.lat_dist_m = anyDouble(in);
      tr.rel_speed_mps = anyDouble(in);
      tr.score = anyDouble(in);
    }
    const double v_ego = in.ConsumeFloatingPointInRange<double>(0.0, 45.0);
    est.addRadarCycle(in.ConsumeBool() ? anyDouble(in) : t, v_ego, tracks);
    const PrevailingSpeedEstimate p = est.estimate(t);
    if (p.v_pr_mps) check(std::isfinite(*p.v_pr_mps));

    SpeedSelectorInput s;
    s.engaged = in.ConsumeBool();
    s.v_ego_mps = v_ego;
    s.v_set_mps = in.ConsumeFloatingPointInRange<double>(0.0, 45.0);
    s.drive_mode = static_cast<DriveMode>(in.ConsumeIntegralInRange<int>(0, 2));
    if (in.ConsumeBool()) s.v_vsl_mps = in.ConsumeFloatingPointInRange<double>(0.0, 40.0);
    s.v_pr_mps = p.v_pr_mps;
    const SpeedSelection out = sel.select(s);
    check(std::isfinite(out.v_des_mps));
    if (s.engaged) check(out.v_des_mps <= sel.config().v_cap_mps && out.v_des_mps <= s.v_set_mps + 1e-9);

    ControlInput c;
    c.t_s = t;
    c.engaged = s.engaged;
    c.v_ego_mps = v_ego;
    c.v_des_mps = out.v_des_mps;
    c.selector_mode = out.mode;
    if (in.ConsumeBool()) {
      c.lead = LeadMeasurement{in.ConsumeBool(), in.ConsumeFloatingPointInRange<double>(0.0, 260.0),
                               in.ConsumeFloatingPointInRange<double>(-40.0, 40.0),
                               t - in.ConsumeFloatingPointInRange<double>(-1.0, 5.0)};
    }
    const ControlOutput u = ctl.step(c);
    check(std::isfinite(u.u_mps2) && u.u_mps2 >= -3.5 && u.u_mps2 <= 2.0);
  }
  return 0;
}
