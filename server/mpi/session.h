// One process's part in an MPI run (Open MPI): initialisation, its rank, and the two ways our
// ranks talk, a receive that never blocks and sends that never block (so that two ranks sending
// each other large messages cannot deadlock). Only one thread at a time calls into MPI: the
// coordinator's thread on rank 0, the main thread on a worker.
#pragma once

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <list>
#include <memory>
#include <optional>
#include <string>

namespace swarm::mpi {

class Session {
 public:
  // MPI_Init_thread (MPI_THREAD_SERIALIZED), once per process; nullptr and `error` when MPI
  // cannot start or gives less thread support than we need.
  static std::unique_ptr<Session> start(std::string& error);
  ~Session();  // MPI_Finalize
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  const std::string& host() const { return host_; }
  // Ends every rank of the run (MPI_Abort) after printing `why` on this one's stderr.
  [[noreturn]] static void abort(const std::string& why);

 private:
  Session() = default;
  int rank_ = 0;
  int size_ = 1;
  std::string host_;
};

struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};

// The next message from `source` (MPI_ANY_SOURCE: anyone), if one has arrived.
std::optional<Message> try_receive(int source = MPI_ANY_SOURCE);

// How long a rank that polls MPI pauses when nothing happened (Open MPI's blocking waits spin a
// core, which the evaluation threads need): from 20 us, doubling while nothing happens, up to
// 1/20 of a genome's evaluation time (a running mean of what was measured) within 0.2-10 ms.
// Results are then noticed at most 5% of a genome late, and a poll (20-40 us of Open MPI's
// progress engine over TCP here) costs little when genomes take seconds.
class PollPause {
 public:
  std::chrono::microseconds next(bool busy) {
    pause_ = busy ? std::chrono::microseconds(20) : std::min(pause_ * 2, ceiling_);
    return pause_;
  }
  void observe(double eval_s) {
    mean_s_ = seen_++ ? mean_s_ + 0.1 * (eval_s - mean_s_) : eval_s;
    const auto us = static_cast<int64_t>(1e6 * mean_s_ / 20);
    ceiling_ = std::chrono::microseconds(std::clamp<int64_t>(us, 200, 10000));
  }

 private:
  std::chrono::microseconds pause_{20};
  std::chrono::microseconds ceiling_{1000};  // until a genome was timed
  double mean_s_ = 0.0;
  int64_t seen_ = 0;
};

// Sends in flight: each keeps its buffer until MPI says it went.
class Outbox {
 public:
  ~Outbox();  // what is still in flight is left to finish (or not) on its own
  void send(int dest, int tag, std::string bytes);
  // Completes what has gone; true when nothing is in flight any more.
  bool progress();
  uint64_t bytes_sent() const { return bytes_sent_; }

 private:
  struct Pending {
    std::string bytes;
    MPI_Request request;
  };
  std::list<Pending> pending_;
  uint64_t bytes_sent_ = 0;
};

}  // namespace swarm::mpi
