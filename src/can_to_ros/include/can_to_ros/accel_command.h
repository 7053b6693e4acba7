// The acceleration command path to the car, ROS-free: the safety gate that decides what
// ACC_CONTROL (0x343) may say, the transmit allow-list that decides which ids may reach the bus
// at all, and the sender that ties them to a sink at a fixed rate.
//
// Time is always passed in (t_s, seconds of the caller's clock: ROS time, sim time in the
// simulator); nothing here reads a clock.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "can_to_ros/frame.h"

namespace can_to_ros {

constexpr uint32_t kAccControlId = 0x343;  // ACC_CONTROL, 835

struct AccelGateConfig {
  double min_accel_mps2 = -3.5;     // the vehicle's limits; commands are clamped into them
  double max_accel_mps2 = 2.0;
  double max_command_age_s = 0.2;   // older commands are not acted on
  double max_cruise_age_s = 0.5;    // PCM_CRUISE arrives at ~33 Hz; older state = not allowed
  double engage_hold_s = 1.0;       // zero for this long after engagement (as deployed)
  bool read_only = false;           // listen only: transmit nothing at all
};

// Why the gate decided what it did; every tick has exactly one.
enum class GateReason : uint8_t {
  kActive = 0,         // controls allowed, fresh finite command sent (maybe clamped)
  kReadOnly,           // read-only mode: nothing transmitted
  kNoCruiseState,      // no CruiseState yet
  kCruiseStateStale,   // CruiseState older than max_cruise_age_s
  kNotEngaged,         // controls not allowed (cruise not engaged, gas pressed, brake)
  kEngageHold,         // within engage_hold_s of engagement: zero commanded
  kNoCommand,          // engaged, but no command received yet
  kCommandStale,       // newest command older than max_command_age_s (or from the future)
  kCommandNotFinite,   // newest command or its stamp was NaN/Inf
  kCount
};
const char* toString(GateReason reason);

// What ACC_CONTROL carries. Neutral (actuate == false) is what the deployment sent whenever
// it did not control: zero acceleration, PERMIT_BRAKING/RELEASE_STANDSTILL/MINI_CAR cleared.
struct AccControlCommand {
  double accel_mps2 = 0.0;
  bool actuate = false;   // PERMIT_BRAKING, RELEASE_STANDSTILL and MINI_CAR set
  bool cancel = false;    // CANCEL_REQ
};

struct GateDecision {
  bool transmit = false;      // a frame goes out this tick (false only in read-only mode)
  AccControlCommand command;  // what it carries
  GateReason reason = GateReason::kNoCruiseState;
  bool clamped = false;       // the command was outside [min, max] and was clamped
  double requested_mps2 = 0.0;  // the command as received (NaN when none)
};

class AccelCommandGate {
 public:
  explicit AccelCommandGate(AccelGateConfig config = {});

  // The controller's command; stamp_s = its header stamp (time of its inputs).
  void onCommand(double stamp_s, double accel_mps2);
  // The car's cruise state; stamp_s = its header stamp (receive time of PCM_CRUISE).
  void onCruiseState(double stamp_s, bool controls_allowed);

  // One tick of the fixed-rate loop at time now_s.
  GateDecision decide(double now_s);

  const AccelGateConfig& config() const { return config_; }
  // How many ticks ended with each reason, and how many active commands were clamped.
  uint64_t count(GateReason r) const { return counts_[static_cast<size_t>(r)]; }
  uint64_t clamped_count() const { return clamped_; }
  uint64_t engagements() const { return engagements_; }

 private:
  AccelGateConfig config_;
  bool have_command_ = false;
  double command_stamp_s_ = 0.0;
  double command_mps2_ = 0.0;
  bool have_cruise_ = false;
  double cruise_stamp_s_ = 0.0;
  bool controls_allowed_ = false;
  double engaged_since_s_ = 0.0;
  uint64_t engagements_ = 0;
  uint64_t clamped_ = 0;
  std::array<uint64_t, static_cast<size_t>(GateReason::kCount)> counts_{};
};

// The only ids the node may ever transmit. Checked in front of every sink.
class AllowListedSink : public FrameSink {
 public:
  AllowListedSink(FrameSink* inner, std::set<uint32_t> allowed_ids);
  bool send(const Frame& frame) override;  // false, and counted, for an id not on the list
  std::string describe() const override;
  uint64_t refused() const { return refused_; }
  uint64_t sent() const { return sent_; }
  uint64_t failed() const { return failed_; }  // allowed, but the inner sink did not send
  const std::set<uint32_t>& allowed_ids() const { return allowed_; }

 private:
  FrameSink* inner_;
  std::set<uint32_t> allowed_;
  uint64_t refused_ = 0, sent_ = 0, failed_ = 0;
  uint32_t last_refused_id_ = 0;
};

// ACC_CONTROL payload with the Toyota checksum, through the generated codec.
Frame encodeAccControl(const AccControlCommand& command, uint8_t bus = 0);

// Gate + encoder + allow-listed sink: call tick() at the fixed rate (30 Hz).
class AccelCommandSender {
 public:
  AccelCommandSender(AccelGateConfig config, FrameSink* sink,
                     std::set<uint32_t> allowed_ids = {kAccControlId}, uint8_t bus = 0);
  AccelCommandGate& gate() { return gate_; }
  const AccelCommandGate& gate() const { return gate_; }
  AllowListedSink& allow_list() { return allow_list_; }
  const AllowListedSink& allow_list() const { return allow_list_; }

  struct Tick {
    GateDecision decision;
    bool sent = false;  // the frame went out
    Frame frame;        // valid when decision.transmit
  };
  Tick tick(double now_s);

 private:
  AccelCommandGate gate_;
  AllowListedSink allow_list_;
  uint8_t bus_;
};

}  // namespace can_to_ros
