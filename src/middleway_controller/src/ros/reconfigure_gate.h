// One nodelet's gate for dynamic_reconfigure requests: a request is checked by the same rules
// as the start parameters (params_ros.h applyReconfigure); a bad one is refused, reverted to
// the last accepted request, counted and its reason kept for diagnostics.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/console.h>

#include "params_ros.h"

namespace middleway_controller {

template <class DrConfig>
class ReconfigureGate {
 public:
  // True with `next` = `current` changed by `request` when valid; else false, `request`
  // reverted (dynamic_reconfigure then publishes the old values) and the reason logged.
  template <class Config, class Visit>
  bool admit(const std::string& node, DrConfig& request, const Config& current, Config& next, Visit visit) {
    std::string why;
    if (!applyReconfigure(request, current, next, why, visit)) {
      ++refused_;
      last_refusal_ = why;
      ROS_ERROR("%s: reconfigure refused, keeping the previous configuration: %s", node.c_str(), why.c_str());
      if (last_accepted_) request = *last_accepted_;
      return false;
    }
    last_accepted_ = request;
    return true;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) const {
    stat.add("reconfigures_refused", refused_);
    if (!last_refusal_.empty()) stat.add("last_reconfigure_refused", last_refusal_);
  }

 private:
  std::optional<DrConfig> last_accepted_;
  uint64_t refused_ = 0;
  std::string last_refusal_;
};

}  // namespace middleway_controller
