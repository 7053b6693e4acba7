// The receiver's frame rate and silence on its own clock (ROS time: simulated time in the
// simulator and in a log replay on /clock), for its diagnostics. ROS-free and clock-free: the
// caller passes the time in. The rate is the frames received between two reports over the time
// between them, so it is the bus's rate in the clock's seconds whatever the replay speed.
#pragma once

#include <cstdint>

namespace can_to_ros {

struct RxActivityReport {
  bool have_rate = false;      // false at the first report (nothing to measure over yet)
  double rate_hz = 0.0;        // frames per second since the previous report
  bool any_frame = false;      // a frame was ever received
  double silent_s = 0.0;       // since the last frame (before the first: since the first report)
  bool timed_out = false;      // silent_s > timeout_s
};

class RxActivity {
 public:
  // timeout_s: silence longer than this is a timeout (ReceiverConfig::rx_timeout_s).
  // The silence before the first frame counts from the first report: a node started on sim time
  // sees ROS time 0 until the first /clock.
  explicit RxActivity(double timeout_s) : timeout_s_(timeout_s) {}

  void onFrame(double now_s) {
    ++frames_;
    any_ = true;
    last_frame_s_ = now_s;
  }

  // One diagnostics update at now_s. Time going backwards (a replay started over) starts the
  // measurement over instead of reporting a negative rate or silence.
  RxActivityReport report(double now_s);

 private:
  double timeout_s_;
  uint64_t frames_ = 0;
  bool any_ = false;
  double last_frame_s_ = 0.0;
  bool reported_ = false;
  double last_report_s_ = 0.0;
  uint64_t frames_at_report_ = 0;
};

}  // namespace can_to_ros
