// --mcap of the commands that run a swarm (simulate, replay): each run recorded as an MCAP file
// of ROS 2 messages beside its other outputs, with --mcap-compression zstd|lz4|none and
// --mcap-every STEPS (poses, tf, IR and links after every STEPS-th step; default every step).
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "app/args.h"
#include "cli/commands.h"
#include "mcap/run_recorder.h"

namespace swarm::cli {

inline const std::vector<std::string>& mcap_options() {
  static const std::vector<std::string> kOptions = {"mcap-compression", "mcap-every"};
  return kOptions;
}

// The options given (UsageError naming the flag); nullopt-like: enabled false without --mcap.
struct McapOption {
  bool enabled = false;
  mcap::RecordingOptions options;
};

inline McapOption mcap_option(const Args& args, int64_t steps) {
  McapOption o;
  o.enabled = args.flag("mcap");
  if (!o.enabled) {
    for (const std::string& f : mcap_options())
      if (args.has(f)) throw UsageError("--" + f + " needs --mcap");
    return o;
  }
  const std::string c = args.str("mcap-compression", "zstd");
  if (!mcap::parse_compression(c, &o.options.compression))
    throw UsageError("--mcap-compression: expected zstd, lz4 or none, got '" + c + "'");
  o.options.every_steps = args.integer("mcap-every", 1, 1, std::max<int64_t>(1, steps));
  return o;
}

// One run's recording file: the recorder writes straight into it.
class McapFile {
 public:
  McapFile(const std::filesystem::path& path, const McapOption& o, int64_t steps,
           mcap::Metadata identity)
      : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
    if (!out_) throw UsageError("--mcap: cannot write " + path.string());
    recorder_ = std::make_unique<mcap::RunRecorder>(
        [this](std::string_view b) {
          out_.write(b.data(), static_cast<std::streamsize>(b.size()));
          return static_cast<bool>(out_);
        },
        o.options, steps, std::move(identity));
  }
  McapFile(const McapFile&) = delete;  // (the recorder writes through `this`)
  McapFile& operator=(const McapFile&) = delete;
  StepObserver* observer() { return recorder_.get(); }
  // after the run; throws when the file could not be written whole
  void finish() {
    if (!recorder_->finish() || !out_.flush())
      throw std::runtime_error("cannot write " + path_.string());
  }
  const std::filesystem::path& path() const { return path_; }
  uint64_t bytes() const { return recorder_->bytes(); }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  std::unique_ptr<mcap::RunRecorder> recorder_;
};

// Calls two observers in turn (a run's own outputs, then its recording).
class BothObservers final : public StepObserver {
 public:
  BothObservers(StepObserver* a, StepObserver* b) : a_(a), b_(b) {}
  void on_step(const Simulation& sim) override {
    if (a_) a_->on_step(sim);
    if (b_) b_->on_step(sim);
  }

 private:
  StepObserver* a_;
  StepObserver* b_;
};

}  // namespace swarm::cli
