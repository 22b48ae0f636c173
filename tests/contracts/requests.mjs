// The OpenAPI document's request bodies against what the server does with them, on random
// mutants of valid bodies:
//   node tests/contracts/requests.mjs SWARMMAPD [--kinds jobs,replays] [--seed S] [--show K]
// It starts a swarmmapd of its own (any free port, a fresh data directory, DDS off). Each body
// below gives mutants (at least 1,000 per operation, as agreement.mjs makes them), each POSTed
// to /v1/jobs or /v1/replays and judged by the operation's requestBody schema (ajv, 2020-12).
// 201 is an accept (the job or replay is cancelled at once), 400 a refusal with its details
// ("field: description"); any other status is a failure. They must agree, except where the
// server names a cross-field rule or one of its own limits (rules.mjs), as agreement.mjs asks.
// Each job body also goes to POST /v1/jobs:validate first, whose verdict and problems must be
// the submission's.
import { spawn } from "node:child_process";
import { mkdtempSync, readdirSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { mutate, rng } from "./mutants.mjs";
import { apiRules, fileRules } from "./rules.mjs";
import { openapiSet, root } from "./schema_set.mjs";

const argv = process.argv.slice(2);
const swarmmapd = argv[0];
const option = (name, d) => {
  const k = argv.indexOf(name);
  return k > 0 ? argv[k + 1] : d;
};
if (!swarmmapd) {
  console.error("usage: node tests/contracts/requests.mjs SWARMMAPD [--kinds jobs,replays] [--seed S]");
  process.exit(2);
}
const show = Number(option("--show", 20));
const random = rng(Number(option("--seed", 20261224)));
const rules = [...fileRules, ...apiRules];

const read = (dir, name) => JSON.parse(readFileSync(join(root, dir, name), "utf8"));
const shippedJobs = readdirSync(join(root, "configs/jobs")).filter((f) => f.endsWith(".json")).sort();
const quick = read("configs/jobs", "quick.json");
// valid bodies, each different in what it gives
const bodies = {
  jobs: [
    ...shippedJobs.map((f) => read("configs/jobs", f)),
    { ...quick, request_id: "agreement-quick" },
    { preset: "quick", evolution: { generations: 2 }, seed: 7 },
    { preset: "explore_map", name: "a preset with keys over it", evaluation: { trials: 2 } },
  ],
  replays: [
    { controller: "random", arenas: ["empty"], steps: 20, seeds: [5] },
    { genome: "explore", arenas: ["environment_1", "env_b_corridor"], steps: 30, seeds: [1, 2] },
    { controller: "braitenberg", preset: "quick", robots: 3, steps: 20, trajectories: false,
      arenas: [read("configs/arenas", "environment_1.json")] },
    { genome: "explore_map", arenas: ["empty"], steps: 40, localisation: "odometry",
      connectivity: "tether", branch: { from_step: 10, branches: 2 } },
    { genome: "report", arenas: ["environment_1"], steps: 30, branch: { from_step: 5, then: "cohesive" } },
    { controller: "cohesive", spec: quick, arenas: ["empty"], steps: 10 },
    { genome: read("configs/genomes", "report.json"), arenas: ["empty"], steps: 10, seeds: [3] },
    { genome: "explore_map", suite: "validation_floors", baselines: ["random"] },
  ],
};
const operations = [
  ["jobs", "/v1/jobs"],
  ["replays", "/v1/replays"],
].filter(([k]) => !argv.includes("--kinds") || option("--kinds").split(",").includes(k));

const { api, ajv, rewrite } = openapiSet();
const work = mkdtempSync(join(tmpdir(), "swarmmap_requests_"));
const server = spawn(swarmmapd, ["--port", "0", "--data-dir", join(work, "data"), "--dds", "off",
  "--workers", "1", "--web-root", join(root, "web")], { stdio: ["ignore", "pipe", "pipe"] });
let log = "";
const listening = new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error(`swarmmapd did not start in 30 s:\n${log}`)), 30000);
  const take = (chunk) => {
    log += chunk;
    const m = /listening on http:\/\/127\.0\.0\.1:(\d+)\//.exec(log);
    if (m) {
      clearTimeout(timer);
      resolve(Number(m[1]));
    }
  };
  server.stdout.on("data", take);
  server.stderr.on("data", take);
  server.on("exit", (code) => reject(new Error(`swarmmapd exited (${code}):\n${log}`)));
});

const json = { "Content-Type": "application/json" };
const failures = [];
const counts = {};
const byRule = Object.fromEntries(rules.map(([name]) => [name, 0]));
try {
  const base = `http://127.0.0.1:${await listening}`;
  for (const [kind, path] of operations) {
    const body = api.paths[path].post.requestBody.content["application/json"].schema;
    const check = ajv.compile({ $id: `${kind}-request.json`, ...rewrite(body) });
    const seeds = bodies[kind];
    const each = Math.ceil(1000 / seeds.length);
    const c = (counts[kind] = { mutants: 0, both_accept: 0, both_refuse: 0, rule: 0, failures: 0, dry_runs: 0 });
    const failuresBefore = failures.length;
    for (const original of seeds) {
      for (let i = 0; i < each; ++i) {
        const { kind: how, doc } = mutate(original, random);
        // a request_id names one spec: each mutant its own
        if (typeof doc.request_id === "string" && doc.request_id === original.request_id)
          doc.request_id += `-${c.mutants}`;
        ++c.mutants;
        const res = await fetch(base + path, {
          method: "POST",
          headers: json,
          body: JSON.stringify(doc),
        });
        const answer = await res.json();
        const schemaOk = check(doc);
        const what = `${path} ${how} ${JSON.stringify(doc).slice(0, 300)}`;
        if (kind === "jobs") {
          // the form's dry run says what the submission did, with the same problems
          const dry = await fetch(base + "/v1/jobs:validate", { method: "POST", headers: json, body: JSON.stringify(doc) });
          const verdict = await dry.json();
          const details = res.status === 400 ? answer.error.details || [] : [];
          const lines = (list) => (list || []).map((d) => `${d.field}: ${d.description}`).join("\n");
          if (dry.status !== 200 || verdict.valid !== (res.status === 201) ||
              lines(verdict.problems) !== lines(details))
            failures.push(`${what}: POST /v1/jobs:validate says ${JSON.stringify(verdict).slice(0, 300)}, ` +
              `POST /v1/jobs ${res.status}`);
          else ++c.dry_runs;
        }
        if (res.status === 201) {
          const cancel = await fetch(`${base}${path}/${answer.id}:cancel`, { method: "POST", headers: json });
          // (409: it has ended already)
          if (cancel.status !== 200 && cancel.status !== 409)
            failures.push(`${path}/${answer.id}:cancel: status ${cancel.status}`);
          if (schemaOk) ++c.both_accept;
          else failures.push(`${what}: the server accepts it, the schema refuses: ${ajv.errorsText(check.errors)}`);
        } else if (res.status === 400) {
          const problems = (answer.error.details || []).map((d) => `${d.field}: ${d.description}`);
          if (problems.length === 0) problems.push(answer.error.message);
          if (!schemaOk) {
            ++c.both_refuse;
            continue;
          }
          // (a document inside the request: its problems under its key, as the file's rules see them)
          const inner = (p) => p.replace(/^(genome|spec|suite|arenas\[\d+\])\./, "");
          const named = problems.map((p) => rules.find(([, re]) => re.test(p) || re.test(inner(p))));
          if (named.every(Boolean)) {
            ++c.rule;
            for (const [name] of new Set(named)) ++byRule[name];
          } else {
            const unnamed = problems.filter((p, k) => !named[k]);
            failures.push(`${what}: the schema accepts what the server refuses: ${unnamed.join("; ")}`);
          }
        } else {
          failures.push(`${what}: status ${res.status}: ${JSON.stringify(answer).slice(0, 300)}`);
        }
      }
    }
    if (c.mutants < 1000) failures.push(`only ${c.mutants} ${kind} mutants (at least 1,000)`);
    c.failures = failures.length - failuresBefore;
  }
} catch (e) {
  failures.push(String(e.stack || e));
} finally {
  server.kill("SIGTERM");
  await new Promise((resolve) => (server.exitCode !== null ? resolve() : server.on("exit", resolve)));
  rmSync(work, { recursive: true, force: true });
}
for (const f of failures.slice(0, show)) console.log(`FAIL ${f}`);
if (failures.length > show) console.log(`... and ${failures.length - show} more`);
for (const [kind, c] of Object.entries(counts))
  console.log(
    `${c.mutants} POST /v1/${kind} mutants: ${c.both_accept} accepted by both, ${c.both_refuse} ` +
      `refused by both, ${c.rule} refused by a cross-field rule or limit only, ${c.failures} disagreements` +
      (c.dry_runs ? `; POST /v1/jobs:validate agreed with the submission on ${c.dry_runs}` : ""),
  );
for (const [name, n] of Object.entries(byRule)) if (n) console.log(`  rule "${name}": ${n}`);
process.exit(failures.length ? 1 : 0);
