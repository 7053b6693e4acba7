// Paces log replay by the recorded stamps: real time (rate 1), N times faster (rate N), or as
// fast as possible (rate <= 0). ROS-free and clock-free: the caller passes its wall time in
// and sleeps for the delay it gets back.
#pragma once

namespace can_to_ros {

class ReplayPacer {
 public:
  explicit ReplayPacer(double rate) : rate_(rate) {}

  // Seconds to wait before handing out a frame stamped stamp_s, given the wall time now.
  // The first frame anchors log time to wall time. A stamp going backwards, or a replay
  // falling more than max_lag_s behind (a stalled consumer), re-anchors instead of bursting.
  double delayFor(double stamp_s, double wall_now_s);

  double rate() const { return rate_; }
  bool asFastAsPossible() const { return !(rate_ > 0.0); }

  static constexpr double kMaxLag_s = 1.0;

 private:
  double rate_;
  bool anchored_ = false;
  double log0_s_ = 0.0, wall0_s_ = 0.0, last_stamp_s_ = 0.0;
};

}  // namespace can_to_ros
