// SimNodeConfig validation and the loading of one drive's data; see sim_node_config.h.
#include "middleway_sim/core/sim_node_config.h"

#include <cmath>
#include <stdexcept>

namespace middleway_sim {

middleway::ParamCheck validate(const SimNodeConfig& c) {
  middleway::ParamCheck k;
  k.range("duration_s", c.duration_s, 0.0, 86400.0);
  k.range("time_factor", c.time_factor, 0.0, 1000.0);
  k.above("truth_rate_hz", c.truth_rate_hz, 0.0, 100.0);
  k.above("progress_period_s", c.progress_period_s, 0.0, 86400.0);
  k.above("wait_for_stack_s", c.wait_for_stack_s, 0.0, 3600.0);
  k.above("step_timeout_s", c.step_timeout_s, 0.0, 600.0);
  k.above("sender_rate_hz", c.sender_rate_hz, 0.0, 1000.0);
  k.above("vsl_rate_hz", c.vsl_rate_hz, 0.0, 1000.0);
  k.integer("seed", c.seed, 0, 2147483647);
  const SimConfig& s = c.sim;
  // The mapped I-24 corridor (gps2vsl's mile-marker table) runs from MM 53 to 81.
  k.range("start_mm", s.start_mm, 53.0, 80.99);
  k.range("end_mm", s.end_mm, 53.0, 80.99);
  k.require(!(std::isfinite(s.start_mm) && std::isfinite(s.end_mm)) || s.end_mm < s.start_mm,
            "parameters 'end_mm' and 'start_mm': westbound needs end_mm < start_mm");
  k.integer("ego_lane", s.ego_lane, 1, 4);
  k.range("initial_speed_mps", s.initial_speed_mps, 0.0, 45.0);
  k.range("start_offset_s", s.field_t0_s, 0.0, 86400.0);
  k.range("gps_noise_m", s.gps_noise_m, 0.0, 100.0);
  k.above("leader_gap_m", s.traffic_params.scripted_leader_gap_m, 0.0, 1000.0);
  k.range("radar_dropout_probability", s.radar.dropout_probability, 0.0, 1.0);
  k.range("radar_long_noise_m", s.radar.long_noise_m, 0.0, 10.0);
  k.range("radar_speed_noise_mps", s.radar.speed_noise_mps, 0.0, 10.0);
  k.require(!s.traffic || !c.rds.empty(), "parameter 'traffic' = true needs parameter 'rds' (the RDS speed field)");
  return k;
}

SimWorld load_world(const SimNodeConfig& c) {
  SimWorld w;
  SimConfig cfg = c.sim;
  cfg.traffic_params.seed = static_cast<unsigned>(c.seed);
  cfg.radar.seed = static_cast<unsigned>(c.seed) + 6;
  cfg.driver = parse_driver_script(c.driver);
  cfg.events = parse_events(c.events);
  if (!c.rds.empty()) w.field = std::make_unique<RdsSpeedField>(RdsSpeedField::load(c.rds));
  if (cfg.traffic && !w.field) throw std::runtime_error("traffic needs ~rds");
  if (!c.leader.empty()) w.leader = std::make_unique<LeaderProfile>(LeaderProfile::load(c.leader));
  if (!c.mm_locations.empty())
    w.line = std::make_unique<MileMarkerLine>(MileMarkerLine::from_csv_file(c.mm_locations));
  if (!c.gantries.empty()) w.gantries = load_westbound_gantries(c.gantries);
  if (!c.schedule.empty()) w.schedule = load_vsl_schedule_csv(c.schedule);
  SpeedField f;
  if (w.field) {
    const RdsSpeedField* fp = w.field.get();
    f = [fp](double mm, double t, int lane) { return fp->speed_mps(mm, t, lane); };
  }
  // ROS time = epoch + field time: the real morning's unix time with RDS data (so bags carry
  // the real clock), else kNoFieldEpochS. The schedule's time_s is ROS time.
  const double epoch = w.field ? w.field->start_unix_s() : kNoFieldEpochS;
  w.clock0_s = epoch + cfg.field_t0_s;
  for (auto& ch : w.schedule) ch.t_s -= epoch;
  w.sim = std::make_unique<Simulation>(cfg, f, w.leader.get(), w.line.get(), w.gantries, w.schedule);
  return w;
}

}  // namespace middleway_sim
