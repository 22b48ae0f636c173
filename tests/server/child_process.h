// Helpers for tests that run our binaries as processes: temporary paths, whole files, commands run
// to their end, and child processes in the background with their output in a log file.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace swarm::testing {

namespace fs = std::filesystem;

// A fresh (removed) path under the test temp directory, unique to this process.
inline fs::path temp_path(const std::string& prefix, const std::string& name) {
  const auto d =
      fs::path(::testing::TempDir()) / (prefix + "_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string binary(const std::string& name) {
  return std::string(SWARM_BINARY_DIR) + "/" + name;
}

struct CommandRun {
  int code = -1;       // exit code, -1 if it did not exit normally
  std::string output;  // stdout and stderr
};

// Runs a shell command to its end.
inline CommandRun run_command(const std::string& cmd) {
  CommandRun r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The processes `pid` started, and those they started, from /proc (mpirun's ranks are in
// process groups of their own).
inline std::vector<pid_t> descendants(pid_t pid) {
  std::vector<std::pair<pid_t, pid_t>> parent_of;  // (pid, ppid)
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const size_t close = line.rfind(')');  // the command name may hold spaces
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    parent_of.push_back({static_cast<pid_t>(std::stoi(name)), ppid});
  }
  std::vector<pid_t> found;
  std::vector<pid_t> todo = {pid};
  while (!todo.empty()) {
    const pid_t p = todo.back();
    todo.pop_back();
    for (const auto& [child, parent] : parent_of)
      if (parent == p) {
        found.push_back(child);
        todo.push_back(child);
      }
  }
  return found;
}

// A process in the background, its stdout and stderr appended to `log`, in a process group of
// its own (with whatever it starts); the group is killed (SIGKILL) when the object goes unless
// the process has ended.
class ChildProcess {
 public:
  ChildProcess(std::vector<std::string> argv, const fs::path& log) : log_(log) {
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    if (pid_ > 0) setpgid(pid_, pid_);  // (also here: the group exists before any kill)
  }
  // A shell command line.
  static std::vector<std::string> shell(const std::string& cmd) {
    return {"/bin/sh", "-c", "exec " + cmd};
  }
  ~ChildProcess() {
    if (pid_ > 0 && code_ < 0) {
      signal_tree(SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The exit code once the process has ended within timeout_s (-1: still running; 128 + n after
  // signal n).
  int exit_code(double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (code_ < 0) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() >= until) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return code_;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  // The process and everything it started (mpirun and its ranks, say), all at once.
  void signal_tree(int sig) {
    const std::vector<pid_t> tree = descendants(pid_);
    ::kill(-pid_, sig);
    for (pid_t p : tree) ::kill(p, sig);
  }
  pid_t pid() const { return pid_; }
  std::string log() const { return read_file(log_); }
  // Waits until the log contains `text` (false on timeout or when the process ended first).
  bool wait_for(const std::string& text, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      if (log().find(text) != std::string::npos) return true;
      if (exit_code(0) >= 0) return log().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  // swarmmapd's port from its "listening on http://127.0.0.1:PORT/" line (0 if none came).
  int wait_for_port(double timeout_s = 30) {
    static const std::string kLine = "listening on http://127.0.0.1:";
    if (!wait_for(kLine, timeout_s)) return 0;
    const std::string text = log();
    return std::stoi(text.substr(text.rfind(kLine) + kLine.size()));
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  int code_ = -1;
};

}  // namespace swarm::testing
