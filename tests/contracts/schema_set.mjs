// The JSON Schemas of docs/schemas/ loaded into one ajv (draft 2020-12, strict but for union
// types: job.json's keys take null over a preset, "type": ["number", "null"]), for both the
// files' check (schemas.mjs) and the API answers' (responses.mjs).
import { readFileSync } from "node:fs";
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
