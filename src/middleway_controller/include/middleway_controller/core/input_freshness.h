// The watchdog's age check of one input, by message time. ROS-free.
#pragma once

#include <optional>

namespace middleway_controller {

// Age check of one input by message time: stale when never seen, older than max_age_s, or
// stamped in the future by more than max_age_s (a clock jump).
class InputFreshness {
 public:
  explicit InputFreshness(double max_age_s = 0.5) : max_age_s_(max_age_s) {}
  void setMaxAge(double max_age_s) { max_age_s_ = max_age_s; }
  void mark(double stamp_s) { last_s_ = stamp_s; }
  void clear() { last_s_.reset(); }
  bool stale(double t_now_s) const {
    if (!last_s_) return true;
    const double age_s = t_now_s - *last_s_;
    return !(age_s <= max_age_s_ && age_s >= -max_age_s_);
  }
  std::optional<double> lastStamp() const { return last_s_; }

 private:
  double max_age_s_;
  std::optional<double> last_s_;
};

}  // namespace middleway_controller
