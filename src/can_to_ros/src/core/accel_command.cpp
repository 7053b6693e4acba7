// Acceleration command gate, transmit allow-list, FCW chime and sender; see accel_command.h.
#include "can_to_ros/core/accel_command.h"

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

middleway::ParamCheck AccelGateConfig::validate() const {
  middleway::ParamCheck c;
  c.range("min_accel_mps2", min_accel_mps2, kVehicleMinAccel_mps2, 0.0);
  c.range("max_accel_mps2", max_accel_mps2, 0.0, kVehicleMaxAccel_mps2);
  c.above("max_command_age_s", max_command_age_s, 0.0, 1.0);
  c.above("max_cruise_age_s", max_cruise_age_s, 0.0, 1.0);
  c.range("engage_hold_s", engage_hold_s, 0.5, 5.0);
  return c;
}

double clampAccel_mps2(double accel_mps2, double min_mps2, double max_mps2) {
  // Written so that every comparison with a NaN takes the safe branch.
  const double lo = (min_mps2 >= kVehicleMinAccel_mps2 && min_mps2 <= 0.0) ? min_mps2 : kVehicleMinAccel_mps2;
  const double hi = (max_mps2 >= 0.0 && max_mps2 <= kVehicleMaxAccel_mps2) ? max_mps2 : kVehicleMaxAccel_mps2;
  if (!std::isfinite(accel_mps2)) return 0.0;
  if (!(accel_mps2 >= lo)) return lo;
  if (!(accel_mps2 <= hi)) return hi;
  return accel_mps2;
}

AccelCommandGate::AccelCommandGate(AccelGateConfig config) : config_(config) {}

void AccelCommandGate::onCommand(double stamp_s, double accel_mps2, bool fcw) {
  have_command_ = true;
  command_stamp_s_ = stamp_s;
  command_mps2_ = accel_mps2;
  command_fcw_ = fcw;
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
  // Every comparison below is written so that NaN (in a time or a limit) takes the safe branch.
  if (config_.read_only) {
    d.reason = GateReason::kReadOnly;
  } else if (!have_cruise_) {
    d.reason = GateReason::kNoCruiseState;
  } else if (!(std::fabs(cruise_age_s) <= config_.max_cruise_age_s)) {
    d.reason = GateReason::kCruiseStateStale;
  } else if (!controls_allowed_) {
    d.reason = GateReason::kNotEngaged;
  } else if (!(now_s - engaged_since_s_ >= config_.engage_hold_s)) {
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
    d.command.accel_mps2 = clampAccel_mps2(command_mps2_, config_.min_accel_mps2, config_.max_accel_mps2);
    d.clamped = d.command.accel_mps2 != command_mps2_;
    if (d.clamped) ++clamped_;
    d.fcw = command_fcw_;
  }
  ++counts_[static_cast<size_t>(d.reason)];
  return d;
}

// ---------------------------------------------------------------- allow-list

AllowListedSink::AllowListedSink(FrameSink* inner, std::set<AllowedFrame> allowed)
    : inner_(inner), allowed_(std::move(allowed)) {}

bool AllowListedSink::send(const Frame& frame) {
  if (frame.is_error || allowed_.count(AllowedFrame(frame.id, frame.is_extended, frame.bus)) == 0) {
    ++refused_;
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
  for (const AllowedFrame& a : allowed_) {
    s << (first ? "" : ",") << "0x" << std::hex << a.id << (a.extended ? "x" : "") << std::dec
      << "@bus" << static_cast<int>(a.bus);
    first = false;
  }
  s << "] -> " << (inner_ ? inner_->describe() : std::string("nothing"));
  return s.str();
}

// ---------------------------------------------------------------- sender

middleway::ParamCheck AccelSenderConfig::validate() const {
  middleway::ParamCheck c = gate.validate();
  c.range("rate_hz", rate_hz, 10.0, 100.0);
  c.integer("bus", bus, 0, 15);
  c.above("reconnect_max_s", reconnect_max_s, 0.0, 10.0);
  c.range("fcw_repeat_s", fcw_repeat_s, 0.1, 5.0);
  middleway::checkTopicRate(c, "accel_cmd", accel_cmd);
  middleway::checkTopicRate(c, "cruise", cruise);
  c.require(sink == "socketcan" || sink == "topic",
            "parameter 'sink' = '" + sink + "': must be 'socketcan' or 'topic'");
  c.require(sink != "socketcan" || !iface.empty(), "parameter 'iface' is empty: name the interface");
  for (int id : allowed_ids) c.integer("allowed_ids", id, 0, 0x7FF);  // 11-bit ids only
  bool has_acc = false, has_hud = false;
  for (int id : allowed_ids) {
    has_acc = has_acc || id == static_cast<int>(kAccControlId);
    has_hud = has_hud || id == static_cast<int>(kAccHudId);
  }
  c.require(has_acc, "parameter 'allowed_ids' must contain ACC_CONTROL (835): the sender sends nothing else");
  c.require(!fcw_chime || has_hud,
            "parameter 'allowed_ids' must contain ACC_HUD (1041) while fcw_chime is true");
  return c;
}

std::set<AllowedFrame> AccelSenderConfig::allowList() const {
  std::set<AllowedFrame> out;
  for (int id : allowed_ids) {
    if (id >= 0 && id <= 0x7FF) out.insert(AllowedFrame(static_cast<uint32_t>(id), false, static_cast<uint8_t>(bus)));
  }
  return out;
}

AccelCommandSender::AccelCommandSender(const AccelSenderConfig& config, FrameSink* sink)
    : config_(config),
      gate_(config.gate),
      allow_list_(sink, config.allowList()),
      bus_(static_cast<uint8_t>(config.bus)) {}

AccelCommandSender::Tick AccelCommandSender::tick(double now_s) {
  Tick t;
  t.decision = gate_.decide(now_s);
  if (!t.decision.transmit) return t;
  t.frame = encodeAccControl(t.decision.command, bus_);
  t.frame.stamp_s = now_s;
  t.sent = allow_list_.send(t.frame);
  if (config_.fcw_chime) {
    // ACC_HUD only around a warning: when it starts or ends, and every fcw_repeat_s while it
    // lasts. We do not own 0x411 otherwise (see README_vehicle_io.md).
    const bool want = t.decision.fcw;
    if (want != fcw_on_ || (want && !(now_s - fcw_last_sent_s_ < config_.fcw_repeat_s))) {
      if (want && !fcw_on_) ++fcw_warnings_;
      fcw_on_ = want;
      fcw_last_sent_s_ = now_s;
      t.hud = true;
      t.hud_frame = encodeAccHud(want, bus_);
      t.hud_frame.stamp_s = now_s;
      t.hud_sent = allow_list_.send(t.hud_frame);
    }
  }
  return t;
}

}  // namespace can_to_ros
