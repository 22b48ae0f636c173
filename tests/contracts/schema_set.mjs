// The JSON Schemas of docs/schemas/ loaded into one ajv (draft 2020-12, strict), for both the
// files' check (schemas.mjs) and the API answers' (responses.mjs).
import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import Ajv2020 from "ajv/dist/2020.js";

export const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
export const kinds = ["job", "arena", "genome", "suite", "robot-model", "server-config"];

// An ajv holding every schema under its $id (job.json, ...).
export function schemaSet() {
  const ajv = new Ajv2020({ strict: true, strictRequired: false, allErrors: true });
  for (const k of kinds)
    ajv.addSchema(JSON.parse(readFileSync(join(root, "docs/schemas", `${k}.json`), "utf8")));
  return ajv;
}
