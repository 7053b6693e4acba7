// The nodelets' inputs as diagnostic_updater watches them (TopicDiagnostic: rate and header
// stamp age on /diagnostics), one struct per nodelet. Diagnostics only: what a nodelet does with
// a late or missing input is decided by its own ages (max_*_age_s, lead_max_age_s). Rates are the
// car's (bags/README.md): /car/state 50 Hz, /car/cruise 33 Hz, /car/radar/tracks 20 Hz,
// /car/lead 5 Hz (DSU_CRUISE 0x365, as openpilot's Toyota interface sends it and middleway_sim emits it), /vsl/state 10 Hz (gps2vsl's publish_rate_hz); prevailing_speed one per radar cycle
// (20 Hz), speed_setpoint one per /car/state (50 Hz). Start parameters (not reconfigurable).
// ROS-free.
#pragma once

#include <string>

#include <middleway_common/param_check.h>
#include <middleway_common/topic_rate.h>

#include "middleway_controller/core/params.h"

namespace middleway_controller {

struct EstimatorInputRates {
  middleway::TopicRate car_state{40.0, 60.0, 0.2};
  middleway::TopicRate radar_tracks{15.0, 25.0, 0.2};
  middleway::ParamCheck validate() const;
};

struct SelectorInputRates {
  middleway::TopicRate car_state{40.0, 60.0, 0.2};
  middleway::TopicRate cruise{25.0, 40.0, 0.5};
  middleway::TopicRate vsl_state{8.0, 12.0, 1.0};
  middleway::TopicRate prevailing_speed{15.0, 25.0, 0.2};
  middleway::ParamCheck validate() const;
};

struct ControllerInputRates {
  middleway::TopicRate speed_setpoint{40.0, 60.0, 0.2};
  middleway::TopicRate lead{4.0, 6.0, 0.5};
  middleway::ParamCheck validate() const;
};

// One topic's three parameters <prefix>_min_rate_hz, <prefix>_max_rate_hz, <prefix>_max_stamp_age_s
// for a params.h visitor (real(name, field, lo, hi)).
template <class R, class V>  // R: [const] middleway::TopicRate
void visitTopicRate(const std::string& prefix, R& r, V& v) {
  v.real((prefix + "_min_rate_hz").c_str(), r.min_rate_hz, 0.1, 1000.0);
  v.real((prefix + "_max_rate_hz").c_str(), r.max_rate_hz, 0.1, 1000.0);
  v.real((prefix + "_max_stamp_age_s").c_str(), r.max_stamp_age_s, 0.01, 60.0);
}

template <class C, class V>  // C: [const] EstimatorInputRates
void visitEstimatorInputRates(C& c, V& v) {
  visitTopicRate("car_state", c.car_state, v);
  visitTopicRate("radar_tracks", c.radar_tracks, v);
}

template <class C, class V>  // C: [const] SelectorInputRates
void visitSelectorInputRates(C& c, V& v) {
  visitTopicRate("car_state", c.car_state, v);
  visitTopicRate("cruise", c.cruise, v);
  visitTopicRate("vsl_state", c.vsl_state, v);
  visitTopicRate("prevailing_speed", c.prevailing_speed, v);
}

template <class C, class V>  // C: [const] ControllerInputRates
void visitControllerInputRates(C& c, V& v) {
  visitTopicRate("speed_setpoint", c.speed_setpoint, v);
  visitTopicRate("lead", c.lead, v);
}

// The ranges of the table, and each topic's min <= max.
class TopicRateCheck : public ParamRangeCheck {
 public:
  explicit TopicRateCheck(middleway::ParamCheck& check) : ParamRangeCheck(check), check_(check) {}
  void ordered(const std::string& prefix, const middleway::TopicRate& r) {
    check_.require(!(r.min_rate_hz > r.max_rate_hz),
                   "parameter '" + prefix + "_min_rate_hz' = " + middleway::ParamCheck::format(r.min_rate_hz) +
                       ": must not exceed " + prefix + "_max_rate_hz = " + middleway::ParamCheck::format(r.max_rate_hz));
  }

 private:
  middleway::ParamCheck& check_;
};

inline middleway::ParamCheck EstimatorInputRates::validate() const {
  middleway::ParamCheck c;
  TopicRateCheck v(c);
  visitEstimatorInputRates(*this, v);
  v.ordered("car_state", car_state);
  v.ordered("radar_tracks", radar_tracks);
  return c;
}

inline middleway::ParamCheck SelectorInputRates::validate() const {
  middleway::ParamCheck c;
  TopicRateCheck v(c);
  visitSelectorInputRates(*this, v);
  v.ordered("car_state", car_state);
  v.ordered("cruise", cruise);
  v.ordered("vsl_state", vsl_state);
  v.ordered("prevailing_speed", prevailing_speed);
  return c;
}

inline middleway::ParamCheck ControllerInputRates::validate() const {
  middleway::ParamCheck c;
  TopicRateCheck v(c);
  visitControllerInputRates(*this, v);
  v.ordered("speed_setpoint", speed_setpoint);
  v.ordered("lead", lead);
  return c;
}

}  // namespace middleway_controller
