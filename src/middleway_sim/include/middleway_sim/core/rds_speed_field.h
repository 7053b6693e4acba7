// The space-time speed field of the real I-24 roadside radar (RDS) data: 30 s samples per
// station and lane, in the layout of shared/data/i24/rds (ASMx):
//   tdot_milemarker,time_unix_fix,lane{1..4}_{speed,volume,occ},milemarker  (speeds in mph)
// Queried by mile marker (the `milemarker` column, the station's calculated position), time
// and lane, with bilinear interpolation between stations and samples.
//
// Cleaning rule (written down so that results can be traced to the data):
//  1. a lane speed that is empty, NaN, <= 0 or > 100 mph is missing;
//  2. a missing lane takes the mean of the station's valid lanes at that time;
//  3. a station-time with no valid lane (or no row) takes the linear interpolation in time of
//     that station's valid samples (the nearest sample at the ends);
//  4. a station without any valid sample is dropped.
// Queries outside the stations' mile-marker span or the file's time span are held at the edge.
#pragma once

#include <string>
#include <vector>

#include "middleway_sim/core/csv.h"

namespace middleway_sim {

class RdsSpeedField {
 public:
  static constexpr int kLanes = 4;

  // Throws std::runtime_error naming the file (and line) on a missing column, a bad number,
  // a duplicate station-time, or fewer than 2 usable stations or time samples.
  static RdsSpeedField load(const std::string& path);
  static RdsSpeedField parse(const std::string& csv_text, const std::string& name);

  // Speed in m/s at mile marker mm, t_s seconds after the first sample, lane 1..4.
  double speed_mps(double mm, double t_s, int lane) const;
  // Mean over the four lanes.
  double mean_speed_mps(double mm, double t_s) const;

  double start_unix_s() const { return start_unix_s_; }
  double duration_s() const { return times_s_.back(); }
  double sample_period_s() const { return times_s_.size() > 1 ? times_s_[1] - times_s_[0] : 0; }
  double min_mm() const { return mm_.front(); }
  double max_mm() const { return mm_.back(); }
  const std::vector<double>& station_mm() const { return mm_; }
  size_t samples() const { return times_s_.size(); }
  size_t cells_missing() const { return cells_missing_; }  // lane-cells filled by rules 2-3
  size_t cells_total() const { return mm_.size() * times_s_.size() * kLanes; }
  size_t stations_dropped() const { return stations_dropped_; }
  // Raw grid value (m/s) after cleaning, for tests: station index, time index, lane 1..4.
  double cell_mps(size_t station, size_t time, int lane) const;

 private:
  static RdsSpeedField from_table(const CsvTable& table);

  std::vector<double> mm_;       // ascending
  std::vector<double> times_s_;  // ascending, from 0
  double start_unix_s_ = 0.0;
  std::vector<float> mps_;       // [station][time][lane]
  size_t cells_missing_ = 0;
  size_t stations_dropped_ = 0;
};

}  // namespace middleway_sim
