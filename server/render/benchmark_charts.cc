#include "render/benchmark_charts.h"

#include <algorithm>
#include <cmath>

namespace swarm::render {

std::array<uint8_t, 3> contender_colour(size_t c) {
  return robot_colour(static_cast<int>(c));  // (the same ten: the dashboard's too)
}

Chart coverage_over_time_chart(const BenchmarkResults& r) {
  Chart chart;
  chart.x_label = "time (s): mean of the runs, band of one sd";
  chart.y_label = "coverage";
  chart.y_lo = 0;
  chart.y_hi = 1;
  for (size_t c = 0; c < r.contenders.size() && c < r.coverage_curves.size(); ++c) {
    const auto& curves = r.coverage_curves[c];
    size_t n = 0;
    for (const auto& v : curves) n = std::max(n, v.size());
    ChartSeries s;
    s.name = r.contenders[c];
    s.colour = contender_colour(c);
    for (size_t k = 0; k < n; ++k) {
      // (a run cut short, a failed one, holds its last value: it covered nothing more)
      double sum = 0, sum2 = 0;
      int runs = 0;
      for (const auto& v : curves) {
        if (v.empty()) continue;
        const double x = v[std::min(k, v.size() - 1)];
        sum += x;
        sum2 += x * x;
        ++runs;
      }
      if (runs == 0) continue;
      const double mean = sum / runs;
      const double sd =
          runs > 1 ? std::sqrt(std::max(0.0, (sum2 - runs * mean * mean) / (runs - 1))) : 0.0;
      s.x.push_back(static_cast<double>(k + 1) * r.curve_interval_s);
      s.y.push_back(mean);
      s.lo.push_back(std::max(0.0, mean - sd));
      s.hi.push_back(std::min(1.0, mean + sd));
    }
    chart.series.push_back(std::move(s));
  }
  return chart;
}

Chart coverage_against_connected_chart(const BenchmarkResults& r) {
  Chart chart;
  chart.x_label = "connected fraction (a dot per run, a square per mean)";
  chart.y_label = "coverage";
  chart.x_lo = 0;
  chart.x_hi = 1;
  chart.y_lo = 0;
  chart.y_hi = 1;
  std::vector<ChartSeries> means;
  for (size_t c = 0; c < r.contenders.size(); ++c) {
    ChartSeries dots, mean;
    dots.name = r.contenders[c];
    dots.colour = mean.colour = contender_colour(c);
    dots.style = ChartSeries::Style::kDots;
    mean.style = ChartSeries::Style::kMarker;
    double sx = 0, sy = 0;
    for (const TrialResult& t : r.runs[c]) {
      const double connected = metric_of(t, BenchMetric::kConnected);
      const double coverage = metric_of(t, BenchMetric::kCoverage);
      dots.x.push_back(connected);
      dots.y.push_back(coverage);
      sx += connected;
      sy += coverage;
    }
    if (!r.runs[c].empty()) {
      mean.x.push_back(sx / r.runs[c].size());
      mean.y.push_back(sy / r.runs[c].size());
    }
    chart.series.push_back(std::move(dots));
    means.push_back(std::move(mean));
  }
  // (the means on top of every contender's dots)
  for (ChartSeries& m : means) chart.series.push_back(std::move(m));
  return chart;
}

}  // namespace swarm::render
