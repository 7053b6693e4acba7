// SocketCAN raw-socket source and sink; see socketcan.h.
#include "can_to_ros/core/socketcan.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

namespace can_to_ros {

double monotonicNow_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double realtimeNow_s() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {

std::string errnoText(int err) {
  if (err == EAFNOSUPPORT) return "this kernel has no SocketCAN (AF_CAN not supported)";
  if (err == ENODEV) return "no such interface";
  return std::strerror(err);
}

// Opens a raw CAN socket bound to iface. Returns the fd, or -1 with *why set. The interface
// must exist and be up: binding to a down interface succeeds but would receive nothing.
int openRawSocket(const std::string& iface, std::string* why) {
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    *why = "invalid interface name '" + iface + "'";
    return -1;
  }
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC | SOCK_NONBLOCK, CAN_RAW);
  if (fd < 0) {
    *why = errnoText(errno);
    return -1;
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    *why = errnoText(errno);
    close(fd);
    return -1;
  }
  const int ifindex = ifr.ifr_ifindex;
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
    *why = errnoText(errno);
    close(fd);
    return -1;
  }
  if (!(ifr.ifr_flags & IFF_UP)) {
    *why = "interface is down";
    close(fd);
    return -1;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    *why = std::string("bind: ") + errnoText(errno);
    close(fd);
    return -1;
  }
  return fd;
}

double nextBackoff_s(double min_s, double max_s, int failures_in_row) {
  const double b = min_s * std::pow(2.0, std::min(failures_in_row, 20));
  return std::min(std::max(b, min_s), max_s);
}

void countErrorClasses(uint32_t err_class, SocketCanRxCounters* c) {
  if (err_class & CAN_ERR_BUSOFF) ++c->bus_off;
  if (err_class & CAN_ERR_CRTL) ++c->controller_errors;
  if (err_class & CAN_ERR_PROT) ++c->protocol_errors;
  if (err_class & CAN_ERR_ACK) ++c->ack_errors;
  if (err_class & CAN_ERR_LOSTARB) ++c->lost_arbitration;
  if (err_class & CAN_ERR_RESTARTED) ++c->restarted;
}

}  // namespace

bool parseCanIdList(const std::string& text, std::vector<uint32_t>* ids, std::string* error) {
  ids->clear();
  std::string item;
  std::stringstream ss(text);
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    char* end = nullptr;
    errno = 0;
    const unsigned long v = std::strtoul(item.c_str(), &end, 0);
    if (errno != 0 || end == item.c_str() || *end != '\0' || v > CAN_EFF_MASK) {
      if (error) *error = "bad CAN id '" + item + "' (expected e.g. 0x343 or 835)";
      return false;
    }
    ids->push_back(static_cast<uint32_t>(v));
  }
  return true;
}

// ---------------------------------------------------------------- source

void SocketCanSource::setStatus(std::string s) {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  status_ = std::move(s);
}

SocketCanSource::Snapshot SocketCanSource::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return Snapshot{fd_ >= 0, status_, counters_};
}

SocketCanSource::SocketCanSource(SocketCanOptions options) : options_(std::move(options)) {
  status_ = options_.iface + ": not opened yet";
}

SocketCanSource::~SocketCanSource() {
  if (fd_ >= 0) close(fd_);
}

std::string SocketCanSource::describe() const { return "socketcan:" + options_.iface; }

double SocketCanSource::backoff_s() const {
  return nextBackoff_s(options_.reconnect_min_s, options_.reconnect_max_s, failures_in_row_ - 1);
}

bool SocketCanSource::tryOpen() {
  std::string why;
  const int fd = openRawSocket(options_.iface, &why);
  if (fd < 0) {
    {
      std::lock_guard<std::mutex> lock(snapshot_mutex_);
      ++counters_.open_failures;
    }
    ++failures_in_row_;
    std::ostringstream s;
    s << options_.iface << ": " << why << " (retrying in " << backoff_s() << " s)";
    setStatus(s.str());
    next_open_mono_s_ = monotonicNow_s() + backoff_s();
    return false;
  }
  // Kernel-side id filter: the socket only wakes for ids we decode. Error frames pass the
  // separate error mask, not this filter.
  if (!options_.id_filter.empty()) {
    std::vector<can_filter> filters;
    for (uint32_t id : options_.id_filter) {
      can_filter f{};
      if (id > CAN_SFF_MASK) {
        f.can_id = (id & CAN_EFF_MASK) | CAN_EFF_FLAG;
        f.can_mask = CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
      } else {
        f.can_id = id;
        f.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
      }
      filters.push_back(f);
    }
    setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
               static_cast<socklen_t>(filters.size() * sizeof(can_filter)));
  }
  const can_err_mask_t err_mask = options_.receive_error_frames ? CAN_ERR_MASK : 0;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask));
  const int on = 1;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on));  // accept CAN FD too
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
  setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on));
  {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    fd_ = fd;
    ++counters_.opens;
  }
  failures_in_row_ = 0;
  have_drop_count_ = false;
  setStatus("receiving on " + options_.iface);
  return true;
}

void SocketCanSource::disconnect(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    ++counters_.disconnects;
  }
  ++failures_in_row_;
  std::ostringstream s;
  s << options_.iface << ": " << why << " (reopening in " << backoff_s() << " s)";
  setStatus(s.str());
  next_open_mono_s_ = monotonicNow_s() + backoff_s();
}

ReadStatus SocketCanSource::read(Frame* frame, double timeout_s) {
  const double deadline = monotonicNow_s() + std::max(0.0, timeout_s);
  for (;;) {
    const double now = monotonicNow_s();
    if (fd_ < 0) {
      if (now >= next_open_mono_s_ && tryOpen()) continue;
      // Not usable yet: wait until the next attempt or the caller's deadline.
      const double wait = std::min(deadline, next_open_mono_s_) - now;
      if (now >= deadline) return ReadStatus::kTimeout;
      if (wait > 0) {
        timespec ts{static_cast<time_t>(wait), static_cast<long>((wait - std::floor(wait)) * 1e9)};
        nanosleep(&ts, nullptr);
      }
      continue;
    }

    canfd_frame cf{};
    iovec iov{&cf, sizeof(cf)};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t)) + 64];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) {
        const double left = deadline - monotonicNow_s();
        if (left <= 0) return ReadStatus::kTimeout;
        pollfd p{fd_, POLLIN, 0};
        const int ms = static_cast<int>(std::ceil(left * 1000.0));
        if (poll(&p, 1, ms) == 0) return ReadStatus::kTimeout;
        continue;  // readable, or an error pending: recvmsg reports it
      }
      // ENETDOWN (link set down), ENODEV (interface deleted), ...: reopen with back-off.
      disconnect(err == ENETDOWN ? std::string("interface went down") : errnoText(err));
      continue;
    }
    if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) continue;

    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    bool stamped = false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        frame->stamp_s = static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
        stamped = true;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        if (have_drop_count_) counters_.kernel_drops += drops - last_drop_count_;
        else counters_.kernel_drops += drops;
        last_drop_count_ = drops;
        have_drop_count_ = true;
      }
    }
    if (!stamped) {
      frame->stamp_s = realtimeNow_s();
      ++counters_.unstamped;
    }
    frame->bus = options_.bus;
    frame->is_extended = (cf.can_id & CAN_EFF_FLAG) != 0;
    frame->is_error = (cf.can_id & CAN_ERR_FLAG) != 0;
    frame->id = frame->is_error ? (cf.can_id & CAN_ERR_MASK)
                                : (cf.can_id & (frame->is_extended ? CAN_EFF_MASK : CAN_SFF_MASK));
    frame->dlc = std::min<uint8_t>(cf.len, n == static_cast<ssize_t>(CAN_MTU) ? 8 : 64);
    frame->data.fill(0);
    std::memcpy(frame->data.data(), cf.data, frame->dlc);
    if (frame->is_error) {
      ++counters_.error_frames;
      countErrorClasses(frame->id, &counters_);
    } else {
      ++counters_.frames;
    }
    return ReadStatus::kFrame;
  }
}

// ---------------------------------------------------------------- sink

SocketCanSink::SocketCanSink(SocketCanOptions options) : options_(std::move(options)) {
  status_ = options_.iface + ": not opened yet";
  ensureOpen();
}

SocketCanSink::~SocketCanSink() {
  if (fd_ >= 0) close(fd_);
}

std::string SocketCanSink::describe() const { return "socketcan:" + options_.iface; }

bool SocketCanSink::ensureOpen() {
  if (fd_ >= 0) return true;
  const double now = monotonicNow_s();
  if (now < next_open_mono_s_) return false;
  std::string why;
  const int fd = openRawSocket(options_.iface, &why);
  if (fd < 0) {
    ++failures_in_row_;
    const double b = nextBackoff_s(options_.reconnect_min_s, options_.reconnect_max_s,
                                   failures_in_row_ - 1);
    std::ostringstream s;
    s << options_.iface << ": " << why << " (retrying in " << b << " s)";
    status_ = s.str();
    next_open_mono_s_ = now + b;
    return false;
  }
  // A transmit-only socket: receive nothing, so its queue never fills.
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
  const int on = 1;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on));
  fd_ = fd;
  failures_in_row_ = 0;
  ++counters_.opens;
  status_ = "transmitting on " + options_.iface;
  return true;
}

bool SocketCanSink::send(const Frame& frame) {
  if (!ensureOpen()) {
    ++counters_.not_connected;
    return false;
  }
  canfd_frame cf{};
  const bool fd_frame = frame.dlc > 8;
  cf.can_id = frame.id & (frame.is_extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (frame.is_extended) cf.can_id |= CAN_EFF_FLAG;
  cf.len = std::min<uint8_t>(frame.dlc, fd_frame ? 64 : 8);
  std::memcpy(cf.data, frame.data.data(), cf.len);
  const size_t size = fd_frame ? CANFD_MTU : CAN_MTU;
  const ssize_t n = write(fd_, &cf, size);
  if (n == static_cast<ssize_t>(size)) {
    ++counters_.sent;
    if (failures_in_row_ != 0 || status_.compare(0, 12, "transmitting") != 0) {
      status_ = "transmitting on " + options_.iface;
    }
    return true;
  }
  const int err = n < 0 ? errno : EIO;
  if (err == ENOBUFS || err == EAGAIN) {
    ++counters_.enobufs;
    status_ = options_.iface + ": transmit queue full (ENOBUFS), frame dropped";
    return false;
  }
  ++counters_.other_errors;
  close(fd_);
  fd_ = -1;
  ++failures_in_row_;
  const double b =
      nextBackoff_s(options_.reconnect_min_s, options_.reconnect_max_s, failures_in_row_ - 1);
  next_open_mono_s_ = monotonicNow_s() + b;
  status_ = options_.iface + ": send failed: " +
            (err == ENETDOWN ? std::string("interface is down") : errnoText(err)) +
            " (reopening in " + std::to_string(b) + " s)";
  return false;
}

}  // namespace can_to_ros
