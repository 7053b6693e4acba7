// SocketCAN behind the frame-source factory; see socketcan_source.h.
#include "can_to_ros/core/socketcan_source.h"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "can_to_ros/dbc/codec.h"

namespace can_to_ros {
namespace {

void addBus(const std::string& prefix, const SocketCanSource::Snapshot& s,
            std::vector<std::pair<std::string, std::string>>* v) {
  const SocketCanRxCounters& c = s.counters;
  auto add = [&](const char* k, uint64_t n) { v->emplace_back(prefix + k, std::to_string(n)); };
  v->emplace_back(prefix + "status", s.status);
  add("frames", c.frames);
  add("error_frames", c.error_frames);
  add("bus_off", c.bus_off);
  add("controller_errors", c.controller_errors);
  add("protocol_errors", c.protocol_errors);
  add("ack_errors", c.ack_errors);
  add("lost_arbitration", c.lost_arbitration);
  add("restarted", c.restarted);
  add("kernel_drops", c.kernel_drops);
  add("unstamped", c.unstamped);
  add("opens", c.opens);
  add("open_failures", c.open_failures);
  add("disconnects", c.disconnects);
}

}  // namespace

SocketCanBusSet::SocketCanBusSet(const std::vector<SocketCanOptions>& buses) {
  for (const auto& o : buses) buses_.push_back(std::make_unique<SocketCanSource>(o));
  ready_.assign(buses_.size(), true);  // first call: try (and open) each one
}

std::string SocketCanBusSet::describe() const {
  std::string s = "socketcan:";
  for (size_t i = 0; i < buses_.size(); ++i) s += (i ? "," : "") + buses_[i]->options().iface;
  return s;
}

ReadStatus SocketCanBusSet::read(Frame* frame, double timeout_s) {
  const double deadline = monotonicNow_s() + std::max(0.0, timeout_s);
  std::vector<pollfd> fds(buses_.size());
  for (;;) {
    // Drain the buses the last poll found readable, round robin; a non-blocking read of a
    // disconnected bus also performs its reconnect attempt when due.
    for (size_t k = 0; k < buses_.size(); ++k) {
      const size_t i = (next_ + k) % buses_.size();
      if (!ready_[i] && buses_[i]->connected()) continue;
      if (buses_[i]->read(frame, 0.0) == ReadStatus::kFrame) {
        next_ = (i + 1) % buses_.size();
        return ReadStatus::kFrame;
      }
      ready_[i] = false;
    }
    const double left = deadline - monotonicNow_s();
    if (left <= 0) return ReadStatus::kTimeout;
    bool any_down = false;
    for (size_t i = 0; i < buses_.size(); ++i) {
      fds[i] = pollfd{buses_[i]->fd(), POLLIN, 0};  // fd -1 is ignored by poll
      any_down = any_down || !buses_[i]->connected();
    }
    // While a bus is down, wake at least every 50 ms to let it retry on its own schedule.
    const double wait = any_down ? std::min(left, 0.05) : left;
    const int n = poll(fds.data(), fds.size(), static_cast<int>(std::ceil(wait * 1000.0)));
    for (size_t i = 0; i < buses_.size(); ++i) ready_[i] = n > 0 && fds[i].revents != 0;
  }
}

std::vector<SocketCanOptions> parseSocketCanInterfaces(const std::string& interfaces,
                                                       const std::vector<uint32_t>& ids) {
  std::vector<SocketCanOptions> out;
  std::stringstream ss(interfaces);
  std::string name;
  while (std::getline(ss, name, ',')) {
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name.empty()) continue;
    SocketCanOptions o;
    o.iface = name;
    o.bus = static_cast<uint8_t>(out.size());
    o.id_filter = ids;
    out.push_back(o);
  }
  return out;
}

std::vector<uint32_t> topicMapIds() {
  std::vector<uint32_t> ids;
  for (int i = 0; i < dbc::kMessageCount; ++i) {
    const codec::MessageInfo& m = dbc::messages()[i];
    if (dbc::topics::feeds(m.id, m.is_extended) != 0) ids.push_back(m.id);
  }
  return ids;
}

std::unique_ptr<FrameSource> makeSocketCanSource(const FrameSourceParams& p, std::string* error) {
  std::vector<uint32_t> ids;
  if (p.socketcan_id_filter == "topics") {
    ids = topicMapIds();
  } else if (!p.socketcan_id_filter.empty() && p.socketcan_id_filter != "none") {
    std::string why;
    if (!parseCanIdList(p.socketcan_id_filter, &ids, &why)) {
      if (error) *error = "socketcan id filter: " + why;
      return nullptr;
    }
  }
  const std::vector<SocketCanOptions> buses = parseSocketCanInterfaces(p.interface, ids);
  if (buses.empty()) {
    if (error) *error = "source socketcan needs ~interface (e.g. can0, or can0,can1 for two buses)";
    return nullptr;
  }
  if (buses.size() == 1) return std::make_unique<SocketCanSource>(buses.front());
  return std::make_unique<SocketCanBusSet>(buses);
}

bool socketCanDiagnostics(const FrameSource* source,
                          std::vector<std::pair<std::string, std::string>>* values,
                          std::string* problem) {
  std::vector<const SocketCanSource*> buses;
  if (auto* one = dynamic_cast<const SocketCanSource*>(source)) {
    buses.push_back(one);
  } else if (auto* set = dynamic_cast<const SocketCanBusSet*>(source)) {
    for (size_t i = 0; i < set->size(); ++i) buses.push_back(&set->bus(i));
  } else {
    return false;
  }
  problem->clear();
  for (const SocketCanSource* b : buses) {
    const SocketCanSource::Snapshot s = b->snapshot();
    addBus(b->options().iface + "_", s, values);
    if (!s.connected) *problem += (problem->empty() ? "" : "; ") + s.status;
    else if (s.counters.bus_off > 0 && s.counters.restarted < s.counters.bus_off)
      *problem += (problem->empty() ? "" : "; ") + b->options().iface + ": bus-off";
  }
  return true;
}

}  // namespace can_to_ros
