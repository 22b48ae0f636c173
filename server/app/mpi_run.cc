#include "app/mpi_run.h"

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <map>

#ifdef SWARM_HAVE_MPI
#include "mpi/coordinator.h"
#include "mpi/mpi_evaluator.h"
#include "mpi/session.h"
#include "mpi/worker.h"
#endif

namespace swarm::app {

namespace {

// The ranks of the MPI run this process is part of, from the launcher's environment (Open
// MPI's mpirun, or srun --mpi=pmi2); 1 when it is not under such a launcher.
int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  return 1;
}

// Under mpirun with --evaluator threads, every rank would run the whole job on its own.
void refuse_threads_under_mpirun() {
  const int ranks = launched_ranks();
  if (ranks > 1)
    throw UsageError("--evaluator: this process is one of " + std::to_string(ranks) +
                     " MPI ranks, and with --evaluator threads each would run the whole job "
                     "alone; add --evaluator mpi");
}

// --evaluator (threads or mpi) and --mpi-batch only with mpi; true for mpi.
bool wants_mpi(const Args& args) {
  const std::string kind = args.str("evaluator", "threads");
  if (kind != "threads" && kind != "mpi")
    throw UsageError("--evaluator: must be threads or mpi, got '" + kind + "'");
  if (args.has("mpi-batch") && kind != "mpi")
    throw UsageError("--mpi-batch: needs --evaluator mpi");
  return kind == "mpi";
}

}  // namespace

#ifdef SWARM_HAVE_MPI

bool mpi_built() {
  return true;
}

struct MpiRun::Impl {
  std::unique_ptr<mpi::Session> session;
  mpi::CoordinatorOptions options;
  std::unique_ptr<mpi::Coordinator> coordinator;  // rank 0, from the first evaluator()
};

MpiRun::MpiRun(const Args& args) {
  mpi_ = wants_mpi(args);
  if (!mpi_) {
    refuse_threads_under_mpirun();
    return;
  }
  impl_ = std::make_unique<Impl>();
  impl_->options.max_batch = static_cast<int>(args.integer("mpi-batch", 0, 1, kMaxPopulation));
  // Workers end when rank 0 says so (or are killed): SIGINT and SIGTERM, which mpirun and
  // Slurm send every rank, are blocked for them and for the threads MPI starts, so that rank 0
  // can checkpoint and stop them cleanly. Rank 0 gets its own mask back.
  sigset_t stop_signals, before;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, &before);
  std::string error;
  impl_->session = mpi::Session::start(error);
  if (!impl_->session || impl_->session->rank() == 0)
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
  if (!impl_->session) throw UsageError("--evaluator mpi: " + error);
  if (impl_->session->size() < 2)
    throw UsageError(
        "--evaluator mpi: no worker ranks; run it under mpirun -np K with K >= 2 (rank 0 "
        "coordinates, ranks 1..K-1 evaluate)");
}

MpiRun::~MpiRun() {
  if (!impl_) return;
  // rank 0 tells the workers to stop before MPI_Finalize, also when the command ended before
  // it needed them (the workers wait for that)
  if (impl_->session->rank() == 0 && !impl_->coordinator) {
    try {
      impl_->coordinator = std::make_unique<mpi::Coordinator>(*impl_->session, impl_->options);
    } catch (const std::exception&) {
    }
  }
  impl_->coordinator.reset();
}

bool MpiRun::worker() const {
  return impl_ && impl_->session->rank() != 0;
}

int MpiRun::serve(int worker_threads, double sleep_per_genome_s) {
  return mpi::serve_worker(*impl_->session, {worker_threads, sleep_per_genome_s});
}

std::unique_ptr<Evaluator> MpiRun::evaluator(const std::atomic<bool>* cancel) {
  if (!impl_->coordinator)
    impl_->coordinator = std::make_unique<mpi::Coordinator>(*impl_->session, impl_->options);
  return std::make_unique<mpi::MpiEvaluator>(*impl_->coordinator, cancel);
}

std::string MpiRun::describe() const {
  if (!impl_ || !impl_->coordinator) return "";
  const mpi::CoordinatorStats s = impl_->coordinator->stats();
  std::map<std::string, int> hosts;
  for (const auto& h : impl_->coordinator->worker_hosts()) ++hosts[h];
  std::string where;
  for (const auto& [h, n] : hosts)
    where += (where.empty() ? "" : ", ") + h + (n > 1 ? " x" + std::to_string(n) : "");
  return std::to_string(s.workers) + " worker rank" + (s.workers == 1 ? "" : "s") + ", " +
         std::to_string(s.worker_threads) + " threads (" + where + ")";
}

mpi::CoordinatorStats MpiRun::stats() const {
  return impl_ && impl_->coordinator ? impl_->coordinator->stats() : mpi::CoordinatorStats{};
}

#else  // built without MPI

bool mpi_built() {
  return false;
}

struct MpiRun::Impl {};

MpiRun::MpiRun(const Args& args) {
  if (wants_mpi(args))
    throw UsageError(
        "--evaluator mpi: this build has no MPI (install libopenmpi-dev and openmpi-bin, "
        "then rebuild)");
  refuse_threads_under_mpirun();
}

MpiRun::~MpiRun() = default;
bool MpiRun::worker() const {
  return false;
}
int MpiRun::serve(int, double) {
  return 1;
}
std::unique_ptr<Evaluator> MpiRun::evaluator(const std::atomic<bool>*) {
  return nullptr;
}
std::string MpiRun::describe() const {
  return "";
}
mpi::CoordinatorStats MpiRun::stats() const {
  return {};
}

#endif

}  // namespace swarm::app
