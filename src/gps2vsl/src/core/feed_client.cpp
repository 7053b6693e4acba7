#include "gps2vsl/core/feed_client.hpp"

#include <curl/curl.h>

#include <chrono>
#include <mutex>
#include <stdexcept>

namespace gps2vsl {

namespace {

std::once_flag curl_init_once;

struct Transfer {
  std::string body;
  std::size_t cap;
  bool over_cap = false;
  const std::atomic<bool>* abort_flag;
};

std::size_t on_data(char* data, std::size_t size, std::size_t n, void* user) {
  auto* t = static_cast<Transfer*>(user);
  const std::size_t len = size * n;
  if (t->body.size() + len > t->cap) {
    t->over_cap = true;
    return 0;  // makes curl stop with CURLE_WRITE_ERROR
  }
  t->body.append(data, len);
  return len;
}

int on_progress(void* user, curl_off_t, curl_off_t, curl_off_t, curl_off_t) {
  const auto* t = static_cast<Transfer*>(user);
  return (t->abort_flag != nullptr && t->abort_flag->load()) ? 1 : 0;  // nonzero aborts
}

std::string describe(CURLcode rc) {
  std::string what;
  switch (rc) {
    case CURLE_OPERATION_TIMEDOUT: what = "timeout"; break;
    case CURLE_COULDNT_CONNECT: what = "connection refused"; break;
    case CURLE_COULDNT_RESOLVE_HOST: what = "host not found"; break;
    case CURLE_PARTIAL_FILE: what = "truncated body"; break;
    case CURLE_GOT_NOTHING: what = "empty reply"; break;
    case CURLE_PEER_FAILED_VERIFICATION: what = "TLS certificate rejected"; break;
    case CURLE_SSL_CONNECT_ERROR: what = "TLS handshake failed"; break;
    case CURLE_ABORTED_BY_CALLBACK: what = "aborted"; break;
    default: what = curl_easy_strerror(rc); break;
  }
  return what;
}

}  // namespace

FetchResult FeedClient::fetch_once(const FeedClientConfig& cfg, const std::atomic<bool>* abort_flag) {
  std::call_once(curl_init_once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  FetchResult r;
  const auto start = std::chrono::steady_clock::now();
  CURL* curl = curl_easy_init();
  if (curl == nullptr) {
    r.error = "curl_easy_init failed";
    return r;
  }
  // libcurl reads 0 ms as "no timeout": never hand it one (NodeConfig::validate refuses them too).
  if (!(cfg.connect_timeout_s >= 0.001 && cfg.connect_timeout_s <= 3600.0 && cfg.total_timeout_s >= 0.001 &&
        cfg.total_timeout_s <= 3600.0)) {
    curl_easy_cleanup(curl);
    r.error = "timeouts must be finite and in [0.001, 3600] s";
    return r;
  }
  Transfer t{{}, cfg.max_body_bytes, false, abort_flag};
  char errbuf[CURL_ERROR_SIZE] = {0};
  curl_easy_setopt(curl, CURLOPT_URL, cfg.url.c_str());
  curl_easy_setopt(curl, CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);  // required with threads and timeouts
  curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, static_cast<long>(cfg.connect_timeout_s * 1000));
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, static_cast<long>(cfg.total_timeout_s * 1000));
  curl_easy_setopt(curl, CURLOPT_SSL_VERIFYPEER, cfg.verify_tls ? 1L : 0L);
  curl_easy_setopt(curl, CURLOPT_SSL_VERIFYHOST, cfg.verify_tls ? 2L : 0L);
  if (!cfg.ca_file.empty()) curl_easy_setopt(curl, CURLOPT_CAINFO, cfg.ca_file.c_str());
  curl_easy_setopt(curl, CURLOPT_FOLLOWLOCATION, 0L);
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, on_data);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &t);
  curl_easy_setopt(curl, CURLOPT_NOPROGRESS, 0L);
  curl_easy_setopt(curl, CURLOPT_XFERINFOFUNCTION, on_progress);
  curl_easy_setopt(curl, CURLOPT_XFERINFODATA, &t);
  curl_easy_setopt(curl, CURLOPT_ERRORBUFFER, errbuf);
  curl_easy_setopt(curl, CURLOPT_USERAGENT, "gps2vsl");
  const CURLcode rc = curl_easy_perform(curl);
  curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &r.http_status);
  curl_easy_cleanup(curl);
  r.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (t.over_cap) {
    r.error = "body over " + std::to_string(cfg.max_body_bytes) + " bytes";
  } else if (rc != CURLE_OK) {
    r.error = describe(rc);
    r.detail = errbuf[0] != '\0' ? errbuf : curl_easy_strerror(rc);
  } else if (r.http_status != 200) {
    r.error = "HTTP " + std::to_string(r.http_status);
  } else {
    r.ok = true;
    r.body = std::move(t.body);
  }
  return r;
}

FeedClient::FeedClient(FeedClientConfig cfg) : cfg_(std::move(cfg)) {
  if (cfg_.url.rfind("http://", 0) != 0 && cfg_.url.rfind("https://", 0) != 0)
    throw std::invalid_argument("feed URL must start with http:// or https://: '" + cfg_.url + "'");
  worker_ = std::thread([this] { run(); });
}

FeedClient::~FeedClient() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void FeedClient::request(const std::string& query) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_ || busy_) ++merged_;
    pending_ = true;
    pending_query_ = query;
  }
  wake_.notify_one();
}

bool FeedClient::wait_idle(double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return !(busy_ || pending_); });
}

std::optional<FetchResult> FeedClient::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_.empty()) return std::nullopt;
  FetchResult r = std::move(done_.front());
  done_.pop_front();
  return r;
}

bool FeedClient::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_ || pending_;
}

std::uint64_t FeedClient::requests_merged() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return merged_;
}

void FeedClient::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_; });
    if (stop_) return;
    pending_ = false;
    busy_ = true;
    FeedClientConfig cfg = cfg_;
    if (!pending_query_.empty())
      cfg.url += (cfg.url.find('?') == std::string::npos ? "?" : "&") + pending_query_;
    lock.unlock();
    // The progress callback reads stop_ (atomic) so that a destructor aborts a hung transfer.
    FetchResult r = fetch_once(cfg, &stop_);
    lock.lock();
    busy_ = false;
    if (stop_) return;
    done_.push_back(std::move(r));
    if (done_.size() > 16) done_.pop_front();  // nobody polling: keep the newest
    if (!pending_) idle_.notify_all();  // the result is in done_ before a waiter wakes
  }
}

}  // namespace gps2vsl
