#include "metrics/registry.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "swarm/base.h"

namespace swarm::metrics {

namespace {
constexpr EnumName<Type> kTypeNames[] = {
    {Type::kCounter, "counter"}, {Type::kGauge, "gauge"}, {Type::kHistogram, "histogram"}};
}  // namespace

std::string format_value(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[32];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {  // counts: 200, not 2e+02
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  // the fewest significant digits that read back as v, in %g's style (0.0005, not 5e-04)
  for (int digits = 1;; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (digits >= 17 || std::strtod(buf, nullptr) == v) return buf;
  }
}

std::string escape_label(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"')
      out += {'\\', c};
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}

Writer& Writer::family(const std::string& name, const std::string& help, Type type) {
  family_ = name;
  out_ +=
      "# HELP " + name + " " + help + "\n# TYPE " + name + " " + name_of(kTypeNames, type) + "\n";
  return *this;
}

Writer& Writer::sample(double value, const Labels& labels, const std::string& suffix) {
  out_ += family_ + suffix;
  if (!labels.empty()) {
    out_ += '{';
    for (size_t i = 0; i < labels.size(); ++i)
      out_ += (i ? "," : "") + labels[i].first + "=\"" + escape_label(labels[i].second) + "\"";
    out_ += '}';
  }
  out_ += " " + format_value(value) + "\n";
  return *this;
}

void Writer::counter(const std::string& name, const std::string& help, double value) {
  family(name, help, Type::kCounter).sample(value);
}

void Writer::gauge(const std::string& name, const std::string& help, double value) {
  family(name, help, Type::kGauge).sample(value);
}

void Writer::histogram(const std::string& name, const std::string& help,
                       const std::vector<double>& bounds, const std::vector<uint64_t>& counts,
                       double sum, uint64_t count) {
  family(name, help, Type::kHistogram);
  for (size_t b = 0; b < bounds.size() && b < counts.size(); ++b)
    sample(static_cast<double>(counts[b]), {{"le", format_value(bounds[b])}}, "_bucket");
  sample(static_cast<double>(count), {{"le", "+Inf"}}, "_bucket");
  sample(sum, {}, "_sum");
  sample(static_cast<double>(count), {}, "_count");
}

std::string Registry::text() const {
  Writer w;
  for (const Collector& c : collectors_) c(w);
  return w.text();
}

}  // namespace swarm::metrics
