// The served JSON Schema against `swarmmap validate`, on random mutants of the shipped files:
//   node tests/contracts/agreement.mjs SWARMMAP [--kinds job,arena,...] [--per-file N] [--seed S]
//                                              [--show K]
// Each shipped file of a kind (job, arena, genome, suite, server config) gives N mutants (default
// 100, and at least 1,000 per kind, so a kind of one file gives 1,000): a value of another
// type, a number out of range, a bad enum name, an unknown key, a deleted key, or a number
// nudged (which often stays valid). Each mutant is judged by the schema (ajv, draft 2020-12)
// and by `swarmmap validate --as KIND`. They must agree, except where validate names a
// cross-field rule a schema cannot state (the named list below; each is counted).
// - validate accepts, the schema refuses: always a failure (the schema would refuse a good file);
// - validate refuses, the schema accepts: a failure unless every problem is a named rule.
// Exit 1 on any failure, listing up to K (default 20).
import { execFileSync } from "node:child_process";
import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { root, schemaSet } from "./schema_set.mjs";

const argv = process.argv.slice(2);
const swarmmap = argv[0];
const option = (name, d) => {
  const k = argv.indexOf(name);
  return k > 0 ? Number(argv[k + 1]) : d;
};
if (!swarmmap) {
  console.error("usage: node tests/contracts/agreement.mjs SWARMMAP [--per-file N] [--seed S]");
  process.exit(2);
}
const perFile = option("--per-file", 100);
const show = option("--show", 20);

// The cross-field rules: what validate may refuse that the schema accepts. Each matches a
// problem line "path: message" of `swarmmap validate`.
const rules = [
  ["elite below the population", /^evolution\.elite: must be in \[0, population - 1\]/],
  ["an optimiser's population", /^evolution\.population: \w+ needs a (population|batch)/],
  ["R&B needed", /needs R&B/],
  ["[min, max] in order", /must be \[min, max\] with/],
  ["graded_comms' ranges", /^fitness\.(soft_range_m: must be > 0|max_range_m: must)/],
  ["the map's cells", /gives more than 4,000,000 cells/],
  ["validation seeds within the suites'", /^evolution\.validation\.seeds: must be in \[1, \d+\]/],
  ["the work of a generation", /population x trials x steps x robots/],
  ["an elman network's memory", /must be >= 1 for an elman network/],
  ["connected_power for exploration", /only for fitness "exploration"/],
  ["the archive for map_elites", /^evolution\.archive: is (required by|for) map_elites/],
  ["the archive's resampling", /^evolution\.archive\.resample: must be at most half/],
  ["no validation for nsga2", /not for nsga2/],
  ["a genome that fits", /(does not fit controller|^evolution\.initial_genome: has \d+ genes)/],
  ["placement", /^(job\.)?(swarm\.robots|arenas?)(\[\d+\])?: .*(place|fit|room|spawn)/i],
  ["the spawn inside the arena", /spawn.*must lie inside the arena bounds/],
  ["GA fields for the GA", /only for algorithms? /],
  // arenas (also a job's inline arena)
  ["an obstacle inside the bounds", /lies entirely outside the arena bounds/],
  ["a range's minimum below its maximum", /minimum must be less than maximum/],
  ["a side of at most 50 m", /must span at most/],
  ["a heading range in order", /min <= max and a span <= 360 deg/],
  // genomes: the genes are what runs, the weights a copy for humans
  ["weights that agree with the genes", /^weights(\[\d+\]: disagrees with genes|: must be the \d+ weights)/],
  ["genes that fit the network", /genes: must have \d+ values for this network/],
  // server config
  ["the default page within the largest", /default_page_size: must not exceed max_page_size/],
  ["event streams that leave threads for requests", /max_event_streams: must leave \d+ of http_threads/],
  ["a client's connections within all", /max_connections_per_client: must not exceed max_connections/],
];

// mulberry32: a fixed stream, so that the mutants are the same on every run
function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
const random = rng(option("--seed", 20261224));
const pick = (list) => list[Math.floor(random() * list.length)];

// every node below the root: [parent, key, value]
function nodes(doc) {
  const out = [];
  const walk = (v) => {
    if (v && typeof v === "object")
      for (const k of Object.keys(v)) {
        out.push([v, Array.isArray(v) ? Number(k) : k, v[k]]);
        walk(v[k]);
      }
  };
  walk(doc);
  return out;
}

const kinds = ["type", "range", "enum", "unknown", "delete", "nudge"];
function mutate(original) {
  for (;;) {
    const doc = structuredClone(original);
    const all = nodes(doc);
    const kind = pick(kinds);
    if (kind === "unknown") {
      const objects = [[null, null, doc], ...all].filter(([, , v]) => v && typeof v === "object" && !Array.isArray(v));
      const [, , target] = pick(objects);
      const keys = Object.keys(target);
      const key = keys.length && random() < 0.5 ? pick(keys) + "s" : "unknown_key";
      if (key in target) continue;
      target[key] = pick([1, "x", true]);
      return { kind, doc };
    }
    if (all.length === 0) continue;
    const [parent, key, value] = pick(all);
    if (kind === "delete") {
      if (Array.isArray(parent)) continue;
      delete parent[key];
    } else if (kind === "type") {
      const other = pick(["text", true, 17, 2.5, [], {}, null, [1, 2]]);
      if (JSON.stringify(other) === JSON.stringify(value)) continue;
      parent[key] = other;
    } else if (kind === "range") {
      if (typeof value !== "number") continue;
      parent[key] = pick([-1, 0, -value, value * 1e6, 1e12, -1e12, value + 0.5, 2 ** 31, 2 ** 33,
        -(2 ** 31) - 1, 1e-9, 1.5, 1e300]);
    } else if (kind === "enum") {
      if (typeof value !== "string") continue;
      parent[key] = pick(["bogus", "", value.toUpperCase(), value + "x"]);
    } else {
      if (typeof value !== "number") continue;
      parent[key] = pick([value * 0.5, value * 2, value + 1, value - 1, value * 0.9, value * 1.1]);
    }
    if (JSON.stringify(doc) === JSON.stringify(original)) continue;
    return { kind, doc };
  }
}

// swarmmap validate over many files at once: path -> problem lines ([] = valid)
function validateAll(files, kind) {
  const verdicts = new Map();
  for (let k = 0; k < files.length; k += 200) {
    const chunk = files.slice(k, k + 200);
    let stdout = "",
      stderr = "";
    try {
      stdout = execFileSync(swarmmap, ["validate", ...chunk, "--as", kind], {
        stdio: "pipe",
        maxBuffer: 64 << 20,
      }).toString();
    } catch (e) {
      if (e.status !== 2) throw new Error(`swarmmap validate: exit ${e.status}: ${e.stderr}`);
      stdout = String(e.stdout);
      stderr = String(e.stderr);
    }
    for (const line of stdout.split("\n")) {
      const m = /^(.*): valid \(/.exec(line);
      if (m) verdicts.set(m[1], []);
    }
    let current = null;
    for (const line of stderr.split("\n")) {
      const head = /^(\S.*): \d+ problems?$/.exec(line);
      if (head) {
        current = [];
        verdicts.set(head[1], current);
      } else if (line.startsWith("  ") && current) {
        // (a file's own problems may repeat its path: "  FILE: path: message")
        const own = `${[...verdicts.keys()].pop()}: `;
        current.push(line.slice(2).startsWith(own) ? line.slice(2 + own.length) : line.slice(2));
      }
    }
    for (const f of chunk)
      if (!verdicts.has(f)) throw new Error(`swarmmap validate said nothing of ${f}`);
  }
  return verdicts;
}

const kindsToCheck = [
  ["job", "configs/jobs"],
  ["arena", "configs/arenas"],
  ["genome", "configs/genomes"],
  ["suite", "configs/suites"],
  ["server-config", "configs", "server.json"],
].filter(
  ([kind]) => !argv.includes("--kinds") || argv[argv.indexOf("--kinds") + 1].split(",").includes(kind),
);
const ajv = schemaSet();
const failures = [];
const counts = {};
const byRule = Object.fromEntries(rules.map(([name]) => [name, 0]));
const work = mkdtempSync(join(tmpdir(), "swarmmap_agreement_"));
try {
  for (const [kind, dir, only] of kindsToCheck) {
    const check = ajv.getSchema(`${kind}.json`);
    const files = [];
    const docs = new Map();
    const names = readdirSync(join(root, dir))
      .filter((f) => f.endsWith(".json") && (!only || f === only))
      .sort();
    const each = Math.max(perFile, Math.ceil(1000 / names.length));
    for (const name of names) {
      const original = JSON.parse(readFileSync(join(root, dir, name), "utf8"));
      for (let i = 0; i < each; ++i) {
        const { kind: how, doc } = mutate(original);
        const f = join(work, `${kind}-${name.replace(".json", "")}-${i}-${how}.json`);
        writeFileSync(f, JSON.stringify(doc));
        files.push(f);
        docs.set(f, doc);
      }
    }
    const verdicts = validateAll(files, kind);
    const c = (counts[kind] = { mutants: 0, both_accept: 0, both_refuse: 0, rule: 0, failures: 0 });
    const failuresBefore = failures.length;
    for (const f of files) {
      ++c.mutants;
      const problems = verdicts.get(f);
      const schemaOk = check(docs.get(f));
      const schemaWhy = schemaOk ? "" : ajv.errorsText(check.errors);
      if (problems.length === 0 && schemaOk) ++c.both_accept;
      else if (problems.length > 0 && !schemaOk) ++c.both_refuse;
      else if (problems.length === 0)
        failures.push(`${f}: swarmmap validate accepts it, the schema refuses: ${schemaWhy}`);
      else {
        const named = problems.map((p) => rules.find(([, re]) => re.test(p)));
        if (named.every(Boolean)) {
          ++c.rule;
          for (const [name] of new Set(named)) ++byRule[name];
        } else {
          const unnamed = problems.filter((p, k) => !named[k]);
          failures.push(`${f}: the schema accepts what validate refuses: ${unnamed.join("; ")}`);
        }
      }
    }
    if (files.length < 1000) failures.push(`only ${files.length} ${kind} mutants (at least 1,000)`);
    c.failures = failures.length - failuresBefore;
  }
} finally {
  rmSync(work, { recursive: true, force: true });
}
for (const f of failures.slice(0, show)) console.log(`FAIL ${f}`);
if (failures.length > show) console.log(`... and ${failures.length - show} more`);
for (const [kind, c] of Object.entries(counts))
  console.log(
    `${c.mutants} ${kind} mutants: ${c.both_accept} accepted by both, ${c.both_refuse} refused ` +
      `by both, ${c.rule} refused by a cross-field rule only, ${c.failures} disagreements`,
  );
for (const [name, n] of Object.entries(byRule)) if (n) console.log(`  rule "${name}": ${n}`);
process.exit(failures.length ? 1 : 0);
