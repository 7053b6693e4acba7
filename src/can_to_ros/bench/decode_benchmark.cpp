// Decoder throughput (frames/s) of the generated codec on the frames of a log, by default the
// sample drive: ~69 % radar (TRACK_A/B at 20 Hz x 16 x 2), the rest powertrain, like the car's
// bus mix. Run by bench/compare_cantools.py next to cantools on the same frames.
//   can_to_ros_decode_benchmark [--log FILE] [google benchmark flags]
#include <benchmark/benchmark.h>

#include <cstring>
#include <string>
#include <vector>

#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/core/log_sources.h"
#include "can_to_ros/core/vehicle_state_assembler.h"

namespace {

std::vector<can_to_ros::Frame>& frames() {
  static std::vector<can_to_ros::Frame> f;
  return f;
}

// Typed dispatch: every signal of every known frame into its struct (length + checksum checked).
void BM_TypedDispatch(benchmark::State& state) {
  const auto& fs = frames();
  double sink = 0;
  for (auto _ : state) {
    for (const can_to_ros::Frame& f : fs) {
      can_to_ros::dbc::dispatch(f.id, f.is_extended, f.data.data(), f.dlc, [&](const auto& m) {
        benchmark::DoNotOptimize(&m);
        sink += 1;
      });
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(fs.size()));
}

// Generic (by-name table) decode: what can_decode does per frame, minus the JSON.
void BM_GenericDecode(benchmark::State& state) {
  const auto& fs = frames();
  std::vector<can_to_ros::codec::SignalValue> values(256);
  for (auto _ : state) {
    for (const can_to_ros::Frame& f : fs) {
      const auto* m = can_to_ros::dbc::findMessage(f.id, f.is_extended);
      if (m) benchmark::DoNotOptimize(m->decode(f.data.data(), f.dlc, values.data()));
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(fs.size()));
}

// The node's whole per-frame path: decode + vehicle/cruise/lead/radar-cycle assembly.
void BM_Assembler(benchmark::State& state) {
  const auto& fs = frames();
  can_to_ros::VehicleStateAssembler a;
  for (auto _ : state) {
    for (const can_to_ros::Frame& f : fs) benchmark::DoNotOptimize(a.onFrame(f));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(fs.size()));
}

BENCHMARK(BM_TypedDispatch)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GenericDecode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Assembler)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::string log = CAN_TO_ROS_SAMPLE_LOG;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--log") == 0 && i + 1 < argc) log = argv[++i];
    else args.push_back(argv[i]);
  }
  can_to_ros::LogFrameSource src(log, can_to_ros::guessLogFormat(log));
  can_to_ros::Frame f;
  while (src.read(&f, 0) == can_to_ros::ReadStatus::kFrame) frames().push_back(f);
  size_t radar = 0;
  for (const auto& fr : frames()) radar += (fr.id >= 0x180 && fr.id < 0x1A0);
  benchmark::AddCustomContext("log", log);
  benchmark::AddCustomContext("frames", std::to_string(frames().size()));
  benchmark::AddCustomContext("radar_share", std::to_string(frames().empty() ? 0.0 : double(radar) / frames().size()));
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
