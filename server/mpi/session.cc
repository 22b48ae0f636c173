#include "mpi/session.h"

#include <unistd.h>

#include <cstdio>

namespace swarm::mpi {

std::unique_ptr<Session> Session::start(std::string& error) {
  int provided = MPI_THREAD_SINGLE;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    error = "MPI_Init_thread failed";
    return nullptr;
  }
  if (provided < MPI_THREAD_SERIALIZED) {
    error = "this MPI library gives no MPI_THREAD_SERIALIZED support";
    MPI_Finalize();
    return nullptr;
  }
  std::unique_ptr<Session> s(new Session());
  MPI_Comm_rank(MPI_COMM_WORLD, &s->rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &s->size_);
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int len = 0;
  MPI_Get_processor_name(name, &len);
  s->host_.assign(name, len);
  return s;
}

Session::~Session() {
  MPI_Finalize();
}

void Session::abort(const std::string& why) {
  int rank = -1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::fprintf(stderr, "swarmmap mpi rank %d: %s\n", rank, why.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  _exit(1);  // (MPI_Abort does not return)
}

std::optional<Message> try_receive(int source) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m;
  m.source = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.bytes.resize(static_cast<size_t>(count));
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

Outbox::~Outbox() {
  if (progress()) return;
  // Sends that never went (their receiver died): MPI may still read their buffers, so they are
  // left to the end of the process rather than waited for.
  auto* left = new std::list<Pending>(std::move(pending_));
  for (Pending& p : *left) MPI_Request_free(&p.request);
}

void Outbox::send(int dest, int tag, std::string bytes) {
  bytes_sent_ += bytes.size();
  pending_.push_back({std::move(bytes), MPI_REQUEST_NULL});
  Pending& p = pending_.back();
  MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD,
            &p.request);
}

bool Outbox::progress() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? pending_.erase(it) : std::next(it);
  }
  return pending_.empty();
}

}  // namespace swarm::mpi
