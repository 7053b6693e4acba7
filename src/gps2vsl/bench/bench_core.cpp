// Google Benchmark of the per-fix work (built, not run by ctest):
//   devel/lib/gps2vsl/gps2vsl_bench_core
#include "gps2vsl/core/vsl_state_estimator.hpp"

#include <benchmark/benchmark.h>

#include <string>

using namespace gps2vsl;

namespace {
const std::string kData = GPS2VSL_DATA_DIR;

void BM_ProjectOnMileMarkerLine(benchmark::State& state) {
  const auto line = MileMarkerLine::from_csv_file(kData + "/mm_locations.csv");
  const LatLon p = line.position(61.234);
  for (auto _ : state) benchmark::DoNotOptimize(line.project(p));
}
BENCHMARK(BM_ProjectOnMileMarkerLine);

void BM_EstimatorOnFixAndState(benchmark::State& state) {
  VslStateEstimator est(MileMarkerLine::from_csv_file(kData + "/mm_locations.csv"),
                        Geofence::from_json_file(kData + "/corridor_polygon.json"),
                        GantryMap::from_csv_file(kData + "/gantries.csv"));
  double mm = 70.0, t = 0.0;
  for (auto _ : state) {
    est.on_fix({t, est.line().position(mm), 0});
    benchmark::DoNotOptimize(est.state(t));
    t += 0.1;
    mm -= 3.0 / kMetersPerMile;
    if (mm < 53.5) mm = 70.0, t += 100.0;
  }
}
BENCHMARK(BM_EstimatorOnFixAndState);
}  // namespace

BENCHMARK_MAIN();
