// The server's one metrics registry: collectors (the HTTP counters, the jobs, the process, DDS,
// MPI) add their families to a Writer, which alone knows the Prometheus text format (0.0.4).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace swarm::metrics {

enum class Type { kCounter, kGauge, kHistogram };
using Labels = std::vector<std::pair<std::string, std::string>>;

// One scrape's text: each family's HELP and TYPE lines once, then its samples.
class Writer {
 public:
  // Starts a family; the samples after it are its own.
  Writer& family(const std::string& name, const std::string& help, Type type);
  // A sample of the current family (`suffix`: "_bucket", "_sum", "_count" of a histogram).
  Writer& sample(double value, const Labels& labels = {}, const std::string& suffix = "");

  // A family of one unlabelled sample.
  void counter(const std::string& name, const std::string& help, double value);
  void gauge(const std::string& name, const std::string& help, double value);
  // `counts[i]`: observations <= bounds[i] (cumulative); `count` all of them.
  void histogram(const std::string& name, const std::string& help,
                 const std::vector<double>& bounds, const std::vector<uint64_t>& counts,
                 double sum, uint64_t count);

  const std::string& text() const { return out_; }

 private:
  std::string out_;
  std::string family_;
};

// A value as the format writes it: the shortest %g text that reads back as the same double
// (integers without a fraction), NaN, +Inf, -Inf.
std::string format_value(double v);
// A label value with \, " and newlines escaped.
std::string escape_label(const std::string& v);

class Registry {
 public:
  using Collector = std::function<void(Writer&)>;
  // Before serving: a collector, called on every scrape in the order added.
  void add(Collector collector) { collectors_.push_back(std::move(collector)); }
  std::string text() const;

 private:
  std::vector<Collector> collectors_;
};

}  // namespace swarm::metrics
