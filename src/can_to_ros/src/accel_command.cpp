// Acceleration command gate, transmit allow-list and sender; see accel_command.h.
#include "can_to_ros/accel_command.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace can_to_ros {

const char* toString(GateReason reason) {
  switch (reason) {
    case GateReason::kActive: return "active";
    case GateReason::kReadOnly: return "read_only";
    case GateReason::kNoCruiseState: return "no_cruise_state";
    case GateReason::kCruiseStateStale: return "cruise_state_stale";
    case GateReason::kNotEngaged: return "not_engaged";
    case GateReason::kEngageHold: return "engage_hold";
    case GateReason::kNoCommand: return "no_command";
    case GateReason::kCommandStale: return "command_stale";
    case GateReason::kCommandNotFinite: return "command_not_finite";
    case GateReason::kCount: break;
  }
  return "unknown";
}

AccelCommandGate::AccelCommandGate(AccelGateConfig config) : config_(config) {}

void AccelCommandGate::onCommand(double stamp_s, double accel_mps2) {
  have_command_ = true;
  command_stamp_s_ = stamp_s;
  command_mps2_ = accel_mps2;
}

void AccelCommandGate::onCruiseState(double stamp_s, bool controls_allowed) {
  if (!std::isfinite(stamp_s)) return;  // an unusable stamp never refreshes the state
  // Engagement = a rising edge of controls_allowed, or the first state seen already engaged.
  if (controls_allowed && (!have_cruise_ || !controls_allowed_)) {
    engaged_since_s_ = stamp_s;
    ++engagements_;
  }
  have_cruise_ = true;
  cruise_stamp_s_ = stamp_s;
  controls_allowed_ = controls_allowed;
}

GateDecision AccelCommandGate::decide(double now_s) {
  GateDecision d;
  d.transmit = !config_.read_only;
  d.requested_mps2 = have_command_ ? command_mps2_ : std::numeric_limits<double>::quiet_NaN();
  const double cruise_age_s = now_s - cruise_stamp_s_;
  const double command_age_s = now_s - command_stamp_s_;
  if (config_.read_only) {
    d.reason = GateReason::kReadOnly;
  } else if (!have_cruise_) {
    d.reason = GateReason::kNoCruiseState;
  } else if (!(std::fabs(cruise_age_s) <= config_.max_cruise_age_s)) {
    d.reason = GateReason::kCruiseStateStale;
  } else if (!controls_allowed_) {
    d.reason = GateReason::kNotEngaged;
  } else if (now_s - engaged_since_s_ < config_.engage_hold_s) {
    d.reason = GateReason::kEngageHold;
    d.command.actuate = true;  // in control, holding zero (as the deployment did)
    d.command.accel_mps2 = 0.0;
  } else if (!have_command_) {
    d.reason = GateReason::kNoCommand;
  } else if (!std::isfinite(command_mps2_) || !std::isfinite(command_stamp_s_)) {
    d.reason = GateReason::kCommandNotFinite;
  } else if (!(std::fabs(command_age_s) <= config_.max_command_age_s)) {
    d.reason = GateReason::kCommandStale;  // too old, or stamped in the future
  } else {
    d.reason = GateReason::kActive;
    d.command.actuate = true;
    d.command.accel_mps2 =
        std::min(std::max(command_mps2_, config_.min_accel_mps2), config_.max_accel_mps2);
    d.clamped = d.command.accel_mps2 != command_mps2_;
    if (d.clamped) ++clamped_;
  }
  ++counts_[static_cast<size_t>(d.reason)];
  return d;
}

// ---------------------------------------------------------------- allow-list

AllowListedSink::AllowListedSink(FrameSink* inner, std::set<uint32_t> allowed_ids)
    : inner_(inner), allowed_(std::move(allowed_ids)) {}

bool AllowListedSink::send(const Frame& frame) {
  if (frame.is_error || allowed_.count(frame.id) == 0) {
    ++refused_;
    last_refused_id_ = frame.id;
    return false;
  }
  if (inner_ == nullptr || !inner_->send(frame)) {
    ++failed_;
    return false;
  }
  ++sent_;
  return true;
}

std::string AllowListedSink::describe() const {
  std::ostringstream s;
  s << "allow-list [";
  bool first = true;
  for (uint32_t id : allowed_) {
    s << (first ? "" : ",") << "0x" << std::hex << id;
    first = false;
  }
  s << "] -> " << (inner_ ? inner_->describe() : std::string("nothing"));
  return s.str();
}

// ---------------------------------------------------------------- sender

AccelCommandSender::AccelCommandSender(AccelGateConfig config, FrameSink* sink,
                                       std::set<uint32_t> allowed_ids, uint8_t bus)
    : gate_(config), allow_list_(sink, std::move(allowed_ids)), bus_(bus) {}

AccelCommandSender::Tick AccelCommandSender::tick(double now_s) {
  Tick t;
  t.decision = gate_.decide(now_s);
  if (!t.decision.transmit) return t;
  t.frame = encodeAccControl(t.decision.command, bus_);
  t.frame.stamp_s = now_s;
  t.sent = allow_list_.send(t.frame);
  return t;
}

}  // namespace can_to_ros
