// ROS layer of the drive view: owns the topics, parameters, tf and time; the content comes
// from the ROS-free DriveScene.
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include <can_to_ros/LeadVehicle.h>
#include <can_to_ros/RadarTracks.h>
#include <can_to_ros/VehicleState.h>
#include <geometry_msgs/TransformStamped.h>
#include <gps2vsl/VslState.h>
#include <middleway_controller/MiddlewayState.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "vsl_viz/drive_scene.h"
#include "vsl_viz/heading_estimator.h"
#include "vsl_viz/local_map_frame.h"

namespace vsl_viz {

namespace {

geometry_msgs::Quaternion yawQuaternion(double yaw_rad) {
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, yaw_rad);
  geometry_msgs::Quaternion out;
  out.x = q.x();
  out.y = q.y();
  out.z = q.z();
  out.w = q.w();
  return out;
}

std_msgs::ColorRGBA toColor(const Rgba& c) {
  std_msgs::ColorRGBA out;
  out.r = c.r;
  out.g = c.g;
  out.b = c.b;
  out.a = c.a;
  return out;
}

visualization_msgs::Marker toMarker(const MarkerSpec& spec, const std::string& map_frame) {
  visualization_msgs::Marker m;
  m.header.frame_id = spec.frame_id;
  if (spec.frame_id == map_frame) {
    m.header.stamp = ros::Time(spec.stamp_s);
  } else {
    // Markers on the car: stamp 0 (the latest transform) and frame-locked, so that rviz draws
    // them with the car as it moves instead of dropping them while tf for a stamp is in flight.
    m.header.stamp = ros::Time(0);
    m.frame_locked = true;
  }
  m.ns = spec.ns;
  m.id = spec.id;
  switch (spec.shape) {
    case MarkerShape::kCube: m.type = visualization_msgs::Marker::CUBE; break;
    case MarkerShape::kText: m.type = visualization_msgs::Marker::TEXT_VIEW_FACING; break;
    case MarkerShape::kLineStrip: m.type = visualization_msgs::Marker::LINE_STRIP; break;
    case MarkerShape::kTriangleList: m.type = visualization_msgs::Marker::TRIANGLE_LIST; break;
  }
  m.action = visualization_msgs::Marker::ADD;
  m.pose.position.x = spec.position_m.x();
  m.pose.position.y = spec.position_m.y();
  m.pose.position.z = spec.position_m.z();
  m.pose.orientation = yawQuaternion(spec.yaw_rad);
  m.scale.x = spec.scale_m.x();
  m.scale.y = spec.scale_m.y();
  m.scale.z = spec.scale_m.z();
  m.color = toColor(spec.color);
  m.text = spec.text;
  for (const auto& p : spec.points_m) {
    geometry_msgs::Point q;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
    m.points.push_back(q);
  }
  return m;
}

}  // namespace

class DriveMarkersNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();

    // The corridor's tables are gps2vsl's (the one copy the whole stack reads).
    const std::string corridor_data = ros::package::getPath("gps2vsl") + "/data";
    const std::string gantry_path = pnh.param<std::string>("gantry_table", corridor_data + "/gantries.csv");
    const std::string road_path = pnh.param<std::string>("mile_marker_line", corridor_data + "/mm_locations.csv");
    const double origin_lat = pnh.param("origin_latitude_deg", kCorridorOriginLatitudeDeg);
    const double origin_lon = pnh.param("origin_longitude_deg", kCorridorOriginLongitudeDeg);
    map_frame_ = std::make_unique<LocalMapFrame>(origin_lat, origin_lon);

    DriveScene::Config config;
    config.map_frame = pnh.param<std::string>("map_frame", config.map_frame);
    config.base_frame = pnh.param<std::string>("base_frame", config.base_frame);
    config.radar_frame = pnh.param<std::string>("radar_frame", config.radar_frame);
    config.gantry_radius_m = pnh.param("gantry_radius_m", config.gantry_radius_m);
    config.road_radius_m = pnh.param("road_radius_m", config.road_radius_m);
    try {
      scene_ = std::make_unique<DriveScene>(config, GantryTable::load(gantry_path, *map_frame_),
                                            MileMarkerLine::load(road_path, *map_frame_));
    } catch (const std::exception& e) {
      NODELET_FATAL("vsl_viz: %s", e.what());
      throw;
    }
    NODELET_INFO("vsl_viz: %zu gantries from %s; map origin %.7f, %.7f", scene_->gantryTable().gantries().size(),
                 gantry_path.c_str(), origin_lat, origin_lon);

    // base_link -> radar: the radar behind the front bumper (RAV4: rear axle to bumper ~3.6 m).
    geometry_msgs::TransformStamped radar;
    radar.header.stamp = ros::Time(0);
    radar.header.frame_id = config.base_frame;
    radar.child_frame_id = config.radar_frame;
    radar.transform.translation.x = pnh.param("radar_x_m", 3.6);
    radar.transform.translation.y = pnh.param("radar_y_m", 0.0);
    radar.transform.translation.z = pnh.param("radar_z_m", 0.5);
    radar.transform.rotation = yawQuaternion(0.0);
    static_broadcaster_.sendTransform(radar);

    publish_tf_ = pnh.param("publish_tf", true);
    publisher_ = nh.advertise<visualization_msgs::MarkerArray>("vsl_viz/markers", 2);
    subscribers_.push_back(nh.subscribe("car/radar/tracks", 5, &DriveMarkersNodelet::onRadar, this));
    subscribers_.push_back(nh.subscribe("car/state", 5, &DriveMarkersNodelet::onState, this));
    subscribers_.push_back(nh.subscribe("car/lead", 5, &DriveMarkersNodelet::onLead, this));
    subscribers_.push_back(nh.subscribe("vsl/state", 5, &DriveMarkersNodelet::onVsl, this));
    subscribers_.push_back(nh.subscribe("middleway/state", 5, &DriveMarkersNodelet::onController, this));
    subscribers_.push_back(nh.subscribe("gps/fix", 5, &DriveMarkersNodelet::onFix, this));
    const double rate_hz = pnh.param("rate_hz", 10.0);
    timer_ = nh.createTimer(ros::Duration(1.0 / std::max(rate_hz, 0.1)), &DriveMarkersNodelet::onTimer, this);
  }

  void onRadar(const can_to_ros::RadarTracks::ConstPtr& msg) {
    RadarCycleInput in;
    in.t_s = msg->header.stamp.toSec();
    for (const auto& t : msg->tracks) {
      in.tracks.push_back({t.index, t.valid && std::isfinite(t.long_dist_m) && std::isfinite(t.lat_dist_m) &&
                                        std::isfinite(t.rel_speed_mps),
                           t.long_dist_m, t.lat_dist_m, t.rel_speed_mps});
    }
    std::lock_guard<std::mutex> lock(mutex_);
    scene_->setRadar(in);
    have_data_ = true;
  }

  void onState(const can_to_ros::VehicleState::ConstPtr& msg) {
    if (!std::isfinite(msg->speed_mps)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    scene_->setEgoSpeed(msg->header.stamp.toSec(), msg->speed_mps);
    have_data_ = true;
  }

  void onLead(const can_to_ros::LeadVehicle::ConstPtr& msg) {
    LeadInput in{msg->header.stamp.toSec(), msg->valid && std::isfinite(msg->distance_m), msg->distance_m,
                 msg->rel_speed_mps};
    std::lock_guard<std::mutex> lock(mutex_);
    scene_->setLead(in);
  }

  void onVsl(const gps2vsl::VslState::ConstPtr& msg) {
    VslInput in;
    in.t_s = msg->header.stamp.toSec();
    in.in_corridor = msg->in_corridor;
    in.direction = msg->direction == gps2vsl::VslState::DIRECTION_EAST   ? TravelDirection::kEast
                   : msg->direction == gps2vsl::VslState::DIRECTION_WEST ? TravelDirection::kWest
                                                                         : TravelDirection::kUnknown;
    in.gantry_id = msg->gantry_id;
    in.posted_limit_mph = msg->posted_limit_mph;
    in.valid = msg->valid;
    in.invalid_reason = msg->invalid_reason;
    std::lock_guard<std::mutex> lock(mutex_);
    scene_->setVsl(in);
  }

  void onController(const middleway_controller::MiddlewayState::ConstPtr& msg) {
    ControllerInput in;
    in.t_s = msg->header.stamp.toSec();
    in.mode = msg->mode;
    in.engaged = msg->engaged;
    in.v_ego_mps = msg->v_ego_mps;
    in.v_pr_mps = msg->v_pr_mps;
    in.v_pr_valid = msg->v_pr_valid;
    in.v_vsl_mps = msg->v_vsl_mps;
    in.vsl_valid = msg->vsl_valid;
    in.v_des_mps = msg->v_des_mps;
    std::lock_guard<std::mutex> lock(mutex_);
    scene_->setController(in);
    have_data_ = true;
  }

  void onFix(const sensor_msgs::NavSatFix::ConstPtr& msg) {
    if (msg->status.status < sensor_msgs::NavSatStatus::STATUS_FIX || !std::isfinite(msg->latitude) ||
        !std::isfinite(msg->longitude)) {
      return;  // no fix: keep the last pose rather than jump to the origin
    }
    const double t_s = msg->header.stamp.toSec();
    const Eigen::Vector3d map_m = map_frame_->toMap(msg->latitude, msg->longitude);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto yaw_rad = heading_.update(t_s, map_m.head<2>());
    if (!yaw_rad) return;  // no heading until the car has moved
    scene_->setPose({t_s, map_m, *yaw_rad});
    have_data_ = true;
    if (!publish_tf_) return;
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = msg->header.stamp;
    tf.header.frame_id = scene_->config().map_frame;
    tf.child_frame_id = scene_->config().base_frame;
    tf.transform.translation.x = map_m.x();
    tf.transform.translation.y = map_m.y();
    tf.transform.translation.z = 0.0;
    tf.transform.rotation = yawQuaternion(*yaw_rad);
    broadcaster_.sendTransform(tf);
  }

  void onTimer(const ros::TimerEvent&) {
    visualization_msgs::MarkerArray array;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!have_data_) return;
      // The set of gantries and valid tracks changes: clear, then draw the whole scene.
      visualization_msgs::Marker clear;
      clear.action = visualization_msgs::Marker::DELETEALL;
      array.markers.push_back(clear);
      for (const auto& spec : scene_->markers()) array.markers.push_back(toMarker(spec, scene_->config().map_frame));
    }
    publisher_.publish(array);
  }

  std::mutex mutex_;
  std::unique_ptr<LocalMapFrame> map_frame_;
  std::unique_ptr<DriveScene> scene_;
  HeadingEstimator heading_;
  bool have_data_ = false;
  bool publish_tf_ = true;
  ros::Publisher publisher_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
};

}  // namespace vsl_viz

PLUGINLIB_EXPORT_CLASS(vsl_viz::DriveMarkersNodelet, nodelet::Nodelet)
