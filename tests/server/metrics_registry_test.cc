// Tests for server/metrics/registry.cc: the Prometheus text format (0.0.4) of GET /metrics.
#include "metrics/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarm::metrics {
namespace {

TEST(MetricsWriter, ValuesAreShortestAndIntegersHaveNoFraction) {
  EXPECT_EQ(format_value(192.0), "192");
  EXPECT_EQ(format_value(200.0), "200");  // (the fewest digits would be 2e+02)
  EXPECT_EQ(format_value(-3.0), "-3");
  EXPECT_EQ(format_value(1234567890123.0), "1234567890123");
  EXPECT_EQ(format_value(0.0), "0");
  EXPECT_EQ(format_value(0.0005), "0.0005");
  EXPECT_EQ(format_value(1.5e-9), "1.5e-09");
  EXPECT_EQ(format_value(std::numeric_limits<double>::infinity()), "+Inf");
  EXPECT_EQ(format_value(-std::numeric_limits<double>::infinity()), "-Inf");
  EXPECT_EQ(format_value(std::nan("")), "NaN");
}

TEST(MetricsWriter, FamiliesHaveHelpAndTypeOnceAndLabelsAreEscaped) {
  Writer w;
  w.family("a_total", "A things.", Type::kCounter)
      .sample(1, {{"code", "200"}})
      .sample(2, {{"code", "4\"0\\4\n"}, {"x", "y"}});
  w.gauge("b", "B.", 0.25);
  EXPECT_EQ(w.text(),
            "# HELP a_total A things.\n# TYPE a_total counter\n"
            "a_total{code=\"200\"} 1\n"
            "a_total{code=\"4\\\"0\\\\4\\n\",x=\"y\"} 2\n"
            "# HELP b B.\n# TYPE b gauge\nb 0.25\n");
}

TEST(MetricsWriter, HistogramsEndWithInfSumAndCount) {
  Writer w;
  w.histogram("d_seconds", "D.", {0.1, 1}, {3, 5}, 2.5, 7);
  EXPECT_EQ(w.text(),
            "# HELP d_seconds D.\n# TYPE d_seconds histogram\n"
            "d_seconds_bucket{le=\"0.1\"} 3\nd_seconds_bucket{le=\"1\"} 5\n"
            "d_seconds_bucket{le=\"+Inf\"} 7\nd_seconds_sum 2.5\nd_seconds_count 7\n");
}

TEST(MetricsRegistry, CollectsInTheOrderAddedOnEveryScrape) {
  Registry r;
  int scrapes = 0;
  r.add([&](Writer& w) { w.counter("first_total", "F.", ++scrapes); });
  r.add([](Writer& w) { w.gauge("second", "S.", 2); });
  const std::string one = r.text();
  EXPECT_LT(one.find("first_total 1\n"), one.find("second 2\n"));
  EXPECT_NE(r.text().find("first_total 2\n"), std::string::npos);
}

}  // namespace
}  // namespace swarm::metrics
