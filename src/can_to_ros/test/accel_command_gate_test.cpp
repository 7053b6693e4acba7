// The acceleration command's safety gate, the transmit allow-list and the ACC_CONTROL bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "can_to_ros/core/accel_command.h"

using namespace can_to_ros;

namespace {

struct RecordingSink : FrameSink {
  std::vector<Frame> frames;
  bool accept = true;
  bool send(const Frame& f) override {
    if (!accept) return false;
    frames.push_back(f);
    return true;
  }
  std::string describe() const override { return "recording"; }
};

int16_t accelRaw(const Frame& f) { return static_cast<int16_t>((f.data[0] << 8) | f.data[1]); }

bool toyotaChecksumOk(const Frame& f) {
  unsigned sum = f.dlc + (f.id & 0xFF) + (f.id >> 8);
  for (int i = 0; i + 1 < f.dlc; ++i) sum += f.data[i];
  return (sum & 0xFF) == f.data[f.dlc - 1];
}

// An engaged gate whose engagement hold is over at t = 10 s.
AccelCommandGate engagedGate(AccelGateConfig cfg = {}) {
  AccelCommandGate g(cfg);
  g.onCruiseState(8.5, true);
  g.onCruiseState(10.0, true);
  return g;
}

}  // namespace

TEST(AccelGate, NothingActionableWithoutCruiseState) {
  AccelCommandGate g;
  g.onCommand(1.0, 1.0);
  const GateDecision d = g.decide(1.0);
  EXPECT_TRUE(d.transmit);  // the heartbeat still goes out, neutral
  EXPECT_FALSE(d.command.actuate);
  EXPECT_EQ(d.command.accel_mps2, 0.0);
  EXPECT_EQ(d.reason, GateReason::kNoCruiseState);
  EXPECT_EQ(g.count(GateReason::kNoCruiseState), 1u);
}

TEST(AccelGate, NothingActionableWhenNotEngaged) {
  AccelCommandGate g;
  g.onCruiseState(1.0, false);
  g.onCommand(1.0, 1.5);
  const GateDecision d = g.decide(1.05);
  EXPECT_FALSE(d.command.actuate);
  EXPECT_EQ(d.command.accel_mps2, 0.0);
  EXPECT_EQ(d.reason, GateReason::kNotEngaged);
  EXPECT_DOUBLE_EQ(d.requested_mps2, 1.5);
}

TEST(AccelGate, ZeroForTheFirstSecondAfterEngagement) {
  AccelCommandGate g;
  g.onCruiseState(0.0, false);
  g.onCruiseState(5.0, true);  // engagement
  for (double t = 5.0; t < 5.99; t += 1.0 / 30.0) {
    g.onCommand(t, 1.0);
    g.onCruiseState(t, true);
    const GateDecision d = g.decide(t);
    EXPECT_EQ(d.reason, GateReason::kEngageHold) << t;
    EXPECT_TRUE(d.command.actuate);
    EXPECT_EQ(d.command.accel_mps2, 0.0);
  }
  g.onCommand(6.01, 1.0);
  g.onCruiseState(6.01, true);
  const GateDecision d = g.decide(6.01);
  EXPECT_EQ(d.reason, GateReason::kActive);
  EXPECT_DOUBLE_EQ(d.command.accel_mps2, 1.0);
  EXPECT_EQ(g.engagements(), 1u);
}

TEST(AccelGate, DisengageIsImmediateAndReengageHoldsAgain) {
  AccelCommandGate g = engagedGate();
  g.onCommand(10.0, 0.5);
  EXPECT_EQ(g.decide(10.0).reason, GateReason::kActive);
  g.onCruiseState(10.03, false);  // brake pressed
  g.onCommand(10.03, 0.5);
  const GateDecision off = g.decide(10.03);
  EXPECT_EQ(off.reason, GateReason::kNotEngaged);
  EXPECT_FALSE(off.command.actuate);
  g.onCruiseState(10.5, true);
  g.onCommand(10.5, 0.5);
  EXPECT_EQ(g.decide(10.5).reason, GateReason::kEngageHold);
  EXPECT_EQ(g.engagements(), 2u);
}

TEST(AccelGate, ClampsToVehicleLimits) {
  AccelCommandGate g = engagedGate();
  g.onCommand(10.0, 5.0);
  GateDecision d = g.decide(10.0);
  EXPECT_EQ(d.reason, GateReason::kActive);
  EXPECT_TRUE(d.clamped);
  EXPECT_DOUBLE_EQ(d.command.accel_mps2, 2.0);
  g.onCommand(10.0, -9.0);
  d = g.decide(10.0);
  EXPECT_DOUBLE_EQ(d.command.accel_mps2, -3.5);
  g.onCommand(10.0, -3.5);
  d = g.decide(10.0);
  EXPECT_FALSE(d.clamped);
  EXPECT_DOUBLE_EQ(d.command.accel_mps2, -3.5);
  EXPECT_EQ(g.clamped_count(), 2u);
}

TEST(AccelGate, StaleOrFutureCommandIsNotActedOn) {
  AccelCommandGate g = engagedGate();
  g.onCommand(9.81, 1.0);  // 0.19 s old at t = 10
  EXPECT_EQ(g.decide(10.0).reason, GateReason::kActive);
  g.onCommand(9.79, 1.0);  // 0.21 s old
  GateDecision d = g.decide(10.0);
  EXPECT_EQ(d.reason, GateReason::kCommandStale);
  EXPECT_FALSE(d.command.actuate);
  EXPECT_EQ(d.command.accel_mps2, 0.0);
  g.onCommand(10.5, 1.0);  // from the future: a clock problem, not a fresh command
  EXPECT_EQ(g.decide(10.0).reason, GateReason::kCommandStale);
  EXPECT_EQ(g.count(GateReason::kCommandStale), 2u);
}

TEST(AccelGate, ConfigurableMaxAge) {
  AccelGateConfig cfg;
  cfg.max_command_age_s = 0.5;
  AccelCommandGate g = engagedGate(cfg);
  g.onCommand(9.6, -1.0);
  EXPECT_EQ(g.decide(10.0).reason, GateReason::kActive);
}

TEST(AccelGate, NoCommandYet) {
  AccelCommandGate g = engagedGate();
  const GateDecision d = g.decide(10.0);
  EXPECT_EQ(d.reason, GateReason::kNoCommand);
  EXPECT_FALSE(d.command.actuate);
  EXPECT_TRUE(std::isnan(d.requested_mps2));
}

TEST(AccelGate, NanAndInfAreNotActedOnAndDoNotFallBackToOlderCommands) {
  AccelCommandGate g = engagedGate();
  g.onCommand(10.0, 1.0);
  EXPECT_EQ(g.decide(10.0).reason, GateReason::kActive);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    g.onCommand(10.0, bad);
    const GateDecision d = g.decide(10.0);
    EXPECT_EQ(d.reason, GateReason::kCommandNotFinite);
    EXPECT_FALSE(d.command.actuate);
    EXPECT_EQ(d.command.accel_mps2, 0.0);
  }
  g.onCommand(std::numeric_limits<double>::quiet_NaN(), 1.0);  // NaN stamp
  EXPECT_EQ(g.decide(10.0).reason, GateReason::kCommandNotFinite);
  EXPECT_EQ(g.count(GateReason::kCommandNotFinite), 4u);
}

TEST(AccelGate, StaleCruiseStateIsNotAllowed) {
  AccelCommandGate g = engagedGate();
  g.onCommand(10.6, 1.0);
  EXPECT_EQ(g.decide(10.6).reason, GateReason::kCruiseStateStale);  // last state 0.6 s old
}

TEST(AccelGate, ReadOnlyTransmitsNothing) {
  AccelSenderConfig cfg;
  cfg.gate.read_only = true;
  RecordingSink sink;
  AccelCommandSender sender(cfg, &sink);
  sender.gate().onCruiseState(8.0, true);
  for (int i = 0; i < 60; ++i) {
    const double t = 10.0 + i / 30.0;
    sender.gate().onCruiseState(t, true);
    sender.gate().onCommand(t, 1.0);
    const auto tick = sender.tick(t);
    EXPECT_FALSE(tick.decision.transmit);
    EXPECT_FALSE(tick.sent);
  }
  EXPECT_TRUE(sink.frames.empty());
  EXPECT_EQ(sender.gate().count(GateReason::kReadOnly), 60u);
}

TEST(AllowList, RefusesAndCountsIdsNotOnTheList) {
  RecordingSink sink;
  AllowListedSink allow(&sink, {kAccControlId});
  Frame f;
  f.dlc = 8;
  f.id = 0x2E4;  // STEERING_LKA: never ours to send
  EXPECT_FALSE(allow.send(f));
  f.id = 0x343;
  f.is_extended = false;
  EXPECT_TRUE(allow.send(f));
  f.is_error = true;  // an error frame is never transmitted, whatever its id
  EXPECT_FALSE(allow.send(f));
  EXPECT_EQ(allow.refused(), 2u);
  EXPECT_EQ(allow.sent(), 1u);
  ASSERT_EQ(sink.frames.size(), 1u);
  EXPECT_EQ(sink.frames[0].id, 0x343u);
  sink.accept = false;
  f.is_error = false;
  EXPECT_FALSE(allow.send(f));
  EXPECT_EQ(allow.failed(), 1u);
}

TEST(AllowList, IsConfiguration) {
  RecordingSink sink;
  AllowListedSink allow(&sink, {0x343, 0x2E4});
  Frame f;
  f.id = 0x2E4;
  EXPECT_TRUE(allow.send(f));
  AllowListedSink none(&sink, {});
  f.id = 0x343;
  EXPECT_FALSE(none.send(f));
}

TEST(AccControlEncoding, ActiveCommandBytesAndChecksum) {
  AccControlCommand c;
  c.accel_mps2 = -1.0;
  c.actuate = true;
  const Frame f = encodeAccControl(c);
  EXPECT_EQ(f.id, 0x343u);
  EXPECT_EQ(f.dlc, 8);
  // raw -1000 = 0xFC18; 0x63 = ALLOW_LONG_PRESS 3 | MINI_CAR | ACC_TYPE 1;
  // 0xC0 = PERMIT_BRAKING | RELEASE_STANDSTILL; checksum (8+0x43+0x03+sum) & 0xFF = 0x85.
  const std::vector<uint8_t> want = {0xFC, 0x18, 0x63, 0xC0, 0x00, 0x00, 0x00, 0x85};
  EXPECT_EQ(std::vector<uint8_t>(f.data.begin(), f.data.begin() + 8), want);
  EXPECT_TRUE(toyotaChecksumOk(f));
}

TEST(AccControlEncoding, NeutralFrame) {
  const Frame f = encodeAccControl(AccControlCommand{});
  const std::vector<uint8_t> want = {0x00, 0x00, 0x43, 0x00, 0x00, 0x00, 0x00, 0x91};
  EXPECT_EQ(std::vector<uint8_t>(f.data.begin(), f.data.begin() + 8), want);
}

TEST(AccControlEncoding, ScaleRoundsToMilli) {
  for (double a : {2.0, -3.5, 0.001, -0.0016, 1.2344, -2.7183}) {
    AccControlCommand c;
    c.accel_mps2 = a;
    c.actuate = true;
    const Frame f = encodeAccControl(c);
    EXPECT_EQ(accelRaw(f), std::lround(a / 0.001)) << a;
    EXPECT_TRUE(toyotaChecksumOk(f));
  }
}

TEST(AccelSender, EveryTickSendsOneAllowListedFrame) {
  RecordingSink sink;
  AccelCommandSender sender(AccelSenderConfig{}, &sink);
  sender.gate().onCruiseState(0.0, false);
  int active = 0;
  for (int i = 0; i < 90; ++i) {  // 3 s at 30 Hz: disengaged 1 s, then engaged
    const double t = i / 30.0;
    sender.gate().onCruiseState(t, t >= 1.0);
    sender.gate().onCommand(t, 3.0);
    const auto tick = sender.tick(t);
    EXPECT_TRUE(tick.sent);
    if (tick.decision.reason == GateReason::kActive) {
      ++active;
      EXPECT_EQ(accelRaw(tick.frame), 2000);  // clamped to +2.0
    } else {
      EXPECT_EQ(accelRaw(tick.frame), 0);
    }
  }
  EXPECT_EQ(sink.frames.size(), 90u);
  EXPECT_GE(active, 29);
  EXPECT_LE(active, 31);
  for (const Frame& f : sink.frames) {
    EXPECT_EQ(f.id, 0x343u);
    EXPECT_TRUE(toyotaChecksumOk(f));
  }
}

// ---------------------------------------------------------------- configuration and NaN

TEST(AccelConfig, DefaultsAreValid) {
  EXPECT_TRUE(AccelSenderConfig{}.validate().ok()) << AccelSenderConfig{}.validate().message();
}

TEST(AccelConfig, EveryNumericFieldRefusesNanInfAndOutOfRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Field {
    const char* name;
    double AccelSenderConfig::*plain;
    double AccelGateConfig::*gate;
    double negative, out_of_range;
  };
  const std::vector<Field> fields = {
      {"min_accel_mps2", nullptr, &AccelGateConfig::min_accel_mps2, -3.6, 0.5},
      {"max_accel_mps2", nullptr, &AccelGateConfig::max_accel_mps2, -0.1, 2.1},
      {"max_command_age_s", nullptr, &AccelGateConfig::max_command_age_s, -0.1, 1.5},
      {"max_cruise_age_s", nullptr, &AccelGateConfig::max_cruise_age_s, -0.1, 1.5},
      {"engage_hold_s", nullptr, &AccelGateConfig::engage_hold_s, -0.5, 6.0},
      {"rate_hz", &AccelSenderConfig::rate_hz, nullptr, -30.0, 1000.0},
      {"reconnect_max_s", &AccelSenderConfig::reconnect_max_s, nullptr, -0.5, 11.0},
      {"fcw_repeat_s", &AccelSenderConfig::fcw_repeat_s, nullptr, -1.0, 10.0},
  };
  for (const Field& f : fields) {
    for (double v : {nan, inf, -inf, f.negative, f.out_of_range}) {
      AccelSenderConfig c;
      if (f.plain) c.*(f.plain) = v;
      else c.gate.*(f.gate) = v;
      const auto check = c.validate();
      EXPECT_FALSE(check.ok()) << f.name << " = " << v;
      EXPECT_NE(check.message().find(std::string("'") + f.name + "'"), std::string::npos) << check.message();
    }
  }
  AccelSenderConfig c;
  c.bus = 16;
  EXPECT_FALSE(c.validate().ok());
  c.bus = -1;
  EXPECT_FALSE(c.validate().ok());
  c = AccelSenderConfig{};
  c.allowed_ids = {835, 0x800};  // not an 11-bit id
  EXPECT_FALSE(c.validate().ok());
  c.allowed_ids = {0x411};  // without ACC_CONTROL the sender could send nothing useful
  EXPECT_FALSE(c.validate().ok());
  c.allowed_ids = {835};  // the chime is on, its id must be allowed
  EXPECT_FALSE(c.validate().ok());
  c.fcw_chime = false;
  EXPECT_TRUE(c.validate().ok());
}

TEST(AccelGate, ClampIsNanProof) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(clampAccel_mps2(-9.0, nan, 2.0), -3.5);  // the issue's -9.0 on 0x343
  EXPECT_EQ(clampAccel_mps2(9.0, -3.5, nan), 2.0);
  EXPECT_EQ(clampAccel_mps2(nan, -3.5, 2.0), 0.0);
  EXPECT_EQ(clampAccel_mps2(-9.0, -10.0, 10.0), -3.5);  // limits wider than the car's: the car's
  EXPECT_EQ(clampAccel_mps2(1.0, -1.0, 0.5), 0.5);
  EXPECT_EQ(clampAccel_mps2(-0.7, -1.0, 0.5), -0.7);
  // An unvalidated gate with NaN limits still never sends more than the car's authority.
  for (double bad : {nan, -9.0}) {
    AccelGateConfig cfg;
    cfg.min_accel_mps2 = bad;
    cfg.max_accel_mps2 = nan;
    cfg.engage_hold_s = 1.0;
    AccelCommandGate g = engagedGate(cfg);
    g.onCommand(10.0, -9.0);
    GateDecision d = g.decide(10.0);
    ASSERT_EQ(d.reason, GateReason::kActive);
    EXPECT_EQ(d.command.accel_mps2, -3.5);
    g.onCommand(10.0, 9.0);
    d = g.decide(10.0);
    EXPECT_EQ(d.command.accel_mps2, 2.0);
  }
}

TEST(AccelGate, NanEngageHoldHoldsInsteadOfSkipping) {
  AccelGateConfig cfg;
  cfg.engage_hold_s = std::numeric_limits<double>::quiet_NaN();
  AccelCommandGate g(cfg);
  g.onCruiseState(10.0, true);
  g.onCruiseState(20.0, true);
  g.onCommand(20.0, 1.0);
  EXPECT_EQ(g.decide(20.0).reason, GateReason::kEngageHold);
}

TEST(AccControlEncoding, OutOfAuthorityOrNanGoesOutNeutral) {
  for (double a : {std::numeric_limits<double>::quiet_NaN(), -9.0, 9.0}) {
    AccControlCommand c;
    c.accel_mps2 = a;
    c.actuate = true;
    const Frame f = encodeAccControl(c);
    const std::vector<uint8_t> neutral = {0x00, 0x00, 0x43, 0x00, 0x00, 0x00, 0x00, 0x91};
    EXPECT_EQ(std::vector<uint8_t>(f.data.begin(), f.data.begin() + 8), neutral) << a;
  }
}

TEST(AllowList, ChecksExtendedFlagAndBus) {
  RecordingSink sink;
  AllowListedSink allow(&sink, {AllowedFrame(0x343, false, 0)});
  Frame f;
  f.dlc = 8;
  f.id = 0x343;
  EXPECT_TRUE(allow.send(f));
  f.is_extended = true;  // 29-bit 0x343 is another frame
  EXPECT_FALSE(allow.send(f));
  f.is_extended = false;
  f.bus = 1;  // the radar bus
  EXPECT_FALSE(allow.send(f));
  EXPECT_EQ(allow.refused(), 2u);
  EXPECT_EQ(sink.frames.size(), 1u);
}

// ---------------------------------------------------------------- FCW chime (ACC_HUD 0x411)

// Expected bytes by hand from strym's toyota_rav4_2019.dbc (big-endian signals): FCW 4|1 ->
// byte 0 bit 4; SET_ME_X20 15|8 -> byte 1; SET_ME_X10 39|8 -> byte 4; SET_ME_X80 55|8 -> byte 6.
// cantools agrees: db.get_message_by_name('ACC_HUD').encode({'FCW': 1, 'SET_ME_X20': 0x20,
// 'SET_ME_X10': 0x10, 'SET_ME_X80': 0x80}, strict=False).hex() == '1020000010008000'.
TEST(AccHudEncoding, FcwBitAndConstants) {
  const Frame on = encodeAccHud(true);
  EXPECT_EQ(on.id, 0x411u);
  EXPECT_FALSE(on.is_extended);
  EXPECT_EQ(on.dlc, 8);
  const std::vector<uint8_t> want_on = {0x10, 0x20, 0x00, 0x00, 0x10, 0x00, 0x80, 0x00};
  EXPECT_EQ(std::vector<uint8_t>(on.data.begin(), on.data.begin() + 8), want_on);
  const Frame off = encodeAccHud(false);
  const std::vector<uint8_t> want_off = {0x00, 0x20, 0x00, 0x00, 0x10, 0x00, 0x80, 0x00};
  EXPECT_EQ(std::vector<uint8_t>(off.data.begin(), off.data.begin() + 8), want_off);
}

// The chime follows the gate: sounded only while the command is acted on, repeated every
// fcw_repeat_s, cleared once when the warning ends or the gate stops acting on commands.
TEST(AccelSender, FcwChimeThroughTheGates) {
  RecordingSink sink;
  AccelSenderConfig cfg;
  AccelCommandSender sender(cfg, &sink);
  auto hud = [&]() {
    std::vector<Frame> v;
    for (const Frame& f : sink.frames)
      if (f.id == 0x411) v.push_back(f);
    return v;
  };
  sender.gate().onCruiseState(0.0, true);
  double t = 0.0;
  auto run = [&](double until_s, bool fcw, bool fresh = true) {
    for (; t < until_s - 1e-9; t += 1.0 / 30.0) {
      sender.gate().onCruiseState(t, true);
      if (fresh) sender.gate().onCommand(t, -3.0, fcw);
      sender.tick(t);
    }
  };
  run(0.9, true);  // engage hold: the command (and its warning) is not acted on yet
  EXPECT_TRUE(hud().empty());
  run(2.0, false);
  EXPECT_TRUE(hud().empty());  // no warning, no ACC_HUD at all
  run(4.5, true);              // a 2.5 s warning: on at 2.0, repeated at ~3.0 and ~4.0
  std::vector<Frame> h = hud();
  ASSERT_EQ(h.size(), 3u);
  for (const Frame& f : h) EXPECT_EQ(f.data[0], 0x10);
  EXPECT_NEAR(h[0].stamp_s, 2.0, 0.04);
  EXPECT_NEAR(h[1].stamp_s, 3.0, 0.04);
  run(5.0, false);  // the warning ends: one clearing frame
  h = hud();
  ASSERT_EQ(h.size(), 4u);
  EXPECT_EQ(h[3].data[0], 0x00);
  EXPECT_NEAR(h[3].stamp_s, 4.5, 0.04);
  run(5.5, true);  // a new warning, then the controller goes silent: stale -> cleared
  const double silent_from = t;
  run(7.0, true, /*fresh=*/false);
  h = hud();
  ASSERT_EQ(h.size(), 6u);
  EXPECT_EQ(h[4].data[0], 0x10);
  EXPECT_EQ(h[5].data[0], 0x00);
  EXPECT_GT(h[5].stamp_s, silent_from + cfg.gate.max_command_age_s - 0.04);
  EXPECT_LT(h[5].stamp_s, silent_from + cfg.gate.max_command_age_s + 0.1);
  EXPECT_EQ(sender.fcw_warnings(), 2u);
  EXPECT_EQ(sender.allow_list().refused(), 0u);

  // Read-only: nothing, warning or not.
  RecordingSink ro_sink;
  AccelSenderConfig ro = cfg;
  ro.gate.read_only = true;
  AccelCommandSender ro_sender(ro, &ro_sink);
  for (double u = 0; u < 3.0; u += 1.0 / 30.0) {
    ro_sender.gate().onCruiseState(u, true);
    ro_sender.gate().onCommand(u, -3.0, true);
    ro_sender.tick(u);
  }
  EXPECT_TRUE(ro_sink.frames.empty());
}

TEST(AccelSender, FcwChimeNeedsItsIdOnTheAllowList) {
  RecordingSink sink;
  AccelSenderConfig cfg;
  cfg.allowed_ids = {835};  // validate() refuses this; the allow-list still stops the frame
  AccelCommandSender sender(cfg, &sink);
  sender.gate().onCruiseState(0.0, true);
  for (double t = 0; t < 2.0; t += 1.0 / 30.0) {
    sender.gate().onCruiseState(t, true);
    sender.gate().onCommand(t, -3.0, true);
    sender.tick(t);
  }
  for (const Frame& f : sink.frames) EXPECT_EQ(f.id, 0x343u);
  EXPECT_GE(sender.allow_list().refused(), 1u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
