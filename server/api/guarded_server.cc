#include "api/guarded_server.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
#include <vector>

namespace swarm::api {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kListenBacklog = 1024;  // the kernel caps it at net.core.somaxconn

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

int ms_until(Clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<int64_t>(ms, 0, INT32_MAX));
}

bool wait_for(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int r = ::poll(&p, 1, timeout_ms);
    if (r >= 0) return r > 0 && (p.revents & (events | POLLHUP | POLLERR));
    if (errno != EINTR) return false;
  }
}

// Sends what the socket takes now; a refusal to a client that does not read is dropped.
void send_now(int fd, const std::string& bytes) {
  (void)::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

// A socket's numeric address and port: its peer's (`remote`) or its own; left as they are when the
// socket cannot tell.
void socket_name(int fd, bool remote, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  auto* sa = reinterpret_cast<sockaddr*>(&a);
  if ((remote ? ::getpeername(fd, sa, &len) : ::getsockname(fd, sa, &len)) != 0) return;
  char host[NI_MAXHOST];
  if (::getnameinfo(sa, len, host, sizeof host, nullptr, 0, NI_NUMERICHOST) == 0) ip = host;
  if (a.ss_family == AF_INET) port = ntohs(reinterpret_cast<const sockaddr_in&>(a).sin_port);
  if (a.ss_family == AF_INET6) port = ntohs(reinterpret_cast<const sockaddr_in6&>(a).sin6_port);
}

// cpp-httplib's line reader takes a header line of at most this many bytes with its CRLF.
constexpr size_t kMaxHeaderLineBytes = 8192;

bool known_method(std::string_view m) {
  for (const char* k :
       {"GET", "HEAD", "POST", "PUT", "DELETE", "OPTIONS", "PATCH", "CONNECT", "TRACE"})
    if (m == k) return true;
  return false;
}

// A method as it may be quoted in a message: at most 32 bytes of visible ASCII.
std::string printable_token(std::string_view s) {
  std::string out;
  for (char ch : s.substr(0, 32))
    out += (ch > 32 && ch < 127 && ch != '"' && ch != '\\') ? ch : '?';
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// cpp-httplib's request processing reads through this: first the bytes the loop read (the
// whole request, and any pipelined after it), then, only for a body the loop handed over
// unread, the socket until a deadline; writes wait for the socket up to the I/O timeout.
class BufferedSocketStream final : public httplib::Stream {
 public:
  BufferedSocketStream(int fd, const std::string& buf, Clock::time_point read_deadline,
                       int io_timeout_ms)
      : fd_(fd), buf_(buf), read_deadline_(read_deadline), io_timeout_ms_(io_timeout_ms) {}

  size_t consumed() const { return pos_; }

  bool is_readable() const override {
    return pos_ < buf_.size() || wait_for(fd_, POLLIN, ms_until(read_deadline_));
  }
  bool is_writable() const override {
    return wait_for(fd_, POLLOUT, io_timeout_ms_) && peer_still_there();
  }
  ssize_t read(char* ptr, size_t size) override {
    if (pos_ < buf_.size()) {
      const size_t n = std::min(size, buf_.size() - pos_);
      std::memcpy(ptr, buf_.data() + pos_, n);
      pos_ += n;
      return static_cast<ssize_t>(n);
    }
    for (;;) {
      const ssize_t r = ::recv(fd_, ptr, size, MSG_DONTWAIT);
      if (r >= 0) return r;
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
      const int ms = ms_until(read_deadline_);
      if (ms <= 0 || !wait_for(fd_, POLLIN, ms)) return -1;
    }
  }
  ssize_t write(const char* ptr, size_t size) override {
    size_t done = 0;
    while (done < size) {
      const ssize_t r = ::send(fd_, ptr + done, size - done, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (r > 0) {
        done += static_cast<size_t>(r);
      } else if (r < 0 && errno == EINTR) {
        continue;
      } else if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        if (!wait_for(fd_, POLLOUT, io_timeout_ms_)) return -1;
      } else {
        return -1;
      }
    }
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    socket_name(fd_, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    socket_name(fd_, false, ip, port);
  }
  socket_t socket() const override { return fd_; }

 private:
  // an event stream learns that its client left from this (as with cpp-httplib's own stream)
  bool peer_still_there() const {
    if (!wait_for(fd_, POLLIN, 0)) return true;
    char c;
    const ssize_t r = ::recv(fd_, &c, 1, MSG_PEEK | MSG_DONTWAIT);
    return r > 0 || (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK));
  }

  int fd_;
  const std::string& buf_;
  size_t pos_ = 0;
  Clock::time_point read_deadline_;
  int io_timeout_ms_;
};

}  // namespace

// Every connection is registered with one epoll set, one-shot: whichever worker thread the
// kernel wakes for it reads it and, once a request is complete, handles it right there (no hand
// over between threads, as in a thread-per-connection server), then re-arms it. A timer thread
// enforces the deadlines of the connections no worker holds.
struct GuardedServer::Loop {
  enum class Phase { kHead, kBody, kDrain };
  enum class Step { kIncomplete, kComplete, kRefused };
  struct Conn {
    std::mutex mu;  // held by the thread that reads or serves it (a worker, or the timer)
    uint64_t id = 0;
    int fd = -1;
    std::string client;  // the remote address (its share of connections is counted)
    bool dead = false;
    std::string buf;  // read, not yet handled
    Phase phase = Phase::kHead;
    bool head_started = false;  // a byte of the next request came (else: idle on keep-alive)
    std::atomic<int64_t> deadline_ns{0};  // steady clock (read by the timer without mu)
    size_t need = 0;           // bytes of the request (head and body) at the start of buf
    bool close_after = false;  // its body length is unknown, or the client closed its side
    int requests = 0;

    void set_deadline(Clock::time_point t) {
      deadline_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
    }
    bool due(Clock::time_point now) const {
      return std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count() >=
             deadline_ns.load();
    }
  };
  using ConnPtr = std::shared_ptr<Conn>;
  using Process = std::function<bool(httplib::Stream&, bool, bool&)>;
  static constexpr uint64_t kWakeId = 0;

  ConnectionLimits lim;
  std::function<std::string(int, const std::string&)> error_body;
  Process process;

  int epfd = -1;
  int wakefd = -1;
  std::atomic<bool> stopping{false};
  std::atomic<int> open{0};
  std::atomic<uint64_t> accepted{0}, busy{0}, client_busy{0}, timeouts{0}, big_head{0}, big_body{0},
      malformed{0};

  std::mutex table_mu;
  std::unordered_map<uint64_t, ConnPtr> table;
  std::unordered_map<std::string, int> per_client;  // open connections per remote address
  uint64_t next_id = 1;

  std::mutex timer_mu;
  std::condition_variable timer_cv;
  std::vector<std::thread> workers;
  std::thread timer;

  Loop(ConnectionLimits l, std::function<std::string(int, const std::string&)> eb, Process p)
      : lim(l), error_body(std::move(eb)), process(std::move(p)) {
    epfd = ::epoll_create1(EPOLL_CLOEXEC);
    wakefd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    // level-triggered and never read once written: every worker sees it and ends
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u64 = kWakeId;
    ::epoll_ctl(epfd, EPOLL_CTL_ADD, wakefd, &ev);
    for (int i = 0; i < lim.threads; ++i) workers.emplace_back([this] { work(); });
    timer = std::thread([this] { watch_deadlines(); });
  }

  void stop() {
    if (stopping.exchange(true)) return;
    const uint64_t one = 1;
    (void)!::write(wakefd, &one, sizeof one);
    timer_cv.notify_all();
    if (timer.joinable()) timer.join();
    for (auto& w : workers)
      if (w.joinable()) w.join();
    std::lock_guard<std::mutex> lock(table_mu);
    for (auto& [id, c] : table) {
      ::close(c->fd);
      --open;
    }
    table.clear();
    per_client.clear();
    ::close(epfd);
    ::close(wakefd);
  }

  ConnPtr find(uint64_t id) {
    std::lock_guard<std::mutex> lock(table_mu);
    auto it = table.find(id);
    return it == table.end() ? nullptr : it->second;
  }

  // (c.mu held) the next event of the connection goes to a worker
  void arm(Conn& c) {
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
    ev.data.u64 = c.id;
    if (::epoll_ctl(epfd, EPOLL_CTL_MOD, c.fd, &ev) != 0) close_conn(c);
  }

  // (c.mu held; the caller holds a ConnPtr to it)
  void close_conn(Conn& c) {
    if (c.dead) return;
    c.dead = true;
    ::epoll_ctl(epfd, EPOLL_CTL_DEL, c.fd, nullptr);
    ::close(c.fd);
    --open;
    std::lock_guard<std::mutex> lock(table_mu);
    table.erase(c.id);
    auto it = per_client.find(c.client);
    if (it != per_client.end() && --it->second <= 0) per_client.erase(it);
  }

  // The remote address of a connection ("" when the socket cannot tell: counted together).
  static std::string remote_address(int fd) {
    std::string ip;
    int port = 0;
    socket_name(fd, true, ip, port);
    return ip;
  }

  // A new connection, from cpp-httplib's accept loop.
  void accept(int fd) {
    ++accepted;
    if (stopping || open.load() >= lim.max_connections) {
      if (!stopping) {
        ++busy;
        send_now(fd, answer(503, "the server has limits.max_connections = " +
                                     std::to_string(lim.max_connections) +
                                     " connections open; retry later"));
      }
      ::close(fd);
      return;
    }
    auto c = std::make_shared<Conn>();
    c->fd = fd;
    c->client = remote_address(fd);
    {
      std::lock_guard<std::mutex> lock(table_mu);
      int& mine = per_client[c->client];
      if (mine >= lim.max_connections_per_client) {
        ++client_busy;
        send_now(fd, answer(429,
                            "too many connections from this address (limits."
                            "max_connections_per_client = " +
                                std::to_string(lim.max_connections_per_client) +
                                "); close some, or retry later"));
        ::close(fd);
        return;
      }
      ++mine;
      ++open;
      c->id = next_id++;
      table[c->id] = c;
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    c->set_deadline(Clock::now() + seconds(lim.keep_alive_timeout_s));
    std::lock_guard<std::mutex> lock(c->mu);
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
    ev.data.u64 = c->id;
    if (::epoll_ctl(epfd, EPOLL_CTL_ADD, fd, &ev) != 0) close_conn(*c);
  }

  std::string answer(int status, const std::string& message) const {
    const std::string body = error_body(status, message);
    const char* reason = status == 400   ? "Bad Request"
                         : status == 501 ? "Not Implemented"
                         : status == 408 ? "Request Timeout"
                         : status == 413 ? "Payload Too Large"
                         : status == 431 ? "Request Header Fields Too Large"
                         : status == 429 ? "Too Many Requests"
                                         : "Service Unavailable";
    return "HTTP/1.1 " + std::to_string(status) + " " + reason +
           "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
           (status == 503 || status == 429 ? "\r\nRetry-After: 1" : "") +
           "\r\nConnection: close\r\n\r\n" + body;
  }

  // Answers and closes: the write side at once, the connection once the client has stopped
  // sending (or in 2 s), so that the client reads the answer instead of a reset.
  Step refuse(Conn& c, int status, const std::string& message) {
    send_now(c.fd, answer(status, message));
    ::shutdown(c.fd, SHUT_WR);
    c.phase = Phase::kDrain;
    c.buf.clear();
    c.set_deadline(Clock::now() + std::chrono::seconds(2));
    return Step::kRefused;
  }

  void work() {
    while (!stopping) {
      epoll_event ev{};
      const int n = ::epoll_wait(epfd, &ev, 1, 1000);
      if (n <= 0) continue;
      if (ev.data.u64 == kWakeId) break;
      const ConnPtr c = find(ev.data.u64);
      if (!c) continue;
      std::lock_guard<std::mutex> lock(c->mu);
      if (!c->dead) on_event(*c);
    }
  }

  // (c.mu held) Reads what came; serves every complete request; re-arms or closes.
  void on_event(Conn& c) {
    char chunk[16384];
    bool eof = false;
    for (;;) {
      size_t room = sizeof chunk;
      if (c.phase == Phase::kHead)
        room =
            std::min(room, lim.max_header_bytes + 1 - std::min(c.buf.size(), lim.max_header_bytes));
      const ssize_t r = ::recv(c.fd, chunk, room, 0);
      if (r == 0) {
        eof = true;
        break;
      }
      if (r < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) break;
        return close_conn(c);
      }
      if (c.phase == Phase::kDrain) continue;
      c.buf.append(chunk, static_cast<size_t>(r));
      if (c.phase == Phase::kHead && c.buf.size() > lim.max_header_bytes) break;
      if (c.phase == Phase::kBody && c.buf.size() >= c.need) break;
    }
    // a client that sent its request and closed its side still gets the answer
    if (eof) c.close_after = true;
    while (c.phase != Phase::kDrain && advance(c) == Step::kComplete) {
      if (!serve(c)) return close_conn(c);
    }
    // a closed side: nothing more will complete (after a refusal: the client read it)
    if (eof) return close_conn(c);
    arm(c);
  }

  // (c.mu held) What the connection has read: a complete request, not yet one, or refused.
  Step advance(Conn& c) {
    if (c.phase == Phase::kHead) {
      if (c.buf.empty()) return Step::kIncomplete;
      if (!c.head_started) {
        c.head_started = true;
        c.set_deadline(Clock::now() + seconds(lim.header_timeout_s));
      }
      const size_t end = c.buf.find("\r\n\r\n");
      if (end == std::string::npos || end + 4 > lim.max_header_bytes) {
        if (c.buf.size() > lim.max_header_bytes || end != std::string::npos) {
          ++big_head;
          return refuse(c, 431,
                        "request line and headers larger than " +
                            std::to_string(lim.max_header_bytes) + " bytes");
        }
        return Step::kIncomplete;
      }
      const Step s = read_head(c, end);
      if (s != Step::kComplete) return s;
    }
    return c.buf.size() >= c.need ? Step::kComplete : Step::kIncomplete;
  }

  // The head is complete (ends at `end`): checks its lines, learns the body's length.
  // kComplete: the phase is now kBody (or the request is whole).
  Step read_head(Conn& c, size_t end) {
    const std::string_view head(c.buf.data(), end);
    int lines = 0;
    std::optional<uint64_t> length;
    bool unknown_length = false;
    bool expect_continue = false;
    size_t expect_at = 0, expect_len = 0;
    size_t at = head.find("\r\n");
    // the method: one cpp-httplib knows, else 501 (RFC 9110, 9.1; it answered 400 "malformed")
    const std::string_view method = head.substr(0, std::min(head.find(' '), at));
    if (method.size() < head.size() && !known_method(method)) {
      ++malformed;
      return refuse(c, 501,
                    "method " + printable_token(method) +
                        " is not implemented (this server takes GET, HEAD, POST and DELETE)");
    }
    int content_lengths = 0, hosts = 0, origins = 0;
    while (at != std::string_view::npos) {
      const size_t start = at + 2;
      const size_t stop = head.find("\r\n", start);
      const std::string_view line =
          head.substr(start, (stop == std::string_view::npos ? head.size() : stop) - start);
      ++lines;
      if (line.size() + 2 > kMaxHeaderLineBytes) {
        // cpp-httplib reads a line of at most 8 KiB and answered a longer one 400
        ++big_head;
        return refuse(
            c, 431,
            "a header line longer than " + std::to_string(kMaxHeaderLineBytes - 2) + " bytes");
      }
      const size_t colon = line.find(':');
      if (colon != std::string_view::npos) {
        const std::string_view name = line.substr(0, colon);
        const std::string_view value = trim(line.substr(colon + 1));
        // two of these are refused: two lengths are how requests are smuggled past a proxy
        // (RFC 9112, 6.3), two Hosts or Origins make the checks of either one meaningless
        hosts += iequals(name, "Host");
        origins += iequals(name, "Origin");
        content_lengths += iequals(name, "Content-Length");
        if (hosts > 1 || origins > 1 || content_lengths > 1) {
          ++malformed;
          return refuse(c, 400,
                        "two " + std::string(name) + " headers in one request (one is allowed)");
        }
        if (iequals(name, "Content-Length")) {
          uint64_t n = 0;
          const auto r = std::from_chars(value.data(), value.data() + value.size(), n);
          if (value.empty() || r.ec != std::errc() || r.ptr != value.data() + value.size() ||
              (length && *length != n))
            unknown_length = true;
          length = n;
        } else if (iequals(name, "Transfer-Encoding")) {
          unknown_length = true;
        } else if (iequals(name, "Expect") && iequals(value, "100-continue")) {
          expect_continue = true;
          expect_at = start;
          expect_len = line.size() + 2;
        }
      }
      at = stop;
    }
    if (lines > lim.max_header_count) {
      ++big_head;
      return refuse(c, 431, "more than " + std::to_string(lim.max_header_count) + " header lines");
    }
    size_t head_len = end + 4;
    if (unknown_length) {
      // cpp-httplib's handling (and the API's pre-routing checks) answer it; nothing may follow
      c.need = head_len;
      c.close_after = true;
      c.phase = Phase::kBody;
      return Step::kComplete;
    }
    const uint64_t body = length.value_or(0);
    if (body > lim.max_body_bytes) {
      ++big_body;
      return refuse(c, 413,
                    "request body of " + std::to_string(body) +
                        " bytes is larger than the server's limit of " +
                        std::to_string(lim.max_body_bytes));
    }
    if (!length) {
      // no Content-Length and no Transfer-Encoding: no body (RFC 9112, 6.3). Said so to
      // cpp-httplib, which would otherwise read a POST's body until the connection closes.
      static constexpr std::string_view kNoBody = "\r\nContent-Length: 0";
      c.buf.insert(end, kNoBody);
      head_len += kNoBody.size();
      if (expect_continue && expect_at > end) expect_at += kNoBody.size();
    }
    if (expect_continue) {
      // answered here: the request handed on no longer expects it
      c.buf.erase(expect_at, expect_len);
      head_len -= expect_len;
      if (c.buf.size() < head_len + body) send_now(c.fd, "HTTP/1.1 100 Continue\r\n\r\n");
    }
    c.need = head_len + static_cast<size_t>(body);
    c.phase = Phase::kBody;
    if (c.buf.size() < c.need)
      c.set_deadline(Clock::now() + seconds(lim.header_timeout_s +
                                            static_cast<double>(body) / lim.body_min_bytes_per_s));
    return Step::kComplete;
  }

  // (c.mu held) One complete request through cpp-httplib; false: close the connection.
  bool serve(Conn& c) {
    const bool last = ++c.requests >= lim.max_requests_per_connection;
    BufferedSocketStream s(c.fd, c.buf, Clock::now() + seconds(lim.header_timeout_s),
                           static_cast<int>(lim.io_timeout_s * 1000));
    bool closed = false;
    const bool ok = process(s, last || c.close_after, closed);
    // (a request whose body was not read, as after a refusal before it, ends the connection)
    if (!ok || closed || last || c.close_after || s.consumed() < c.need || stopping) return false;
    c.buf.erase(0, s.consumed());
    c.phase = Phase::kHead;
    c.head_started = false;
    c.need = 0;
    c.set_deadline(Clock::now() + seconds(lim.keep_alive_timeout_s));
    return true;
  }

  void watch_deadlines() {
    std::unique_lock<std::mutex> wait_lock(timer_mu);
    while (!stopping) {
      timer_cv.wait_for(wait_lock, std::chrono::milliseconds(100));
      const auto now = Clock::now();
      std::vector<ConnPtr> due;
      {
        std::lock_guard<std::mutex> lock(table_mu);
        for (auto& [id, c] : table)
          if (c->due(now)) due.push_back(c);
      }
      for (auto& c : due) {
        // a connection a worker holds is being read or served: its deadline waits
        std::unique_lock<std::mutex> lock(c->mu, std::try_to_lock);
        if (!lock || c->dead || !c->due(now)) continue;
        if ((c->phase == Phase::kHead && !c->head_started) || c->phase == Phase::kDrain) {
          close_conn(*c);  // idle on keep-alive, or done with a refusal: closed without a word
        } else {
          ++timeouts;
          refuse(*c, 408,
                 c->phase == Phase::kHead
                     ? "request headers not complete within " + fmt(lim.header_timeout_s) + " s"
                     : "request body not received at " + fmt(lim.body_min_bytes_per_s) +
                           " bytes/s or faster");
        }
      }
    }
  }

  static std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
  }
};

namespace {
// cpp-httplib's accept loop runs each connection's task at once: the task only hands the
// socket to the loop.
class InlineQueue final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};
}  // namespace

GuardedServer::GuardedServer(ConnectionLimits limits,
                             std::function<std::string(int, const std::string&)> error_body) {
  new_task_queue = [] { return new InlineQueue(); };
  const std::function<void(httplib::Request&)> no_setup;
  loop_ = std::make_unique<Loop>(limits, std::move(error_body),
                                 [this, no_setup](httplib::Stream& s, bool close, bool& closed) {
                                   return process_request(s, close, closed, no_setup);
                                 });
}

GuardedServer::~GuardedServer() {
  close_connections();
}

void GuardedServer::close_connections() {
  loop_->stop();
}

ConnectionCounters GuardedServer::counters() const {
  ConnectionCounters c;
  c.open = loop_->open.load();
  c.accepted = loop_->accepted.load();
  c.busy = loop_->busy.load();
  c.client_busy = loop_->client_busy.load();
  c.malformed = loop_->malformed.load();
  c.header_timeout = loop_->timeouts.load();
  c.header_too_large = loop_->big_head.load();
  c.body_too_large = loop_->big_body.load();
  return c;
}

int GuardedServer::bind_exclusive(const std::string& host, int port) {
  // SO_REUSEADDR only (restarts need it) and no SO_REUSEPORT, which cpp-httplib sets by default
  // and which lets a second server on the port take half the connections
  int sock = -1;
  set_socket_options([&sock](socket_t fd) {
    int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    sock = fd;
  });
  const int bound = port == 0 ? bind_to_any_port(host) : bind_to_port(host, port) ? port : -1;
  // Debian's compiled cpp-httplib listens with a backlog of 5: bursts of connections overflowed
  // it (each overflow a 1 s or 3 s SYN retry for the client). listen() again widens it.
  if (bound > 0 && sock >= 0) ::listen(sock, kListenBacklog);
  return bound;
}

void GuardedServer::adopt(int fd) {
  loop_->accept(fd);
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  loop_->accept(sock);
  return true;
}

}  // namespace swarm::api
