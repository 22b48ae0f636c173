#include "render/benchmark_charts.h"

#include <algorithm>

#include "swarm/benchmark.h"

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
    std::vector<double> at;
    for (size_t k = 0; k < n; ++k) {
      // (a run cut short, a failed one, holds its last value: it covered nothing more)
      at.clear();
      for (const auto& v : curves)
        if (!v.empty()) at.push_back(v[std::min(k, v.size() - 1)]);
      const MeanStd m = mean_std(at);
      s.x.push_back(static_cast<double>(k + 1) * r.curve_interval_s);
      s.y.push_back(m.mean);
      s.lo.push_back(std::max(0.0, m.mean - m.std));
      s.hi.push_back(std::min(1.0, m.mean + m.std));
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
    for (const TrialResult& t : r.runs[c]) {
      dots.x.push_back(metric_of(t, BenchMetric::kConnected));
      dots.y.push_back(metric_of(t, BenchMetric::kCoverage));
    }
    if (!r.runs[c].empty()) {
      mean.x.push_back(mean_std(dots.x).mean);
      mean.y.push_back(mean_std(dots.y).mean);
    }
    chart.series.push_back(std::move(dots));
    means.push_back(std::move(mean));
  }
  // (the means on top of every contender's dots)
  for (ChartSeries& m : means) chart.series.push_back(std::move(m));
  return chart;
}

}  // namespace swarm::render
