#include "can_to_ros/core/replay_pacer.h"

namespace can_to_ros {

double ReplayPacer::delayFor(double stamp_s, double wall_now_s) {
  if (asFastAsPossible()) return 0.0;
  if (!anchored_ || stamp_s < last_stamp_s_) {
    anchored_ = true;
    log0_s_ = stamp_s;
    wall0_s_ = wall_now_s;
  }
  last_stamp_s_ = stamp_s;
  const double due_s = wall0_s_ + (stamp_s - log0_s_) / rate_;
  const double delay_s = due_s - wall_now_s;
  if (delay_s < -kMaxLag_s) {  // far behind: start over from here rather than burst
    log0_s_ = stamp_s;
    wall0_s_ = wall_now_s;
    return 0.0;
  }
  return delay_s > 0.0 ? delay_s : 0.0;
}

}  // namespace can_to_ros
