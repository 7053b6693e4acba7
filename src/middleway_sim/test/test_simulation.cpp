#include <gtest/gtest.h>

#include "can_to_ros/dbc/codec.h"
#include "middleway_sim/core/drive_summary.h"
#include "middleway_sim/core/simulation.h"
#include "middleway_sim/core/units.h"

using namespace middleway_sim;
namespace dbc = can_to_ros::dbc;

namespace {
const std::string kData = MW_SIM_TEST_DATA;
const std::string kCorridorData = GPS2VSL_DATA_DIR;  // gps2vsl's corridor tables

can_to_ros::Frame acc(double accel) {
  dbc::AccControl c;
  c.accel_cmd = accel;
  c.permit_braking = true;
  can_to_ros::Frame f;
  f.id = c.kId;
  f.dlc = c.kLength;
  c.encode(f.data.data());
  return f;
}

SimConfig quiet(double start_mm = 61.9) {
  SimConfig c;
  c.start_mm = start_mm;
  c.end_mm = 58.1;
  c.traffic = false;
  c.radar.dropout_probability = 0;
  c.initial_speed_mps = 20.0;
  return c;
}
}  // namespace

TEST(Simulation, DriverScriptEngagesAndTheCarFollowsAccControl) {
  SimConfig c = quiet();
  c.driver = parse_driver_script("1:mode=eco,1:set=70,2:engage");
  const auto line = MileMarkerLine::from_csv_file(kCorridorData + "/mm_locations.csv");
  Simulation sim(c, nullptr, nullptr, &line, {}, {});
  bool saw_engaged_frame = false;
  double v_at_3 = 0;
  while (sim.t_s() < 6.0) {
    if (sim.t_s() > 3.0 && int(sim.t_s() * 100) % 3 == 0) sim.on_can_frame(acc(-1.0));  // ~33 Hz
    auto out = sim.step();
    if (std::abs(sim.t_s() - 3.0) < 0.005) v_at_3 = out.truth.ego_speed_mps;
    for (const auto& f : out.frames) {
      if (f.id == dbc::PcmCruise::kId) {
        dbc::PcmCruise m;
        ASSERT_EQ(dbc::PcmCruise::decode(f.data.data(), f.dlc, &m), can_to_ros::codec::DecodeStatus::kOk);
        EXPECT_EQ(m.cruise_active, f.stamp_s >= 2.0) << f.stamp_s;
        saw_engaged_frame |= m.cruise_active;
      }
    }
  }
  EXPECT_TRUE(saw_engaged_frame);
  EXPECT_EQ(sim.can_state().drive_mode, DriveMode::kEco);
  EXPECT_NEAR(sim.can_state().set_speed_mps, mph_to_mps(70), 1e-9);
  // 3 s at -1 m/s^2 minus the actuator lag, plus a little drag.
  EXPECT_NEAR(v_at_3 - sim.ego().speed_mps(), 3.0 - 0.4, 0.3);
  EXPECT_GT(sim.commands(), 80u);
  EXPECT_EQ(sim.bad_commands(), 0u);
}

TEST(Simulation, WithoutFreshCommandsTheCarDoesNotFollowAStaleOne) {
  SimConfig c = quiet();
  c.dynamics.rolling_drag_mps2 = c.dynamics.aero_drag_per_m = 0;
  c.driver = parse_driver_script("0:engage");
  Simulation sim(c, nullptr, nullptr, nullptr, {}, {});
  sim.on_can_frame(acc(-2.0));
  StepOutput out;
  while (sim.t_s() < 3.0) out = sim.step();
  EXPECT_FALSE(out.truth.command_fresh);
  EXPECT_EQ(out.truth.accel_request_mps2, 0.0);
  EXPECT_GT(sim.ego().speed_mps(), 20.0 - 2.0 * 0.6);  // only the first half second braked
}

TEST(Simulation, GpsFollowsTheRoadAndGoesQuietDuringLoss) {
  SimConfig c = quiet();
  c.events = parse_events("gps_loss@2-4");
  const auto line = MileMarkerLine::from_csv_file(kCorridorData + "/mm_locations.csv");
  Simulation sim(c, nullptr, nullptr, &line, {}, {});
  int fixes = 0, valid = 0;
  while (sim.t_s() < 6.0) {
    auto out = sim.step();
    if (!out.gps) continue;
    ++fixes;
    if (out.gps->valid) {
      ++valid;
      const auto expect = line.position(out.truth.ego_mile_marker);
      EXPECT_NEAR(out.gps->position.latitude_deg, expect.lat_deg, 1e-9);
      EXPECT_GT(out.gps->course_deg, 270.0);
    } else {
      EXPECT_GE(out.gps->t_s, 2.0 - 1e-6);
      EXPECT_LT(out.gps->t_s, 4.0 + 0.011);
    }
  }
  EXPECT_NEAR(fixes, 60, 1);
  EXPECT_NEAR(valid, 40, 2);
}

TEST(Simulation, CoastingIntoABrakingLeaderIsACollision) {
  SimConfig c = quiet();
  c.traffic_params.scripted_leader_gap_m = 30.0;
  c.driver = parse_driver_script("0:engage");  // engaged, but nobody commands: no braking
  const auto leader = LeaderProfile::parse("time_s,speed_mps\n0,20\n2,20\n4,0\n30,0\n", "brake.csv");
  Simulation sim(c, nullptr, &leader, nullptr, {}, {});
  DriveSummary summary(0.0);  // the paper rule is not under test here
  StepOutput out;
  bool was = false;
  while (sim.t_s() < 15.0) {
    out = sim.step();
    summary.add_truth(out.truth.t_s, c.dt_s, out.truth.cruise_engaged, out.truth.ego_speed_mps,
                      out.truth.ego_accel_mps2, out.truth.lead_present, out.truth.gap_m,
                      out.truth.collision && !was, out.truth.posted_limit_mph);
    was = out.truth.collision;
  }
  EXPECT_EQ(out.truth.collisions, 1u);
  EXPECT_EQ(summary.to_json()["collisions"], 1);
  EXPECT_LT(summary.to_json()["min_gap_m"].get<double>(), 0.0);
}

TEST(Simulation, ManualDriverFollowsTheLeaderSafely) {
  SimConfig c = quiet();
  c.traffic_params.scripted_leader_gap_m = 30.0;
  const auto leader = LeaderProfile::parse("time_s,speed_mps\n0,20\n2,20\n6,0\n20,0\n25,15\n60,15\n", "l.csv");
  Simulation sim(c, nullptr, &leader, nullptr, {}, {});
  double min_gap = 1e9;
  while (sim.t_s() < 60.0) min_gap = std::min(min_gap, sim.step().truth.gap_m);
  EXPECT_GT(min_gap, 1.0);
  EXPECT_NEAR(sim.ego().speed_mps(), 15.0, 1.0);
}

TEST(Simulation, RadarDropoutSilencesTracksAndTheLead) {
  SimConfig c = quiet();
  c.events = parse_events("radar_dropout@1-2");
  const auto leader = LeaderProfile::parse("time_s,speed_mps\n0,20\n10,20\n", "l.csv");
  Simulation sim(c, nullptr, &leader, nullptr, {}, {});
  int in = 0, out_of = 0;
  while (sim.t_s() < 3.0) {
    for (const auto& f : sim.step().frames) {
      if (f.id != 0x180 && f.id != 0x365) continue;
      (f.stamp_s >= 1.0 && f.stamp_s < 2.0 ? in : out_of)++;
    }
  }
  EXPECT_EQ(in, 0);
  EXPECT_GE(out_of, 38 + 8);
}

TEST(Simulation, BusErrorsAddUndecodableSpeedFramesOnlyInTheirWindow) {
  namespace dbc = can_to_ros::dbc;
  SimConfig c = quiet();
  c.events = parse_events("bus_errors@1-2");
  Simulation sim(c, nullptr, nullptr, nullptr, {}, {});
  int bad_checksum = 0, bad_length = 0, outside = 0, good_speed_in_window = 0;
  while (sim.t_s() < 3.0) {
    const StepOutput out = sim.step();
    for (const auto& f : out.bus_error_frames) {
      if (!(f.stamp_s >= 1.0 && f.stamp_s < 2.0)) ++outside;
      EXPECT_EQ(f.id, 0xB4u);
      EXPECT_EQ(f.bus, 0);
      dbc::Speed s;
      const auto st = dbc::Speed::decode(f.data.data(), f.dlc, &s);
      if (st == can_to_ros::codec::DecodeStatus::kBadChecksum) ++bad_checksum;
      else if (st == can_to_ros::codec::DecodeStatus::kBadLength) ++bad_length;
      else ADD_FAILURE() << "a bus-error frame decoded: status " << static_cast<int>(st);
    }
    for (const auto& f : out.frames) {  // the real SPEED frames go on, intact
      dbc::Speed s;
      if (f.id == 0xB4 && f.stamp_s >= 1.0 && f.stamp_s < 2.0 &&
          dbc::Speed::decode(f.data.data(), f.dlc, &s) == can_to_ros::codec::DecodeStatus::kOk)
        ++good_speed_in_window;
    }
  }
  EXPECT_EQ(outside, 0);
  // SPEED is 50 Hz: one second of the event is 50 corrupted copies, half of each kind
  EXPECT_EQ(bad_checksum + bad_length, 50);
  EXPECT_EQ(bad_checksum, 25);
  EXPECT_EQ(bad_length, 25);
  EXPECT_EQ(good_speed_in_window, 50);
  EXPECT_EQ(sim.bus_error_frames(), 50u);
}

TEST(Simulation, PostedLimitIsTheScheduleAtTheGantryTheEgoIsUnder) {
  SimConfig c = quiet(61.0);
  const std::vector<Gantry> g = {{7, 60.9}, {8, 60.4}};
  const std::vector<VslChange> s = {{0, 7, 60}, {0, 8, 45}, {20, 8, 40}};
  Simulation sim(c, nullptr, nullptr, nullptr, g, s);
  StepOutput out = sim.step();
  EXPECT_EQ(out.truth.gantry_id, 7);  // 0.1 mile before gantry 7
  EXPECT_EQ(out.truth.posted_limit_mph, 60);
  while (out.truth.ego_mile_marker > 60.5) out = sim.step();
  EXPECT_EQ(out.truth.gantry_id, 8);  // within 0.15 mile of gantry 8
  EXPECT_EQ(out.truth.posted_limit_mph, sim.t_s() >= 20 ? 40 : 45);
}

TEST(Simulation, ScriptsAndEventsRejectNonsense) {
  EXPECT_THROW(parse_driver_script("5:fly"), std::invalid_argument);
  EXPECT_THROW(parse_driver_script("x:engage"), std::invalid_argument);
  EXPECT_THROW(parse_driver_script("1:set=200"), std::invalid_argument);
  EXPECT_THROW(parse_driver_script("1:mode=turbo"), std::invalid_argument);
  EXPECT_THROW(parse_events("gps_loss@5"), std::invalid_argument);
  EXPECT_THROW(parse_events("gps_loss@5-3"), std::invalid_argument);
  EXPECT_THROW(parse_events("meteor@1-2"), std::invalid_argument);
  EXPECT_THROW(parse_events("bus_errors@5"), std::invalid_argument);
  const auto e = parse_events("cut_in@12:20,feed_outage@30-60");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].value, 20.0);
  EXPECT_EQ(e[1].end_s, 60.0);
}

