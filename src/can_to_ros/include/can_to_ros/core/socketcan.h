// SocketCAN raw-socket frame source and sink (Linux AF_CAN). ROS-free.
//
// The source stamps every frame with the kernel's receive time (SO_TIMESTAMPNS control
// message of recvmsg, CLOCK_REALTIME, the same clock as ROS wall time), can install kernel-side
// id filters so the process only wakes for frames it decodes, counts error frames (bus-off,
// controller, protocol, ack, lost arbitration) and kernel queue overflows, and survives the
// interface going down, being deleted or missing at start: it closes the socket and
// reopens it with exponential back-off, while status() says why nothing arrives.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "can_to_ros/core/frame.h"

namespace can_to_ros {

// Device-side clocks (reconnect back-off, benchmarks; kernel stamps are CLOCK_REALTIME), seconds.
double monotonicNow_s();
double realtimeNow_s();

struct SocketCanOptions {
  std::string iface = "can0";
  uint8_t bus = 0;                    // bus index written into every Frame
  std::vector<uint32_t> id_filter;    // 11-bit ids to receive; empty: every frame
  bool receive_error_frames = true;   // CAN_RAW_ERR_FILTER: all error classes
  double reconnect_min_s = 0.1;       // back-off after a failed open, doubled up to max
  double reconnect_max_s = 1.0;
};

// Counters for diagnostics. Monotonic over the life of the object.
struct SocketCanRxCounters {
  uint64_t frames = 0;            // data frames returned
  uint64_t error_frames = 0;      // error frames returned (is_error)
  uint64_t bus_off = 0;           // error frames with CAN_ERR_BUSOFF
  uint64_t controller_errors = 0; // CAN_ERR_CRTL (error passive/warning, overflow)
  uint64_t protocol_errors = 0;   // CAN_ERR_PROT
  uint64_t ack_errors = 0;        // CAN_ERR_ACK
  uint64_t lost_arbitration = 0;  // CAN_ERR_LOSTARB
  uint64_t restarted = 0;         // CAN_ERR_RESTARTED (controller back from bus-off)
  uint64_t kernel_drops = 0;      // frames the kernel dropped on a full receive queue (SO_RXQ_OVFL)
  uint64_t unstamped = 0;         // frames without a kernel stamp (stamped in user space instead)
  uint64_t opens = 0;             // successful (re)opens
  uint64_t open_failures = 0;
  uint64_t disconnects = 0;       // socket errors that closed the socket (ENETDOWN, ENODEV, ...)
};

class SocketCanSource : public FrameSource {
 public:
  explicit SocketCanSource(SocketCanOptions options);
  ~SocketCanSource() override;
  SocketCanSource(const SocketCanSource&) = delete;
  SocketCanSource& operator=(const SocketCanSource&) = delete;

  // Blocks for at most timeout_s. kFrame: *frame holds a data or error frame. kTimeout:
  // nothing arrived, or the interface is not usable yet (status() says why; the source keeps
  // retrying on later calls). Never returns kEnd; kError only for unusable options.
  ReadStatus read(Frame* frame, double timeout_s) override;
  std::string describe() const override;

  bool connected() const { return fd_ >= 0; }
  int fd() const { return fd_; }  // -1 while disconnected (for polling several sources)
  // "receiving on can0", "can0: no such interface (retrying in 0.8 s)", "can0: interface is
  // down ...". status() and counters() are for the reading thread; another thread (diagnostics)
  // uses snapshot().
  const std::string& status() const { return status_; }
  const SocketCanRxCounters& counters() const { return counters_; }
  const SocketCanOptions& options() const { return options_; }
  struct Snapshot {
    bool connected;
    std::string status;
    SocketCanRxCounters counters;
  };
  Snapshot snapshot() const;

 private:
  bool tryOpen();
  void disconnect(const std::string& why);
  void setStatus(std::string s);
  double backoff_s() const;

  SocketCanOptions options_;
  mutable std::mutex snapshot_mutex_;  // guards status_ and counters_ against snapshot()
  int fd_ = -1;
  std::string status_;
  SocketCanRxCounters counters_;
  uint32_t last_drop_count_ = 0;
  bool have_drop_count_ = false;
  double next_open_mono_s_ = 0.0;  // monotonic time of the next open attempt
  int failures_in_row_ = 0;
};

struct SocketCanTxCounters {
  uint64_t sent = 0;
  uint64_t enobufs = 0;          // transmit queue full: frame dropped, caller sends the next one
  uint64_t other_errors = 0;     // ENETDOWN, ENODEV, ... (socket reopened with back-off)
  uint64_t not_connected = 0;    // send() while the interface was unusable
  uint64_t opens = 0;
};

// Writes frames to a raw socket. Non-blocking: a full transmit queue (ENOBUFS) drops the frame
// and counts it instead of stalling the caller (a 30 Hz command loop must not block).
class SocketCanSink : public FrameSink {
 public:
  explicit SocketCanSink(SocketCanOptions options);
  ~SocketCanSink() override;
  SocketCanSink(const SocketCanSink&) = delete;
  SocketCanSink& operator=(const SocketCanSink&) = delete;

  bool send(const Frame& frame) override;
  std::string describe() const override;
  bool connected() const { return fd_ >= 0; }
  const std::string& status() const { return status_; }
  const SocketCanTxCounters& counters() const { return counters_; }

 private:
  bool ensureOpen();
  SocketCanOptions options_;
  int fd_ = -1;
  std::string status_;
  SocketCanTxCounters counters_;
  double next_open_mono_s_ = 0.0;
  int failures_in_row_ = 0;
};

// Parses "0x343,0xB4, 467" into ids; returns false (and says why) on a bad entry.
bool parseCanIdList(const std::string& text, std::vector<uint32_t>* ids, std::string* error);

}  // namespace can_to_ros
