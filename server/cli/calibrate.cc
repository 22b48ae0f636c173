// `swarmmap calibrate FILE.csv --out MODEL.json`: a robot model re-fitted from measured pairs.
//
// FILE.csv has the header `kind,distance_m,reading` and one measurement per line:
// - `ir`: an IR sensor facing a flat obstacle at distance_m (from the sensor), reading =
//   get_calibrated_prox() on the e-puck2 (0 with nothing in range). Measure at fixed distances,
//   several readings each (all sensors may be pooled).
// - `rab`: two robots distance_m apart (centre to centre), reading = the range the receiving
//   board reported, in metres.
// The IR table becomes, per distance, the mean reading (plus the no-return level our table
// reads with nothing in range, so that the simulation's units stay those of the sensor table)
// and its relative standard deviation; R&B becomes the least-squares line reading = offset +
// scale x distance and the residuals' standard deviation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "app/args.h"
#include "cli/commands.h"
#include "config/robot_model_json.h"
#include "export/epuck2_export.h"

namespace swarm::cli {

namespace {

constexpr size_t kMaxLines = 1000000;

struct Pairs {
  std::map<double, std::vector<double>> ir;  // distance -> readings
  std::vector<std::pair<double, double>> rab;
};

Pairs read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": cannot read");
  std::string line;
  if (!std::getline(in, line))
    throw UsageError(path + ": empty (expected kind,distance_m,reading)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "kind,distance_m,reading")
    throw UsageError(path + ":1: the header must be kind,distance_m,reading");
  Pairs p;
  size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (n > kMaxLines) throw UsageError(path + ": more than 1000000 lines");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::stringstream cells(line);
    std::string kind, d, v, extra;
    const std::string at = path + ":" + std::to_string(n);
    if (!std::getline(cells, kind, ',') || !std::getline(cells, d, ',') ||
        !std::getline(cells, v, ',') || std::getline(cells, extra, ','))
      throw UsageError(at + ": expected 3 fields: kind,distance_m,reading");
    const double distance = parse_number(d, at + ": distance_m", 0.0, 10.0);
    if (kind == "ir") {
      if (distance > 0.5) throw UsageError(at + ": distance_m: an IR distance must be at most 0.5");
      p.ir[distance].push_back(parse_number(v, at + ": reading", -4095.0, 4095.0));
    } else if (kind == "rab") {
      p.rab.push_back({distance, parse_number(v, at + ": reading", 0.0, 100.0)});
    } else {
      throw UsageError(at + ": kind: expected ir or rab, got '" + kind + "'");
    }
  }
  return p;
}

// A fitted value to 10 significant digits: its last bits are the arithmetic's (a mean of readings
// 3068.79 came out as 3068.790000000001), and the file should say what was measured.
double rounded(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return std::strtod(buf, nullptr);
}

// Per distance, the mean reading and its relative deviation, made strictly falling: readings
// that do not fall (the far plateau, noise) are pooled with the row before (pool adjacent
// violators), and equal neighbours merged into the nearer one.
IrTable fit_ir(const std::map<double, std::vector<double>>& ir) {
  struct Block {
    double distance_m, sum, sum2;
    size_t n;
  };
  std::vector<Block> blocks;
  for (const auto& [d, readings] : ir) {
    Block b{d, 0.0, 0.0, readings.size()};
    for (double r : readings) {
      const double raw = std::clamp(r + exporter::kProxNoReturnRaw, 0.0, kIrMaxValue);
      b.sum += raw;
      b.sum2 += raw * raw;
    }
    blocks.push_back(b);
    // pool while the mean does not fall
    while (blocks.size() > 1) {
      Block& a = blocks[blocks.size() - 2];
      const Block& c = blocks.back();
      if (c.sum / c.n < a.sum / a.n) break;
      a.sum += c.sum;
      a.sum2 += c.sum2;
      a.n += c.n;
      blocks.pop_back();
    }
  }
  IrTable t;
  if (blocks.empty() || blocks.front().distance_m > 0.0)
    t.push_back({0.0, kIrMaxValue, 0.0});  // (touching, the sensor saturates)
  for (const Block& b : blocks) {
    const double mean = b.sum / b.n;
    const double var = b.n > 1 ? std::max(0.0, (b.sum2 - b.n * mean * mean) / (b.n - 1)) : 0.0;
    const double rel = mean > 0.0 ? std::min(1.0, std::sqrt(var) / mean) : 0.0;
    if (!t.empty() && !(mean < t.back().value)) continue;  // (a saturated row at 0 m)
    t.push_back({b.distance_m, rounded(mean), rounded(rel)});
  }
  return t;
}

config::RobotModel::Rab fit_rab(const std::vector<std::pair<double, double>>& pairs) {
  const double n = static_cast<double>(pairs.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : pairs) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double det = n * sxx - sx * sx;
  if (!(det > 1e-12)) throw UsageError("rab: the pairs need at least two different distances");
  config::RobotModel::Rab r;
  r.range_scale = (n * sxy - sx * sy) / det;
  r.range_offset_m = (sy - r.range_scale * sx) / n;
  double ss = 0;
  for (const auto& [x, y] : pairs) {
    const double e = y - (r.range_offset_m + r.range_scale * x);
    ss += e * e;
  }
  r.range_noise_sd_m = pairs.size() > 2 ? rounded(std::sqrt(ss / (n - 2))) : 0.0;
  r.range_scale = rounded(r.range_scale);
  r.range_offset_m = rounded(r.range_offset_m);
  return r;
}

}  // namespace

int calibrate_main(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  if (rest.empty() || rest[0].rfind("--", 0) == 0)
    throw UsageError("calibrate: give the measurements FILE.csv first");
  const std::string csv = rest[0];
  rest.erase(rest.begin());
  const Args args(rest, {"out", "name"}, {});
  const std::string out = args.required("out");
  const Pairs pairs = read_csv(csv);
  if (pairs.ir.empty() && pairs.rab.empty()) throw UsageError(csv + ": no ir or rab rows");

  config::RobotModel m;
  m.name = args.str("name", "calibrated");
  size_t ir_readings = 0;
  for (const auto& [d, r] : pairs.ir) ir_readings += r.size();
  if (!pairs.ir.empty()) {
    if (pairs.ir.size() < 2) throw UsageError("ir: measure at two distances at least");
    m.ir_table = fit_ir(pairs.ir);
    if (m.ir_table->size() < 2)
      throw UsageError(
          "ir: the readings do not fall with distance (check the sensor and the "
          "obstacle)");
  }
  if (!pairs.rab.empty()) {
    if (pairs.rab.size() < 3) throw UsageError("rab: give three pairs at least");
    m.rab = fit_rab(pairs.rab);
    if (m.rab->range_scale < 0.5 || m.rab->range_scale > 2.0 ||
        std::abs(m.rab->range_offset_m) > 0.5)
      throw UsageError("rab: the fitted line (scale " + format_double(m.rab->range_scale) +
                       ", offset " + format_double(m.rab->range_offset_m) +
                       " m) is outside the model's bounds (scale 0.5-2, offset within 0.5 m)");
  }
  m.source = "swarmmap calibrate " + csv + ": " + std::to_string(ir_readings) + " IR readings at " +
             std::to_string(pairs.ir.size()) + " distances, " + std::to_string(pairs.rab.size()) +
             " R&B pairs";
  // what is written must read back (the same checks a job applies)
  const nlohmann::json doc = config::robot_model_to_json(m);
  const auto check = config::robot_model_from_json(doc);
  if (!check.ok())
    throw UsageError("the fitted model is not valid: " + to_string(check.problems[0]));
  std::ofstream f(out);
  f << doc.dump(2) << "\n";
  if (!f) throw std::runtime_error("cannot write " + out);
  std::printf("%s\n", m.source.c_str());
  if (m.ir_table) {
    std::printf("IR table (%zu rows): distance_m value relative_noise_sd\n", m.ir_table->size());
    for (const IrTableRow& r : *m.ir_table)
      std::printf("  %.4f %8.2f %.4f\n", r.distance_m, r.value, r.relative_noise_sd);
  }
  if (m.rab)
    std::printf("R&B: reported = %.4f m + %.4f x distance, residual sd %.4f m\n",
                m.rab->range_offset_m, m.rab->range_scale, m.rab->range_noise_sd_m);
  std::printf("wrote %s (name it in a job: \"robot_model\": \"%s\")\n", out.c_str(), out.c_str());
  return kExitOk;
}

}  // namespace swarm::cli
