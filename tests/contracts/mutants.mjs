// Random mutants of a JSON document, shared by the schema-agreement tests (agreement.mjs for the
// files, requests.mjs for the API's request bodies): a value of another type, a number out of
// range, a bad enum name, an unknown key, a deleted key, or a number nudged (which often stays
// valid). The stream is fixed by its seed, so the mutants are the same on every run.

// mulberry32: a fixed stream, so that the mutants are the same on every run
export function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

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
// A mutant of `original` that differs from it, and how it was made, drawn from `random`.
export function mutate(original, random) {
  const pick = (list) => list[Math.floor(random() * list.length)];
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

