// The libcurl client against the package's own feed server on loopback, in every fault mode.
#include "gps2vsl/core/feed_client.hpp"
#include "gps2vsl/core/vsl_feed.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

using namespace gps2vsl;

namespace {

// Runs scripts/vsl_feed_server on a free loopback port for the lifetime of the object.
class FeedServer {
 public:
  // clock: the server's --clock (wall: the schedule's 100 s row is never reached in a test).
  explicit FeedServer(const std::string& layout, bool tls = false, const char* clock = "wall") {
    schedule_ = "/tmp/gps2vsl_test_schedule_" + std::to_string(::getpid()) + ".csv";
    std::ofstream(schedule_) << "time_s,gantry_id,mph\n0,41,55\n0,42,60\n0,1,70\n100,41,45\n";
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      if (tls)
        ::execl("/usr/bin/python3", "python3", GPS2VSL_FEED_SERVER, "--schedule", schedule_.c_str(), "--layout",
                layout.c_str(), "--port", "0", "--tls-cert", GPS2VSL_TEST_TLS_DIR "/localhost.crt", "--tls-key",
                GPS2VSL_TEST_TLS_DIR "/localhost.key", static_cast<char*>(nullptr));
      else
        ::execl("/usr/bin/python3", "python3", GPS2VSL_FEED_SERVER, "--schedule", schedule_.c_str(), "--layout",
                layout.c_str(), "--port", "0", "--clock", clock, static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    FILE* out = ::fdopen(fds[0], "r");
    char line[512] = {0};
    if (std::fgets(line, sizeof line, out) == nullptr) throw std::runtime_error("feed server did not start");
    const std::string s(line);
    auto at = s.find("http://127.0.0.1:");
    if (at == std::string::npos) at = s.find("https://127.0.0.1:");
    if (at == std::string::npos) throw std::runtime_error("unexpected server line: " + s);
    base_ = s.substr(at, s.find("/vsl", at) - at);
    out_ = out;
  }
  ~FeedServer() {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    std::fclose(out_);
    std::remove(schedule_.c_str());
  }
  std::string url() const { return base_ + "/vsl"; }
  void fault(const std::string& query) {
    FeedClientConfig c;
    c.ca_file = GPS2VSL_TEST_TLS_DIR "/localhost.crt";
    c.url = base_ + "/control?fault=" + query;
    const auto r = FeedClient::fetch_once(c);
    if (!r.ok) throw std::runtime_error("control failed: " + r.error);
  }

 private:
  pid_t pid_;
  std::string schedule_, base_;
  FILE* out_ = nullptr;
};

FeedClientConfig config(const std::string& url) {
  FeedClientConfig c;
  c.url = url;
  c.connect_timeout_s = 1.0;
  c.total_timeout_s = 1.5;
  return c;
}

FetchResult wait_result(FeedClient& client, double max_s = 10.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_s);
  while (std::chrono::steady_clock::now() < until) {
    if (auto r = client.poll()) return *r;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  throw std::runtime_error("no fetch result");
}

}  // namespace

TEST(FeedClient, FetchesAndParsesBothLayouts) {
  for (const std::string layout : {"deployed", "project"}) {
    FeedServer server(layout);
    FeedClient client(config(server.url()));
    client.request();
    const auto r = wait_result(client);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.http_status, 200);
    const auto p = parse_feed(r.body, {parse_layout(layout)}, {});
    ASSERT_TRUE(p.ok) << p.error;
    EXPECT_EQ(p.postings.at(41).mph, 55);
    EXPECT_EQ(p.postings.at(42).mph, 60);
    EXPECT_EQ(p.postings.at(1).mph, 70);
  }
}

TEST(FeedClient, FaultsBecomeErrorsWithoutBlockingTheCaller) {
  FeedServer server("deployed");
  FeedClient client(config(server.url()));
  struct Case {
    const char* fault;
    const char* error_prefix;
  };
  for (const Case c : {Case{"http500", "HTTP 500"}, Case{"truncated", "truncated body"}, Case{"hang", "timeout"},
                       Case{"delay&seconds=5", "timeout"}}) {
    server.fault(c.fault);
    const auto t0 = std::chrono::steady_clock::now();
    client.request();
    // request() returns at once even though the server will take seconds or forever.
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.05) << c.fault;
    const auto r = wait_result(client);
    EXPECT_FALSE(r.ok) << c.fault;
    EXPECT_EQ(r.error.rfind(c.error_prefix, 0), 0u) << c.fault << ": " << r.error;
    EXPECT_LT(r.duration_s, 2.5) << c.fault;  // bounded by the total timeout
  }
  server.fault("garbage");
  client.request();
  auto r = wait_result(client);
  ASSERT_TRUE(r.ok);  // transport fine, body is not JSON
  EXPECT_EQ(parse_feed(r.body, {}, {}).error, "malformed JSON");
  server.fault("out_of_range");
  client.request();
  r = wait_result(client);
  ASSERT_TRUE(r.ok);
  const auto p = parse_feed(r.body, {}, {});
  EXPECT_TRUE(p.postings.empty());
  EXPECT_EQ(p.rows_out_of_range, 3u);
  server.fault("none");
  client.request();
  r = wait_result(client);
  EXPECT_TRUE(r.ok) << r.error;
}

TEST(FeedClient, RequestsDuringAFetchAreMerged) {
  FeedServer server("deployed");
  server.fault("delay&seconds=0.5");
  FeedClient client(config(server.url()));
  client.request();
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // the first fetch is under way
  for (int i = 0; i < 9; ++i) client.request();
  auto first = wait_result(client);
  auto second = wait_result(client);
  EXPECT_TRUE(first.ok && second.ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_FALSE(client.poll().has_value());  // 10 requests, 2 fetches
  EXPECT_EQ(client.requests_merged(), 9u);
}

// The simulator's lockstep (gps2vsl's `lockstep`): the query reaches the server with the fetch,
// and wait_idle returns only once the result can be polled.
TEST(FeedClient, QueryAndWaitIdleForTheLockstep) {
  FeedServer server("deployed", false, "request");
  FeedClient client(config(server.url()));
  const auto limit_41 = [&client](const char* query) {
    client.request(query);
    EXPECT_TRUE(client.wait_idle(5.0)) << query;
    const auto r = client.poll();  // no sleeping: the result is there when wait_idle returns
    if (!r || !r->ok) return -1;
    return parse_feed(r->body, {}, {}).postings.at(41).mph;
  };
  EXPECT_EQ(limit_41("at_s=99.999"), 55);  // the schedule's rows by hand: 55 from 0, 45 from 100
  EXPECT_EQ(limit_41("at_s=100"), 45);
  EXPECT_EQ(limit_41("at_s=0.5"), 55);
  client.request();  // no at_s: this server refuses (HTTP 400)
  ASSERT_TRUE(client.wait_idle(5.0));
  const auto r = client.poll();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->error, "HTTP 400");
  EXPECT_TRUE(client.wait_idle(0.0));  // nothing requested: idle at once
  server.fault("delay&seconds=0.6");
  client.request("at_s=1");
  EXPECT_FALSE(client.wait_idle(0.1));  // the fetch is still under way
  EXPECT_TRUE(client.wait_idle(5.0));
  EXPECT_TRUE(client.poll().has_value());
}

TEST(FeedClient, ConnectionRefusedAndBodyCap) {
  int port;
  {
    FeedServer gone("deployed");  // learn a port, then let the server go
    port = std::stoi(gone.url().substr(gone.url().rfind(':') + 1));
  }
  const auto refused = FeedClient::fetch_once(config("http://127.0.0.1:" + std::to_string(port) + "/vsl"));
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(refused.error.rfind("connection refused", 0), 0u) << refused.error;
  FeedServer server("deployed");
  auto c = config(server.url());
  c.max_body_bytes = 64;
  const auto capped = FeedClient::fetch_once(c);
  EXPECT_FALSE(capped.ok);
  EXPECT_EQ(capped.error, "body over 64 bytes");
}

TEST(FeedClient, DestructorAbortsAHungTransfer) {
  FeedServer server("deployed");
  server.fault("hang");
  auto c = config(server.url());
  c.total_timeout_s = 60.0;
  const auto t0 = std::chrono::steady_clock::now();
  {
    FeedClient client(c);
    client.request();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_TRUE(client.busy());
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3.0);
}

TEST(FeedClient, RejectsNonHttpUrlsAndVerifiesTlsByDefault) {
  EXPECT_THROW(FeedClient(FeedClientConfig{"file:///etc/passwd"}), std::invalid_argument);
  EXPECT_THROW(FeedClient(FeedClientConfig{"ftp://127.0.0.1/"}), std::invalid_argument);
  EXPECT_TRUE(FeedClientConfig{}.verify_tls);
  // TLS to a plain-HTTP server fails the handshake rather than passing silently.
  FeedServer server("deployed");
  auto c = config(server.url());
  c.url.replace(0, 4, "https");
  const auto r = FeedClient::fetch_once(c);
  EXPECT_FALSE(r.ok);
}

TEST(FeedClient, HttpsVerifiesTheCertificate) {
  FeedServer server("deployed", /*tls=*/true);
  ASSERT_EQ(server.url().rfind("https://", 0), 0u) << server.url();
  auto c = config(server.url());
  // Verification on (the default) and a self-signed certificate not in the system's store.
  auto r = FeedClient::fetch_once(c);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "TLS certificate rejected") << r.detail;
  // Trusting that certificate explicitly: fetched.
  c.ca_file = GPS2VSL_TEST_TLS_DIR "/localhost.crt";
  r = FeedClient::fetch_once(c);
  EXPECT_TRUE(r.ok) << r.error << ": " << r.detail;
  EXPECT_EQ(parse_feed(r.body, {}, {}).postings.at(41).mph, 55);
  // Verification off (a test bench only): fetched without the CA.
  auto off = config(server.url());
  off.verify_tls = false;
  r = FeedClient::fetch_once(off);
  EXPECT_TRUE(r.ok) << r.error;
}
