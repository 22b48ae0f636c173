// The served JSON Schema against `swarmmap validate`, on random mutants of the shipped files:
//   node tests/contracts/agreement.mjs SWARMMAP [--kinds job,arena,...] [--per-file N] [--seed S]
//                                              [--show K]
// Each shipped file of a kind (job, arena, genome, suite, server config; and a robot model
// `swarmmap calibrate` makes, none being shipped) gives N mutants (default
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
import { basename, join } from "node:path";
import { mutate, rng } from "./mutants.mjs";
import { fileRules as rules } from "./rules.mjs";
import { calibratedRobotModel, root, schemaSet } from "./schema_set.mjs";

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


const random = rng(option("--seed", 20261224));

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

const work = mkdtempSync(join(tmpdir(), "swarmmap_agreement_"));
const shipped = (dir) =>
  readdirSync(join(root, dir))
    .filter((f) => f.endsWith(".json"))
    .sort()
    .map((f) => join(root, dir, f));
const kindsToCheck = [
  ["job", () => shipped("configs/jobs")],
  ["arena", () => shipped("configs/arenas")],
  ["genome", () => shipped("configs/genomes")],
  ["suite", () => shipped("configs/suites")],
  ["server-config", () => [join(root, "configs/server.json")]],
  ["robot-model", () => [calibratedRobotModel(swarmmap, work)]],
].filter(
  ([kind]) => !argv.includes("--kinds") || argv[argv.indexOf("--kinds") + 1].split(",").includes(kind),
);
const ajv = schemaSet();
const failures = [];
const counts = {};
const byRule = Object.fromEntries(rules.map(([name]) => [name, 0]));
try {
  for (const [kind, sources] of kindsToCheck) {
    const check = ajv.getSchema(`${kind}.json`);
    const files = [];
    const docs = new Map();
    const paths = sources();
    const each = Math.max(perFile, Math.ceil(1000 / paths.length));
    for (const path of paths) {
      const name = basename(path);
      const original = JSON.parse(readFileSync(path, "utf8"));
      for (let i = 0; i < each; ++i) {
        const { kind: how, doc } = mutate(original, random);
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
