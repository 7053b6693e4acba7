// Fetches the VSL feed with libcurl on a background thread, so that no ROS callback waits on
// the network. request() only raises a flag; poll() hands over what has come back.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace gps2vsl {

struct FeedClientConfig {
  std::string url = "http://127.0.0.1:8765/vsl";  // http:// or https:// (the feed server's default)
  double connect_timeout_s = 2.0;
  double total_timeout_s = 3.0;       // whole transfer, connect included
  std::size_t max_body_bytes = 1 << 20;
  bool verify_tls = true;             // certificate and host name; off only for a test server
  std::string ca_file;                // empty: the system's CA store
};

struct FetchResult {
  bool ok = false;         // HTTP 200 and the whole body within the cap
  long http_status = 0;    // 0 when no HTTP response
  std::string body;
  std::string error;       // short: "timeout", "connection refused", "HTTP 500", "body over 1048576 bytes"
  std::string detail;      // curl's own message, for logs
  double duration_s = 0;   // wall time the transfer took (for diagnostics only)
};

class FeedClient {
 public:
  explicit FeedClient(FeedClientConfig cfg);  // starts the worker; throws on a bad URL scheme
  ~FeedClient();                              // aborts a transfer under way and joins
  FeedClient(const FeedClient&) = delete;
  FeedClient& operator=(const FeedClient&) = delete;

  // Asks for a fetch; returns at once. Requests made while a fetch runs are merged into one
  // fetch after it, so a slow server never queues up work. query (e.g. "at_s=12.5"), when not
  // empty, is appended to the URL of that fetch (the newest one wins when requests merge).
  void request(const std::string& query = {});
  // Blocks until no fetch is requested or under way, at most timeout_s of wall time; false on
  // the timeout. Only for the simulator's lockstep (NodeConfig::lockstep): never on the car.
  bool wait_idle(double timeout_s);
  // The oldest completed fetch not yet handed over, if any; never blocks on the network.
  std::optional<FetchResult> poll();
  bool busy() const;
  std::uint64_t requests_merged() const;

  // One blocking fetch on the calling thread (used by the worker; also for command-line tools).
  static FetchResult fetch_once(const FeedClientConfig& cfg, const std::atomic<bool>* abort_flag = nullptr);

 private:
  void run();
  FeedClientConfig cfg_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  bool pending_ = false, busy_ = false;
  std::string pending_query_;
  std::atomic<bool> stop_{false};
  std::uint64_t merged_ = 0;
  std::deque<FetchResult> done_;
  std::thread worker_;
};

}  // namespace gps2vsl
