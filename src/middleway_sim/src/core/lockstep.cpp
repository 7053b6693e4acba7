// Lockstep tick arithmetic; see lockstep.h.
#include "middleway_sim/core/lockstep.h"

#include <cmath>
#include <string>

namespace middleway_sim {

int64_t timer_period_ns(double rate_hz) {
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0) || rate_hz > 1000.0)
    throw std::invalid_argument("timer rate " + std::to_string(rate_hz) + " Hz: must be a finite number in (0, 1000]");
  // As ros::Duration::fromSec: sec = floor(d), nsec = round((d - sec) * 1e9).
  const double d = 1.0 / rate_hz;
  const double sec = std::floor(d);
  return static_cast<int64_t>(sec) * 1000000000LL + std::llround((d - sec) * 1e9);
}

int64_t offset_ns(double t_s) { return std::llround(t_s * 1e9); }

TimerTicks::TimerTicks(int64_t period_ns) : period_ns_(period_ns) {
  if (period_ns_ < 1000000) throw std::invalid_argument("timer period below 1 ms");
}

}  // namespace middleway_sim
