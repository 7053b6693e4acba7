// Latency benchmark: feeds the pipeline at the car's message rates and reports, per cycle,
//   pipeline: a VehicleState reaching the selector -> the AccelCommand published by the
//             controller (measured inside the pipeline, MiddlewayState.pipeline_latency_s)
//   round trip: this node publishing the VehicleState -> this node receiving the AccelCommand
//             (adds the two TCP hops between this process and the pipeline)
// as p50 / p99 / max. Wall time (run without use_sim_time). Started by
// benchmark/run_latency_benchmark.sh against the manager and against separate processes.
#include <algorithm>
#include <cstdio>
#include <mutex>
#include <vector>

#include <can_to_ros/AccelCommand.h>
#include <can_to_ros/CruiseState.h>
#include <can_to_ros/LeadVehicle.h>
#include <can_to_ros/RadarTracks.h>
#include <can_to_ros/VehicleState.h>
#include <gps2vsl/VslState.h>
#include <ros/ros.h>

#include "middleway_controller/MiddlewayState.h"

namespace {
std::mutex g_mutex;
std::vector<double> g_pipeline_s, g_round_trip_s;
bool g_recording = false;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "middleway_latency_benchmark");
  ros::NodeHandle nh, pnh("~");
  const double duration_s = pnh.param("duration_s", 30.0);
  const double warmup_s = pnh.param("warmup_s", 3.0);
  const std::string label = pnh.param<std::string>("label", "pipeline");

  auto pub_state = nh.advertise<can_to_ros::VehicleState>("car/state", 10);
  auto pub_cruise = nh.advertise<can_to_ros::CruiseState>("car/cruise", 10);
  auto pub_lead = nh.advertise<can_to_ros::LeadVehicle>("car/lead", 10);
  auto pub_tracks = nh.advertise<can_to_ros::RadarTracks>("car/radar/tracks", 10);
  auto pub_vsl = nh.advertise<gps2vsl::VslState>("vsl/state", 10);
  const auto hints = ros::TransportHints().tcpNoDelay();
  auto sub_state = nh.subscribe<middleway_controller::MiddlewayState>(
      "middleway/state", 100,
      [](const middleway_controller::MiddlewayState::ConstPtr& s) {
        std::lock_guard<std::mutex> lock(g_mutex);
        if (g_recording && s->command_published && std::isfinite(s->pipeline_latency_s))
          g_pipeline_s.push_back(s->pipeline_latency_s);
      },
      ros::VoidConstPtr(), hints);
  auto sub_cmd = nh.subscribe<can_to_ros::AccelCommand>(
      "car/cruise/accel_cmd", 100,
      [](const can_to_ros::AccelCommand::ConstPtr& c) {
        const double now = ros::WallTime::now().toSec();
        std::lock_guard<std::mutex> lock(g_mutex);
        if (g_recording) g_round_trip_s.push_back(now - c->header.stamp.toSec());
      },
      ros::VoidConstPtr(), hints);

  ros::AsyncSpinner spinner(1);
  spinner.start();
  ros::WallDuration(1.0).sleep();  // let the connections come up

  // The car's rates: SPEED 50 Hz, PCM_CRUISE ~33 Hz, DSU_CRUISE 20 Hz, radar 20 Hz (16 tracks), VSL 1 Hz.
  const double base_hz = 100.0;
  ros::WallRate rate(base_hz);
  const ros::WallTime start = ros::WallTime::now();
  for (long tick = 0; ros::ok(); ++tick) {
    const ros::WallTime now_w = ros::WallTime::now();
    const double elapsed = (now_w - start).toSec();
    if (elapsed > warmup_s + duration_s) break;
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      g_recording = elapsed > warmup_s;
    }
    const ros::Time now(now_w.toSec());
    if (tick % 100 == 0) {
      auto v = boost::make_shared<gps2vsl::VslState>();
      v->header.stamp = now;
      v->in_corridor = true;
      v->valid = true;
      v->posted_limit_mps = 22.352;
      v->posted_limit_mph = 50.0;
      pub_vsl.publish(v);
    }
    if (tick % 3 == 0) {
      auto c = boost::make_shared<can_to_ros::CruiseState>();
      c->header.stamp = now;
      c->main_on = c->engaged = c->controls_allowed = true;
      c->cruise_state = 8;
      c->set_speed_mps = 31.0;
      pub_cruise.publish(c);
    }
    if (tick % 5 == 0) {
      auto l = boost::make_shared<can_to_ros::LeadVehicle>();
      l->header.stamp = now;
      l->valid = true;
      l->distance_m = 45.0;
      l->rel_speed_mps = -0.5;
      pub_lead.publish(l);
      auto r = boost::make_shared<can_to_ros::RadarTracks>();
      r->header.stamp = now;
      r->tracks.resize(16);
      for (int i = 0; i < 16; ++i) {
        auto& t = r->tracks[i];
        t.index = i;
        t.valid = i < 6;
        t.long_dist_m = i < 6 ? 30.0 + 15.0 * i : 255.0;
        t.lat_dist_m = (i % 2 ? 3.6 : -3.6);
        t.rel_speed_mps = 2.0 + 0.5 * i;
        t.score = 60.0;
        t.rel_accel_mps2 = 0.0;
      }
      pub_tracks.publish(r);
    }
    if (tick % 2 == 0) {
      auto s = boost::make_shared<can_to_ros::VehicleState>();
      s->header.stamp = ros::Time(ros::WallTime::now().toSec());
      s->speed_mps = 24.0 + 0.001 * (tick % 100);
      s->gas_released = true;
      pub_state.publish(s);
    }
    rate.sleep();
  }
  spinner.stop();
  std::lock_guard<std::mutex> lock(g_mutex);
  std::printf("%-10s cycles %6zu  pipeline (VehicleState at selector -> AccelCommand published): p50 %7.1f us  p99 %7.1f us  max %7.1f us\n",
              label.c_str(), g_pipeline_s.size(), 1e6 * percentile(g_pipeline_s, 0.5),
              1e6 * percentile(g_pipeline_s, 0.99), 1e6 * percentile(g_pipeline_s, 1.0));
  std::printf("%-10s cycles %6zu  round trip (benchmark publish -> AccelCommand received):      p50 %7.1f us  p99 %7.1f us  max %7.1f us\n",
              label.c_str(), g_round_trip_s.size(), 1e6 * percentile(g_round_trip_s, 0.5),
              1e6 * percentile(g_round_trip_s, 0.99), 1e6 * percentile(g_round_trip_s, 1.0));
  return g_pipeline_s.empty() ? 1 : 0;
}
