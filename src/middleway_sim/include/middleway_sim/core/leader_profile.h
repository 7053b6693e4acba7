// A leader given as a CSV trajectory: `time_s,speed_mps[,lane]` (any recorded trajectory can
// be replayed as the car ahead). Speed is interpolated linearly, the lane holds from its row.
#pragma once

#include <string>
#include <vector>

#include "middleway_sim/core/csv.h"

namespace middleway_sim {

class LeaderProfile {
 public:
  // Throws std::runtime_error naming file and line: missing columns, non-increasing time,
  // negative or non-finite speed, lane outside 1..4, fewer than 2 rows.
  static LeaderProfile load(const std::string& path);
  static LeaderProfile parse(const std::string& csv_text, const std::string& name);

  double speed_mps(double t_s) const;
  int lane(double t_s) const;  // 0 when the file has no lane column (the ego's lane)
  bool has_lane() const { return has_lane_; }
  double duration_s() const { return t_.back(); }

 private:
  static LeaderProfile from_table(const CsvTable& table);

  std::vector<double> t_, v_;
  std::vector<int> lane_;
  bool has_lane_ = false;
};

}  // namespace middleway_sim
