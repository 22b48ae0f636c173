#include "jobs/log.h"

#include <cstdio>

#include "store/store.h"

namespace swarm::jobs {

namespace {
LogFormat g_format = LogFormat::kText;
}  // namespace

void set_log_format(LogFormat format) {
  g_format = format;
}

void log_event(const std::string& event, const std::string& subject, const nlohmann::json& fields) {
  std::string line;
  if (g_format == LogFormat::kJson) {
    nlohmann::json j = {{"time", store::now_rfc3339()}, {"event", event}, {"subject", subject}};
    for (const auto& [k, v] : fields.items()) j[k] = v;
    line = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } else {
    line = "swarmmapd: " + subject + " " + event;
    const char* sep = ": ";
    for (const auto& [k, v] : fields.items()) {
      line += sep + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
      sep = " ";
    }
  }
  line += "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);  // one write: lines do not interleave
}

}  // namespace swarm::jobs
