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
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) name(a, len, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) name(a, len, ip, port);
  }
  socket_t socket() const override { return fd_; }

 private:
  static void name(const sockaddr_storage& a, socklen_t len, std::string& ip, int& port) {
    char host[NI_MAXHOST];
    if (::getnameinfo(reinterpret_cast<const sockaddr*>(&a), len, host, sizeof host, nullptr, 0,
                      NI_NUMERICHOST) == 0)
      ip = host;
    if (a.ss_family == AF_INET) port = ntohs(reinterpret_cast<const sockaddr_in&>(a).sin_port);
    if (a.ss_family == AF_INET6) port = ntohs(reinterpret_cast<const sockaddr_in6&>(a).sin6_port);
  }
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

struct GuardedServer::Loop {
  enum class Phase { kHead, kBody, kDrain };
  struct Conn {
    int fd = -1;
    std::string buf;  // read, not yet handled
    Phase phase = Phase::kHead;
    bool head_started = false;  // a byte of the next request came (else: idle on keep-alive)
    Clock::time_point deadline;
    size_t need = 0;           // bytes of the request (head and body) at the start of buf
    bool close_after = false;  // its body length is unknown: no request may follow on it
    int requests = 0;
  };
  using Process = std::function<bool(httplib::Stream&, bool, bool&)>;

  ConnectionLimits lim;
  std::function<std::string(int, const std::string&)> error_body;
  Process process;

  int epfd = -1;
  int wakefd = -1;
  std::atomic<bool> stopping{false};
  std::atomic<int> open{0};
  std::atomic<uint64_t> accepted{0}, busy{0}, timeouts{0}, big_head{0}, big_body{0};

  std::mutex in_mu;
  std::vector<Conn> incoming;  // new connections, and keep-alive ones back from the workers
  std::unordered_map<int, Conn> conns;  // the loop's own (its thread only)

  std::mutex work_mu;
  std::condition_variable work_cv;
  std::deque<Conn> work;
  std::vector<std::thread> workers;
  std::thread loop;

  Loop(ConnectionLimits l, std::function<std::string(int, const std::string&)> eb, Process p)
      : lim(l), error_body(std::move(eb)), process(std::move(p)) {
    epfd = ::epoll_create1(EPOLL_CLOEXEC);
    wakefd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.fd = wakefd;
    ::epoll_ctl(epfd, EPOLL_CTL_ADD, wakefd, &ev);
    loop = std::thread([this] { run(); });
    for (int i = 0; i < lim.threads; ++i) workers.emplace_back([this] { work_loop(); });
  }

  void stop() {
    if (stopping.exchange(true)) return;
    wake();
    work_cv.notify_all();
    if (loop.joinable()) loop.join();
    for (auto& w : workers)
      if (w.joinable()) w.join();
    for (auto& c : work) close_conn(c);
    work.clear();
    for (auto& c : incoming) close_conn(c);  // handed back while the loop ended
    incoming.clear();
    ::close(epfd);
    ::close(wakefd);
  }

  void wake() {
    const uint64_t one = 1;
    (void)!::write(wakefd, &one, sizeof one);
  }

  void close_conn(Conn& c) {
    if (c.fd < 0) return;
    ::close(c.fd);
    c.fd = -1;
    --open;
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
    ++open;
    const int flags = O_NONBLOCK;
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | flags);
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    Conn c;
    c.fd = fd;
    c.deadline = Clock::now() + seconds(lim.keep_alive_timeout_s);
    hand_to_loop(std::move(c));
  }

  void hand_to_loop(Conn c) {
    {
      std::lock_guard<std::mutex> lock(in_mu);
      incoming.push_back(std::move(c));
    }
    wake();
  }

  std::string answer(int status, const std::string& message) const {
    const std::string body = error_body(status, message);
    const char* reason = status == 408   ? "Request Timeout"
                         : status == 413 ? "Payload Too Large"
                         : status == 431 ? "Request Header Fields Too Large"
                                         : "Service Unavailable";
    return "HTTP/1.1 " + std::to_string(status) + " " + reason +
           "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
           (status == 503 ? "\r\nRetry-After: 1" : "") + "\r\nConnection: close\r\n\r\n" + body;
  }

  // Answers and closes: the write side at once, the connection once the client has stopped
  // sending (or in 2 s), so that the client reads the answer instead of a reset.
  void refuse(Conn& c, int status, const std::string& message) {
    send_now(c.fd, answer(status, message));
    ::shutdown(c.fd, SHUT_WR);
    c.phase = Phase::kDrain;
    c.buf.clear();
    c.deadline = Clock::now() + std::chrono::seconds(2);
  }

  void run() {
    std::vector<epoll_event> events(256);
    auto next_scan = Clock::now();
    while (!stopping) {
      const int n = ::epoll_wait(epfd, events.data(), static_cast<int>(events.size()), 250);
      for (int i = 0; i < n; ++i) {
        const int fd = events[i].data.fd;
        if (fd == wakefd) {
          uint64_t v;
          (void)!::read(wakefd, &v, sizeof v);
          continue;
        }
        auto it = conns.find(fd);
        if (it != conns.end()) on_readable(it->second);
      }
      take_incoming();
      if (Clock::now() >= next_scan) {
        expire();
        next_scan = Clock::now() + std::chrono::milliseconds(100);
      }
    }
    for (auto& [fd, c] : conns) close_conn(c);
    conns.clear();
    std::lock_guard<std::mutex> lock(in_mu);
    for (auto& c : incoming) close_conn(c);
    incoming.clear();
  }

  void take_incoming() {
    std::vector<Conn> got;
    {
      std::lock_guard<std::mutex> lock(in_mu);
      got.swap(incoming);
    }
    for (auto& c : got) {
      const int fd = c.fd;
      epoll_event ev{};
      ev.events = EPOLLIN | EPOLLRDHUP;
      ev.data.fd = fd;
      if (::epoll_ctl(epfd, EPOLL_CTL_ADD, fd, &ev) != 0) {
        close_conn(c);
        continue;
      }
      Conn& mine = conns[fd] = std::move(c);
      // a keep-alive connection may hold the next (pipelined) request already
      if (!mine.buf.empty()) advance(mine);
    }
  }

  void drop(Conn& c) {
    const int fd = c.fd;
    ::epoll_ctl(epfd, EPOLL_CTL_DEL, fd, nullptr);
    close_conn(c);
    conns.erase(fd);
  }

  void on_readable(Conn& c) {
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
        return drop(c);
      }
      if (c.phase == Phase::kDrain) continue;
      c.buf.append(chunk, static_cast<size_t>(r));
      if (c.phase == Phase::kHead && c.buf.size() > lim.max_header_bytes) break;
      if (c.phase == Phase::kBody && c.buf.size() >= c.need) break;
    }
    if (c.phase == Phase::kDrain) {
      if (eof) drop(c);
      return;
    }
    const int fd = c.fd;
    // a client that sent its request and closed its side still gets the answer
    if (eof) c.close_after = true;
    advance(c);
    if (!eof) return;
    auto it = conns.find(fd);  // not handed to a worker: nothing complete will come
    if (it != conns.end()) drop(it->second);
  }

  // Moves a connection on with what it has read: a complete request goes to a worker.
  void advance(Conn& c) {
    if (c.phase == Phase::kHead) {
      if (c.buf.empty()) return;
      if (!c.head_started) {
        c.head_started = true;
        c.deadline = Clock::now() + seconds(lim.header_timeout_s);
      }
      const size_t end = c.buf.find("\r\n\r\n");
      if (end == std::string::npos || end + 4 > lim.max_header_bytes) {
        if (c.buf.size() > lim.max_header_bytes || end != std::string::npos) {
          ++big_head;
          refuse(c, 431,
                 "request line and headers larger than " + std::to_string(lim.max_header_bytes) +
                     " bytes");
        }
        return;
      }
      if (!read_head(c, end)) return;
      if (c.phase == Phase::kDrain) return;
    }
    if (c.phase == Phase::kBody && c.buf.size() < c.need) return;
    dispatch(c);
  }

  // The head is complete (ends at `end`): checks its lines, learns the body's length.
  bool read_head(Conn& c, size_t end) {
    std::string_view head(c.buf.data(), end);
    int lines = 0;
    std::optional<uint64_t> length;
    bool unknown_length = false;
    bool expect_continue = false;
    size_t expect_at = 0, expect_len = 0;
    size_t at = head.find("\r\n");
    while (at != std::string_view::npos) {
      const size_t start = at + 2;
      size_t stop = head.find("\r\n", start);
      const std::string_view line =
          head.substr(start, (stop == std::string_view::npos ? head.size() : stop) - start);
      ++lines;
      const size_t colon = line.find(':');
      if (colon != std::string_view::npos) {
        const std::string_view name = line.substr(0, colon);
        const std::string_view value = trim(line.substr(colon + 1));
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
      refuse(c, 431, "more than " + std::to_string(lim.max_header_count) + " header lines");
      return false;
    }
    size_t head_len = end + 4;
    if (unknown_length) {
      // cpp-httplib's handling (and the API's pre-routing checks) answer it; nothing may follow
      c.need = head_len;
      c.close_after = true;
      return true;
    }
    const uint64_t body = length.value_or(0);
    if (body > lim.max_body_bytes) {
      ++big_body;
      refuse(c, 413,
             "request body of " + std::to_string(body) +
                 " bytes is larger than the server's limit of " +
                 std::to_string(lim.max_body_bytes));
      return false;
    }
    if (expect_continue) {
      // answered here: the request handed on no longer expects it
      c.buf.erase(expect_at, expect_len);
      head_len -= expect_len;
      if (c.buf.size() < head_len + body) send_now(c.fd, "HTTP/1.1 100 Continue\r\n\r\n");
    }
    c.need = head_len + static_cast<size_t>(body);
    if (c.buf.size() < c.need) {
      c.phase = Phase::kBody;
      c.deadline = Clock::now() + seconds(lim.header_timeout_s +
                                          static_cast<double>(body) / lim.body_min_bytes_per_s);
    }
    return true;
  }

  void dispatch(Conn& c) {
    const int fd = c.fd;
    ::epoll_ctl(epfd, EPOLL_CTL_DEL, fd, nullptr);
    {
      std::lock_guard<std::mutex> lock(work_mu);
      work.push_back(std::move(c));
    }
    conns.erase(fd);
    work_cv.notify_one();
  }

  void expire() {
    const auto now = Clock::now();
    std::vector<int> gone;
    for (auto& [fd, c] : conns) {
      if (now < c.deadline) continue;
      if (c.phase == Phase::kHead && !c.head_started) {
        gone.push_back(fd);  // idle on keep-alive: closed without a word
      } else if (c.phase == Phase::kDrain) {
        gone.push_back(fd);
      } else {
        ++timeouts;
        refuse(c, 408,
               c.phase == Phase::kHead
                   ? "request headers not complete within " + fmt(lim.header_timeout_s) + " s"
                   : "request body not received at " + fmt(lim.body_min_bytes_per_s) +
                         " bytes/s or faster");
      }
    }
    for (int fd : gone) drop(conns[fd]);
  }

  static std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
  }

  void work_loop() {
    for (;;) {
      Conn c;
      {
        std::unique_lock<std::mutex> lock(work_mu);
        work_cv.wait(lock, [&] { return stopping || !work.empty(); });
        if (work.empty()) return;  // stopping
        c = std::move(work.front());
        work.pop_front();
      }
      serve(c);
    }
  }

  // One request through cpp-httplib; the connection then goes back to the loop or is closed.
  void serve(Conn& c) {
    const bool last = ++c.requests >= lim.max_requests_per_connection;
    BufferedSocketStream s(c.fd, c.buf, Clock::now() + seconds(lim.header_timeout_s),
                           static_cast<int>(lim.io_timeout_s * 1000));
    bool closed = false;
    const bool ok = process(s, last || c.close_after, closed);
    // (a request whose body was not read, as after a refusal before it, ends the connection)
    if (ok && !closed && !last && !c.close_after && s.consumed() >= c.need && !stopping) {
      c.buf.erase(0, s.consumed());
      c.phase = Phase::kHead;
      c.head_started = false;
      c.need = 0;
      c.deadline = Clock::now() + seconds(lim.keep_alive_timeout_s);
      hand_to_loop(std::move(c));
      return;
    }
    ::shutdown(c.fd, SHUT_RDWR);
    close_conn(c);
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

bool GuardedServer::process_and_close_socket(socket_t sock) {
  loop_->accept(sock);
  return true;
}

}  // namespace swarm::api
