// Lockstep between the simulator and the stack, ROS-free: which of the stack's timer ticks a
// simulation step triggers, on integer nanoseconds as roscpp keeps time.
//
// A roscpp timer on simulated time created while /clock is held at clock0 (the simulator holds
// it there until the stack is up) is due at clock0 + n * period (n >= 1) and fires at the first
// /clock value at or past that (roscpp's TimerManager: next_expected += period; after a jump
// forward next_expected = now, i.e. clock0). The period is ros::Duration(1.0 / rate_hz):
// whole seconds floored, nanoseconds rounded. The simulator waits, after each /clock, for the
// output of every tick due by then, so a tick always sees the stack's state after the steps
// before it and never a half-processed step.
#pragma once

#include <cstdint>
#include <stdexcept>

namespace middleway_sim {

// ros::Duration(1.0 / rate_hz) in nanoseconds; throws std::invalid_argument for a rate that is
// not finite and > 0 or a period under 1 ms (the simulator's step is 10 ms).
int64_t timer_period_ns(double rate_hz);

// Simulated seconds since the start of the drive -> nanoseconds, rounded (the stamp of a step).
int64_t offset_ns(double t_s);

// The ticks of one timer of the stack, counted from clock0 (the ticks at clock0 itself happen
// while the simulator waits for the stack, before the drive).
class TimerTicks {
 public:
  explicit TimerTicks(int64_t period_ns);
  // Ticks due in (clock0, clock0 + offset_ns].
  int64_t due_by(int64_t offset_ns) const { return offset_ns <= 0 ? 0 : offset_ns / period_ns_; }
  int64_t period_ns() const { return period_ns_; }

 private:
  int64_t period_ns_;
};

}  // namespace middleway_sim
