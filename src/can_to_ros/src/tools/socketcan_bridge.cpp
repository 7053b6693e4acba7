// socketcan_bridge: the SocketCAN path without ROS, for the car's bench and the qemu test.
//
//   socketcan_bridge rx --iface vcan0 [--bus 0] [--ids 0xB4,0x1D2] [--count N] [--duration S]
//       one JSON line per frame: kernel receive stamp (t), bus, id, payload, and name, signals
//       and checksum_ok decoded by the generated codec (the project's DBC);
//       a status line whenever the interface state changes; a summary line at the end.
//   socketcan_bridge tx --iface vcan0 --script FILE [--rate-hz 30] [--allow 0x343]
//                       [--forbidden-id 0x2E4] [--max-age-s 0.2] [--read-only]
//       feeds a scripted drive through the AccelCommandGate and sends ACC_CONTROL at the fixed
//       rate; one JSON line per tick (reason, command, sent) and a summary line.
//       Script lines (times in seconds since start, monotonic clock):
//         "<t_s> cruise <0|1>"            controls allowed from then on (refreshed every tick,
//                                          as PCM_CRUISE repeats on the car)
//         "<t_s> accel <mps2|nan|inf> [<age_s>]"  the controller publishes this command every
//                                          tick from then on, stamped age_s in the past
//         "<t_s> silence"                 the controller stops publishing
//         "<t_s> end"
// Exit codes: 0 ok, 2 bad usage or script.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "can_to_ros/core/accel_command.h"
#include "can_to_ros/core/codec_registry.h"
#include "can_to_ros/core/socketcan.h"

using namespace can_to_ros;
using nlohmann::json;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }


int usage(const std::string& why) {
  std::cerr << "socketcan_bridge: " << why << "\n"
            << "usage: socketcan_bridge rx --iface IF [--bus N] [--ids LIST] [--count N] "
               "[--duration S]\n"
            << "       socketcan_bridge tx --iface IF --script FILE [--rate-hz HZ] "
               "[--allow LIST] [--forbidden-id ID] [--max-age-s S] [--read-only]\n";
  return 2;
}

std::string hex(const Frame& f) {
  static const char* d = "0123456789ABCDEF";
  std::string s;
  for (int i = 0; i < f.dlc; ++i) {
    s += d[f.data[i] >> 4];
    s += d[f.data[i] & 15];
  }
  return s;
}

void emit(const json& j) {
  std::fputs(j.dump().c_str(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

json rxCounters(const SocketCanRxCounters& c) {
  return {{"frames", c.frames},          {"error_frames", c.error_frames},
          {"bus_off", c.bus_off},        {"controller_errors", c.controller_errors},
          {"protocol_errors", c.protocol_errors}, {"ack_errors", c.ack_errors},
          {"lost_arbitration", c.lost_arbitration}, {"restarted", c.restarted},
          {"kernel_drops", c.kernel_drops}, {"unstamped", c.unstamped},
          {"opens", c.opens},            {"open_failures", c.open_failures},
          {"disconnects", c.disconnects}};
}

struct Args {
  std::string mode, iface, script, ids, allow = "0x343";
  int bus = 0;
  long count = -1;
  double duration_s = -1, rate_hz = AccelSenderConfig{}.rate_hz, max_age_s = AccelGateConfig{}.max_command_age_s;
  long forbidden_id = -1;
  bool read_only = false;
};

int runRx(const Args& a) {
  SocketCanOptions o;
  o.iface = a.iface;
  o.bus = static_cast<uint8_t>(a.bus);
  std::string err;
  if (!parseCanIdList(a.ids, &o.id_filter, &err)) return usage(err);
  SocketCanSource src(o);
  const CompiledDbc& dbc = compiledDbcs().front();  // the project's DBC
  const double t_end = a.duration_s > 0 ? monotonicNow_s() + a.duration_s : INFINITY;
  std::string last_status;
  long n = 0;
  Frame f;
  while (!g_stop && (a.count < 0 || n < a.count) && monotonicNow_s() < t_end) {
    const ReadStatus st = src.read(&f, 0.1);
    if (src.status() != last_status) {
      last_status = src.status();
      emit({{"event", "status"}, {"connected", src.connected()}, {"status", last_status}});
      std::cerr << "socketcan_bridge: " << last_status << "\n";
    }
    if (st != ReadStatus::kFrame) continue;
    const double now = realtimeNow_s();
    // Decoded by the generated codec: name, signals (physical values), checksum_ok.
    std::string decoded;
    frameToJson(dbc, f, &decoded);
    json j = json::parse(decoded);
    j["lag_s"] = now - f.stamp_s;
    j["ext"] = f.is_extended;
    j["err"] = f.is_error;
    j["dlc"] = f.dlc;
    j["data"] = hex(f);
    emit(j);
    ++n;
  }
  emit({{"event", "summary"}, {"status", src.status()}, {"counters", rxCounters(src.counters())}});
  return 0;
}

struct ScriptEvent {
  double t_s;
  std::string what;
  double value;
  double age_s;
};

bool readScript(const std::string& path, std::vector<ScriptEvent>* events, std::string* err) {
  std::ifstream in(path);
  if (!in) {
    *err = "cannot open script " + path;
    return false;
  }
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    ScriptEvent e{0, "", 0, 0};
    std::string value;
    if (!(ss >> e.t_s >> e.what)) {
      *err = path + ":" + std::to_string(lineno) + ": expected '<t_s> <cruise|accel|end> ...'";
      return false;
    }
    if (e.what == "cruise" || e.what == "accel") {
      if (!(ss >> value)) {
        *err = path + ":" + std::to_string(lineno) + ": missing value";
        return false;
      }
      e.value = std::strtod(value.c_str(), nullptr);  // accepts nan, inf
      ss >> e.age_s;
    } else if (e.what != "end" && e.what != "silence") {
      *err = path + ":" + std::to_string(lineno) + ": unknown event '" + e.what + "'";
      return false;
    }
    events->push_back(e);
  }
  return true;
}

int runTx(const Args& a) {
  std::vector<ScriptEvent> events;
  std::string err;
  if (a.script.empty()) return usage("tx needs --script");
  if (!readScript(a.script, &events, &err)) return usage(err);
  std::vector<uint32_t> allow;
  if (!parseCanIdList(a.allow, &allow, &err)) return usage(err);
  // The same configuration, defaults and validation as the sender nodelet.
  AccelSenderConfig cfg;
  cfg.gate.read_only = a.read_only;
  cfg.gate.max_command_age_s = a.max_age_s;
  cfg.rate_hz = a.rate_hz;
  cfg.bus = a.bus;
  cfg.iface = a.iface;
  cfg.allowed_ids.assign(allow.begin(), allow.end());
  // The chime only when ACC_HUD is on the allow-list given (the script has no warnings).
  cfg.fcw_chime = std::find(allow.begin(), allow.end(), kAccHudId) != allow.end();
  const middleway::ParamCheck check = cfg.validate();
  if (!check.ok()) return usage(check.message());

  SocketCanOptions o;
  o.iface = a.iface;
  o.bus = static_cast<uint8_t>(a.bus);
  o.reconnect_max_s = cfg.reconnect_max_s;
  SocketCanSink sink(o);
  AccelCommandSender sender(cfg, &sink);
  double t_end = INFINITY;
  for (const auto& e : events) {
    if (e.what == "end") t_end = std::min(t_end, e.t_s);
  }
  if (!std::isfinite(t_end)) return usage("script needs an '<t_s> end' line");

  const double period = 1.0 / a.rate_hz;
  const double t0 = monotonicNow_s();
  size_t next_event = 0;
  bool cruise = false;
  bool have_cruise = false;
  bool publishing = false;
  double cmd_mps2 = 0.0, cmd_age_s = 0.0;
  uint64_t ticks = 0, forbidden_attempts = 0;
  timespec wake{};
  clock_gettime(CLOCK_MONOTONIC, &wake);
  while (!g_stop) {
    const double t = monotonicNow_s() - t0;
    if (t >= t_end) break;
    while (next_event < events.size() && events[next_event].t_s <= t) {
      const ScriptEvent& e = events[next_event++];
      if (e.what == "cruise") {
        cruise = e.value != 0.0;
        have_cruise = true;
      } else if (e.what == "accel") {
        publishing = true;
        cmd_mps2 = e.value;
        cmd_age_s = e.age_s;
      } else if (e.what == "silence") {
        publishing = false;
      }
    }
    if (publishing) sender.gate().onCommand(t - cmd_age_s, cmd_mps2);
    // PCM_CRUISE repeats at ~33 Hz on the car: refresh the state every tick.
    if (have_cruise) sender.gate().onCruiseState(t, cruise);
    const auto tick = sender.tick(t);
    ++ticks;
    if (a.forbidden_id >= 0) {  // a frame the allow-list must stop
      Frame bad = tick.frame;
      bad.id = static_cast<uint32_t>(a.forbidden_id);
      bad.dlc = 8;
      sender.allow_list().send(bad);
      ++forbidden_attempts;
    }
    emit({{"t", t},
          {"reason", toString(tick.decision.reason)},
          {"transmit", tick.decision.transmit},
          {"actuate", tick.decision.command.actuate},
          {"accel_mps2", tick.decision.command.accel_mps2},
          {"clamped", tick.decision.clamped},
          {"sent", tick.sent},
          {"data", tick.decision.transmit ? hex(tick.frame) : ""}});
    // Absolute deadlines: the rate does not drift with the loop's own run time.
    wake.tv_nsec += static_cast<long>(period * 1e9);
    while (wake.tv_nsec >= 1000000000L) {
      wake.tv_nsec -= 1000000000L;
      ++wake.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
  }
  json reasons;
  for (int r = 0; r < static_cast<int>(GateReason::kCount); ++r) {
    reasons[toString(static_cast<GateReason>(r))] = sender.gate().count(static_cast<GateReason>(r));
  }
  const auto& tc = sink.counters();
  emit({{"event", "summary"},
        {"ticks", ticks},
        {"reasons", reasons},
        {"clamped", sender.gate().clamped_count()},
        {"allow_list", sender.allow_list().describe()},
        {"refused", sender.allow_list().refused()},
        {"forbidden_attempts", forbidden_attempts},
        {"allowed_sent", sender.allow_list().sent()},
        {"sink", {{"sent", tc.sent}, {"enobufs", tc.enobufs}, {"other_errors", tc.other_errors},
                  {"not_connected", tc.not_connected}, {"opens", tc.opens},
                  {"status", sink.status()}}}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (argc < 2) return usage("missing mode (rx or tx)");
  Args a;
  a.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    std::string v;
    if (k == "--read-only") {
      a.read_only = true;
    } else if (!val(&v)) {
      return usage("missing value for " + k);
    } else if (k == "--iface") {
      a.iface = v;
    } else if (k == "--bus") {
      a.bus = std::atoi(v.c_str());
    } else if (k == "--ids") {
      a.ids = v;
    } else if (k == "--count") {
      a.count = std::atol(v.c_str());
    } else if (k == "--duration") {
      a.duration_s = std::atof(v.c_str());
    } else if (k == "--script") {
      a.script = v;
    } else if (k == "--rate-hz") {
      a.rate_hz = std::atof(v.c_str());
    } else if (k == "--allow") {
      a.allow = v;
    } else if (k == "--forbidden-id") {
      a.forbidden_id = std::strtol(v.c_str(), nullptr, 0);
    } else if (k == "--max-age-s") {
      a.max_age_s = std::atof(v.c_str());
    } else {
      return usage("unknown option " + k);
    }
  }
  if (a.iface.empty()) return usage("--iface is required");
  if (a.mode == "rx") return runRx(a);
  if (a.mode == "tx") return runTx(a);
  return usage("unknown mode '" + a.mode + "'");
}
