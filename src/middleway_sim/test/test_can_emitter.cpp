#include <gtest/gtest.h>

#include <map>

#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/core/vehicle_state_assembler.h"
#include "middleway_sim/core/can_emitter.h"
#include "middleway_sim/core/units.h"

using namespace middleway_sim;
namespace dbc = can_to_ros::dbc;

namespace {
std::vector<can_to_ros::Frame> run(CanEmitter* e, const CarCanState& s, double seconds) {
  std::vector<can_to_ros::Frame> all;
  for (int i = 1; i <= int(seconds / 0.01 + 0.5); ++i) {
    auto f = e->frames_due(i * 0.01, s);
    all.insert(all.end(), f.begin(), f.end());
  }
  return all;
}
CarCanState cruising() {
  CarCanState s;
  s.speed_mps = 25.0;
  s.accel_mps2 = -0.5;
  s.cruise_active = true;
  s.cruise_state = 8;
  s.set_speed_mps = mph_to_mps(70);
  s.drive_mode = DriveMode::kSport;
  s.lead = {true, 42.0, -1.5, 3};
  s.tracks[0] = {true, true, 42.0, 0.0, -1.5, 0.0, 100.0, 3};
  s.tracks[5] = {true, false, 60.0, 3.66, 2.0, 0.0, 100.0, 4};
  return s;
}
}  // namespace

TEST(CanEmitter, EachMessageAtItsRate) {
  CanEmitter e;
  const auto frames = run(&e, cruising(), 10.0);
  std::map<uint32_t, int> n;
  for (const auto& f : frames) n[f.id]++;
  EXPECT_NEAR(n[0xB4], 500, 2);
  EXPECT_NEAR(n[0xAA], 800, 2);
  EXPECT_NEAR(n[0x1D2], 330, 2);
  EXPECT_NEAR(n[0x1D3], 330, 2);
  EXPECT_NEAR(n[0x3BC], 10, 1);
  EXPECT_NEAR(n[0x365], 50, 1);
  for (uint32_t i = 0; i < 16; ++i) {
    EXPECT_NEAR(n[0x180 + i], 200, 1);
    EXPECT_NEAR(n[0x190 + i], 200, 1);
  }
  for (size_t i = 1; i < frames.size(); ++i) ASSERT_LE(frames[i - 1].stamp_s, frames[i].stamp_s);
}

TEST(CanEmitter, FramesDecodeWithValidChecksumsToTheState) {
  CanEmitter e;
  const auto frames = run(&e, cruising(), 0.5);
  int checked = 0;
  for (const auto& f : frames) {
    auto st = dbc::dispatch(f.id, f.is_extended, f.data.data(), f.dlc, [&](const auto& m) {
      using M = std::decay_t<decltype(m)>;
      if constexpr (std::is_same_v<M, dbc::Speed>) { EXPECT_NEAR(m.speed, 90.0, 0.01); ++checked; }
      if constexpr (std::is_same_v<M, dbc::PcmCruise>) {
        EXPECT_TRUE(m.cruise_active);
        EXPECT_EQ(m.cruise_state, 8u);
        EXPECT_NEAR(m.accel_net, -0.5, 0.001);
        ++checked;
      }
      if constexpr (std::is_same_v<M, dbc::PcmCruise2>) { EXPECT_EQ(m.set_speed, 113u); ++checked; }
      if constexpr (std::is_same_v<M, dbc::GearPacket>) { EXPECT_TRUE(m.sport_on); EXPECT_FALSE(m.econ_on); ++checked; }
      if constexpr (std::is_same_v<M, dbc::DsuCruise>) { EXPECT_EQ(m.lead_distance, 42u); ++checked; }
      if constexpr (std::is_same_v<M, dbc::TrackA0>) { EXPECT_NEAR(m.long_dist, 42.0, 0.04); EXPECT_TRUE(m.valid); ++checked; }
      if constexpr (std::is_same_v<M, dbc::TrackA5>) { EXPECT_NEAR(m.lat_dist, 3.66, 0.04); ++checked; }
      if constexpr (std::is_same_v<M, dbc::TrackA1>) { EXPECT_FALSE(m.valid); ++checked; }
    });
    ASSERT_EQ(st, can_to_ros::codec::DecodeStatus::kOk) << std::hex << f.id;
  }
  EXPECT_GT(checked, 50);
}

TEST(CanEmitter, RadarCounterRollsOverAndNoLeadIs252) {
  CanEmitter e;
  CarCanState s = cruising();
  s.lead = LeadSim{};
  const auto frames = run(&e, s, 13.0);  // 260 radar cycles
  std::vector<uint64_t> counters;
  for (const auto& f : frames) {
    if (f.id == 0x180) {
      dbc::TrackA0 m;
      ASSERT_EQ(dbc::TrackA0::decode(f.data.data(), f.dlc, &m), can_to_ros::codec::DecodeStatus::kOk);
      counters.push_back(m.counter);
    }
    if (f.id == 0x365) {
      dbc::DsuCruise m;
      dbc::DsuCruise::decode(f.data.data(), f.dlc, &m);
      EXPECT_EQ(m.lead_distance, 252u);
    }
  }
  ASSERT_GT(counters.size(), 256u);
  for (size_t i = 1; i < counters.size(); ++i) EXPECT_EQ(counters[i], (counters[i - 1] + 1) % 256);
}

TEST(CanEmitter, RadarDropoutSilencesTheRadarAndItsLeadOnly) {
  CanEmitter e;
  CarCanState s = cruising();
  s.radar_on = false;
  int radar = 0, speed = 0;
  for (const auto& f : run(&e, s, 1.0)) {
    radar += (f.id >= 0x180 && f.id < 0x1A0) || f.id == 0x365;
    speed += f.id == 0xB4;
  }
  EXPECT_EQ(radar, 0);
  EXPECT_GT(speed, 40);
}

TEST(CanEmitter, TheProjectsAssemblerReadsTheBusBack) {
  CanEmitter e;
  can_to_ros::VehicleStateAssembler as;
  for (const auto& f : run(&e, cruising(), 1.0)) as.onFrame(f);
  EXPECT_EQ(as.counters().bad_checksum, 0u);
  EXPECT_GE(as.counters().radar_cycles, 18u);
}

TEST(AccControl, DecodesTheStacksCommandAndRejectsBadChecksums) {
  dbc::AccControl cmd;
  cmd.accel_cmd = -1.25;
  cmd.permit_braking = true;
  can_to_ros::Frame f;
  f.id = cmd.kId;
  f.dlc = cmd.kLength;
  ASSERT_TRUE(cmd.encode(f.data.data()));
  const AccCommand c = decode_acc_control(f);
  EXPECT_TRUE(c.ok);
  EXPECT_NEAR(c.accel_mps2, -1.25, 1e-9);
  f.data[7] ^= 0xFF;
  EXPECT_FALSE(decode_acc_control(f).ok);
  EXPECT_STREQ(decode_acc_control(f).error, "bad checksum");
}
