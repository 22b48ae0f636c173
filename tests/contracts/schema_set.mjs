// The JSON Schemas of docs/schemas/ loaded into one ajv (draft 2020-12, strict but for union
// types: job.json's keys take null over a preset, "type": ["number", "null"]), for both the
// files' check (schemas.mjs) and the API answers' (responses.mjs).
import { execFileSync } from "node:child_process";
import { readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import Ajv2020 from "ajv/dist/2020.js";

export const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
export const kinds = ["job", "arena", "genome", "suite", "robot-model", "server-config", "replay-request"];

// An ajv holding every schema under its $id (job.json, ...).
export function schemaSet() {
  const ajv = new Ajv2020({ strict: true, strictRequired: false, allowUnionTypes: true, allErrors: true });
  for (const k of kinds)
    ajv.addSchema(JSON.parse(readFileSync(join(root, "docs/schemas", `${k}.json`), "utf8")));
  return ajv;
}

// The OpenAPI document, and an ajv holding the schemas with its components as openapi.json's
// $defs; rewrite() turns the document's references into that ajv's ("#/components/schemas/X"
// -> "openapi.json#/$defs/X", "schemas/job.json" -> "job.json").
export function openapiSet() {
  const api = JSON.parse(readFileSync(join(root, "docs/openapi.json"), "utf8"));
  const ajv = schemaSet();
  const rewrite = (v) => {
    if (Array.isArray(v)) return v.map(rewrite);
    if (v && typeof v === "object") {
      const out = {};
      for (const [k, x] of Object.entries(v)) {
        if (k === "$ref" && typeof x === "string")
          out[k] = x.startsWith("#/components/schemas/")
            ? `openapi.json#/$defs/${x.slice("#/components/schemas/".length)}`
            : x.replace(/^schemas\//, "");
        else out[k] = rewrite(x);
      }
      return out;
    }
    return v;
  };
  ajv.addSchema({ $id: "openapi.json", $defs: rewrite(api.components.schemas) });
  return { api, ajv, rewrite };
}

// A robot model as `swarmmap calibrate` writes it, in `dir` (none is shipped: each robot has its
// own): its path.
export function calibratedRobotModel(swarmmap, dir) {
  const csv = join(dir, "pairs.csv");
  const rows = ["kind,distance_m,reading"];
  [0.005, 0.01, 0.02, 0.03, 0.05, 0.07].forEach((d, k) => {
    for (let i = 0; i < 5; ++i) rows.push(`ir,${d},${3000 - 450 * k + 7 * i}`);
  });
  for (const d of [0.1, 0.3, 0.5, 0.7]) rows.push(`rab,${d},${0.02 + 1.1 * d + 0.001}`);
  writeFileSync(csv, rows.join("\n") + "\n");
  const file = join(dir, "robot.json");
  execFileSync(swarmmap, ["calibrate", csv, "--out", file], { stdio: "pipe" });
  return file;
}
