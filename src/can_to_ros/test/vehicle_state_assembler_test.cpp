// VehicleStateAssembler: unit conversion at the edge, controls_allowed, no-lead, radar cycles,
// and that a frame failing length or checksum never changes a published value.
#include <gtest/gtest.h>

#include <cmath>

#include "can_to_ros/core/log_sources.h"
#include "can_to_ros/core/vehicle_state_assembler.h"

using namespace can_to_ros;
namespace t = can_to_ros::dbc::topics;

namespace {

template <class M>
Frame frameOf(const M& m, double stamp_s, uint8_t bus = 0) {
  Frame f;
  f.stamp_s = stamp_s;
  f.bus = bus;
  f.id = M::kId;
  f.dlc = M::kLength;
  m.encode(f.data.data());
  return f;
}

dbc::PcmCruise cruise(bool active, int state, bool gas_released) {
  dbc::PcmCruise c;
  c.cruise_active = active;
  c.cruise_state = static_cast<uint64_t>(state);
  c.gas_released = gas_released;
  return c;
}

}  // namespace

TEST(VehicleStateAssembler, SpeedInMetresPerSecondPublishedOnSpeed) {
  VehicleStateAssembler a;
  dbc::Speed s;
  s.speed = 90.0;  // km/h
  EXPECT_EQ(a.onFrame(frameOf(s, 10.0)), t::kVehicleState);
  EXPECT_NEAR(a.vehicleState().speed_mps, 25.0, 1e-9);
  EXPECT_DOUBLE_EQ(a.vehicleState().stamp_s, 10.0);
  dbc::WheelSpeeds w;
  w.wheel_speed_fl = 36.0;
  w.wheel_speed_rr = 72.0;
  EXPECT_EQ(a.onFrame(frameOf(w, 10.01)), 0u);  // feeds, does not publish
  EXPECT_NEAR(a.vehicleState().wheel_speed_fl_mps, 10.0, 1e-3);
  EXPECT_NEAR(a.vehicleState().wheel_speed_rr_mps, 20.0, 1e-3);
}

TEST(VehicleStateAssembler, BadFramesNeverChangeValues) {
  VehicleStateAssembler a;
  dbc::Speed s;
  s.speed = 50.0;
  a.onFrame(frameOf(s, 1.0));
  s.speed = 120.0;
  Frame bad = frameOf(s, 2.0);
  bad.data[7] ^= 0xFF;  // checksum
  EXPECT_EQ(a.onFrame(bad), 0u);
  Frame shorty = frameOf(s, 2.1);
  shorty.dlc = 7;
  EXPECT_EQ(a.onFrame(shorty), 0u);
  Frame unknown = frameOf(s, 2.2);
  unknown.id = 0x7E8;
  EXPECT_EQ(a.onFrame(unknown), 0u);
  EXPECT_NEAR(a.vehicleState().speed_mps, 50.0 / 3.6, 1e-9);
  EXPECT_DOUBLE_EQ(a.vehicleState().stamp_s, 1.0);
  EXPECT_EQ(a.counters().bad_checksum, 1u);
  EXPECT_EQ(a.counters().bad_length, 1u);
  EXPECT_EQ(a.counters().unknown_id, 1u);
  EXPECT_EQ(a.counters().decoded, 1u);
}

TEST(VehicleStateAssembler, ControlsAllowedNeedsEngagedStateGasAndBrake) {
  VehicleStateAssembler a;
  dbc::PcmCruise2 c2;
  c2.main_on = true;
  c2.set_speed = 100;  // km/h
  a.onFrame(frameOf(c2, 1.0));
  EXPECT_TRUE(a.cruiseState().main_on);
  EXPECT_NEAR(a.cruiseState().set_speed_mps, 27.7778, 1e-4);  // not truncated to an integer
  EXPECT_EQ(a.onFrame(frameOf(cruise(true, 8, true), 1.1)), t::kCruise);
  EXPECT_TRUE(a.cruiseState().controls_allowed);
  a.onFrame(frameOf(cruise(true, 7, true), 1.2));  // standstill state
  EXPECT_FALSE(a.cruiseState().controls_allowed);
  a.onFrame(frameOf(cruise(true, 8, false), 1.3));  // driver on the gas
  EXPECT_FALSE(a.cruiseState().controls_allowed);
  a.onFrame(frameOf(cruise(false, 8, true), 1.4));  // not active
  EXPECT_FALSE(a.cruiseState().controls_allowed);
  a.onFrame(frameOf(cruise(true, 9, true), 1.5));
  EXPECT_TRUE(a.cruiseState().controls_allowed);
  c2.brake_pressed = true;
  a.onFrame(frameOf(c2, 1.6));
  EXPECT_FALSE(a.cruiseState().controls_allowed);
  EXPECT_TRUE(a.vehicleState().brake_pressed);
}

TEST(VehicleStateAssembler, DriveModeFromGearPacket) {
  VehicleStateAssembler a;
  dbc::GearPacket g;
  a.onFrame(frameOf(g, 1.0));
  EXPECT_EQ(a.vehicleState().drive_mode, DriveMode::kNormal);
  g.sport_on = true;
  a.onFrame(frameOf(g, 2.0));
  EXPECT_EQ(a.vehicleState().drive_mode, DriveMode::kSport);
  g.sport_on = false;
  g.econ_on = true;
  a.onFrame(frameOf(g, 3.0));
  EXPECT_EQ(a.vehicleState().drive_mode, DriveMode::kEco);
}

TEST(VehicleStateAssembler, LeadDistance252MeansNoLead) {
  VehicleStateAssembler a;
  dbc::DsuCruise d;
  d.lead_distance = 252;
  EXPECT_EQ(a.onFrame(frameOf(d, 1.0)), t::kLead);
  EXPECT_FALSE(a.leadVehicle().valid);
  d.lead_distance = 40;
  d.rel_speed = -2.0;
  a.onFrame(frameOf(d, 2.0));
  EXPECT_TRUE(a.leadVehicle().valid);
  EXPECT_DOUBLE_EQ(a.leadVehicle().distance_m, 40.0);
  EXPECT_NEAR(a.leadVehicle().rel_speed_mps, -2.0, 0.0125);
}

TEST(VehicleStateAssembler, RadarCycleOfSixteenOnTheLastFrame) {
  VehicleStateAssembler a;
  auto sendCycle = [&](double t0, bool with_b15) {
    uint32_t published = 0;
    for (int i = 0; i < 16; ++i) {
      Frame f;
      f.bus = 1;
      f.stamp_s = t0 + i * 0.001;
      f.id = 0x180 + i;
      f.dlc = 8;
      dbc::TrackA0 ta;  // every TRACK_A_i has the same layout
      ta.long_dist = 10.0 + i;
      ta.lat_dist = i % 2 ? -1.0 : 1.0;
      ta.rel_speed = 0.5 * i;
      ta.valid = i < 4;
      ta.encode(f.data.data());
      f.data[7] = codec::toyotaChecksum(f.id, f.data.data(), 8);
      published |= a.onFrame(f);
    }
    for (int i = 0; i < (with_b15 ? 16 : 15); ++i) {
      Frame f;
      f.bus = 1;
      f.stamp_s = t0 + 0.02 + i * 0.001;
      f.id = 0x190 + i;
      f.dlc = 8;
      dbc::TrackB0 tb;
      tb.rel_accel = -1;
      tb.score = 50 + i;
      tb.encode(f.data.data());
      f.data[7] = codec::toyotaChecksum(f.id, f.data.data(), 8);
      published |= a.onFrame(f);
    }
    return published;
  };
  EXPECT_EQ(sendCycle(100.0, true), t::kRadarTracks);
  const RadarCycleData& c = a.radarCycle();
  EXPECT_DOUBLE_EQ(c.stamp_s, 100.015);  // the last TRACK_A frame
  EXPECT_EQ(c.received_a, 16);
  EXPECT_EQ(c.received_b, 16);
  EXPECT_TRUE(c.tracks[3].valid);
  EXPECT_FALSE(c.tracks[4].valid);
  EXPECT_NEAR(c.tracks[5].long_dist_m, 15.0, 0.02);
  EXPECT_NEAR(c.tracks[5].lat_dist_m, -1.0, 0.02);
  EXPECT_NEAR(c.tracks[5].rel_speed_mps, 2.5, 0.0125);
  EXPECT_DOUBLE_EQ(c.tracks[9].rel_accel_mps2, -1.0);
  EXPECT_DOUBLE_EQ(c.tracks[9].score, 59.0);
  // TRACK_B_15 lost: the next cycle's TRACK_A_0 closes the cycle (TRACK_B_15's fields NaN).
  EXPECT_EQ(sendCycle(100.05, false), 0u);
  EXPECT_EQ(sendCycle(100.10, true) & t::kRadarTracks, t::kRadarTracks);
  EXPECT_EQ(a.counters().radar_cycles, 3u);
  // Radar ids on the powertrain bus are not radar (0x191 is STEERING_LTA there).
  Frame lta;
  lta.bus = 0;
  lta.id = 0x191;
  lta.dlc = 8;
  EXPECT_EQ(a.onFrame(lta), 0u);
  EXPECT_EQ(a.counters().other_bus, 1u);
}

TEST(VehicleStateAssembler, LostLastFrameLeavesNaN) {
  VehicleStateAssembler a;
  for (int cycle = 0; cycle < 2; ++cycle) {
    for (int i = 0; i < 16; ++i) {
      Frame f;
      f.bus = 1;
      f.stamp_s = cycle + i * 0.001;
      f.id = 0x180 + i;
      f.dlc = 8;
      dbc::TrackA0().encode(f.data.data());
      f.data[7] = codec::toyotaChecksum(f.id, f.data.data(), 8);
      a.onFrame(f);
    }
  }
  EXPECT_EQ(a.counters().radar_cycles, 1u);
  EXPECT_TRUE(std::isnan(a.radarCycle().tracks[0].score));
  EXPECT_EQ(a.radarCycle().received_b, 0);
}

TEST(VehicleStateAssembler, SampleDriveAsScripted) {
  // data/sample_drive.candump (scripts/make_sample_drive.py): engaged at 12 s, brake at 45 s.
  LogFrameSource src(CAN_TO_ROS_SOURCE_DIR "/data/sample_drive.candump", LogFormat::kCandump);
  VehicleStateAssembler a;
  Frame f;
  bool allowed_at_20 = false, allowed_at_45_3 = true;
  double max_speed = 0;
  while (src.read(&f, 0) == ReadStatus::kFrame) {
    const uint32_t p = a.onFrame(f);
    const double t = f.stamp_s - 1700000000.0;
    if ((p & t::kCruise) && t > 20.0 && t < 20.1) allowed_at_20 = a.cruiseState().controls_allowed;
    if ((p & t::kCruise) && t > 45.3 && t < 45.4) allowed_at_45_3 = a.cruiseState().controls_allowed;
    if (p & t::kVehicleState) max_speed = std::max(max_speed, a.vehicleState().speed_mps);
  }
  EXPECT_TRUE(allowed_at_20);
  EXPECT_FALSE(allowed_at_45_3);
  EXPECT_NEAR(max_speed, 26.5, 0.1);
  EXPECT_EQ(a.counters().bad_checksum, 2u);
  EXPECT_EQ(a.counters().bad_length, 1u);
  EXPECT_EQ(a.counters().unknown_id, 60u);
  EXPECT_EQ(a.counters().radar_cycles, 1200u);
  EXPECT_EQ(src.counters().bad_lines, 0u);
}
