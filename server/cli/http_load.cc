// `swarmmap bench --http URL`: a fixed-rate (open-loop) HTTP load on a running swarmmapd.
//
// Each request has a scheduled time (rate R over C keep-alive connections, round robin over the
// paths) and its latency runs from that time, not from when it was sent: a server that stalls
// makes the requests queued behind it late, as real clients would see it, instead of silently
// lowering the rate (the "coordinated omission" of closed-loop tools such as wrk).
#include "cli/http_load.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/commands.h"

namespace swarm::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Target {
  std::string host;
  int port = 80;
};

Target parse_url(const std::string& url) {
  const std::string prefix = "http://";
  if (url.rfind(prefix, 0) != 0) throw UsageError("--http: only http://HOST:PORT URLs, got " + url);
  std::string rest = url.substr(prefix.size());
  rest = rest.substr(0, rest.find('/'));
  Target t;
  const size_t colon = rest.rfind(':');
  t.host = colon == std::string::npos ? rest : rest.substr(0, colon);
  if (colon != std::string::npos) {
    try {
      t.port = std::stoi(rest.substr(colon + 1));
    } catch (...) {
      t.port = -1;
    }
  }
  if (t.host.empty() || t.port <= 0 || t.port > 65535) throw UsageError("--http: bad URL " + url);
  return t;
}

// The kernel's count of connections dropped from a full listen queue (this machine only).
int64_t listen_overflows() {
  std::ifstream in("/proc/net/netstat");
  std::string names, values;
  while (std::getline(in, names) && std::getline(in, values)) {
    if (names.rfind("TcpExt:", 0) != 0) continue;
    std::istringstream n(names), v(values);
    std::string name, value;
    while (n >> name && v >> value)
      if (name == "ListenOverflows") return std::stoll(value);
  }
  return -1;
}

// One keep-alive connection; reconnects when the server closes it.
class Connection {
 public:
  explicit Connection(const Target& t) : target_(t) {}
  ~Connection() { close(); }
  // The status of GET path (0 if no answer within the timeout).
  int get(const std::string& path, int timeout_ms) {
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (fd_ < 0 && !connect()) return 0;
      const std::string req = "GET " + path + " HTTP/1.1\r\nHost: " + target_.host + ":" +
                              std::to_string(target_.port) + "\r\n\r\n";
      if (::send(fd_, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size())) {
        close();
        continue;
      }
      bool keep = true;
      const int status = read_response(timeout_ms, keep);
      if (!keep) close();
      if (status > 0) return status;
      // a keep-alive connection the server had just closed: once more on a new one
      if (attempt == 0 && sent_on_this_ > 0) continue;
      return 0;
    }
    return 0;
  }
  int reconnects() const { return connects_ > 0 ? connects_ - 1 : 0; }

 private:
  bool connect() {
    addrinfo hints{}, *res = nullptr;
    hints.ai_socktype = SOCK_STREAM;
    if (::getaddrinfo(target_.host.c_str(), std::to_string(target_.port).c_str(), &hints, &res) !=
        0)
      return false;
    fd_ = ::socket(res->ai_family, SOCK_STREAM, 0);
    const bool ok = fd_ >= 0 && ::connect(fd_, res->ai_addr, res->ai_addrlen) == 0;
    ::freeaddrinfo(res);
    if (!ok) {
      close();
      return false;
    }
    int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ++connects_;
    sent_on_this_ = 0;
    buf_.clear();
    return true;
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int read_response(int timeout_ms, bool& keep) {
    const auto until = Clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      const size_t end = buf_.find("\r\n\r\n");
      if (end != std::string::npos) {
        std::string head = buf_.substr(0, end);
        for (auto& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        size_t length = 0;
        const size_t cl = head.find("content-length:");
        if (cl != std::string::npos) length = std::stoul(head.substr(cl + 15));
        if (buf_.size() >= end + 4 + length) {
          const int status = buf_.size() > 12 ? std::atoi(buf_.c_str() + 9) : 0;
          keep = head.find("connection: close") == std::string::npos;
          buf_.erase(0, end + 4 + length);
          ++sent_on_this_;
          return status;
        }
      }
      const auto ms =
          std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      pollfd p{fd_, POLLIN, 0};
      if (ms <= 0 || ::poll(&p, 1, static_cast<int>(ms)) <= 0) {
        keep = false;
        return 0;
      }
      char chunk[16384];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) {
        keep = false;
        return 0;
      }
      buf_.append(chunk, static_cast<size_t>(n));
    }
  }

  Target target_;
  int fd_ = -1;
  int connects_ = 0;
  int sent_on_this_ = 0;
  std::string buf_;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int bench_http(const std::string& url, const std::vector<std::string>& paths, double rate,
               double seconds, int connections, bool as_json) {
  const Target target = parse_url(url);
  if (paths.empty()) throw UsageError("--paths: give at least one path");
  for (const auto& p : paths)
    if (p.empty() || p[0] != '/' || p.find_first_of(" \r\n") != std::string::npos)
      throw UsageError("--paths: '" + p + "' is not an absolute path");
  const int64_t total = static_cast<int64_t>(rate * seconds);
  const int64_t overflows_before = listen_overflows();
  std::vector<double> latency_s;
  std::map<int, int64_t> statuses;
  int reconnects = 0;
  std::mutex mu;
  const auto start = Clock::now() + std::chrono::milliseconds(100);
  std::vector<std::thread> threads;
  for (int c = 0; c < connections; ++c)
    threads.emplace_back([&, c] {
      Connection conn(target);
      std::vector<double> mine;
      std::map<int, int64_t> codes;
      for (int64_t k = c; k < total; k += connections) {
        const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(static_cast<double>(k) / rate));
        std::this_thread::sleep_until(due);
        const int status = conn.get(paths[static_cast<size_t>(k) % paths.size()], 10000);
        mine.push_back(std::chrono::duration<double>(Clock::now() - due).count());
        ++codes[status];
      }
      std::lock_guard<std::mutex> lock(mu);
      latency_s.insert(latency_s.end(), mine.begin(), mine.end());
      for (auto [code, n] : codes) statuses[code] += n;
      reconnects += conn.reconnects();
    });
  for (auto& t : threads) t.join();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const int64_t overflows_after = listen_overflows();
  int64_t errors = 0;
  for (auto [code, n] : statuses)
    if (code < 200 || code >= 300) errors += n;
  const double p50 = quantile(latency_s, 0.50), p90 = quantile(latency_s, 0.90),
               p99 = quantile(latency_s, 0.99), p999 = quantile(latency_s, 0.999),
               worst = quantile(latency_s, 1.0);
  const int64_t overflows =
      overflows_before >= 0 && overflows_after >= 0 ? overflows_after - overflows_before : -1;
  if (as_json) {
    nlohmann::json codes = nlohmann::json::object();
    for (auto [code, n] : statuses) codes[std::to_string(code)] = n;
    std::printf("%s\n", nlohmann::json({{"url", url},
                                        {"paths", paths},
                                        {"rate_per_s", rate},
                                        {"requests", static_cast<int64_t>(latency_s.size())},
                                        {"achieved_per_s", static_cast<double>(total) / wall},
                                        {"connections", connections},
                                        {"p50_ms", p50 * 1e3},
                                        {"p90_ms", p90 * 1e3},
                                        {"p99_ms", p99 * 1e3},
                                        {"p999_ms", p999 * 1e3},
                                        {"max_ms", worst * 1e3},
                                        {"errors", errors},
                                        {"statuses", codes},
                                        {"reconnects", reconnects},
                                        {"listen_overflows", overflows}})
                            .dump()
                            .c_str());
  } else {
    std::printf(
        "%s: %lld requests at %.0f/s (achieved %.0f/s) over %d connections, paths %zu\n"
        "latency from the scheduled time: p50 %.2f ms, p90 %.2f ms, p99 %.2f ms, p99.9 %.2f ms, "
        "max %.2f ms\n"
        "errors %lld (non-2xx or no answer), reconnects %d, listen overflows %lld\n",
        url.c_str(), static_cast<long long>(latency_s.size()), rate,
        static_cast<double>(total) / wall, connections, paths.size(), p50 * 1e3, p90 * 1e3,
        p99 * 1e3, p999 * 1e3, worst * 1e3, static_cast<long long>(errors), reconnects,
        static_cast<long long>(overflows));
    for (auto [code, n] : statuses)
      std::printf("  status %d: %lld\n", code, static_cast<long long>(n));
  }
  return errors == 0 ? 0 : 1;
}

}  // namespace swarm::cli
