// The job page: live chart from the job's event stream, the map per generation, metrics,
// actions, the spec, genome download and replays (whose results also arrive as events).
import { api, authed, el, ensureAccess, fmt, stateBadge, actionButtons } from './api.js';
import { openPlayer } from './player.js';

const id = new URLSearchParams(location.search).get('id');
const errorBox = document.getElementById('error');
const data = [[], [], [], []];  // generation, best, mean, worst
let chart = null;
let job = null;
let done = 0;  // generations done

function showError(e) { errorBox.textContent = e.message || String(e); }

function makeChart() {
  const box = document.getElementById('chart');
  const width = Math.max(300, box.clientWidth || 500);
  chart = new uPlot({
    width, height: 300,
    scales: { x: { time: false } },
    axes: [{ label: 'generation' }, { label: 'fitness' }],
    series: [{ label: 'generation' },
      { label: 'best', stroke: '#1f77b4', width: 2 },
      { label: 'mean', stroke: '#2ca02c', width: 2 },
      { label: 'worst', stroke: '#d62728', width: 2 }],
  }, data, box);
  new ResizeObserver(() => chart.setSize({ width: Math.max(300, box.clientWidth), height: 300 }))
    .observe(box);
}

function renderJob(j) {
  job = j;
  document.title = `swarmmap · ${j.id}`;
  document.getElementById('title').textContent = `${j.id} · ${j.name}`;
  document.getElementById('state').replaceChildren(stateBadge(j.state));
  const parts = [`${j.generation} / ${j.generations} generations`];
  if (j.best_fitness !== undefined) parts.push(`best ${fmt(j.best_fitness)}`);
  if (j.evaluations_per_second) parts.push(`${Math.round(j.evaluations_per_second)} trials/s`);
  if (j.eta_seconds !== undefined && j.state === 'RUNNING') parts.push(`ETA ${Math.round(j.eta_seconds)} s`);
  if (j.queue_position) parts.push(`#${j.queue_position} in the queue`);
  if (j.error) parts.push(`error: ${j.error}`);
  document.getElementById('summary').textContent = parts.join(' · ');
  document.getElementById('actions').replaceChildren(actionButtons(j, async (a) => {
    if (a === 'delete') location.href = 'index.html';
    else renderJob(await api('GET', `/v1/jobs/${id}`));
  }, showError));
}

// --- map and metrics for the chosen generation ---
const slider = document.getElementById('generation');
const follow = document.getElementById('follow');
const overlay = document.getElementById('overlay');
const mapImg = document.getElementById('map');

let shown = 0;  // the latest generation asked for: an answer for an earlier one is dropped
async function showGeneration(g) {
  const mine = ++shown;
  slider.value = g;
  document.getElementById('generation-value').textContent = String(g);
  mapImg.src = authed(`/v1/jobs/${id}/map.png?generation=${g}&size=512&overlay=${overlay.checked ? 1 : 0}`);
  try {
    const m = await api('GET', `/v1/jobs/${id}/metrics?generation=${g}`);
    if (mine !== shown) return;  // (answers can come out of order: it raced before)
    const rows = [['fitness', m.fitness], ['coverage', m.mean.coverage],
      ['occupied precision', m.mean.occupied_precision], ['occupied recall', m.mean.occupied_recall],
      ['connected fraction', m.mean.connected_fraction]];
    document.getElementById('metrics-title').textContent = `metrics of generation ${m.generation}'s best genome`;
    document.getElementById('metrics').replaceChildren(...rows.flatMap(([k, v]) =>
      [el('dt', {}, k), el('dd', {}, fmt(v))]));
  } catch (e) { if (mine === shown) showError(e); }
}

// Following the latest generation: the backlog of a job opened late (and bursts of quick
// generations) would ask for a picture and metrics per generation; only the last one asked
// within 150 ms is shown.
let followTimer = null;
let followWanted = 0;
function followTo(g) {
  followWanted = g;
  if (followTimer) return;
  followTimer = setTimeout(() => { followTimer = null; showGeneration(followWanted); }, 150);
}

// The summary line (generations, best, speed, ETA) while the job runs: the job again, at most
// once a second, after generations come in.
let refreshTimer = null;
function refreshJobSoon() {
  if (refreshTimer) return;
  refreshTimer = setTimeout(async () => {
    refreshTimer = null;
    try { renderJob(await api('GET', `/v1/jobs/${id}`)); } catch (e) { showError(e); }
  }, 1000);
}
slider.addEventListener('input', () => { follow.checked = Number(slider.value) === done - 1; showGeneration(Number(slider.value)); });
overlay.addEventListener('change', () => showGeneration(Number(slider.value)));
follow.addEventListener('change', () => { if (follow.checked && done > 0) followTo(done - 1); });

function onGeneration(g) {
  data[0].push(g.generation); data[1].push(g.best); data[2].push(g.mean); data[3].push(g.worst);
  chart.setData(data);
  done = g.generation + 1;
  document.getElementById('chart-count').textContent = `${done} generation${done === 1 ? '' : 's'}`;
  slider.max = String(done - 1);
  slider.disabled = false;
  if (follow.checked) followTo(g.generation);
  if (job && g.generation >= job.generation) refreshJobSoon();  // (not for the backlog)
}

function followEvents() {
  const source = new EventSource(authed(`/v1/jobs/${id}/events`));
  source.addEventListener('generation', (ev) => {
    const g = JSON.parse(ev.data);
    if (g.generation >= done) onGeneration(g);  // a reconnect replays nothing twice
  });
  source.addEventListener('state', (ev) => renderJob(JSON.parse(ev.data)));
  source.addEventListener('end', () => source.close());
  source.addEventListener('deleted', () => {
    source.close();
    showError(`${id} was deleted`);
    document.getElementById('content').hidden = true;
  });
}

// --- replays ---
async function setupReplay() {
  const arenas = (await api('GET', '/v1/arenas')).arenas;
  document.getElementById('arenas').replaceChildren(...arenas.map((a, k) => el('label', {},
    el('input', { type: 'checkbox', name: 'arena', value: a.name,
      checked: a.name === 'env_c_central' || (k === 0 && !arenas.some((x) => x.name === 'env_c_central')) }),
    ` ${a.name}`)));
  document.getElementById('replay').addEventListener('submit', async (ev) => {
    ev.preventDefault();
    const status = document.getElementById('replay-status');
    const errors = document.getElementById('replay-errors');
    errors.replaceChildren();
    const chosen = [...document.querySelectorAll('input[name=arena]:checked')].map((i) => i.value);
    const num = (v) => (v.trim() === '' ? undefined : Number(v));
    const body = { job: id, arenas: chosen, trajectories: true,
      robots: num(document.getElementById('r-robots').value),
      steps: num(document.getElementById('r-steps').value),
      seeds: document.getElementById('r-seeds').value.split(',').map((s) => s.trim()).filter(Boolean).map(Number) };
    try {
      status.textContent = 'queued…';
      const r = await api('POST', '/v1/replays', body);
      const source = new EventSource(authed(`/v1/replays/${r.id}/events`));
      source.addEventListener('state', (e) => { status.textContent = `${r.id}: ${JSON.parse(e.data).state}`; });
      source.addEventListener('end', async () => {
        source.close();
        showReplay(await api('GET', `/v1/replays/${r.id}?view=BASIC`));
      });
    } catch (e) {
      status.textContent = '';
      for (const d of (e.details.length ? e.details : [{ field: '', description: e.message }]))
        errors.append(el('li', {}, d.field ? el('strong', {}, d.field) : '', d.field ? ': ' : '', d.description));
    }
  });
}

function showReplay(r) {
  const box = document.getElementById('replay-result');
  if (r.state !== 'SUCCEEDED') { box.replaceChildren(el('p', { class: 'errors' }, `${r.id}: ${r.state} ${r.error || ''}`)); return; }
  const cols = ['coverage', 'occupied_precision', 'occupied_recall', 'connected_fraction', 'fitness'];
  const head = el('tr', {}, el('th', {}, 'arena'), el('th', { class: 'num' }, 'seeds'),
    cols.map((c) => el('th', { class: 'num' }, c.replace('_', ' '))));
  const matrix = el('table', { id: 'matrix' }, el('caption', { class: 'muted' },
    'Generalisation matrix: means over the seeds'), el('thead', {}, head),
  el('tbody', {}, r.result.matrix.map((m) => el('tr', {}, el('td', {}, m.arena),
    el('td', { class: 'num' }, m.seeds), cols.map((c) => el('td', { class: 'num' }, fmt(m.mean[c], 3)))))));
  const player = el('div', { id: 'player', class: 'player' });
  const maps = el('div', { class: 'replay-maps' }, r.result.runs.map((run, k) => el('figure', {},
    el('img', { src: authed(`/v1/replays/${r.id}/map.png?run=${k}&size=300`), alt: `map of ${run.arena} seed ${run.seed}`, loading: 'lazy' }),
    el('figcaption', { class: 'muted' }, `${run.arena} · seed ${run.seed} · coverage ${fmt(run.coverage, 3)} `,
      el('button', { type: 'button', class: 'play-run', 'aria-label': `play ${run.arena} seed ${run.seed}`,
        onclick: () => openPlayer(player, r.id, k, `${run.arena} · seed ${run.seed}`).catch(showError) }, '▶ play')))));
  box.replaceChildren(el('h3', {}, `${r.id}`), matrix, maps, player);
}

async function init() {
  // (the page's sections stay hidden until there is a job to show: a missing one showed a
  // broken picture and live buttons)
  if (!id) { showError('no job id in the address (job.html?id=job-000001)'); return; }
  try {
    await ensureAccess();
    renderJob(await api('GET', `/v1/jobs/${id}`));
  } catch (e) {
    showError(e.status === 404 ? `${id}: no such job (it may have been deleted)` : e);
    document.title = 'swarmmap · no such job';
    return;
  }
  document.getElementById('content').hidden = false;
  document.getElementById('spec').textContent = JSON.stringify(job.spec, null, 2);
  document.getElementById('genome').href = authed(`/v1/jobs/${id}/genomes/best`);
  document.getElementById('fitness-png').href = authed(`/v1/jobs/${id}/fitness.png`);
  makeChart();
  followEvents();
  setupReplay().catch(showError);
}
init();
