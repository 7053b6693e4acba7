// An input topic on /diagnostics the ROS way: diagnostic_updater's TopicDiagnostic (a
// FrequencyStatus over the last 5 updater periods and a TimeStampStatus of the header stamps),
// named "<topic> topic status", from a TopicRate (middleway_common/topic_rate.h). Call tick(stamp)
// for each message received (HeaderlessTopic: tick()). Diagnostics only: nothing here changes
// what a node does with a message. ROS layer, header-only: the package that
// includes it depends on diagnostic_updater.
#pragma once

#include <memory>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <middleway_common/topic_rate.h>
#include <ros/time.h>

namespace middleway {

class WatchedTopic {
 public:
  // The rates are copied here: FrequencyStatusParam keeps pointers to them. Tolerance 0: the
  // min/max are the bounds. A stamp as far in the future as the allowed age is an error too.
  WatchedTopic(const std::string& topic, diagnostic_updater::Updater& updater, const TopicRate& rate)
      : min_hz_(rate.min_rate_hz), max_hz_(rate.max_rate_hz) {
    diag_ = std::make_unique<diagnostic_updater::TopicDiagnostic>(
        topic, updater, diagnostic_updater::FrequencyStatusParam(&min_hz_, &max_hz_, 0.0, kWindow),
        diagnostic_updater::TimeStampStatusParam(-rate.max_stamp_age_s, rate.max_stamp_age_s));
  }
  void tick(const ros::Time& stamp) { diag_->tick(stamp); }

 private:
  static constexpr int kWindow = 5;  // updater periods the rate is measured over
  double min_hz_, max_hz_;
  std::unique_ptr<diagnostic_updater::TopicDiagnostic> diag_;
};

}  // namespace middleway
