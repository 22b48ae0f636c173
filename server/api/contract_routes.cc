// The machine-readable contracts: the OpenAPI document of this API and the JSON Schemas of the
// files swarmmap reads, served as the repository's docs/ holds them (so the document's
// relative references, schemas/job.json, resolve here as they do there).
#include <map>
#include <optional>
#include <string>

#include "api/server_impl.h"
#include "config/contract_files.h"

namespace swarm::api {

namespace {
// A schema's text: the ones the code makes as it makes them (docs/schemas/ holds the same texts,
// by test), the others as docs/schemas/ holds them.
std::optional<std::string> schema_text(const std::string& name) {
  static const auto made = [] {
    std::map<std::string, std::string> out;
    for (const std::string& kind : config::generated_schema_kinds())
      out[kind] = config::generated_schema(kind)->dump(2) + "\n";
    return out;
  }();
  if (auto it = made.find(name); it != made.end()) return it->second;
  for (const auto& f : config::builtin_schema_files())
    if (f.name == name) return std::string(f.text);
  return std::nullopt;
}

// The list of schemas with their titles, read once: the embedded files never change.
const json& schema_list() {
  static const json list = [] {
    json out = json::array();
    for (const auto& f : config::builtin_schema_files())
      out.push_back({{"name", f.name},
                     {"url", "/v1/schemas/" + f.name + ".json"},
                     {"title", json::parse(*schema_text(f.name)).value("title", "")}});
    return out;
  }();
  return list;
}
}  // namespace

void ApiServer::Impl::contract_routes() {
  get("/v1/openapi.json", wrap([](const Request&, Response& res) {
        const auto& files = config::builtin_openapi_files();
        res.status = 200;
        res.set_content(std::string(files.at(0).text), "application/json");
      }));
  get("/v1/schemas", wrap([](const Request&, Response& res) {
        send_json(res, 200, {{"schemas", schema_list()}});
      }));
  get("/v1/schemas/([a-z-]{1,32})\\.json", wrap([](const Request& req, Response& res) {
        const std::string name = req.matches[1];
        const std::optional<std::string> text = schema_text(name);
        if (!text) throw not_found("schema " + name + ".json");
        res.status = 200;
        res.set_content(*text, "application/json");
      }));
}

}  // namespace swarm::api
