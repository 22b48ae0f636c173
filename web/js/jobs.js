// The jobs page: the list, live from GET /v1/events (no polling), and the submit form.
import { api, authed, el, ensureAccess, fmt, stateBadge, actionButtons, staticMode } from './api.js';
import { hintsAt } from './spec_hints.js';

const tbody = document.querySelector('#jobs tbody');
const listError = document.getElementById('list-error');
const live = document.getElementById('live');

function renderJobs(jobs) {
  document.getElementById('empty').hidden = jobs.length > 0;
  tbody.replaceChildren(...jobs.map((j) => el('tr', { 'data-job': j.id },
    el('td', {}, el('a', { href: `job.html?id=${encodeURIComponent(j.id)}` }, j.id)),
    el('td', {}, j.name),
    el('td', {}, stateBadge(j.state),
      j.queue_position ? el('span', { class: 'muted', title: j.queue_note || '' }, ` #${j.queue_position} in queue`) : null),
    el('td', {}, el('progress', { max: j.generations, value: j.generation,
      'aria-label': `${j.generation} of ${j.generations} generations` }),
      ` ${j.generation} / ${j.generations}`),
    el('td', { class: 'num' }, j.best_fitness !== undefined ? fmt(j.best_fitness) : '–'),
    el('td', {}, j.create_time ? new Date(j.create_time).toLocaleString() : ''),
    el('td', {}, actionButtons(j, () => {}, (e) => { listError.textContent = e.message; })),
  )));
}

// Newest first, a page at a time. The first page is live (the event stream, or one GET with
// ?static=1); older pages are read with GET and their page tokens.
const PAGE = 50;
const LIST = `page_size=${PAGE}&order_by=seq%20desc`;
const pageTokens = [''];  // the token of each page shown so far ('' = the first)
let page = 0;
let total = 0;

// (how many jobs run at once, said beside the submit button: a job waited 44 s in QUEUED with no
// word of why)
function noteQueue(body) {
  const n = body.max_running_jobs;
  if (!n) return;
  document.getElementById('max-running').textContent = n === 1 ? 'one job' : `${n} jobs`;
}

function showPage(jobs, totalSize, nextToken) {
  total = totalSize;
  renderJobs(jobs);
  const first = page * PAGE + 1;
  document.getElementById('page-info').textContent = jobs.length
    ? `jobs ${first}–${first + jobs.length - 1} of ${total}, newest first${page === 0 && !staticMode ? ' (live)' : ''}`
    : '';
  document.getElementById('newer').disabled = page === 0;
  document.getElementById('older').disabled = !nextToken && first + jobs.length - 1 >= total;
  if (nextToken) pageTokens[page + 1] = nextToken;
}

async function loadPage(k) {
  // at once: a live update of the first page arriving meanwhile must not be shown, nor drop the
  // token this page is read with (it did, and the older page showed the first one again)
  page = k;
  try {
    let token = pageTokens[k] || '';
    if (k === 1 && !token) {
      // the first page's token (the live stream does not carry one)
      token = (await api('GET', `/v1/jobs?${LIST}`)).next_page_token || '';
    }
    const r = await api('GET', `/v1/jobs?${LIST}${token ? `&page_token=${token}` : ''}`);
    if (page !== k) return;  // another page was asked for meanwhile
    noteQueue(r);
    pageTokens[k] = token;
    showPage(r.jobs, r.total_size, r.next_page_token);
  } catch (e) { listError.textContent = e.message; }
}
document.getElementById('older').addEventListener('click', () => loadPage(page + 1));
document.getElementById('newer').addEventListener('click', () => loadPage(page - 1));

function follow() {
  if (staticMode) { loadPage(0); return; }
  const source = new EventSource(authed(`/v1/events?${LIST}`));
  source.addEventListener('jobs', (ev) => {
    live.textContent = '· live';
    listError.textContent = '';
    if (page !== 0) return;  // (an older page stays as it was read)
    pageTokens.length = 1;  // the first page moved: older pages start after its new last job
    const body = JSON.parse(ev.data);
    noteQueue(body);
    showPage(body.jobs, body.total_size, null);
  });
  source.onerror = () => { live.textContent = '· reconnecting…'; };
}

// --- the submit form: a preset's document in the editor, common fields as inputs ---
const spec = document.getElementById('spec');
const presetSelect = document.getElementById('preset');
const inputs = [...document.querySelectorAll('input[data-path]')];
let presets = [];

function get(obj, path) {
  return path.split('.').reduce((o, k) => (o && typeof o === 'object' ? o[k] : undefined), obj);
}
function set(obj, path, value) {
  const keys = path.split('.');
  let o = obj;
  for (const k of keys.slice(0, -1)) { if (typeof o[k] !== 'object' || o[k] === null) o[k] = {}; o = o[k]; }
  o[keys[keys.length - 1]] = value;
}
function parseSpec() { try { return JSON.parse(spec.value); } catch { return null; } }

function fillInputs() {
  const doc = parseSpec();
  for (const input of inputs) {
    const v = doc ? get(doc, input.dataset.path) : undefined;
    input.value = v === undefined ? '' : String(v);
  }
}

for (const input of inputs) {
  input.addEventListener('input', () => {
    const doc = parseSpec();
    if (!doc) return;
    const raw = input.value.trim();
    const num = Number(raw);
    // numbers stay numbers (so that the server can say what is wrong with them)
    set(doc, input.dataset.path, raw === '' ? undefined : (input.dataset.path === 'name' ? raw :
      (Number.isFinite(num) && /^-?[0-9.e+-]+$/i.test(raw) ? num : raw)));
    spec.value = JSON.stringify(doc, null, 2);
  });
}
spec.addEventListener('input', fillInputs);

// hints from the job schema at the caret (GET /v1/schemas/job.json; none if it cannot be read)
let jobSchema = null;
function showHints() {
  const box = document.getElementById('spec-hints');
  if (!jobSchema) { box.replaceChildren(); return; }
  const { lines, unknown } = hintsAt(jobSchema, spec.value, spec.selectionStart);
  const items = lines.map((l) => el('p', { 'data-path': l.path }, el('strong', {}, l.path), ': ', l.text));
  if (unknown.length)
    items.push(el('p', { class: 'unknown-keys' }, el('strong', {}, 'not in the job schema'), ': ',
      unknown.join(', ')));
  box.replaceChildren(...items);
}
for (const ev of ['input', 'click', 'keyup', 'focus']) spec.addEventListener(ev, showHints);

presetSelect.addEventListener('change', () => {
  const p = presets.find((x) => x.name === presetSelect.value);
  if (p) { spec.value = JSON.stringify(p.document, null, 2); fillInputs(); clearErrors(); }
});

function clearErrors() {
  document.getElementById('spec-errors').replaceChildren();
  for (const e of document.querySelectorAll('.field-error')) e.textContent = '';
  for (const e of document.querySelectorAll('[aria-invalid]')) e.removeAttribute('aria-invalid');
}

function showErrors(err) {
  clearErrors();
  const list = document.getElementById('spec-errors');
  const details = err.details && err.details.length ? err.details : [{ field: '', description: err.message }];
  for (const d of details) {
    const input = inputs.find((i) => i.dataset.path === d.field);
    if (input) {
      // next to the field it concerns
      input.setAttribute('aria-invalid', 'true');
      document.getElementById(`err-${d.field}`).textContent = d.description;
    } else {
      spec.setAttribute('aria-invalid', 'true');
      list.append(el('li', { 'data-field': d.field }, d.field ? el('strong', {}, d.field) : '',
        d.field ? ': ' : '', d.description));
    }
  }
}

document.getElementById('submit').addEventListener('submit', async (ev) => {
  ev.preventDefault();
  const status = document.getElementById('submit-status');
  status.textContent = 'checking…';
  try {
    let body;
    try { body = JSON.parse(spec.value); } catch (e) {
      throw Object.assign(new Error(`the spec is not valid JSON: ${e.message}`), { details: [] });
    }
    // the server's verdict first (a 200 either way), then the submission
    const verdict = await api('POST', '/v1/jobs:validate', body);
    if (!verdict.valid) {
      status.textContent = '';
      showErrors({ message: 'invalid spec', details: verdict.problems });
      return;
    }
    status.textContent = 'submitting…';
    const job = await api('POST', '/v1/jobs', body);
    clearErrors();
    status.replaceChildren('submitted ', el('a', { href: `job.html?id=${job.id}`, id: 'new-job' }, job.id));
  } catch (e) {
    status.textContent = '';
    showErrors(e);
  }
});

// --- the replays: newest first, a page at a time, each linking to its own page ---
const REPLAYS = 20;
const replayTokens = [''];
let replayPage = 0;
async function loadReplays(k) {
  replayPage = k;
  const box = document.getElementById('replays-error');
  try {
    const token = replayTokens[k] || '';
    const r = await api('GET', `/v1/replays?page_size=${REPLAYS}&order_by=seq%20desc${token ? `&page_token=${token}` : ''}`);
    if (replayPage !== k) return;
    box.textContent = '';
    if (r.next_page_token) replayTokens[k + 1] = r.next_page_token;
    document.getElementById('replays-empty').hidden = r.replays.length > 0;
    document.querySelector('#replays tbody').replaceChildren(...r.replays.map((x) => el('tr', { 'data-replay': x.id },
      el('td', {}, el('a', { href: `replay.html?id=${encodeURIComponent(x.id)}` }, x.id)),
      el('td', {}, x.summary || ''),
      el('td', {}, stateBadge(x.state)),
      el('td', {}, x.create_time ? new Date(x.create_time).toLocaleString() : ''))));
    const first = k * REPLAYS + 1;
    document.getElementById('replays-info').textContent = r.replays.length
      ? `replays ${first}–${first + r.replays.length - 1} of ${r.total_size}, newest first` : '';
    document.getElementById('replays-newer').disabled = k === 0;
    document.getElementById('replays-older').disabled = !r.next_page_token;
  } catch (e) { box.textContent = e.message; }
}
document.getElementById('replays-older').addEventListener('click', () => loadReplays(replayPage + 1));
document.getElementById('replays-newer').addEventListener('click', () => loadReplays(replayPage - 1));
document.getElementById('replays-refresh').addEventListener('click', () => loadReplays(replayPage));

async function init() {
  try { await ensureAccess(); } catch (e) { listError.textContent = e.message; return; }
  follow();  // the list does not wait for the form
  loadReplays(0);
  api('GET', '/v1/schemas/job.json').then((s) => { jobSchema = s; showHints(); }).catch(() => {});
  try {
    presets = (await api('GET', '/v1/presets')).presets;
    presetSelect.replaceChildren(...presets.map((p) => el('option', { value: p.name }, p.name)));
    presetSelect.value = presets.some((p) => p.name === 'quick') ? 'quick' : presets[0].name;
    presetSelect.dispatchEvent(new Event('change'));
  } catch (e) { listError.textContent = `presets: ${e.message}`; }
}
init();
