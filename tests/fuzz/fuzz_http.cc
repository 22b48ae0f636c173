// Fuzz target: HTTP request handling, bytes in through a socket pair: the connection loop
// (heads, bodies, pipelining, 100-continue), cpp-httplib's parsing, the API's checks (Host,
// Origin, Content-Type, lengths) and its routes (POST /v1/jobs:validate reads the whole job
// parser; jobs are stored, never run). Every input gets HTTP answers or a closed connection,
// within the loop's deadlines, never a crash.
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "api/api_server.h"
#include "fuzz_util.h"

namespace {

struct Server {
  std::filesystem::path dir;
  std::unique_ptr<swarm::store::Store> store;
  swarm::service::EventHub hub;
  std::unique_ptr<swarm::service::JobManager> jobs;
  std::unique_ptr<swarm::service::ReplayRunner> replays;
  std::unique_ptr<swarm::api::ApiServer> api;
  Server() {
    dir =
        std::filesystem::temp_directory_path() / ("swarmmap_fuzz_http_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    store = swarm::store::Store::open(dir);
    swarm::service::JobManagerOptions options;
    options.workers = 1;
    options.max_queued_jobs = 20;
    jobs = std::make_unique<swarm::service::JobManager>(*store, hub, options);  // never started
    replays = std::make_unique<swarm::service::ReplayRunner>(*store, hub, 20);
    hub.shutdown();  // event streams end at once instead of waiting for events
    swarm::config::ServerConfig cfg;
    cfg.web_root = "";
    cfg.limits.header_timeout_s = 1;
    cfg.limits.http_threads = 8;
    cfg.limits.max_event_streams = 4;
    api = std::make_unique<swarm::api::ApiServer>(cfg, *store, *jobs, *replays, hub);
  }
  ~Server() {
    api.reset();
    std::filesystem::remove_all(dir);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Server server;
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return 0;
  server.api->adopt_connection(sv[0]);
  // the request, then the end of it: the server answers what is complete and closes
  size_t sent = 0;
  while (sent < size) {
    const ssize_t n = ::send(sv[1], data + sent, size - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server closed early (a refusal): fine
    sent += static_cast<size_t>(n);
  }
  ::shutdown(sv[1], SHUT_WR);
  std::string answer;
  // (the loop's deadlines are 1 s for a head, 2 s to drain after a refusal)
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  for (;;) {
    pollfd p{sv[1], POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          until - std::chrono::steady_clock::now())
                          .count();
    const int ready = left > 0 ? ::poll(&p, 1, static_cast<int>(left)) : 0;
    // libFuzzer's -timeout watchdog is a SIGALRM: a poll it interrupts is tried again (taking
    // EINTR for a timeout made a "hang" once a minute or so of fuzzing)
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      // is the server stuck, or only this connection? (what it said so far, and a new request)
      int probe[2];
      std::string health = "no socket";
      if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, probe) == 0) {
        server.api->adopt_connection(probe[0]);
        const char req[] = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
        (void)!::send(probe[1], req, sizeof req - 1, MSG_NOSIGNAL);
        pollfd q{probe[1], POLLIN, 0};
        char b[256] = {};
        health = ::poll(&q, 1, 5000) > 0 && ::recv(probe[1], b, sizeof b - 1, 0) > 0
                     ? std::string(b).substr(0, 40)
                     : "no answer in 5 s";
        ::close(probe[1]);
      }
      if (const char* dump = std::getenv("SWARM_FUZZ_STACKS"))  // (debugging a hang)
        (void)!std::system(("gdb -p " + std::to_string(getpid()) +
                            " -batch -ex 'thread apply all bt 25' > " + dump + " 2>&1")
                               .c_str());
      // (and the server's end of this connection: still open? the same socket?)
      char self[64], link0[256] = {}, link1[256] = {};
      std::snprintf(self, sizeof self, "/proc/self/fd/%d", sv[0]);
      (void)!::readlink(self, link0, sizeof link0 - 1);
      std::snprintf(self, sizeof self, "/proc/self/fd/%d", sv[1]);
      (void)!::readlink(self, link1, sizeof link1 - 1);
      answer += std::string("[fds ") + std::to_string(sv[0]) + "=" + link0 + " " +
                std::to_string(sv[1]) + "=" + link1 + "]";
      swarm::fuzz::violated(
          "the server answers and closes within 20 s",
          "answered so far: " + answer.substr(0, 200) + "\nhealthz now: " + health +
              "\ninput: " + std::string(reinterpret_cast<const char*>(data), size));
    }
    char buf[65536];
    const ssize_t n = ::recv(sv[1], buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buf, static_cast<size_t>(n));
  }
  ::close(sv[1]);
  if (!answer.empty() && answer.rfind("HTTP/1.1 ", 0) != 0)
    swarm::fuzz::violated("what comes back is HTTP", answer);
  return 0;
}
