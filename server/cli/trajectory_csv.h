// trajectories.csv, streamed while a simulation runs (columns step,robot,x,y,yaw,ir0..ir7).
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "swarm/trajectory.h"

namespace swarm::cli {

// Streams trajectories.csv while the simulation runs, so that memory does not grow with the run.
class CsvTrajectoryWriter final : public StepObserver {
 public:
  explicit CsvTrajectoryWriter(const std::filesystem::path& file)
      : file_(file), out_(file, std::ios::binary) {
    out_ << "step,robot,x,y,yaw";
    for (int s = 0; s < kNumIr; ++s) out_ << ",ir" << s;
    out_ << '\n';
  }

  void on_step(const Simulation& sim) override {
    current_rows(sim, rows_);
    line_.clear();
    for (const TrajectoryRow& r : rows_) {
      hash_.add(r);
      line_ += std::to_string(r.step);
      line_ += ',';
      line_ += std::to_string(r.robot);
      for (double v : {r.pose.x_m, r.pose.y_m, r.pose.yaw_rad}) {
        line_ += ',';
        line_ += format_double(v);
      }
      for (double v : r.ir_raw) {
        line_ += ',';
        line_ += format_double(v);
      }
      line_ += '\n';
    }
    out_ << line_;
  }

  // Flushes and reports a write failure (disk full, removed directory) as an exception.
  void finish() {
    out_.flush();
    if (!out_) throw std::runtime_error("cannot write " + file_.string());
  }
  bool ok() const { return static_cast<bool>(out_); }
  uint64_t hash() const { return hash_.value(); }

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  std::vector<TrajectoryRow> rows_;
  std::string line_;
  TrajectoryHash hash_;
};

}  // namespace swarm::cli
