// A variable-speed-limit schedule DERIVED from the RDS speed field (no recording of the
// real I-24 VSL feed is public). The rule, evaluated every period_s for each westbound gantry:
//  1. downstream speed: the field's lane-mean speed at downstream_mi past the gantry in the
//     direction of travel (westbound: mile marker - downstream_mi), averaged over the last
//     average_s (the field's samples in that window);
//  2. rounded to the nearest multiple of step_mph and clamped to [min_mph, max_mph];
//  3. towards upstream, no gantry is more than max_upstream_step_mph above the next gantry
//     downstream (the corridor steps limits down gradually ahead of congestion);
//  4. a gantry's limit changes at most every min_hold_s.
// Written as the gps2vsl feed server's schedule CSV: `time_s,gantry_id,mph`, one row per
// gantry at the start and one per change.
#pragma once

#include "middleway_sim/core/csv.h"

#include <string>
#include <vector>

#include "middleway_sim/core/rds_speed_field.h"

namespace middleway_sim {

struct Gantry {
  int id = 0;
  double mm = 0.0;
};

// Reads the westbound gantries from gps2vsl's data/gantries.csv (`vsl_id,direction,
// mile_marker`) or from the original vsl_locations.csv (`vsl_id`, `calculated_milemarker`, and
// the direction "w" in its `latitude` column - a quirk of that table). Throws std::runtime_error naming the file on bad data or no westbound gantry.
std::vector<Gantry> load_westbound_gantries(const std::string& path);

struct VslRule {
  double downstream_mi = 0.5;
  double average_s = 120.0;
  double step_mph = 5.0;
  double min_mph = 30.0;
  double max_mph = 70.0;
  double max_upstream_step_mph = 10.0;
  double period_s = 30.0;
  double min_hold_s = 30.0;
};

struct VslChange {
  double t_s = 0.0;   // field time (seconds after the field's first sample)
  int gantry_id = 0;
  int mph = 0;
};

// The rule above over [t0_s, t0_s + duration_s] of the field.
std::vector<VslChange> derive_vsl_schedule(const RdsSpeedField& field,
                                          const std::vector<Gantry>& gantries, const VslRule& rule,
                                          double t0_s, double duration_s);

// The posted limit of a gantry at time t_s from a schedule (NaN before its first row).
double posted_mph_at(const std::vector<VslChange>& schedule, int gantry_id, double t_s);

// ROS time of field time 0 when a drive has no RDS field (a leader-only scenario).
constexpr double kNoFieldEpochS = 1.0e9;

// Reads a feed-server schedule CSV (`time_s,gantry_id,mph`, times as written). Throws
// std::runtime_error naming file and line on bad rows or limits outside 0-100 mph.
std::vector<VslChange> load_vsl_schedule_csv(const std::string& path);
std::vector<VslChange> parse_vsl_schedule_csv(const std::string& text, const std::string& name);
std::vector<VslChange> vsl_schedule_from_table(const CsvTable& table);

// Writes the feed server's CSV with times shifted by clock_offset_s (the ROS time of field
// time 0 in the simulation: time_s = clock_offset_s + t_s). `label` goes into a leading
// '#' comment line when not empty (the feed server wants none: pass ""). Throws std::runtime_error when the file cannot be written.
void write_vsl_schedule_csv(const std::string& path, const std::vector<VslChange>& schedule,
                            double clock_offset_s, const std::string& label);

}  // namespace middleway_sim
