// Hints for the job editor from the job schema (GET /v1/schemas/job.json): what the field at the
// caret means, which keys its object takes, and which keys of the document the schema does not
// know. The server's checks stay the verdict (POST /v1/jobs:validate); these only guide typing.

// The path of keys to the caret: the enclosing objects' keys, then the key being written or
// whose value the caret is in (a small scanner: strings, braces, brackets, colons, commas).
export function pathAt(text, caret) {
  const stack = [];  // per open container: {array, key}
  let key = null, pendingKey = null, inString = false, escaped = false, str = '';
  let expectKey = false, stringIsKey = false;
  for (let i = 0; i < caret && i < text.length; ++i) {
    const c = text[i];
    if (inString) {
      if (escaped) escaped = false;
      else if (c === '\\') escaped = true;
      else if (c === '"') { inString = false; if (stringIsKey) pendingKey = str; }
      else str += c;
      continue;
    }
    const top = stack[stack.length - 1];
    if (c === '"') { inString = true; str = ''; stringIsKey = expectKey; }
    else if (c === ':') { key = pendingKey; expectKey = false; }
    else if (c === '{' || c === '[') {
      stack.push({ array: c === '[', key });
      key = null; pendingKey = null; expectKey = c === '{';
    } else if (c === '}' || c === ']') {
      const closed = stack.pop();
      key = closed ? closed.key : null;
      expectKey = false;
    } else if (c === ',') { key = null; pendingKey = null; expectKey = !!top && !top.array; }
  }
  const path = stack.slice(1).map((s) => s.key).filter((k) => k !== null);
  // the caret inside a key's string (a key being typed), or anywhere in its value: that key
  const current = inString && stringIsKey ? str : key;
  return { objectPath: path, key: current };
}

// The schema node of an object's path, following properties (and $ref to the job's own
// definitions, oneOf alternatives that are objects).
function objectNode(schema, path) {
  let node = schema;
  for (const k of path) {
    node = node && node.properties && node.properties[k];
    if (node && node.oneOf) node = node.oneOf.find((n) => n.type === 'object' || n.properties) || node;
    if (node && node.type === 'array' && node.items) node = node.items;
  }
  return node && node.properties ? node : null;
}

// Keys of the document that the schema does not know, as "path.key".
export function unknownKeys(schema, doc, path = []) {
  const node = path.length ? objectNode(schema, path) : schema;
  if (!node || !node.properties || typeof doc !== 'object' || doc === null || Array.isArray(doc)) return [];
  const out = [];
  for (const [k, v] of Object.entries(doc)) {
    if (!(k in node.properties)) out.push([...path, k].join('.'));
    else if (v && typeof v === 'object' && !Array.isArray(v)) out.push(...unknownKeys(schema, v, [...path, k]));
  }
  return out;
}

// The hint lines for a caret: [{path, text}] (the field's description first, then its object's
// keys), and the unknown keys of the whole document.
export function hintsAt(schema, text, caret) {
  const { objectPath, key } = pathAt(text, caret);
  const node = objectPath.length ? objectNode(schema, objectPath) : schema;
  const lines = [];
  if (node && key && node.properties[key]) {
    const p = node.properties[key];
    const d = p.description || (p.$ref ? `see ${p.$ref}` : '');
    lines.push({ path: [...objectPath, key].join('.'), text: d });
  }
  if (node) {
    const where = objectPath.length ? objectPath.join('.') : 'the job';
    lines.push({ path: `${where} takes`, text: Object.keys(node.properties).join(', ') });
  }
  let unknown = [];
  try { unknown = unknownKeys(schema, JSON.parse(text)); } catch { /* typing: not JSON yet */ }
  return { lines, unknown };
}
