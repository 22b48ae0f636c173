// cpp-httplib's server with connections read by an epoll set of our own.
//
// cpp-httplib gives each connection a thread from accept to close, so a client that sends its
// headers a byte every few seconds (slowloris), trickles a body, or idles on keep-alive holds a
// thread: 60 of them blocked all 48. Here the worker threads wait on one epoll set and read a
// connection only when it has sent something, with a deadline for a request's head, a minimum
// rate for its body and bounds on header bytes and lines (408, 413 and 431 answered here); once a
// request is complete, the thread that read its last bytes runs cpp-httplib's own request
// processing on them (routing, handlers, responses) and re-arms the connection, so idle and slow
// clients hold no thread.
// Included only by api/*.cc (it brings in httplib.h).
#pragma once

#include <httplib.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace swarm::api {

struct ConnectionLimits {
  double header_timeout_s = 5;          // a request's head, from its first byte to its blank line
  double keep_alive_timeout_s = 5;      // an idle connection between requests, then closed
  double body_min_bytes_per_s = 16384;  // the body's deadline: head timeout + length / rate
  size_t max_header_bytes = 16384;      // request line and headers; more get 431
  int max_header_count = 64;            // header lines; more get 431
  size_t max_body_bytes = 1 << 20;      // an announced larger body gets 413 (not read)
  int max_connections = 1024;           // open at once; more get 503 and are closed
  // open at once from one remote address; more get 429 and are closed, so that one client
  // cannot take every connection from the others (1,030 unfinished heads from one address
  // kept /healthz at 503 for everyone)
  int max_connections_per_client = 256;
  int max_requests_per_connection = 1000;
  int threads = 48;          // requests handled at once (an event stream holds one)
  double io_timeout_s = 10;  // a write that makes no progress for this long fails
};

// Since start, for /metrics.
struct ConnectionCounters {
  int open = 0;
  uint64_t accepted = 0;
  uint64_t busy = 0;            // 503: max_connections open
  uint64_t client_busy = 0;     // 429: max_connections_per_client open from its address
  uint64_t header_timeout = 0;  // 408 for a head (or body) not complete in time
  uint64_t header_too_large = 0;
  uint64_t body_too_large = 0;
  uint64_t malformed = 0;  // 400 (two Content-Length, Host or Origin headers), 501 (a method)
};

class GuardedServer : public httplib::Server {
 public:
  // `error_body(status, message)`: the JSON body of the loop's own answers.
  GuardedServer(ConnectionLimits limits,
                std::function<std::string(int, const std::string&)> error_body);
  ~GuardedServer() override;
  GuardedServer(const GuardedServer&) = delete;
  GuardedServer& operator=(const GuardedServer&) = delete;

  // Binds host:port (0 = any free port) exclusively, with a wide listen backlog; returns the
  // port, or -1. (Use it instead of bind_to_port / bind_to_any_port.)
  int bind_exclusive(const std::string& host, int port);
  // Serves an already connected socket as if accepted (in-process clients: tests, fuzzers).
  void adopt(int fd);
  // After stop(): closes every connection and waits for the requests being handled (an event
  // stream ends when its hub shuts down). Idempotent.
  void close_connections();
  ConnectionCounters counters() const;

 private:
  // called by cpp-httplib's accept loop for each new connection: hands it to the loop
  bool process_and_close_socket(socket_t sock) override;

  struct Loop;
  std::unique_ptr<Loop> loop_;
};

}  // namespace swarm::api
