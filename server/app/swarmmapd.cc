// swarmmapd: the long-running job server. Flags override configs/server.json (or the built-in
// defaults); SIGINT/SIGTERM shut it down cleanly: running jobs keep their last committed
// generation as checkpoint and resume at the next start.
#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "api/api_server.h"
#include "api/auth.h"
#include "api/request_guard.h"
#include "app/args.h"
#include "app/dds_bridge.h"
#include "app/mpi_run.h"
#include "config/job_json.h"
#include "config/server_json.h"
#include "dds/publisher.h"
#include "render/render_service.h"
#include "service/event_hub.h"
#include "service/job_manager.h"
#include "service/log.h"
#include "service/replay_runner.h"
#include "store/backup.h"
#include "store/store.h"

namespace {

// jobs whose latest map and progress DDS hands to late joiners after a restart
constexpr int kRepublishJobs = 100;

constexpr const char* kUsage =
    "usage: swarmmapd [--config FILE] [--bind ADDR] [--port N] [--data-dir DIR] "
    "[--workers N]\n"
    "                 [--max-running-jobs N] [--web-root DIR] [--submit PRESET]\n"
    "                 [--dds on|off] [--dds-domain N] [--dds-config URI] [--init]\n"
    "                 [--log-format text|json] [--log-every N]\n"
    "                 [--token-file FILE] [--auth-reads] [--insecure-no-token]\n"
    "                 [--evaluator threads|mpi [--mpi-batch N]]\n"
    "       swarmmapd --backup FILE [--data-dir DIR]\n"
    "       swarmmapd --check [--data-dir DIR]";

int run(const std::vector<std::string>& argv) {
  using namespace swarm;
  std::vector<std::string> with_value = {
      "config",           "bind",       "port",      "data-dir",   "workers",
      "max-running-jobs", "web-root",   "submit",    "dds",        "dds-domain",
      "dds-config",       "log-format", "log-every", "token-file", "backup"};
  with_value.insert(with_value.end(), app::kEvaluatorOptions.begin(), app::kEvaluatorOptions.end());
  const app::Args args(argv, with_value, {"init", "auth-reads", "insecure-no-token", "check"});
  // signals go to one waiting thread, not to whichever thread they happen to hit (set before
  // MPI starts its threads, which inherit the mask)
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  signal(SIGPIPE, SIG_IGN);
  // Under mpirun every rank gets here with the same flags. Ranks 1..K-1 serve as evaluation
  // workers with --workers threads each (0 = their cores; the flag, not the config file, which
  // like every other file is read on rank 0 only) and open nothing else; rank 0 is the server.
  // mpirun and Slurm send SIGTERM to every rank: rank 0 checkpoints, then stops the workers.
  app::MpiRun mpi(args);
  if (mpi.worker())  // (until rank 0 stops it)
    return mpi.serve(static_cast<int>(args.integer("workers", 0, 0, 1024)));
  config::ServerConfig cfg;
  if (args.has("config")) {
    auto c = config::load_server_config(args.required("config"));
    if (!c.ok()) {
      std::string msg = "--config:";
      for (const auto& p : c.problems) msg += "\n  " + to_string(p);
      throw app::UsageError(msg);
    }
    cfg = c.value;
  }
  cfg.bind = args.str("bind", cfg.bind);
  cfg.port = static_cast<int>(args.integer("port", cfg.port, 0, 65535));
  cfg.data_dir = args.str("data-dir", cfg.data_dir);
  cfg.workers = static_cast<int>(args.integer("workers", cfg.workers, 0, 1024));
  cfg.max_running_jobs =
      static_cast<int>(args.integer("max-running-jobs", cfg.max_running_jobs, 1, 64));
  cfg.web_root = args.str("web-root", cfg.web_root);
  cfg.dds.enabled = args.on_off("dds", cfg.dds.enabled);
  cfg.dds.domain_id =
      static_cast<int>(args.integer("dds-domain", cfg.dds.domain_id, 0, dds::kMaxDomainId));
  cfg.dds.config_uri = args.str("dds-config", cfg.dds.config_uri);
  if (args.has("backup")) {
    // a copy of the database, also while a server runs on it; nothing else is started
    try {
      const store::BackupResult b = store::backup_database(cfg.data_dir, args.required("backup"));
      std::printf(
          "swarmmapd: backed up %s/swarmmap.db to %s: %d jobs, %d generations, %lld bytes "
          "(integrity check ok, %zu damaged records)\n",
          cfg.data_dir.c_str(), args.required("backup").c_str(), b.jobs, b.generations,
          static_cast<long long>(b.bytes), b.damaged.size());
      for (const std::string& r : b.damaged)
        std::fprintf(stderr,
                     "swarmmapd: --backup: %s is damaged; copied as it is (it answers "
                     "DATA_LOSS there too)\n",
                     r.c_str());
      return b.damaged.empty() ? app::kExitOk : app::kExitFailure;
    } catch (const store::StoreError& e) {
      std::fprintf(stderr, "swarmmapd: --backup: %s\n", e.what());
      return app::kExitFailure;
    }
  }
  cfg.auth.token_file = args.str("token-file", cfg.auth.token_file);
  if (args.flag("auth-reads")) cfg.auth.reads = true;
  if (!cfg.auth.token_file.empty()) {
    std::string error;
    if (!api::read_token_file(cfg.auth.token_file, cfg.auth.token, error))
      throw app::UsageError("--token-file: " + error);
  } else if (cfg.auth.reads) {
    throw app::UsageError("--auth-reads: needs a token (--token-file or auth.token_file)");
  }
  // anyone who can reach a non-loopback address could submit, cancel and delete jobs
  if (cfg.auth.token.empty() && !api::is_loopback_host(cfg.bind) && cfg.bind != "::1" &&
      !args.flag("insecure-no-token"))
    throw app::UsageError("--bind " + cfg.bind +
                          ": a non-loopback address needs a token (--token-file FILE or "
                          "auth.token_file), or --insecure-no-token to serve anyone who can "
                          "reach it");
  const std::string log_format = args.str("log-format", "text");
  if (log_format != "text" && log_format != "json")
    throw app::UsageError("--log-format: must be text or json, got '" + log_format + "'");
  service::set_log_format(log_format == "json" ? service::LogFormat::kJson
                                               : service::LogFormat::kText);
  const int log_every = static_cast<int>(args.integer("log-every", 10, 0, 1000000));
  std::optional<Experiment> preset;
  if (args.has("submit")) {
    auto job = config::load_job(args.required("submit"));
    if (!job.ok()) throw app::UsageError("--submit: " + to_string(job.problems.front()));
    preset = job.value;
  }

  std::unique_ptr<store::Store> db;
  try {
    db = store::Store::open(cfg.data_dir, args.flag("init"));
    db->set_max_bytes(static_cast<int64_t>(cfg.limits.max_database_mb) << 20);
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "swarmmapd: %s\n", service::log_text(e.what()).c_str());
    return app::kExitFailure;
  }
  for (const std::string& note : db->open_notes())
    service::log_event("store_opened", "swarmmapd", {{"note", note}});
  {
    // every record's checksum: the damaged ones are named now, and answer DATA_LOSS when read
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::string> damaged = db->check();
    const double scan_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const std::string& r : damaged)
      service::log_event("record_damaged", r,
                         {{"action",
                           "it is not served; restore the data directory from a --backup "
                           "copy (swarmmapd --backup FILE made one)"}});
    if (args.flag("check")) {
      std::printf("swarmmapd: --check: %s: %zu damaged records%s (%.2f s)\n",
                  db->database_path().c_str(), damaged.size(),
                  db->rebuilt_indexes() ? ", damaged indexes rebuilt" : "", scan_s);
      return damaged.empty() && !db->rebuilt_indexes() ? app::kExitOk : app::kExitFailure;
    }
    if (!damaged.empty())
      service::log_event("records_damaged", "swarmmapd",
                         {{"count", damaged.size()}, {"scan_s", scan_s}});
  }
  service::EventHub hub;
  service::EvaluatorFactory evaluator;
  if (mpi.mpi()) {
    // every running job's evaluator shares the worker ranks
    evaluator = [&mpi](int, const std::atomic<bool>* cancel) { return mpi.evaluator(cancel); };
    (void)mpi.evaluator(nullptr);  // waits for the workers' hellos before serving
    service::log_event("mpi_workers", "swarmmapd", {{"workers", mpi.describe()}});
  }
  service::JobManagerOptions jobs_options{cfg.workers, cfg.max_running_jobs,
                                          cfg.limits.max_queued_jobs, log_every, evaluator};
  jobs_options.record_mcap = cfg.recordings;
  jobs_options.record_every_generations = cfg.recordings_every_generations;
  service::JobManager manager(*db, hub, jobs_options);
  service::ReplayRunner replays(*db, hub, cfg.limits.max_queued_replays);
  replays.set_recordings(cfg.recordings);
  // DDS is a window on the jobs, not a part of them: if it cannot start, say so and go on
  std::unique_ptr<dds::Publisher> publisher;
  std::unique_ptr<app::DdsBridge> bridge;
  if (cfg.dds.enabled) {
    std::string error;
    publisher = dds::Publisher::create(app::dds_options(cfg.dds), error);
    if (publisher) {
      bridge = std::make_unique<app::DdsBridge>(*publisher, *db);
      bridge->republish(kRepublishJobs);
      manager.add_listener(bridge.get());
      replays.set_listener(bridge.get());
    } else {
      service::log_event("dds_off", "swarmmapd", {{"reason", error}});
    }
  }
  // images: one render thread with its OSMesa context; without it the PNG endpoints answer 503
  render::RenderService renderer;
  if (!renderer.available())
    service::log_event("images_off", "swarmmapd", {{"reason", renderer.error()}});
  // every connection is a descriptor: the usual soft limit (1024) is below max_connections
  // plus what the store, DDS and the workers hold
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) == 0) {
    const rlim_t want = static_cast<rlim_t>(cfg.limits.max_connections) + 512;
    if (files.rlim_cur < want) {
      files.rlim_cur = std::min(want, files.rlim_max);
      ::setrlimit(RLIMIT_NOFILE, &files);
    }
    if (files.rlim_cur < want)
      service::log_event("open_files_limited", "swarmmapd",
                         {{"open_files", static_cast<uint64_t>(files.rlim_cur)},
                          {"max_connections", cfg.limits.max_connections},
                          {"reason", "ulimit -n is below limits.max_connections"}});
  }
  // Large buffers (a map's cells, a stream's piece) come from and go back to the system: with
  // glibc's adaptive threshold they stayed in the 48 threads' arenas after use (RSS 373 MB
  // after a burst of 48 replay downloads, freed but not returned).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  api::ApiServer server(cfg, *db, manager, replays, hub, publisher.get(), &renderer);
  if (mpi.mpi())
    server.add_metrics([&mpi](metrics::Writer& out) { mpi::collect(mpi.stats(), out); });
  const int port = server.bind();
  if (port < 0) {
    std::fprintf(stderr,
                 "swarmmapd: cannot listen on %s port %d: the port is in use (another server?) or "
                 "the address is not one of this machine's\n",
                 cfg.bind.c_str(), cfg.port);
    return app::kExitFailure;
  }
  manager.start();
  replays.start();
  if (preset) {
    store::JobRecord rec;
    bool created = false;
    // idempotent: a restart does not submit the preset again
    manager.submit(*preset, "submit-" + args.required("submit"), rec, created);
    std::printf("swarmmapd: %s job %s (%s)\n", created ? "submitted" : "already have",
                rec.id.c_str(), rec.name.c_str());
  }
  const std::string dds_text =
      publisher ? "DDS domain " + std::to_string(cfg.dds.domain_id) +
                      (cfg.dds.config_uri.empty() ? "" : " (" + cfg.dds.config_uri + ")")
                : std::string("DDS off");
  service::log_event("server_started", "swarmmapd",
                     {{"url", "http://" + cfg.bind + ":" + std::to_string(port) + "/"},
                      {"database", db->database_path().string()},
                      // (0 asks for all cores: the number the job manager starts)
                      {"workers", cfg.workers > 0 ? cfg.workers
                                                  : static_cast<int>(std::max(
                                                        1u, std::thread::hardware_concurrency()))},
                      {"dds", dds_text},
                      {"token", cfg.auth.token.empty() ? "none"
                                : cfg.auth.reads       ? "all"
                                                       : "writes"}});
  // (the line scripts and tests read the port from, whatever the log format)
  std::printf(
      "swarmmapd: listening on http://%s:%d/ (data %s, %s, %s)\n", cfg.bind.c_str(), port,
      db->database_path().c_str(),
      mpi.mpi() ? ("MPI: " + mpi.describe()).c_str()
      : cfg.workers
          ? (std::to_string(cfg.workers) + " workers").c_str()
          : ("all " + std::to_string(std::max(1u, std::thread::hardware_concurrency())) + " cores")
                .c_str(),
      dds_text.c_str());
  std::fflush(stdout);

  std::atomic<bool> signalled{false};
  std::thread watcher([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    signalled = true;
    if (sig == SIGUSR1) return;  // serve() ended on its own
    std::printf("swarmmapd: signal %d: checkpointing and stopping\n", sig);
    // mpirun ends every rank with SIGTERM when one of them died
    if (mpi.mpi())
      std::printf(
          "swarmmapd: under mpirun, a SIGTERM also comes when a worker rank died (mpirun says "
          "which); running jobs resume from their last generation at the next start\n");
    std::fflush(stdout);
    hub.shutdown();  // ends event streams
    if (bridge) bridge->shutdown();
    server.stop();
  });
  server.serve();
  manager.stop();
  replays.stop();
  // serve() can also return on its own (a listen error): let the watcher go
  if (!signalled) pthread_kill(watcher.native_handle(), SIGUSR1);
  watcher.join();
  std::printf("swarmmapd: stopped\n");
  return app::kExitOk;
}

}  // namespace

constexpr const char* kHelp =
    "swarmmapd: the swarmmap job server (REST API, event streams, dashboard, DDS)\n"
    "\n"
    "  --config FILE        server config (JSON, see configs/server.json); flags override it\n"
    "  --bind ADDR          address to listen on (default 127.0.0.1)\n"
    "  --port N             port (default 8080; 0 = any free port, printed at start)\n"
    "  --data-dir DIR       where the database lives (default ./data)\n"
    "  --workers N          evaluation threads (default 0 = all cores)\n"
    "  --max-running-jobs N jobs evolving at once (default 1)\n"
    "  --web-root DIR       the dashboard's files (default web)\n"
    "  --submit PRESET      submit a built-in preset or a job file at start (once)\n"
    "  --dds on|off         publish progress, maps and poses over DDS (default on)\n"
    "  --dds-domain N       DDS domain id (default 0)\n"
    "  --dds-config URI     Cyclone DDS configuration\n"
    "  --init               start although the database is empty (0 bytes), missing, lost\n"
    "                       its write-ahead log after a crash, or is older than what was\n"
    "                       acknowledged (rolled back; refused without it): it goes on from\n"
    "                       the database as it is, and ids are never handed out twice\n"
    "  --log-format F       text (default) or json: one object per line\n"
    "  --log-every N        a log line every N generations of a job (default 10; 0 = none)\n"
    "  --token-file FILE    a bearer token (first line, >= 16 characters) that every mutating\n"
    "                       call must present (Authorization: Bearer TOKEN)\n"
    "  --auth-reads         the token is needed to read the API too (not /healthz, not the\n"
    "                       dashboard's files)\n"
    "  --insecure-no-token  allow a non-loopback --bind without a token (refused otherwise)\n"
    "  --check              verify every stored record's checksum, name the damaged ones and\n"
    "                       exit (0: none; 1: some); a normal start runs the same scan\n"
    "  --backup FILE        copy the database of --data-dir to FILE (a new file) and exit;\n"
    "                       safe while a swarmmapd runs on it (SQLite's backup API)\n"
    "  --evaluator E        threads (default): evaluate on this machine's cores; mpi: under\n"
    "                       mpirun -np K, rank 0 serves and ranks 1..K-1 evaluate, each with\n"
    "                       --workers threads (0 = all its cores)\n"
    "  --mpi-batch N        genomes per batch sent to a worker at most (default: its threads)\n"
    "\n"
    "exit codes: 0 after a clean stop (SIGINT, SIGTERM), 1 when the data directory or the port\n"
    "cannot be used, 2 for bad flags or config";

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> argv_list(argv + 1, argv + argc);
    if (argv_list.size() == 1 && (argv_list[0] == "--help" || argv_list[0] == "-h")) {
      std::cout << kUsage << "\n\n" << kHelp << "\n";
      return 0;
    }
    return run(argv_list);
  } catch (const swarm::app::UsageError& e) {
    std::cerr << "swarmmapd: " << e.what() << "\n" << kUsage << "\n";
    return swarm::app::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "swarmmapd: " << e.what() << "\n";
    return swarm::app::kExitFailure;
  }
}
