// swarmmapd's log: one line per event on stderr, as text for people or as JSON for collectors
// (`--log-format json`). The format is chosen once at start, before any thread logs.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace swarm::service {

enum class LogFormat { kText, kJson };
void set_log_format(LogFormat format);

// An event ("job_started", "generation", ...) of a subject ("job-000001"), with its fields:
// text "swarmmapd: job-000001 generation: best=0.5 mean=0.3", or JSON
// {"time": ..., "event": "generation", "subject": "job-000001", "best": 0.5, "mean": 0.3}.
// `s` as one line of valid UTF-8: control characters, backslashes and bytes that are not UTF-8
// become \xNN.
std::string log_text(std::string_view s);

void log_event(const std::string& event, const std::string& subject,
               const nlohmann::json& fields = nlohmann::json::object());

}  // namespace swarm::service
