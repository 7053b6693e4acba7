// The acceleration command path to the car, ROS-free: the safety gate that decides what
// ACC_CONTROL (0x343) may say, the transmit allow-list that decides which frames may reach the
// bus at all, the forward-collision warning chime (ACC_HUD 0x411), and the sender that ties them
// to a sink at a fixed rate. The sender's configuration and its validation live here too: they
// are the only source of the sender's defaults (the nodelet reads overrides only).
//
// Time is always passed in (t_s, seconds of the caller's clock: ROS time, sim time in the
// simulator); nothing here reads a clock.
#pragma once

#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <middleway_common/param_check.h>
#include <middleway_common/topic_rate.h>

#include "can_to_ros/core/frame.h"

namespace can_to_ros {

constexpr uint32_t kAccControlId = 0x343;  // ACC_CONTROL, 835
constexpr uint32_t kAccHudId = 0x411;      // ACC_HUD, 1041 (FCW chime)

// The vehicle's longitudinal authority: ISO 15622's limits, the ones openpilot uses for a Toyota.
// Configuration can narrow them, never widen them.
constexpr double kVehicleMinAccel_mps2 = -3.5;
constexpr double kVehicleMaxAccel_mps2 = 2.0;

struct AccelGateConfig {
  double min_accel_mps2 = kVehicleMinAccel_mps2;  // commands are clamped into [min, max]
  double max_accel_mps2 = kVehicleMaxAccel_mps2;
  double max_command_age_s = 0.2;   // older commands are not acted on
  double max_cruise_age_s = 0.5;    // PCM_CRUISE arrives at ~33 Hz; older state = not allowed
  double engage_hold_s = 1.0;       // zero for this long after engagement (as deployed)
  bool read_only = false;           // listen only: transmit nothing at all
  // Every rule here fails on NaN/Inf (see middleway::ParamCheck). Ranges:
  //   min_accel_mps2 [-3.5, 0], max_accel_mps2 [0, 2.0] (the vehicle's authority),
  //   max_command_age_s (0, 1], max_cruise_age_s (0, 1], engage_hold_s [0.5, 5].
  middleway::ParamCheck validate() const;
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
  // The controller's forward-collision warning, passed by the same gates as the command: true
  // only when this tick is kActive and the command asked for it.
  bool fcw = false;
};

// [lo, hi] clamp that no NaN gets through: a NaN value or limit yields the vehicle's limits
// (for the limits) and 0 (for the value, i.e. no acceleration) before clamping.
double clampAccel_mps2(double accel_mps2, double min_mps2, double max_mps2);

class AccelCommandGate {
 public:
  explicit AccelCommandGate(AccelGateConfig config = {});

  // The controller's command; stamp_s = its header stamp (time of its inputs).
  void onCommand(double stamp_s, double accel_mps2, bool fcw = false);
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
  bool command_fcw_ = false;
  bool have_cruise_ = false;
  double cruise_stamp_s_ = 0.0;
  bool controls_allowed_ = false;
  double engaged_since_s_ = 0.0;
  uint64_t engagements_ = 0;
  uint64_t clamped_ = 0;
  std::array<uint64_t, static_cast<size_t>(GateReason::kCount)> counts_{};
};

// One entry of the transmit allow-list: a frame may go out only if its id, its format (11-bit
// or 29-bit) and its bus all match an entry.
struct AllowedFrame {
  AllowedFrame(uint32_t id_, bool extended_ = false, uint8_t bus_ = 0)  // NOLINT: {0x343} reads well
      : id(id_), extended(extended_), bus(bus_) {}
  uint32_t id;
  bool extended;
  uint8_t bus;
  bool operator<(const AllowedFrame& o) const {
    if (id != o.id) return id < o.id;
    if (extended != o.extended) return extended < o.extended;
    return bus < o.bus;
  }
};

// The only frames the node may ever transmit. Checked in front of every sink.
class AllowListedSink : public FrameSink {
 public:
  AllowListedSink(FrameSink* inner, std::set<AllowedFrame> allowed);
  bool send(const Frame& frame) override;  // false, and counted, for a frame not on the list
  std::string describe() const override;
  uint64_t refused() const { return refused_; }
  uint64_t sent() const { return sent_; }
  uint64_t failed() const { return failed_; }  // allowed, but the inner sink did not send
  const std::set<AllowedFrame>& allowed() const { return allowed_; }

 private:
  FrameSink* inner_;
  std::set<AllowedFrame> allowed_;
  uint64_t refused_ = 0, sent_ = 0, failed_ = 0;
};

// ACC_CONTROL payload with the Toyota checksum, through the generated codec. A non-finite or
// out-of-authority acceleration never reaches the payload: it is encoded as neutral.
Frame encodeAccControl(const AccControlCommand& command, uint8_t bus = 0);
// ACC_HUD (0x411) with the FCW bit; see README_vehicle_io.md for the other fields.
Frame encodeAccHud(bool fcw, uint8_t bus = 0);

// Everything the sender (nodelet or socketcan_bridge) is configured with; the defaults here are
// the only ones. Ranges in validate().
struct AccelSenderConfig {
  AccelGateConfig gate;
  double rate_hz = 30.0;          // ACC_CONTROL heartbeat (the deployment's 30 Hz); [10, 100]
  int bus = 0;                    // bus index of the frames sent and of the allow-list; [0, 15]
  std::string sink = "socketcan"; // socketcan | topic
  std::string iface = "can0";
  double reconnect_max_s = 0.5;   // sink back-off ceiling; (0, 10]
  // The transmit allow-list: 11-bit ids on `bus` (29-bit ids are never sent). ACC_CONTROL, and
  // ACC_HUD when the chime is on.
  std::vector<int> allowed_ids = {static_cast<int>(kAccControlId), static_cast<int>(kAccHudId)};
  bool fcw_chime = true;          // sound the cluster's FCW chime through ACC_HUD
  double fcw_repeat_s = 1.0;      // ACC_HUD repeated this often while a warning lasts; [0.1, 5]
  // The inputs on /diagnostics (TopicDiagnostic; the gate's own ages above decide what is sent).
  // accel_cmd: one per /car/state (SPEED, 50 Hz) from the controller; cruise: PCM_CRUISE, 33 Hz.
  // Rates (0, 1000] with min <= max, stamp ages (0, 60].
  middleway::TopicRate accel_cmd{40.0, 60.0, 0.2};
  middleway::TopicRate cruise{25.0, 40.0, 0.5};
  middleway::ParamCheck validate() const;
  std::set<AllowedFrame> allowList() const;
};

// Gate + encoder + allow-listed sink: call tick() at the fixed rate (30 Hz).
class AccelCommandSender {
 public:
  AccelCommandSender(const AccelSenderConfig& config, FrameSink* sink);
  AccelCommandGate& gate() { return gate_; }
  const AccelCommandGate& gate() const { return gate_; }
  AllowListedSink& allow_list() { return allow_list_; }
  const AllowListedSink& allow_list() const { return allow_list_; }

  struct Tick {
    GateDecision decision;
    bool sent = false;  // the frame went out
    Frame frame;        // valid when decision.transmit
    // ACC_HUD this tick: on a change of the warning, and every fcw_repeat_s while it lasts.
    bool hud = false;
    bool hud_sent = false;
    Frame hud_frame;
  };
  Tick tick(double now_s);
  uint64_t fcw_warnings() const { return fcw_warnings_; }  // rising edges of the warning

 private:
  AccelSenderConfig config_;
  AccelCommandGate gate_;
  AllowListedSink allow_list_;
  uint8_t bus_;
  bool fcw_on_ = false;
  double fcw_last_sent_s_ = 0.0;
  uint64_t fcw_warnings_ = 0;
};

}  // namespace can_to_ros
