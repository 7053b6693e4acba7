#include "can_to_ros/core/rx_activity.h"

namespace can_to_ros {

RxActivityReport RxActivity::report(double now_s) {
  RxActivityReport r;
  r.any_frame = any_;
  if (!any_ && !reported_) last_frame_s_ = now_s;
  if (now_s < last_frame_s_) last_frame_s_ = now_s;  // the clock went back: silence from here
  r.silent_s = now_s - last_frame_s_;
  r.timed_out = r.silent_s > timeout_s_;
  if (reported_ && now_s > last_report_s_) {
    r.have_rate = true;
    r.rate_hz = static_cast<double>(frames_ - frames_at_report_) / (now_s - last_report_s_);
  }
  if (!reported_ || now_s != last_report_s_) {  // two reports at one instant: measure from the first
    reported_ = true;
    last_report_s_ = now_s;
    frames_at_report_ = frames_;
  }
  return r;
}

}  // namespace can_to_ros
