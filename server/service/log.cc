#include "service/log.h"

#include <cstdint>
#include <cstdio>
#include <string_view>

#include "store/store.h"

namespace swarm::service {

namespace {

LogFormat g_format = LogFormat::kText;

// Length of the valid UTF-8 sequence (not a control character) at s[i], 0 if none.
size_t utf8_length(std::string_view s, size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c >= 0x20 && c < 0x7f) return 1;
  size_t n = 0;
  uint32_t cp = 0;
  if ((c & 0xe0) == 0xc0) {
    n = 2, cp = c & 0x1f;
  } else if ((c & 0xf0) == 0xe0) {
    n = 3, cp = c & 0x0f;
  } else if ((c & 0xf8) == 0xf0) {
    n = 4, cp = c & 0x07;
  } else {
    return 0;  // a control character, DEL, a stray continuation byte or an invalid lead
  }
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (b & 0x3f);
  }
  // overlong forms, surrogates, beyond U+10FFFF, C1 controls
  static const uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kMin[n] || (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff || cp < 0xa0) return 0;
  return n;
}

}  // namespace

std::string log_text(std::string_view s) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    const size_t n = s[i] == '\\' ? 0 : utf8_length(s, i);
    if (n > 0) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      const auto c = static_cast<unsigned char>(s[i++]);
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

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
    // one line of valid UTF-8 whatever the fields hold (a request's path, a damaged record)
    line = "swarmmapd: " + log_text(subject) + " " + log_text(event);
    const char* sep = ": ";
    for (const auto& [k, v] : fields.items()) {
      line += sep + log_text(k) + "=" +
              log_text(v.is_string()
                           ? v.get<std::string>()
                           : v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
      sep = " ";
    }
  }
  line += "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);  // one write: lines do not interleave
}

}  // namespace swarm::service
