// Tests for server/api/guarded_server: the connection loop in front of cpp-httplib (deadlines,
// header bounds, keep-alive, pipelining, 100-continue, connection limit) over real sockets.
#include "api/guarded_server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace swarm::api {
namespace {

using Clock = std::chrono::steady_clock;

// A client socket with reads that give up at a deadline.
class Raw {
 public:
  // `from`: the local address to connect from (another client on loopback: 127.0.0.2)
  explicit Raw(int port, const char* from = nullptr) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    if (from) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      ::inet_pton(AF_INET, from, &local.sin_addr);
      (void)::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local);
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Raw() { ::close(fd_); }
  Raw(const Raw&) = delete;
  Raw& operator=(const Raw&) = delete;
  bool connected() const { return connected_; }
  void send(const std::string& s) { ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL); }
  void close_write() { ::shutdown(fd_, SHUT_WR); }
  // Reads until `until` appears `times` times, the peer closes, or the timeout passes.
  std::string read(double timeout_s, const std::string& until = "", int times = 1) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      if (!until.empty() && count(until) >= times) return got_;
      const auto ms =
          std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
      if (ms <= 0) return got_;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(ms)) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        return got_;
      }
      got_.append(buf, static_cast<size_t>(n));
    }
  }
  bool closed() const { return closed_; }
  int count(const std::string& s) const {
    int n = 0;
    for (size_t at = got_.find(s); at != std::string::npos; at = got_.find(s, at + 1)) ++n;
    return n;
  }

 private:
  int fd_;
  bool connected_ = false;
  bool closed_ = false;
  std::string got_;
};

class GuardedServerTest : public ::testing::Test {
 protected:
  void start(ConnectionLimits lim) {
    svr_ = std::make_unique<GuardedServer>(lim, [](int status, const std::string& message) {
      return "{\"code\":" + std::to_string(status) + ",\"message\":\"" + message + "\"}";
    });
    svr_->Get("/healthz", [](const httplib::Request&, httplib::Response& res) {
      res.set_content("ok", "text/plain");
    });
    svr_->Post("/echo", [](const httplib::Request& req, httplib::Response& res) {
      res.set_content("echo:" + req.body, "text/plain");
    });
    port_ = svr_->bind_exclusive("127.0.0.1", 0);
    ASSERT_GT(port_, 0);
    thread_ = std::thread([this] { svr_->listen_after_bind(); });
    ASSERT_TRUE(svr_->is_valid());
    for (int i = 0; i < 200 && !svr_->is_running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(svr_->is_running());
  }
  void TearDown() override {
    if (!svr_) return;
    svr_->stop();
    if (thread_.joinable()) thread_.join();
    svr_->close_connections();
  }
  // One GET /healthz on a fresh connection; its answer (empty if none within 5 s).
  std::string healthz() {
    Raw c(port_);
    c.send("GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    return c.read(5);
  }

  std::unique_ptr<GuardedServer> svr_;
  std::thread thread_;
  int port_ = 0;
};

bool starts_with(const std::string& s, const std::string& p) {
  return s.rfind(p, 0) == 0;
}

TEST_F(GuardedServerTest, SlowClientsHoldNoThreadAndGet408AtTheDeadline) {
  ConnectionLimits lim;
  lim.threads = 2;
  lim.header_timeout_s = 1.0;
  start(lim);
  // 40 clients that sent half a head: with a thread per connection, 2 threads would be held
  std::vector<std::unique_ptr<Raw>> slow;
  for (int i = 0; i < 40; ++i) {
    slow.push_back(std::make_unique<Raw>(port_));
    ASSERT_TRUE(slow.back()->connected());
    slow.back()->send("GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: ");
  }
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(starts_with(healthz(), "HTTP/1.1 200")) << i;
  // then each slow one is answered 408 (naming the limit) and closed
  for (auto& c : slow) {
    const std::string r = c->read(10);
    EXPECT_TRUE(starts_with(r, "HTTP/1.1 408")) << r;
    EXPECT_NE(r.find("not complete within 1 s"), std::string::npos) << r;
    EXPECT_TRUE(c->closed());
  }
  EXPECT_EQ(svr_->counters().header_timeout, 40u);
}

TEST_F(GuardedServerTest, ABodyBelowTheMinimumRateGets408) {
  ConnectionLimits lim;
  lim.header_timeout_s = 0.5;
  lim.body_min_bytes_per_s = 100;  // 50 bytes: due 1 s after the head
  start(lim);
  Raw c(port_);
  c.send("POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 50\r\n\r\n0123456789");
  const auto t0 = Clock::now();
  const std::string r = c.read(10);
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(starts_with(r, "HTTP/1.1 408")) << r;
  EXPECT_NE(r.find("request body not received at 100 bytes/s"), std::string::npos) << r;
  EXPECT_GE(s, 0.9);  // not before its deadline
  // the same body sent whole is echoed
  Raw d(port_);
  d.send("POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 10\r\n\r\n0123456789");
  EXPECT_NE(d.read(5, "echo:0123456789").find("echo:0123456789"), std::string::npos);
}

TEST_F(GuardedServerTest, HeadsOverTheBoundsGet431AndBigBodies413Unread) {
  ConnectionLimits lim;
  lim.max_header_bytes = 2048;
  lim.max_header_count = 10;
  lim.max_body_bytes = 1000;
  start(lim);
  {
    Raw c(port_);
    std::string head = "GET /healthz HTTP/1.1\r\nHost: x\r\n";
    for (int i = 0; i < 11; ++i) head += "X-" + std::to_string(i) + ": y\r\n";
    c.send(head + "\r\n");
    const std::string r = c.read(5);
    EXPECT_TRUE(starts_with(r, "HTTP/1.1 431")) << r;
    EXPECT_NE(r.find("more than 10 header lines"), std::string::npos) << r;
  }
  {
    // 10 lines are fine
    Raw c(port_);
    std::string head = "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n";
    for (int i = 0; i < 8; ++i) head += "X-" + std::to_string(i) + ": y\r\n";
    c.send(head + "\r\n");
    EXPECT_TRUE(starts_with(c.read(5), "HTTP/1.1 200"));
  }
  {
    // a head that never ends but keeps coming: refused when it passes the byte limit
    Raw c(port_);
    c.send("GET /healthz HTTP/1.1\r\nX-Long: " + std::string(3000, 'a'));
    const std::string r = c.read(5);
    EXPECT_TRUE(starts_with(r, "HTTP/1.1 431")) << r;
    EXPECT_NE(r.find("larger than 2048 bytes"), std::string::npos) << r;
  }
  {
    Raw c(port_);
    c.send("POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 1001\r\n\r\n");
    const std::string r = c.read(5);
    EXPECT_TRUE(starts_with(r, "HTTP/1.1 413")) << r;
    EXPECT_NE(r.find("limit of 1000"), std::string::npos) << r;
  }
  const ConnectionCounters n = svr_->counters();
  EXPECT_EQ(n.header_too_large, 2u);
  EXPECT_EQ(n.body_too_large, 1u);
}

TEST_F(GuardedServerTest, KeepAliveServesPipelinedRequestsAndClosesWhenIdle) {
  ConnectionLimits lim;
  lim.keep_alive_timeout_s = 0.5;
  start(lim);
  Raw c(port_);
  // three requests in one write, the third with a body
  c.send(
      "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
      "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
      "POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 3\r\n\r\nabc");
  // (until the third answer's body: its head may come in a read of its own)
  std::string r = c.read(5, "echo:abc", 1);
  EXPECT_EQ(c.count("HTTP/1.1 200"), 3) << r;
  EXPECT_NE(r.find("echo:abc"), std::string::npos) << r;
  // the same connection serves one more after a pause, then is closed when idle
  c.send("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
  r = c.read(5, "HTTP/1.1 200", 4);
  EXPECT_EQ(c.count("HTTP/1.1 200"), 4) << r;
  c.read(5);
  EXPECT_TRUE(c.closed());
}

TEST_F(GuardedServerTest, ExpectContinueIsAnsweredOnceAndAHalfClosedClientIsServed) {
  start({});
  Raw c(port_);
  c.send("POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\nExpect: 100-continue\r\n\r\n");
  EXPECT_TRUE(starts_with(c.read(5, "\r\n\r\n"), "HTTP/1.1 100 Continue\r\n\r\n"));
  c.send("hello");
  const std::string r = c.read(5, "echo:hello");
  EXPECT_NE(r.find("HTTP/1.1 200"), std::string::npos) << r;
  EXPECT_EQ(c.count("100 Continue"), 1) << r;
  // a client that closes its side after the request still gets the answer
  Raw d(port_);
  d.send("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
  d.close_write();
  EXPECT_TRUE(starts_with(d.read(5), "HTTP/1.1 200"));
}

TEST_F(GuardedServerTest, ConnectionsBeyondTheLimitGet503) {
  ConnectionLimits lim;
  lim.max_connections = 16;
  lim.keep_alive_timeout_s = 30;
  start(lim);
  std::vector<std::unique_ptr<Raw>> idle;
  for (int i = 0; i < 16; ++i) idle.push_back(std::make_unique<Raw>(port_));
  // wait until the loop has them all
  for (int i = 0; i < 400 && svr_->counters().open < 16; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(svr_->counters().open, 16);
  std::string r = healthz();
  EXPECT_TRUE(starts_with(r, "HTTP/1.1 503")) << r;
  EXPECT_NE(r.find("max_connections = 16"), std::string::npos) << r;
  idle.pop_back();
  for (int i = 0; i < 400 && svr_->counters().open >= 16; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(starts_with(healthz(), "HTTP/1.1 200"));
}

// One address flooding the server with unfinished heads takes at most its share of connections
// (429 beyond it, counted in client_busy); another address is served all the while. Before,
// 1,030 heads from one address kept /healthz at 503 for everyone.
TEST_F(GuardedServerTest, OneAddressCannotTakeEveryConnection) {
  ConnectionLimits lim;
  lim.max_connections = 64;
  lim.max_connections_per_client = 16;
  lim.header_timeout_s = 30;
  lim.keep_alive_timeout_s = 30;
  start(lim);
  std::vector<std::unique_ptr<Raw>> flood;
  for (int i = 0; i < 100; ++i) {
    flood.push_back(std::make_unique<Raw>(port_, "127.0.0.2"));
    ASSERT_TRUE(flood.back()->connected());
    flood.back()->send("GET /healthz HTTP/1.1\r\nHost: x\r\n");  // never finished
  }
  for (int i = 0; i < 400 && svr_->counters().accepted < 100; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(svr_->counters().accepted, 100u);
  EXPECT_EQ(svr_->counters().open, 16);
  EXPECT_EQ(svr_->counters().client_busy, 84u);
  int refused = 0;
  for (auto& c : flood) {
    const std::string r = c->read(0.05);
    if (starts_with(r, "HTTP/1.1 429")) {
      ++refused;
      EXPECT_NE(r.find("max_connections_per_client = 16"), std::string::npos) << r;
    }
  }
  EXPECT_EQ(refused, 84);
  // the flood goes on (its refused connections come back) while 127.0.0.1 is served
  for (int probe = 0; probe < 10; ++probe) {
    Raw again(port_, "127.0.0.2");
    again.send("GET /healthz HTTP/1.1\r\nHost: x\r\n");
    EXPECT_TRUE(starts_with(again.read(5), "HTTP/1.1 429"));
    EXPECT_TRUE(starts_with(healthz(), "HTTP/1.1 200"));
  }
}

// RFC 9110 and 9112 where cpp-httplib answered a plain 400 "malformed": an unknown method is
// 501, a header line over cpp-httplib's 8 KiB line is 431 like any head over the bounds, and
// two Content-Length (request smuggling), Host or Origin headers are refused.
TEST_F(GuardedServerTest, UnknownMethodsLongLinesAndDuplicateHeadersGetTheirOwnAnswers) {
  start(ConnectionLimits{});
  auto exchange = [&](const std::string& request) {
    Raw c(port_);
    c.send(request);
    return c.read(5);
  };
  std::string r = exchange("FOO /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_TRUE(starts_with(r, "HTTP/1.1 501 Not Implemented")) << r;
  EXPECT_NE(r.find("method FOO is not implemented"), std::string::npos) << r;
  r = exchange("GET /healthz HTTP/1.1\r\nHost: x\r\nX-Long: " + std::string(9000, 'a') +
               "\r\n\r\n");
  EXPECT_TRUE(starts_with(r, "HTTP/1.1 431")) << r.substr(0, 200);
  EXPECT_NE(r.find("header line longer than 8190 bytes"), std::string::npos) << r;
  // a line of 8 KiB less a little is still served (the head is within its 16 KiB)
  r = exchange("GET /healthz HTTP/1.1\r\nHost: x\r\nX-Long: " + std::string(8000, 'a') +
               "\r\nConnection: close\r\n\r\n");
  EXPECT_TRUE(starts_with(r, "HTTP/1.1 200")) << r.substr(0, 200);
  for (const std::string& twice :
       {std::string("Content-Length: 4\r\nContent-Length: 5"), std::string("Host: y"),
        std::string("Origin: http://a\r\nOrigin: http://b")}) {
    r = exchange("POST /echo HTTP/1.1\r\nHost: x\r\n" + twice + "\r\n\r\nabcde");
    EXPECT_TRUE(starts_with(r, "HTTP/1.1 400 Bad Request")) << twice << ": " << r;
    EXPECT_NE(r.find("headers in one request"), std::string::npos) << r;
  }
  EXPECT_EQ(svr_->counters().malformed, 4u);
  // and a well-formed request is still served after them
  EXPECT_TRUE(starts_with(healthz(), "HTTP/1.1 200"));
}

}  // namespace
}  // namespace swarm::api
