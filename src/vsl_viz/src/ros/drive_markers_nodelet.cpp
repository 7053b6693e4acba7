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

#include <gps2vsl/core/heading.hpp>
#include <middleway_common/ros_params.h>

#include "vsl_viz/core/drive_markers_config.h"
#include "vsl_viz/core/drive_scene.h"
#include "vsl_viz/core/local_map_frame.h"

namespace vsl_viz {

using middleway_controller::MiddlewayState;
// The core's mode numbers are the message's (one definition: the controller's Mode).
static_assert(static_cast<uint8_t>(Mode::kDisengaged) == MiddlewayState::MODE_DISENGAGED &&
                  static_cast<uint8_t>(Mode::kNormal) == MiddlewayState::MODE_NORMAL &&
                  static_cast<uint8_t>(Mode::kVsl) == MiddlewayState::MODE_VSL &&
                  static_cast<uint8_t>(Mode::kMiddleway) == MiddlewayState::MODE_MIDDLEWAY &&
                  static_cast<uint8_t>(Mode::kCbf) == MiddlewayState::MODE_CBF,
              "middleway_controller::Mode differs from MiddlewayState MODE_*");
static_assert(static_cast<uint8_t>(gps2vsl::Direction::East) == gps2vsl::VslState::DIRECTION_EAST &&
                  static_cast<uint8_t>(gps2vsl::Direction::West) == gps2vsl::VslState::DIRECTION_WEST,
              "gps2vsl::Direction differs from VslState DIRECTION_*");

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

    DriveMarkersConfig cfg;
    middleway::ParamReader reader(pnh);
    reader.get("gantry_table", cfg.gantry_table);
    reader.get("mile_marker_line", cfg.mile_marker_line);
    reader.get("origin_latitude_deg", cfg.origin_latitude_deg);
    reader.get("origin_longitude_deg", cfg.origin_longitude_deg);
    reader.get("radar_x_m", cfg.radar_x_m);
    reader.get("radar_y_m", cfg.radar_y_m);
    reader.get("radar_z_m", cfg.radar_z_m);
    reader.get("publish_tf", cfg.publish_tf);
    reader.get("rate_hz", cfg.rate_hz);
    reader.get("map_frame", cfg.scene.map_frame);
    reader.get("base_frame", cfg.scene.base_frame);
    reader.get("radar_frame", cfg.scene.radar_frame);
    reader.get("gantry_radius_m", cfg.scene.gantry_radius_m);
    reader.get("road_radius_m", cfg.scene.road_radius_m);
    // Not a parameter: the message's definition of the paper's rule.
    cfg.scene.paper_rule_tolerance_mps = MiddlewayState::PAPER_RULE_TOLERANCE_MPS;
    reader.warnUnknown();
    if (!middleway::acceptOrFailStart("vsl_viz/drive_markers", reader, cfg.validate())) return;

    // The corridor's tables are gps2vsl's (the one copy the whole stack reads).
    const std::string corridor_data = ros::package::getPath("gps2vsl") + "/data";
    const std::string gantry_path = cfg.gantry_table.empty() ? corridor_data + "/gantries.csv" : cfg.gantry_table;
    const std::string road_path =
        cfg.mile_marker_line.empty() ? corridor_data + "/mm_locations.csv" : cfg.mile_marker_line;
    map_frame_ = std::make_unique<LocalMapFrame>(cfg.origin_latitude_deg, cfg.origin_longitude_deg);
    try {
      scene_ = std::make_unique<DriveScene>(cfg.scene, GantryTable::load(gantry_path, *map_frame_),
                                            MileMarkerLine::load(road_path, *map_frame_));
    } catch (const std::exception& e) {
      middleway::failStart(std::string("vsl_viz/drive_markers: ") + e.what());
      return;
    }
    const DriveScene::Config& config = scene_->config();
    NODELET_INFO("vsl_viz: %zu gantries from %s; map origin %.7f, %.7f", scene_->gantryTable().gantries().size(),
                 gantry_path.c_str(), cfg.origin_latitude_deg, cfg.origin_longitude_deg);

    geometry_msgs::TransformStamped radar;
    radar.header.stamp = ros::Time(0);
    radar.header.frame_id = config.base_frame;
    radar.child_frame_id = config.radar_frame;
    radar.transform.translation.x = cfg.radar_x_m;
    radar.transform.translation.y = cfg.radar_y_m;
    radar.transform.translation.z = cfg.radar_z_m;
    radar.transform.rotation = yawQuaternion(0.0);
    static_broadcaster_.sendTransform(radar);

    publish_tf_ = cfg.publish_tf;
    publisher_ = nh.advertise<visualization_msgs::MarkerArray>("vsl_viz/markers", 2);
    subscribers_.push_back(nh.subscribe("car/radar/tracks", 5, &DriveMarkersNodelet::onRadar, this));
    subscribers_.push_back(nh.subscribe("car/state", 5, &DriveMarkersNodelet::onState, this));
    subscribers_.push_back(nh.subscribe("car/lead", 5, &DriveMarkersNodelet::onLead, this));
    subscribers_.push_back(nh.subscribe("vsl/state", 5, &DriveMarkersNodelet::onVsl, this));
    subscribers_.push_back(nh.subscribe("middleway/state", 5, &DriveMarkersNodelet::onController, this));
    subscribers_.push_back(nh.subscribe("gps/fix", 5, &DriveMarkersNodelet::onFix, this));
    timer_ = nh.createTimer(ros::Duration(1.0 / cfg.rate_hz), &DriveMarkersNodelet::onTimer, this);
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
    in.direction = msg->direction == gps2vsl::VslState::DIRECTION_EAST   ? gps2vsl::Direction::East
                   : msg->direction == gps2vsl::VslState::DIRECTION_WEST ? gps2vsl::Direction::West
                                                                         : gps2vsl::Direction::Unknown;
    in.gantry_id = msg->gantry_id;
    in.posted_limit_mph = msg->posted_limit_mph;
    in.valid = msg->valid;
    in.invalid_reason = msg->invalid_reason;
    std::lock_guard<std::mutex> lock(mutex_);
    scene_->setVsl(in);
  }

  void onController(const MiddlewayState::ConstPtr& msg) {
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
    in.fcw = msg->fcw;
    in.fcw_reason = msg->fcw_reason;
    in.hold_back = msg->hold_back;
    in.hold_back_reason = msg->hold_back_reason;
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
    if (t_s < last_fix_t_s_) heading_.reset();  // a bag played again: the old heading is not ours
    last_fix_t_s_ = t_s;
    heading_.update({msg->latitude, msg->longitude});
    if (!heading_.valid()) return;  // no heading until the car has moved
    // gps2vsl's heading is clockwise from north; the map frame's yaw counter-clockwise from east.
    const double yaw_rad = M_PI / 2.0 - heading_.heading_rad();
    scene_->setPose({t_s, map_m, yaw_rad});
    have_data_ = true;
    if (!publish_tf_) return;
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = msg->header.stamp;
    tf.header.frame_id = scene_->config().map_frame;
    tf.child_frame_id = scene_->config().base_frame;
    tf.transform.translation.x = map_m.x();
    tf.transform.translation.y = map_m.y();
    tf.transform.translation.z = 0.0;
    tf.transform.rotation = yawQuaternion(yaw_rad);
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
  gps2vsl::HeadingEstimator heading_;
  double last_fix_t_s_ = -1.0;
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
