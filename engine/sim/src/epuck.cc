#include "swarm/epuck.h"

#include <cmath>

#include "int_rounding.h"

namespace swarm {

namespace {
IrMount mount(double x_m, double y_m, double yaw_deg) {
  const double a = yaw_deg * kPi / 180.0;
  return {{x_m, y_m}, a, {std::cos(a), std::sin(a)}};
}
}  // namespace

const std::array<IrMount, kNumIr>& epuck_ir_mounts() {
  static const std::array<IrMount, kNumIr> mounts = {{
      mount(0.030, -0.010, -17.2),    // ps0 front-right
      mount(0.022, -0.025, -45.9),    // ps1
      mount(0.000, -0.031, -90.0),    // ps2 right
      mount(-0.030, -0.015, -151.5),  // ps3 rear-right
      mount(-0.030, 0.015, 151.2),    // ps4 rear-left
      mount(0.000, 0.031, 90.0),      // ps5 left
      mount(0.022, 0.025, 45.8),      // ps6
      mount(0.030, 0.010, 17.1),      // ps7 front-left
  }};
  return mounts;
}

const std::array<IrTableRow, kIrTableRows>& webots_ir_table() {
  static const std::array<IrTableRow, kIrTableRows> table = {{
      {0.000, 4095.0, 0.002},
      {0.005, 2133.33, 0.003},
      {0.010, 1465.73, 0.007},
      {0.015, 601.46, 0.0406},
      {0.020, 383.84, 0.01472},
      {0.030, 234.93, 0.0241},
      {0.040, 158.03, 0.0287},
      {0.050, 120.0, 0.04225},
      {0.060, 104.09, 0.03065},
      {0.070, 67.19, 0.04897},
  }};
  return table;
}

namespace {

// The response at d between two rows of a table (a.distance_m < d <= b.distance_m).
IrResponse between(const IrTableRow& a, const IrTableRow& b, double d) {
  const double f = (d - a.distance_m) / (b.distance_m - a.distance_m);
  return {a.value + f * (b.value - a.value),
          a.relative_noise_sd + f * (b.relative_noise_sd - a.relative_noise_sd)};
}

// The inverse of any table (Webots' array or a robot's own rows), searched from the near end.
template <class Rows>
double distance_from_raw(const Rows& t, double raw) {
  if (raw >= t[0].value) return 0.0;
  for (size_t i = 1; i < t.size(); ++i) {
    if (raw >= t[i].value) {
      const double f = (t[i - 1].value - raw) / (t[i - 1].value - t[i].value);
      return t[i - 1].distance_m + f * (t[i].distance_m - t[i - 1].distance_m);
    }
  }
  return t[t.size() - 1].distance_m;
}

}  // namespace

IrResponse ir_response(double d) {
  const auto& t = webots_ir_table();
  if (!(d > t[0].distance_m)) return {t[0].value, t[0].relative_noise_sd};
  if (d >= t[kIrTableRows - 1].distance_m)
    return {t[kIrTableRows - 1].value, t[kIrTableRows - 1].relative_noise_sd};
  // rows are 5 mm apart up to 2 cm, then 1 cm apart: guess the upper row directly (the guards
  // below then find the one row, whatever the guess, so it needs no exact division)
  int i = ceil_int(d <= 0.02 ? d * 200.0 : 4.0 + (d - 0.02) * 100.0);
  i = i < 1 ? 1 : (i > kIrTableRows - 1 ? kIrTableRows - 1 : i);
  while (i > 1 && d <= t[i - 1].distance_m) --i;  // guard against rounding at row boundaries
  while (i < kIrTableRows - 1 && d > t[i].distance_m) ++i;
  return between(t[i - 1], t[i], d);
}

double ir_distance_from_raw(double raw) {
  return distance_from_raw(webots_ir_table(), raw);
}

IrResponse ir_response(const IrTable& t, double d) {
  if (t.empty()) return ir_response(d);
  const size_t n = t.size();
  if (!(d > t[0].distance_m)) return {t[0].value, t[0].relative_noise_sd};
  if (d >= t[n - 1].distance_m) return {t[n - 1].value, t[n - 1].relative_noise_sd};
  size_t i = 1;
  while (d > t[i].distance_m) ++i;
  return between(t[i - 1], t[i], d);
}

double ir_distance_from_raw(const IrTable& t, double raw) {
  return t.empty() ? ir_distance_from_raw(raw) : distance_from_raw(t, raw);
}

std::vector<std::pair<std::string, std::string>> ir_table_problems(const IrTable& t) {
  std::vector<std::pair<std::string, std::string>> out;
  if (t.empty()) return out;
  if (t.size() < 2 || t.size() > 100) out.push_back({"", "must have 2 to 100 rows"});
  for (size_t k = 0; k < t.size(); ++k) {
    const IrTableRow& r = t[k];
    const std::string at = "[" + std::to_string(k) + "]";
    if (!IrTableRow::kDistanceRange.contains(r.distance_m) || (k == 0 && r.distance_m != 0.0) ||
        (k > 0 && !(r.distance_m > t[k - 1].distance_m)))
      out.push_back({at + ".distance_m", "must start at 0 and increase strictly, up to 0.5 m"});
    if (!IrTableRow::kValueRange.contains(r.value) || (k > 0 && !(r.value < t[k - 1].value)))
      out.push_back({at + ".value", "must fall strictly with distance, within [0, 4095]"});
    if (!IrTableRow::kRelativeNoiseRange.contains(r.relative_noise_sd))
      out.push_back({at + ".relative_noise_sd", range_problem(IrTableRow::kRelativeNoiseRange)});
  }
  return out;
}

}  // namespace swarm
