// The expected rate and stamp age of one input topic, watched on /diagnostics by
// diagnostic_updater's TopicDiagnostic (middleway_common/topic_watch.h). The defaults live in each
// package's core config struct; this is the shape and the rules. ROS-free.
#pragma once

#include <string>

#include <middleway_common/param_check.h>

namespace middleway {

struct TopicRate {
  double min_rate_hz;      // below: WARN "Frequency too low" (0 messages: ERROR)
  double max_rate_hz;      // above: WARN "Frequency too high"
  double max_stamp_age_s;  // header stamp older than this (or this far ahead) at receipt: ERROR
};

// Parameters <prefix>_min_rate_hz, <prefix>_max_rate_hz, <prefix>_max_stamp_age_s: each finite
// and in range, and min <= max.
inline void checkTopicRate(ParamCheck& c, const std::string& prefix, const TopicRate& r, double max_hz = 1000.0,
                           double max_age_s = 60.0) {
  c.above(prefix + "_min_rate_hz", r.min_rate_hz, 0.0, max_hz);
  c.above(prefix + "_max_rate_hz", r.max_rate_hz, 0.0, max_hz);
  c.above(prefix + "_max_stamp_age_s", r.max_stamp_age_s, 0.0, max_age_s);
  c.require(!(r.min_rate_hz > r.max_rate_hz), "parameter '" + prefix + "_min_rate_hz' = " +
                                                   ParamCheck::format(r.min_rate_hz) + ": must not exceed " + prefix +
                                                   "_max_rate_hz = " + ParamCheck::format(r.max_rate_hz));
}

// Calls f(name, field) for the three parameters of one topic (for ParamReader and printers).
template <class R, class F>  // R: [const] TopicRate
void forEachTopicRateParam(const std::string& prefix, R& r, F&& f) {
  f((prefix + "_min_rate_hz").c_str(), r.min_rate_hz);
  f((prefix + "_max_rate_hz").c_str(), r.max_rate_hz);
  f((prefix + "_max_stamp_age_s").c_str(), r.max_stamp_age_s);
}

}  // namespace middleway
