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

#include "vsl_viz/gantry_table.h"

namespace vsl_viz {

constexpr double kMphPerMps = 3600.0 / 1609.344;
inline double toMph(double v_mps) { return v_mps * kMphPerMps; }

struct Rgba {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;
  bool operator==(const Rgba& o) const { return r == o.r && g == o.g && b == o.b && a == o.a; }
};

// The palette, shared with the post-drive report (vsl_viz/report.py uses the same colours).
namespace colors {
constexpr Rgba kFasterTrack{0.10f, 0.80f, 0.25f, 0.9f};  // faster than ego: counts for v_pr
constexpr Rgba kSlowerTrack{0.20f, 0.45f, 1.00f, 0.9f};
constexpr Rgba kLead{1.00f, 0.10f, 0.80f, 1.0f};
constexpr Rgba kLeadBox{1.00f, 0.10f, 0.80f, 0.35f};
constexpr Rgba kActiveGantry{0.90f, 0.10f, 0.10f, 1.0f};  // the gantry whose limit applies
constexpr Rgba kOtherGantry{0.60f, 0.60f, 0.60f, 1.0f};
constexpr Rgba kEgo{0.95f, 0.95f, 0.95f, 1.0f};
constexpr Rgba kRoad{0.22f, 0.22f, 0.25f, 1.0f};
constexpr Rgba kLabel{1.00f, 1.00f, 1.00f, 1.0f};
}  // namespace colors

// Mode numbers as middleway_controller/MiddlewayState.
enum class ControlMode : uint8_t { kDisengaged = 0, kNormal = 1, kVsl = 2, kMiddleway = 3, kCbf = 4 };
std::string modeName(uint8_t mode);  // "Disengaged", "Normal", ... "mode 7" for unknown numbers
Rgba modeColor(uint8_t mode);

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
  TravelDirection direction = TravelDirection::kUnknown;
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

  // The index of the valid radar track the lead is (nearest within the gates), -1 when none.
  int leadTrackIndex() const;

  static std::string trackLabel(double track_speed_mps);             // "62 mph"
  static std::string gantryLabel(int vsl_id, double limit_mph, bool active, double seen_age_s);
  static std::string panelText(const ControllerInput& c);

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
