// Every answer the API suite recorded (tests/api/lib.sh with RECORD_DIR) against the OpenAPI
// document: its operation exists, its status is documented, its content type is one the
// operation answers with, and a JSON body matches the response's schema (ajv, 2020-12).
//   node tests/contracts/responses.mjs RECORD_DIR
// Also lists the documented operations no recorded answer exercised; with REQUIRE_ALL=1 (ctest)
// any such JSON operation is a failure. Exit 1 on any failure.
import { readdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { openapiSet } from "./schema_set.mjs";

const dir = process.argv[2];
if (!dir) {
  console.error("usage: node tests/contracts/responses.mjs RECORD_DIR");
  process.exit(2);
}
const { api, ajv, rewrite } = openapiSet();

// path templates as patterns: {param} is one segment, never across "/" or ":"
const operations = [];
for (const [template, item] of Object.entries(api.paths)) {
  const pattern = new RegExp(
    "^" + template.replace(/[.*+?^$()|[\]\\]/g, "\\$&").replace(/\{[^}]+\}/g, "[^/:]+") + "$",
  );
  for (const method of ["get", "post", "put", "patch", "delete"])
    if (item[method]) operations.push({ template, method, pattern, op: item[method], seen: false });
}
// of the templates a path matches, the one with the most literal text: /v1/jobs:validate over
// /v1/jobs/{id}, /v1/arenas/{name}.png over /v1/arenas/{name}
const literal = (t) => t.replace(/\{[^}]+\}/g, "").length;
operations.sort((a, b) => literal(b.template) - literal(a.template));
const resolve = (r) =>
  r && r.$ref ? r.$ref.split("/").slice(1).reduce((o, k) => o[k], api) : r;

const failures = [];
// the schemas refuse what they must (a check that they can fail)
for (const [name, doc] of [
  ["Job", { id: "job-000001", name: "t", generation: 0, generations: 1 }],
  ["Job", { id: "job-000001", name: "t", state: "DONE", generation: 0, generations: 1 }],
  ["Generation", { generation: 0, best: "high" }],
  ["Error", { error: { code: 404, message: "gone" } }],
  ["Replay", { id: "replay-000001", state: "RUNNING", surprise: 1 }],
]) {
  if (ajv.getSchema(`openapi.json#/$defs/${name}`)(doc))
    failures.push(`the ${name} schema accepts ${JSON.stringify(doc)}`);
}
let checked = 0,
  skipped = 0;
for (const name of readdirSync(dir).filter((f) => f.endsWith(".meta")).sort()) {
  const meta = JSON.parse(readFileSync(join(dir, name), "utf8"));
  const body = readFileSync(join(dir, name.replace(/\.meta$/, ".body")));
  const path = meta.path.split("?")[0];
  const what = `${meta.method} ${meta.path} -> ${meta.status}`;
  const found = operations.find((o) => o.method === meta.method.toLowerCase() && o.pattern.test(path));
  let response;
  if (!found) {
    // outside the API (the dashboard's files) or no such operation: errors are still the Error
    if (!path.startsWith("/v1/") && path !== "/healthz" && path !== "/metrics") {
      ++skipped;
      continue;
    }
    if (meta.status < 400) {
      failures.push(`${what}: no documented operation answers it`);
      continue;
    }
    response = resolve(api.components.responses.Error);
  } else {
    found.seen = found.seen || meta.status < 400;
    response = resolve(found.op.responses[String(meta.status)] || found.op.responses.default);
    if (!response) {
      failures.push(`${what}: status ${meta.status} is not documented for ${found.template}`);
      continue;
    }
  }
  ++checked;
  const content = response.content || {};
  const type = (meta.content_type || "").split(";")[0].trim();
  if (Object.keys(content).length === 0) {
    if (body.length > 0 && meta.status !== 304)
      failures.push(`${what}: a body where the document says there is none`);
    continue;
  }
  if (!content[type]) {
    failures.push(`${what}: content type '${type}', documented: ${Object.keys(content).join(", ")}`);
    continue;
  }
  if (type !== "application/json") continue;
  let doc;
  try {
    doc = JSON.parse(body.toString("utf8"));
  } catch {
    failures.push(`${what}: not JSON`);
    continue;
  }
  const schema = rewrite(content[type].schema);
  const validate = ajv.compile({ $id: `r${checked}.json`, ...schema });
  if (!validate(doc))
    failures.push(`${what}: ${ajv.errorsText(validate.errors, { separator: "; " }).slice(0, 600)}`);
}
const unseen = operations.filter((o) => !o.seen);
for (const o of unseen) {
  const ok = o.op.responses["200"] || o.op.responses["201"];
  const json = ok && ok.content && ok.content["application/json"];
  const line = `${o.method.toUpperCase()} ${o.template}`;
  if (json && process.env.REQUIRE_ALL === "1") failures.push(`${line}: no recorded answer exercised it`);
  else console.log(`unexercised ${line}`);
}
for (const f of failures) console.log(`FAIL ${f}`);
console.log(
  `${checked} answers checked against docs/openapi.json (${skipped} outside the API), ` +
    `${operations.length - unseen.length} of ${operations.length} operations exercised, ` +
    `${failures.length} failed`,
);
process.exit(failures.length ? 1 : 0);
