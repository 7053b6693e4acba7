// The content of the drive view, ROS-free: what to draw (shape, frame, pose, size, colour,
// text) for the radar tracks, the lead, the gantries with their limits, the ego car and the
// controller panel. The ROS layer turns MarkerSpec into visualization_msgs/Marker.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <middleway_common/param_check.h>
#include <middleway_common/units.h>

#include "vsl_viz/core/gantry_table.h"
#include "vsl_viz/core/palette.h"

namespace vsl_viz {

inline double toMph(double v_mps) { return v_mps * middleway::units::kMphPerMps; }

enum class MarkerShape { kCube, kText, kLineStrip, kTriangleList };

struct MarkerSpec {
  std::string ns;
  int id = 0;
  MarkerShape shape = MarkerShape::kCube;
  std::string frame_id;
  double stamp_s = 0.0;  // the stamp of the data the marker shows
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector3d scale_m = Eigen::Vector3d::Ones();  // text: scale_m.z() is the letter height
  Rgba color;
  std::string text;
  std::vector<Eigen::Vector3d> points_m;  // line strips, triangle lists (3 points a triangle)
};

// Inputs, copied from the messages by the ROS layer.
struct RadarTrackInput {
  int index = 0;
  bool valid = false;
  double long_dist_m = 0.0;
  double lat_dist_m = 0.0;  // positive to the left
  double rel_speed_mps = 0.0;
};
struct RadarCycleInput {
  double t_s = 0.0;
  std::vector<RadarTrackInput> tracks;
};
struct LeadInput {
  double t_s = 0.0;
  bool valid = false;
  double distance_m = 0.0;
  double rel_speed_mps = 0.0;
};
struct VslInput {
  double t_s = 0.0;
  bool in_corridor = false;
  gps2vsl::Direction direction = gps2vsl::Direction::Unknown;
  int gantry_id = -1;
  double posted_limit_mph = 0.0;  // NaN when unknown
  bool valid = false;
  std::string invalid_reason;
};
struct ControllerInput {
  double t_s = 0.0;
  uint8_t mode = 0;
  bool engaged = false;
  double v_ego_mps = 0.0;
  double v_pr_mps = 0.0;
  bool v_pr_valid = false;
  double v_vsl_mps = 0.0;
  bool vsl_valid = false;
  double v_des_mps = 0.0;
  bool fcw = false;  // forward-collision warning / take-over request
  std::string fcw_reason;
  bool hold_back = false;  // stale or missing lead data: not accelerating (not the barrier)
  std::string hold_back_reason;
};
struct CarPose {
  double t_s = 0.0;
  Eigen::Vector3d map_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

class DriveScene {
 public:
  struct Config {
    std::string map_frame = "map";
    std::string base_frame = "base_link";
    std::string radar_frame = "radar";
    double gantry_radius_m = 1500.0;  // gantries drawn around the car (~0.9 mile, 2-3 gantries)
    double road_radius_m = 800.0;
    double road_width_m = 16.0;
    // Lead association: the radar track the ACC's lead is, within these gates.
    double lead_gate_long_m = 4.0;
    double lead_gate_lat_m = 2.5;
    // RAV4 body around base_link (rear axle centre, as ROS REP 105 cars do).
    double ego_length_m = 4.6, ego_width_m = 1.86, ego_height_m = 1.7;
    double ego_center_x_m = 1.33;  // 0.97 m rear overhang
    Eigen::Vector3d panel_offset_m{35.0, 15.0, 7.0};  // beside the road, ahead left of the car, in base_link
    // The warning, in base_link: a text above the road ahead, the driver's line of sight in the
    // chase view, and a red wall across the lane in front of the car.
    Eigen::Vector3d fcw_text_offset_m{25.0, 0.0, 9.0};
    double fcw_text_height_m = 4.0;
    double fcw_wall_ahead_m = 12.0;  // from base_link (the car's front is at ~3.6 m)
    // The paper's rule needs the tolerance of middleway_controller/MiddlewayState
    // (PAPER_RULE_TOLERANCE_MPS, set by the ROS layer); without it the panel leaves the rule out.
    std::optional<double> paper_rule_tolerance_mps;

    // Violations of the ranges (finite sizes and distances, positive where a size).
    middleway::ParamCheck validate() const;
  };

  DriveScene(Config config, GantryTable gantries, MileMarkerLine road);

  void setRadar(const RadarCycleInput& radar) { radar_ = radar; }
  void setEgoSpeed(double t_s, double speed_mps) { ego_t_s_ = t_s; ego_speed_mps_ = speed_mps; }
  void setLead(const LeadInput& lead) { lead_ = lead; }
  // Also remembers the gantry's limit, so gantries passed show the last limit seen.
  void setVsl(const VslInput& vsl);
  void setController(const ControllerInput& c) { controller_ = c; }
  void setPose(const CarPose& pose) { pose_ = pose; }

  // Every marker of the current scene; parts without input yet are left out.
  std::vector<MarkerSpec> markers() const;

  // Parts, public for tests.
  std::vector<MarkerSpec> trackMarkers() const;
  std::vector<MarkerSpec> leadMarkers() const;
  std::vector<MarkerSpec> gantryMarkers() const;
  std::vector<MarkerSpec> roadMarkers() const;
  MarkerSpec egoMarker() const;
  std::optional<MarkerSpec> panelMarker() const;
  // The forward-collision warning (text and wall) and the hold-back notice; empty without.
  std::vector<MarkerSpec> warningMarkers() const;

  // The index of the valid radar track the lead is (nearest within the gates), -1 when none.
  int leadTrackIndex() const;

  static std::string trackLabel(double track_speed_mps);             // "62 mph"
  static std::string gantryLabel(int vsl_id, double limit_mph, bool active, double seen_age_s);
  // The controller's mode, speeds, the paper's mode (with a tolerance) and the hold-back notice.
  static std::string panelText(const ControllerInput& c, std::optional<double> paper_rule_tolerance_mps = {});

  const Config& config() const { return config_; }
  const GantryTable& gantryTable() const { return gantries_; }

 private:
  struct SeenLimit {
    double limit_mph;
    double t_s;
  };
  Config config_;
  GantryTable gantries_;
  MileMarkerLine road_;
  std::optional<RadarCycleInput> radar_;
  std::optional<double> ego_speed_mps_;
  double ego_t_s_ = 0.0;
  std::optional<LeadInput> lead_;
  std::optional<VslInput> vsl_;
  std::map<int, SeenLimit> seen_limits_;
  std::optional<ControllerInput> controller_;
  std::optional<CarPose> pose_;
};

}  // namespace vsl_viz
