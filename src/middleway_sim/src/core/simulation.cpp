#include "middleway_sim/core/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <can_to_ros/dbc/codec.h>

#include "middleway_sim/core/units.h"

namespace middleway_sim {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

double to_number(const std::string& s, const std::string& what) {
  size_t used = 0;
  double v = 0;
  try { v = std::stod(s, &used); } catch (const std::exception&) { used = 0; }
  if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(what + ": not a number: '" + s + "'");
  return v;
}

}  // namespace

std::vector<DriverAction> parse_driver_script(const std::string& text) {
  std::vector<DriverAction> out;
  for (const auto& item : split(text, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos) throw std::invalid_argument("driver action '" + item + "': expected T:action");
    DriverAction a;
    a.t_s = to_number(item.substr(0, colon), "driver action '" + item + "'");
    const std::string act = item.substr(colon + 1);
    if (act == "engage") {
      a.kind = DriverAction::kEngage;
    } else if (act == "brake") {
      a.kind = DriverAction::kBrake;
    } else if (act.rfind("set=", 0) == 0) {
      a.kind = DriverAction::kSetSpeed;
      a.set_speed_mph = to_number(act.substr(4), "driver action '" + item + "'");
      if (a.set_speed_mph < 20 || a.set_speed_mph > 90)
        throw std::invalid_argument("driver action '" + item + "': set speed must be 20-90 mph");
    } else if (act.rfind("mode=", 0) == 0) {
      a.kind = DriverAction::kMode;
      const std::string m = act.substr(5);
      if (m == "normal") a.mode = DriveMode::kNormal;
      else if (m == "sport") a.mode = DriveMode::kSport;
      else if (m == "eco") a.mode = DriveMode::kEco;
      else throw std::invalid_argument("driver action '" + item + "': mode is normal, sport or eco");
    } else {
      throw std::invalid_argument("driver action '" + item + "': unknown (engage, brake, set=MPH, mode=M)");
    }
    out.push_back(a);
  }
  std::stable_sort(out.begin(), out.end(), [](const DriverAction& a, const DriverAction& b) { return a.t_s < b.t_s; });
  return out;
}

std::vector<ScenarioEvent> parse_events(const std::string& text) {
  std::vector<ScenarioEvent> out;
  for (const auto& item : split(text, ',')) {
    const auto at = item.find('@');
    if (at == std::string::npos) throw std::invalid_argument("event '" + item + "': expected name@START-END");
    ScenarioEvent e;
    e.name = item.substr(0, at);
    const std::string when = item.substr(at + 1);
    if (e.name == "cut_in") {
      const auto c = when.find(':');
      e.start_s = e.end_s = to_number(when.substr(0, c), "event '" + item + "'");
      e.value = c == std::string::npos ? 15.0 : to_number(when.substr(c + 1), "event '" + item + "'");
    } else if (e.name == "gps_loss" || e.name == "radar_dropout" || e.name == "feed_outage" ||
               e.name == "bus_errors") {
      const auto dash = when.find('-');
      if (dash == std::string::npos) throw std::invalid_argument("event '" + item + "': expected START-END");
      e.start_s = to_number(when.substr(0, dash), "event '" + item + "'");
      e.end_s = to_number(when.substr(dash + 1), "event '" + item + "'");
      if (e.end_s <= e.start_s) throw std::invalid_argument("event '" + item + "': END must be after START");
    } else {
      throw std::invalid_argument("event '" + item +
                                  "': unknown (gps_loss, radar_dropout, feed_outage, bus_errors, cut_in)");
    }
    out.push_back(e);
  }
  return out;
}

Simulation::Simulation(const SimConfig& cfg, SpeedField field, const LeaderProfile* leader,
                       const MileMarkerLine* line, std::vector<Gantry> gantries,
                       std::vector<VslChange> schedule)
    : cfg_(cfg),
      field_(field ? std::move(field) : SpeedField([](double, double, int) { return 30.0; })),
      leader_(leader),
      line_(line),
      gantries_(std::move(gantries)),
      schedule_(std::move(schedule)),
      traffic_(cfg.traffic_params, field_, cfg.start_mm,
               cfg.traffic ? std::vector<int>{std::max(1, cfg.ego_lane - 1), cfg.ego_lane,
                                              std::min(4, cfg.ego_lane + 1)}
                           : std::vector<int>{}),
      radar_(cfg.radar),
      ego_(cfg.dynamics) {
  if (!(cfg_.dt_s > 0.0) || cfg_.dt_s > 0.05) throw std::invalid_argument("dt_s must be in (0, 0.05]");
  if (cfg_.ego_lane < 1 || cfg_.ego_lane > 4) throw std::invalid_argument("ego_lane must be 1..4");
  if (cfg_.end_mm >= cfg_.start_mm) throw std::invalid_argument("westbound: end_mm must be below start_mm");
  ego_.reset(0.0, cfg_.initial_speed_mps);
  traffic_.initialize(cfg_.field_t0_s, 0.0, cfg_.initial_speed_mps, cfg_.ego_lane, leader_);
  set_speed_mps_ = cfg_.initial_speed_mps;
  cut_in_done_.assign(cfg_.events.size(), false);
  can_.speed_mps = cfg_.initial_speed_mps;
  can_.set_speed_mps = set_speed_mps_;
}

bool Simulation::event_active(const std::string& name) const {
  for (const auto& e : cfg_.events)
    if (e.name == name && t_s_ >= e.start_s && t_s_ < e.end_s) return true;
  return false;
}

bool Simulation::finished() const {
  return cfg_.start_mm - ego_.position_m() / kMetersPerMile <= cfg_.end_mm;
}

bool Simulation::on_can_frame(const can_to_ros::Frame& frame) {
  if (frame.id != 0x343 || frame.is_extended) return true;
  const AccCommand c = decode_acc_control(frame);
  if (!c.ok) {
    ++bad_commands_;
    return false;
  }
  ++commands_;
  command_mps2_ = c.accel_mps2;
  last_command_t_s_ = t_s_;
  if (c.cancel_req && can_.cruise_active) {  // the stack asked the car to cancel cruise
    can_.cruise_active = false;
    can_.cruise_state = 0;
  }
  return true;
}

void Simulation::apply_driver(double t) {
  while (next_driver_action_ < cfg_.driver.size() && cfg_.driver[next_driver_action_].t_s <= t) {
    const DriverAction& a = cfg_.driver[next_driver_action_++];
    switch (a.kind) {
      case DriverAction::kEngage:
        can_.cruise_active = true;
        can_.cruise_state = 8;
        can_.brake_pressed = false;
        break;
      case DriverAction::kBrake:
        can_.cruise_active = false;
        can_.cruise_state = 0;
        can_.brake_pressed = true;
        break;
      case DriverAction::kSetSpeed: set_speed_mps_ = mph_to_mps(a.set_speed_mph); break;
      case DriverAction::kMode: can_.drive_mode = a.mode; break;
    }
  }
  // The brake pedal is released a moment after the tap.
  if (can_.brake_pressed && !can_.cruise_active) {
    for (const auto& a : cfg_.driver)
      if (a.kind == DriverAction::kBrake && t - a.t_s > 0.5 && t - a.t_s < 0.5 + cfg_.dt_s * 1.5) can_.brake_pressed = false;
  }
}

double Simulation::manual_accel() const {
  // The human driver: the set speed as the desired speed, following the car ahead.
  const Vehicle* lead = traffic_.leader_of(ego_.position_m(), cfg_.ego_lane);
  const double gap = lead ? lead->position_m - lead->length_m - ego_.position_m()
                          : std::numeric_limits<double>::infinity();
  CarFollowingParams human = cfg_.traffic_params.follow;
  human.time_headway_s = 1.5;
  return follow_accel_mps2(human, ego_.speed_mps(), set_speed_mps_, gap, lead ? lead->speed_mps : 0.0);
}

StepOutput Simulation::step() {
  StepOutput out;
  const double dt = cfg_.dt_s;
  apply_driver(t_s_);

  // Cut-in events: a neighbour moves into the ego's lane ahead.
  for (size_t i = 0; i < cfg_.events.size(); ++i) {
    const auto& e = cfg_.events[i];
    if (e.name == "cut_in" && !cut_in_done_[i] && t_s_ >= e.start_s) {
      cut_in_done_[i] = true;
      traffic_.cut_in(cfg_.field_t0_s + t_s_, ego_.position_m(), cfg_.ego_lane, e.value);
    }
  }

  const bool fresh = t_s_ - last_command_t_s_ <= cfg_.command_timeout_s;
  double request;
  if (can_.cruise_active) {
    request = fresh ? command_mps2_ : 0.0;
  } else {
    request = manual_accel();
  }
  const double field_t = cfg_.field_t0_s + t_s_;
  if (can_.cruise_active) ego_.step(request, dt);
  else ego_.step_manual(request, dt);
  t_s_ += dt;
  traffic_.step(field_t, dt, ego_.position_m(), ego_.speed_mps(), cfg_.ego_lane);

  // What the car's ECUs report.
  can_.speed_mps = ego_.speed_mps();
  can_.accel_mps2 = ego_.actuator_accel_mps2();
  can_.set_speed_mps = set_speed_mps_;
  can_.gas_released = true;
  can_.radar_on = !event_active("radar_dropout");
  can_.lead = radar_.lead(traffic_.vehicles(), ego_.position_m(), ego_.speed_mps(), cfg_.ego_lane);
  if (t_s_ >= next_radar_t_s_) {
    can_.tracks = radar_.scan(t_s_, traffic_.vehicles(), ego_.position_m(), ego_.speed_mps(),
                              ego_.accel_mps2(), cfg_.ego_lane);
    next_radar_t_s_ += 1.0 / CanEmitter::kRadarHz;
  }
  out.frames = emitter_.frames_due(t_s_, can_);
  if (event_active("bus_errors")) {
    for (const auto& f : out.frames) {
      if (f.id != can_to_ros::dbc::Speed::kId || f.is_extended) continue;
      can_to_ros::Frame bad = f;
      if (bus_error_frames_++ % 2 == 0) bad.data[bad.dlc - 1] ^= 0x01;  // the checksum byte, off
      else bad.dlc = 3;                                                  // SPEED is 8 bytes
      out.bus_error_frames.push_back(bad);
    }
  }

  const double mm = cfg_.start_mm - ego_.position_m() / kMetersPerMile;
  if (t_s_ >= next_gps_t_s_) {
    next_gps_t_s_ += 1.0 / cfg_.gps_hz;
    GpsFix fix;
    fix.t_s = t_s_;
    fix.speed_mps = ego_.speed_mps();
    fix.valid = line_ && line_->contains(mm) && !event_active("gps_loss");
    if (fix.valid) {
      const gps2vsl::LatLon p = line_->position(mm);
      fix.position = {p.lat_deg, p.lon_deg};
      fix.course_deg = line_->course_deg(mm, gps2vsl::Direction::West);
      if (cfg_.gps_noise_m > 0) {
        std::normal_distribution<double> n(0.0, cfg_.gps_noise_m);
        fix.position.latitude_deg += n(rng_) / 111320.0;
        fix.position.longitude_deg += n(rng_) / (111320.0 * std::cos(fix.position.latitude_deg * M_PI / 180.0));
      }
    }
    out.gps = fix;
  }

  Truth& tr = out.truth;
  tr.t_s = t_s_;
  tr.ego_position_m = ego_.position_m();
  tr.ego_mile_marker = mm;
  tr.ego_speed_mps = ego_.speed_mps();
  tr.ego_accel_mps2 = ego_.accel_mps2();
  tr.accel_request_mps2 = can_.cruise_active ? request : 0.0;
  tr.cruise_engaged = can_.cruise_active;
  tr.command_fresh = fresh;
  const Vehicle* lead = traffic_.leader_of(ego_.position_m() - 0.5 - 4.8, cfg_.ego_lane);
  // (searched from just behind the ego's front so an overlapping vehicle still counts)
  tr.gap_m = std::numeric_limits<double>::infinity();
  tr.time_headway_s = std::numeric_limits<double>::infinity();
  if (lead) {
    tr.lead_present = true;
    tr.lead_id = lead->id;
    tr.gap_m = lead->position_m - lead->length_m - ego_.position_m();
    tr.lead_speed_mps = lead->speed_mps;
    if (ego_.speed_mps() > 0.1) tr.time_headway_s = std::max(0.0, tr.gap_m) / ego_.speed_mps();
  }
  tr.collision = lead && tr.gap_m <= 0.0;
  if (tr.collision && !in_collision_) ++collisions_;
  in_collision_ = tr.collision;
  tr.collisions = collisions_;
  // The gantry whose range (0.15 mile before it) the ego entered last, westbound.
  tr.posted_limit_mph = std::nan("");
  const Gantry* g = nullptr;
  for (const auto& x : gantries_)
    if (x.mm >= mm - 0.15 && (!g || x.mm < g->mm)) g = &x;
  if (g && g->mm - mm < 0.5 + 0.15) {  // within half a mile behind: its limit still holds
    tr.gantry_id = g->id;
    tr.posted_limit_mph = posted_mph_at(schedule_, g->id, field_t);
  }
  tr.field_speed_mps = cfg_.traffic ? field_(mm, field_t, cfg_.ego_lane) : 0.0;
  std::string ev;
  for (const char* n : {"gps_loss", "radar_dropout", "feed_outage", "bus_errors"})
    if (event_active(n)) ev += (ev.empty() ? "" : ",") + std::string(n);
  tr.events = ev;
  return out;
}

}  // namespace middleway_sim
