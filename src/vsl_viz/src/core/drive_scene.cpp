#include "vsl_viz/core/drive_scene.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace vsl_viz {
namespace {

// Size of a radar-tracked vehicle: the radar sees its rear, so the box starts at the track.
constexpr double kTrackLength_m = 4.5, kTrackWidth_m = 1.8, kTrackHeight_m = 1.5;
constexpr double kGantryPostHeight_m = 7.0;

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

std::string speedLine(const char* name, double v_mps, bool valid) {
  char buf[96];
  if (!valid || !std::isfinite(v_mps)) {
    std::snprintf(buf, sizeof buf, "%-5s --", name);
  } else {
    std::snprintf(buf, sizeof buf, "%-5s %.1f m/s  %.0f mph", name, v_mps, toMph(v_mps));
  }
  return buf;
}

MarkerSpec text(const std::string& ns, int id, const std::string& frame, double stamp_s,
                const Eigen::Vector3d& at_m, double height_m, const Rgba& color, std::string s) {
  MarkerSpec m;
  m.ns = ns;
  m.id = id;
  m.shape = MarkerShape::kText;
  m.frame_id = frame;
  m.stamp_s = stamp_s;
  m.position_m = at_m;
  m.scale_m = {height_m, height_m, height_m};
  m.color = color;
  m.text = std::move(s);
  return m;
}

MarkerSpec cube(const std::string& ns, int id, const std::string& frame, double stamp_s,
                const Eigen::Vector3d& at_m, const Eigen::Vector3d& size_m, const Rgba& color,
                double yaw_rad = 0.0) {
  MarkerSpec m;
  m.ns = ns;
  m.id = id;
  m.shape = MarkerShape::kCube;
  m.frame_id = frame;
  m.stamp_s = stamp_s;
  m.position_m = at_m;
  m.scale_m = size_m;
  m.color = color;
  m.yaw_rad = yaw_rad;
  return m;
}

}  // namespace

middleway::ParamCheck DriveScene::Config::validate() const {
  middleway::ParamCheck check;
  check.above("gantry_radius_m", gantry_radius_m, 0.0, 20000.0)
      .above("road_radius_m", road_radius_m, 0.0, 20000.0)
      .above("road_width_m", road_width_m, 0.0, 100.0)
      .above("lead_gate_long_m", lead_gate_long_m, 0.0, 50.0)
      .above("lead_gate_lat_m", lead_gate_lat_m, 0.0, 20.0);
  check.require(!map_frame.empty() && !base_frame.empty() && !radar_frame.empty(),
                "parameters 'map_frame', 'base_frame', 'radar_frame' must not be empty");
  if (paper_rule_tolerance_mps) check.range("paper_rule_tolerance_mps", *paper_rule_tolerance_mps, 0.0, 5.0);
  return check;
}

DriveScene::DriveScene(Config config, GantryTable gantries, MileMarkerLine road)
    : config_(std::move(config)), gantries_(std::move(gantries)), road_(std::move(road)) {}

void DriveScene::setVsl(const VslInput& vsl) {
  vsl_ = vsl;
  if (vsl.gantry_id >= 0 && std::isfinite(vsl.posted_limit_mph)) {
    seen_limits_[vsl.gantry_id] = {vsl.posted_limit_mph, vsl.t_s};
  }
}

std::string DriveScene::trackLabel(double track_speed_mps) { return format("%.0f mph", toMph(track_speed_mps)); }

std::string DriveScene::gantryLabel(int vsl_id, double limit_mph, bool active, double seen_age_s) {
  std::string s = "gantry " + std::to_string(vsl_id) + "\n";
  if (!std::isfinite(limit_mph)) return s + "? mph";
  s += format("%.0f mph", limit_mph);
  if (!active) s += format(" (%.0f s ago)", seen_age_s);
  return s;
}

std::string DriveScene::panelText(const ControllerInput& c, std::optional<double> paper_rule_tolerance_mps) {
  std::string s = modeName(c.mode);
  if (c.mode != static_cast<uint8_t>(Mode::kDisengaged) && !c.engaged) s += " (not engaged)";
  if (paper_rule_tolerance_mps && c.engaged) {
    s += std::string("\npaper rule: ") +
         paperModeName(paperMode(c.v_ego_mps, c.v_vsl_mps, c.vsl_valid, *paper_rule_tolerance_mps));
  }
  s += "\n" + speedLine("v_vsl", c.v_vsl_mps, c.vsl_valid);
  s += "\n" + speedLine("v_pr", c.v_pr_mps, c.v_pr_valid);
  s += "\n" + speedLine("v_des", c.v_des_mps, true);
  s += "\n" + speedLine("v", c.v_ego_mps, true);
  if (c.hold_back) s += "\nHOLD BACK: " + (c.hold_back_reason.empty() ? std::string("lead data") : c.hold_back_reason);
  return s;
}

int DriveScene::leadTrackIndex() const {
  if (!radar_ || !lead_ || !lead_->valid) return -1;
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& t : radar_->tracks) {
    if (!t.valid) continue;
    const double d_long = std::abs(t.long_dist_m - lead_->distance_m);
    const double d_lat = std::abs(t.lat_dist_m);
    if (d_long > config_.lead_gate_long_m || d_lat > config_.lead_gate_lat_m) continue;
    const double d = std::hypot(d_long, d_lat);
    if (d < best_d) {
      best_d = d;
      best = t.index;
    }
  }
  return best;
}

std::vector<MarkerSpec> DriveScene::trackMarkers() const {
  std::vector<MarkerSpec> out;
  if (!radar_) return out;
  const double stamp_s = pose_ ? pose_->t_s : radar_->t_s;
  const int lead_index = leadTrackIndex();
  for (const auto& t : radar_->tracks) {
    if (!t.valid) continue;
    Rgba color = t.rel_speed_mps > 0.0 ? colors::kFasterTrack : colors::kSlowerTrack;
    if (t.index == lead_index) color = colors::kLead;
    out.push_back(cube("tracks", t.index, config_.radar_frame, stamp_s,
                       {t.long_dist_m + kTrackLength_m / 2, t.lat_dist_m, 0.25},
                       {kTrackLength_m, kTrackWidth_m, kTrackHeight_m}, color));
    const std::string label = ego_speed_mps_ ? trackLabel(*ego_speed_mps_ + t.rel_speed_mps)
                                             : format("%+.1f m/s", t.rel_speed_mps);
    out.push_back(text("track_labels", t.index, config_.radar_frame, stamp_s,
                       {t.long_dist_m + kTrackLength_m / 2, t.lat_dist_m, 2.4}, 1.6, colors::kLabel, label));
  }
  return out;
}

std::vector<MarkerSpec> DriveScene::leadMarkers() const {
  std::vector<MarkerSpec> out;
  if (!lead_ || !lead_->valid) return out;
  const double stamp_s = pose_ ? pose_->t_s : lead_->t_s;
  // The ACC's own lead (bumper-to-bumper gap, straight ahead): a translucent box around it.
  out.push_back(cube("lead", 0, config_.radar_frame, stamp_s,
                     {lead_->distance_m + kTrackLength_m / 2, 0.0, 0.25},
                     {kTrackLength_m + 1.0, kTrackWidth_m + 1.0, kTrackHeight_m + 0.8}, colors::kLeadBox));
  char buf[64];
  std::snprintf(buf, sizeof buf, "lead %.0f m  %+.1f m/s", lead_->distance_m, lead_->rel_speed_mps);
  out.push_back(text("lead", 1, config_.radar_frame, stamp_s,
                     {lead_->distance_m + kTrackLength_m / 2, 0.0, 3.6}, 1.2, colors::kLead, buf));
  return out;
}

std::vector<MarkerSpec> DriveScene::gantryMarkers() const {
  std::vector<MarkerSpec> out;
  if (!pose_) return out;
  const gps2vsl::Direction direction = vsl_ ? vsl_->direction : gps2vsl::Direction::Unknown;
  for (const Gantry* g : gantries_.near(pose_->map_m, config_.gantry_radius_m, direction)) {
    const bool active = vsl_ && vsl_->gantry_id == g->vsl_id;
    double limit_mph = std::numeric_limits<double>::quiet_NaN();
    double age_s = 0.0;
    if (active) {
      limit_mph = vsl_->posted_limit_mph;
    } else if (auto seen = seen_limits_.find(g->vsl_id); seen != seen_limits_.end()) {
      limit_mph = seen->second.limit_mph;
      age_s = std::max(0.0, (vsl_ ? vsl_->t_s : pose_->t_s) - seen->second.t_s);
    }
    const bool active_valid = active && vsl_->valid;
    const Rgba color = active_valid ? colors::kActiveGantry : colors::kOtherGantry;
    out.push_back(cube("gantries", g->vsl_id, config_.map_frame, pose_->t_s,
                       g->map_m + Eigen::Vector3d(0, 0, kGantryPostHeight_m / 2), {1.0, 1.0, kGantryPostHeight_m},
                       color));
    out.push_back(text("gantry_labels", g->vsl_id, config_.map_frame, pose_->t_s,
                       g->map_m + Eigen::Vector3d(0, 0, kGantryPostHeight_m + 3.0), 3.0, color,
                       gantryLabel(g->vsl_id, limit_mph, active, age_s)));
  }
  return out;
}

std::vector<MarkerSpec> DriveScene::roadMarkers() const {
  std::vector<MarkerSpec> out;
  if (!pose_) return out;
  const auto points = road_.pointsNear(pose_->map_m, config_.road_radius_m);
  if (points.size() < 2) return out;
  // A flat ribbon of road_width_m along the line (a line strip is drawn facing the camera).
  MarkerSpec m;
  m.ns = "road";
  m.id = 0;
  m.shape = MarkerShape::kTriangleList;
  m.frame_id = config_.map_frame;
  m.stamp_s = pose_->t_s;
  m.scale_m = {1.0, 1.0, 1.0};
  m.color = colors::kRoad;
  const double half_m = config_.road_width_m / 2;
  const Eigen::Vector3d down(0.0, 0.0, -0.05);  // just under the cars
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector3d along = points[i + 1] - points[i];
    if (along.head<2>().norm() < 1e-6) continue;
    const Eigen::Vector3d left = Eigen::Vector3d(-along.y(), along.x(), 0.0).normalized() * half_m;
    const Eigen::Vector3d a = points[i] + left + down, b = points[i] - left + down;
    const Eigen::Vector3d c = points[i + 1] + left + down, d = points[i + 1] - left + down;
    m.points_m.insert(m.points_m.end(), {a, b, c, c, b, d});
  }
  out.push_back(std::move(m));
  return out;
}

MarkerSpec DriveScene::egoMarker() const {
  return cube("ego", 0, config_.base_frame, pose_ ? pose_->t_s : ego_t_s_,
              {config_.ego_center_x_m, 0.0, config_.ego_height_m / 2},
              {config_.ego_length_m, config_.ego_width_m, config_.ego_height_m}, colors::kEgo);
}

std::optional<MarkerSpec> DriveScene::panelMarker() const {
  if (!controller_) return std::nullopt;
  return text("panel", 0, config_.base_frame, pose_ ? pose_->t_s : controller_->t_s,
              config_.panel_offset_m, 1.5, modeColor(controller_->mode),
              panelText(*controller_, config_.paper_rule_tolerance_mps));
}

std::vector<MarkerSpec> DriveScene::warningMarkers() const {
  std::vector<MarkerSpec> out;
  if (!controller_) return out;
  const double stamp_s = pose_ ? pose_->t_s : controller_->t_s;
  if (controller_->fcw) {
    const std::string reason = controller_->fcw_reason.empty() ? "" : "\n" + controller_->fcw_reason;
    out.push_back(text("fcw", 0, config_.base_frame, stamp_s, config_.fcw_text_offset_m,
                       config_.fcw_text_height_m, colors::kFcw, "BRAKE! TAKE OVER" + reason));
    // a wall across the road ahead: seen from any camera angle, unlike a text
    out.push_back(cube("fcw", 1, config_.base_frame, stamp_s, {config_.fcw_wall_ahead_m, 0.0, 1.5},
                       {0.6, config_.road_width_m, 3.0}, colors::kFcwWall));
  }
  if (controller_->hold_back) {
    const std::string reason = controller_->hold_back_reason.empty() ? "" : ": " + controller_->hold_back_reason;
    out.push_back(text("hold_back", 0, config_.base_frame, stamp_s,
                       {config_.ego_center_x_m, 0.0, config_.ego_height_m + 2.5}, 1.6, colors::kHoldBack,
                       "holding back" + reason));
  }
  return out;
}

std::vector<MarkerSpec> DriveScene::markers() const {
  std::vector<MarkerSpec> out = roadMarkers();
  auto append = [&out](std::vector<MarkerSpec> more) {
    out.insert(out.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  };
  append(gantryMarkers());
  append(trackMarkers());
  append(leadMarkers());
  out.push_back(egoMarker());
  if (auto panel = panelMarker()) out.push_back(std::move(*panel));
  append(warningMarkers());
  return out;
}

}  // namespace vsl_viz
