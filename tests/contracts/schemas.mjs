// The JSON Schemas of docs/schemas/ against the files swarmmap reads:
//   node tests/contracts/schemas.mjs SWARMMAP
// - each schema compiles (ajv, draft 2020-12, strict);
// - every shipped file (configs/) passes its schema and `swarmmap validate --as KIND`, and so
//   does a robot model made by `swarmmap calibrate`;
// - every fuzz-corpus file that `swarmmap validate` accepts passes the schema, so what the schema
//   refuses, validate refuses too (the schema is never stricter than swarmmap);
// - documents with known mistakes are refused by both (the schema is not vacuous).
// Exit 1 on any failure, listing each.
import { execFileSync } from "node:child_process";
import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { calibratedRobotModel, kinds, root, schemaSet } from "./schema_set.mjs";

const swarmmap = process.argv[2];
if (!swarmmap) {
  console.error("usage: node tests/contracts/schemas.mjs SWARMMAP");
  process.exit(2);
}

const ajv = schemaSet();
const check = Object.fromEntries(kinds.map((k) => [k, ajv.getSchema(`${k}.json`)]));

const failures = [];
let checks = 0;
function expect(ok, what) {
  ++checks;
  if (!ok) failures.push(what);
}
function schemaVerdict(kind, text) {
  let doc;
  try {
    doc = JSON.parse(text);
  } catch {
    return { ok: false, why: "not JSON" };
  }
  const ok = check[kind](doc);
  return { ok, why: ok ? "" : ajv.errorsText(check[kind].errors) };
}
function validateVerdict(kind, file) {
  try {
    execFileSync(swarmmap, ["validate", file, "--as", kind], { stdio: "pipe" });
    return { ok: true, why: "" };
  } catch (e) {
    if (e.status !== 2) throw new Error(`swarmmap validate ${file}: exit ${e.status}`);
    return { ok: false, why: String(e.stderr).trim().split("\n").slice(0, 3).join(" ") };
  }
}
const files = (dir) =>
  readdirSync(join(root, dir))
    .filter((f) => f.endsWith(".json"))
    .map((f) => join(root, dir, f));

// shipped files
const shipped = [
  ["job", files("configs/jobs")],
  ["arena", files("configs/arenas")],
  ["genome", files("configs/genomes")],
  ["suite", files("configs/suites")],
  ["server-config", [join(root, "configs/server.json")]],
];
let shippedCount = 0;
for (const [kind, list] of shipped) {
  expect(list.length > 0, `no shipped ${kind} files`);
  for (const f of list) {
    ++shippedCount;
    const s = schemaVerdict(kind, readFileSync(f, "utf8"));
    expect(s.ok, `${f} (${kind}): refused by the schema: ${s.why}`);
    const v = validateVerdict(kind, f);
    expect(v.ok, `${f} (${kind}): refused by swarmmap validate: ${v.why}`);
  }
}

// the fuzz corpora: validate's verdict implies the schema's
const corpora = { job: "job", arena: "arena", genome: "genome", "server-config": "server_config" };
let accepted = 0,
  refused = 0;
for (const [kind, dir] of Object.entries(corpora)) {
  const d = join(root, "tests/fuzz/corpus", dir);
  for (const name of readdirSync(d)) {
    const f = join(d, name);
    const v = validateVerdict(kind, f);
    const s = schemaVerdict(kind, readFileSync(f, "utf8"));
    if (v.ok) ++accepted;
    else ++refused;
    expect(!v.ok || s.ok, `${f} (${kind}): swarmmap validate accepts it, the schema refuses: ${s.why}`);
  }
}
expect(accepted >= 10 && refused >= 1, `the corpora gave ${accepted} accepted, ${refused} refused`);

const work = mkdtempSync(join(tmpdir(), "swarmmap_schemas_"));
const robotFile = calibratedRobotModel(swarmmap, work);
{
  const s = schemaVerdict("robot-model", readFileSync(robotFile, "utf8"));
  expect(s.ok, `calibrate's robot model: refused by the schema: ${s.why}`);
  const v = validateVerdict("robot-model", robotFile);
  expect(v.ok, `calibrate's robot model: refused by swarmmap validate: ${v.why}`);
}
const robot = JSON.parse(readFileSync(robotFile, "utf8"));

// known mistakes: both refuse
const quick = JSON.parse(readFileSync(join(root, "configs/jobs/quick.json"), "utf8"));
const arena = JSON.parse(readFileSync(join(root, "configs/arenas/env_b_corridor.json"), "utf8"));
const genome = JSON.parse(readFileSync(join(root, "configs/genomes/report.json"), "utf8"));
const server = JSON.parse(readFileSync(join(root, "configs/server.json"), "utf8"));
const edit = (doc, f) => {
  const copy = structuredClone(doc);
  f(copy);
  return copy;
};
const bad = [
  ["job", "an unknown key", edit(quick, (j) => (j.evolutoin = {}))],
  ["job", "a string for a number", edit(quick, (j) => (j.evaluation = { steps: "many" }))],
  ["job", "no arena", edit(quick, (j) => delete j.arena)],
  ["job", "arena and arenas", edit(quick, (j) => (j.arenas = ["empty"]))],
  ["job", "an unknown fitness", edit(quick, (j) => (j.fitness = { name: "speed" }))],
  ["job", "an unknown optimiser", edit(quick, (j) => (j.evolution = { algorithm: "pso" }))],
  ["job", "schema_version 2", edit(quick, (j) => (j.schema_version = 2))],
  ["job", "a generator without a seed", edit(quick, (j) => {
    delete j.arena;
    j.arenas = [{ generator: "rooms", count: 2 }];
  })],
  ["arena", "no spawn", edit(arena, (a) => delete a.spawn)],
  ["arena", "an obstacle without a size", edit(arena, (a) => (a.obstacles = [{ center_m: [0, 0] }]))],
  ["arena", "a bound of three numbers", edit(arena, (a) => (a.bounds_m.x = [0, 1, 2]))],
  ["genome", "a gene above 1", edit(genome, (g) => (g.genes[0] = 1.5))],
  ["genome", "another format", edit(genome, (g) => (g.format = "onnx"))],
  ["genome", "no job", edit(genome, (g) => delete g.job)],
  ["robot-model", "an R&B scale of 3", edit(robot, (m) => (m.rab.range_scale = 3))],
  ["robot-model", "an IR table of one row", edit(robot, (m) => (m.ir.table = [m.ir.table[0]]))],
  ["robot-model", "another format", edit(robot, (m) => (m.format = "webots"))],
  ["server-config", "a port out of range", edit(server, (c) => (c.port = 70000))],
  ["server-config", "an unknown limit", edit(server, (c) => (c.limits.max_jobs = 3))],
];
for (const [kind, what, doc] of bad) {
  const f = join(work, `${kind}-${what.replace(/\W+/g, "_")}.json`);
  writeFileSync(f, JSON.stringify(doc));
  expect(!schemaVerdict(kind, JSON.stringify(doc)).ok, `${kind} with ${what}: the schema accepts it`);
  expect(!validateVerdict(kind, f).ok, `${kind} with ${what}: swarmmap validate accepts it`);
}

rmSync(work, { recursive: true, force: true });
for (const f of failures) console.log(`FAIL ${f}`);
console.log(
  `${checks} checks, ${failures.length} failed: ${shippedCount} shipped files, ` +
    `${accepted + refused} corpus files (${accepted} accepted by swarmmap validate), ` +
    `${bad.length} known mistakes`,
);
process.exit(failures.length ? 1 : 0);
