// The job page: live chart from the job's event stream, the map per generation, metrics,
// actions, the spec, genome download and replays (whose results also arrive as events).
import { api, authed, el, ensureAccess, fmt, stateBadge, svg, actionButtons, staticMode, PictureSize } from './api.js';
import { showReplay } from './replay_view.js';
import { ArchiveView } from './archive_view.js';

const id = new URLSearchParams(location.search).get('id');
const errorBox = document.getElementById('error');
const data = [[], [], [], [], []];  // generation, best, mean, worst, validation (or null)
// evolution.validation: each validated generation's best candidate's score, and the champion
let validated = false;
let validationByGeneration = new Map();
let chart = null;
let job = null;
let done = 0;  // generations done
let archiveView = null;  // a map_elites job's archive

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
      { label: 'worst', stroke: '#d62728', width: 2 },
      // (a point per validated generation, joined across the generations between)
      { label: 'validation (coverage while connected)', stroke: '#9467bd', width: 2, dash: [6, 4],
        spanGaps: true, points: { show: true, size: 6 }, show: validated }],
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
  if (j.best_fitness !== undefined) parts.push(`best so far ${fmt(j.best_fitness)}`);
  if (j.evaluations_per_second) parts.push(`${Math.round(j.evaluations_per_second)} trials/s`);
  if (j.eta_seconds !== undefined && j.state === 'RUNNING') parts.push(`ETA ${Math.round(j.eta_seconds)} s`);
  if (j.queue_position) parts.push(`#${j.queue_position} in the queue: ${j.queue_note || ''}`);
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

// The map is asked for at the size it is shown, its card's width (the arena's bounds give its
// shape before a picture came).
const mapSize = new PictureSize(mapImg, 512);
mapImg.addEventListener('load', () => {
  // narrower than its card (another arena's shape): once more, at the size that fits
  if (mapSize.learn()) showGeneration(Number(slider.value));
});

// "Best" has one meaning: each generation's best genome is what the map and the metrics show;
// the job's best genome is the one of its best generation (highest best fitness, the earliest
// on ties, as the server picks it), which the download gives.
let bestGeneration = -1;
function noteBest() {
  let b = -1;
  for (let k = 0; k < data[1].length; ++k) if (b < 0 || data[1][k] > data[1][b]) b = k;
  if (b < 0 || data[0][b] === bestGeneration) return;
  bestGeneration = data[0][b];
  const f = fmt(data[1][b]);
  if (!validated)
    document.getElementById('genome').textContent = `Download the job's best genome (generation ${bestGeneration}, fitness ${f})`;
  document.getElementById('best-note').textContent =
    `Each generation's best genome; the job's best so far is generation ${bestGeneration}'s (fitness ${f}), the one the download gives.`;
}
document.getElementById('show-best').addEventListener('click', () => {
  if (bestGeneration < 0) return;
  follow.checked = false;
  showGeneration(bestGeneration);
});

let shown = 0;  // the latest generation asked for: an answer for an earlier one is dropped
async function showGeneration(g) {
  const mine = ++shown;
  slider.value = g;
  document.getElementById('generation-value').textContent = String(g);
  document.getElementById('map-title').textContent = `Shared map of generation ${g}'s best genome${g === bestGeneration ? ' (the job\'s best)' : ''}`;
  mapImg.src = authed(`/v1/jobs/${id}/map.png?generation=${g}&size=${mapSize.next()}&overlay=${overlay.checked ? 1 : 0}`);
  document.getElementById('recording').href = authed(`/v1/jobs/${id}/generations/${g}/recording.mcap`);
  try {
    const m = await api('GET', `/v1/jobs/${id}/metrics?generation=${g}`);
    if (mine !== shown) return;  // (answers can come out of order: it raced before)
    const rows = [['fitness', m.fitness], ['coverage', m.mean.coverage],
      ['occupied precision', m.mean.occupied_precision], ['occupied recall', m.mean.occupied_recall],
      ['connected fraction', m.mean.connected_fraction]];
    document.getElementById('metrics-title').textContent = `metrics of generation ${m.generation}'s best genome`;
    document.getElementById('metrics').replaceChildren(...rows.flatMap(([k, v]) =>
      [el('dt', {}, k), el('dd', {}, fmt(v))]));
    if (m.pareto_front) showFront(m.generation, m.pareto_front);
  } catch (e) { if (mine === shown) showError(e); }
}

// --- NSGA-II: the generation's Pareto front, coverage against connected fraction ---

function showFront(generation, front) {
  document.getElementById('pareto-card').hidden = false;
  document.getElementById('pareto-caption').textContent =
    `generation ${generation}: ${front.length} genome${front.length === 1 ? '' : 's'} no other of the generation beats in both coverage and connected fraction (means over its trials)`;
  const W = 420, H = 300, L = 50, B = 40, T = 10, R = 10;
  const x = (v) => L + v * (W - L - R);
  const y = (v) => H - B - v * (H - B - T);
  const plot = svg('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H });
  plot.append(svg('rect', { x: L, y: T, width: W - L - R, height: H - B - T, fill: 'none', stroke: '#999' }));
  for (const t of [0, 0.25, 0.5, 0.75, 1]) {
    plot.append(svg('text', { x: x(t), y: H - B + 16, 'text-anchor': 'middle', 'font-size': 11 }, String(t)));
    plot.append(svg('text', { x: L - 6, y: y(t) + 4, 'text-anchor': 'end', 'font-size': 11 }, String(t)));
  }
  plot.append(svg('text', { x: (L + W - R) / 2, y: H - 6, 'text-anchor': 'middle', 'font-size': 12 }, 'coverage'));
  plot.append(svg('text', { x: 12, y: (T + H - B) / 2, 'text-anchor': 'middle', 'font-size': 12,
    transform: `rotate(-90 12 ${(T + H - B) / 2})` }, 'connected fraction'));
  const sorted = [...front].sort((a, b) => a.coverage - b.coverage);
  if (sorted.length > 1) {
    // the front as a staircase: what the generation can trade between the objectives
    let d = `M ${x(sorted[0].coverage)} ${y(sorted[0].connected_fraction)}`;
    for (const p of sorted.slice(1)) d += ` H ${x(p.coverage)} V ${y(p.connected_fraction)}`;
    plot.append(svg('path', { d, fill: 'none', stroke: '#1f77b4', 'stroke-dasharray': '3 3' }));
  }
  for (const p of sorted) {
    const c = svg('circle', { cx: x(p.coverage), cy: y(p.connected_fraction), r: 4, fill: '#1f77b4', class: 'front-point' });
    c.append(svg('title', {}, `genome ${p.index}: coverage ${fmt(p.coverage, 3)}, connected ${fmt(p.connected_fraction, 3)}`));
    plot.append(c);
  }
  document.getElementById('pareto').replaceChildren(plot);
  document.querySelector('#pareto-table tbody').replaceChildren(...sorted.map((p) => el('tr', {},
    el('td', { class: 'num' }, String(p.index)), el('td', { class: 'num' }, fmt(p.coverage, 3)),
    el('td', { class: 'num' }, fmt(p.connected_fraction, 3)), el('td', { class: 'num' }, fmt(p.fitness, 4)))));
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

// The validated generations' scores, and the champion the download gives (the job's result).
let validationsAsked = false;
async function loadValidations() {
  if (!validated) return;
  const v = await api('GET', `/v1/jobs/${id}/validations`);
  validationByGeneration = new Map(v.validations.map((x) => [x.generation, x.score]));
  for (let k = 0; k < data[0].length; ++k) data[4][k] = validationByGeneration.get(data[0][k]) ?? null;
  updateChart();
  const c = v.champion;
  document.getElementById('genome').textContent = c
    ? `Download the job's champion (validation on ${v.suite}: generation ${c.generation}, coverage while connected ${fmt(c.score, 3)}, connected ${fmt(c.connected_fraction, 3)})`
    : `The job's champion: none yet (no generation validated on ${v.suite})`;
}
function validationsSoon() {
  if (!validated || validationsAsked) return;
  validationsAsked = true;
  setTimeout(() => { validationsAsked = false; loadValidations().catch(showError); }, 1000);
}

function onGeneration(g, many = false) {
  data[0].push(g.generation); data[1].push(g.best); data[2].push(g.mean); data[3].push(g.worst);
  data[4].push(validationByGeneration.get(g.generation) ?? null);
  if (archiveView) archiveView.onGeneration(g);
  // (a generation the job validates: every `every`-th and the last)
  const v = job?.spec?.evolution?.validation;
  if (!many && v && ((g.generation + 1) % (v.every ?? 10) === 0 || g.generation + 1 === job.generations))
    validationsSoon();
  if (!many) updateChart();
  done = g.generation + 1;
  document.getElementById('chart-count').textContent = `${done} generation${done === 1 ? '' : 's'}`;
  slider.max = String(done - 1);
  slider.disabled = false;
  if (follow.checked) followTo(g.generation);
  if (job && g.generation >= job.generation) refreshJobSoon();  // (not for the backlog)
}

// The chart and its legend: the legend shows the latest generation's values unless the
// pointer is on the chart (uPlot's legend said "--" until then).
function updateChart() {
  chart.setData(data);
  if (chart.cursor.idx === null || chart.cursor.idx === undefined)
    chart.setLegend({ idx: data[0].length - 1 });
  noteBest();
}

// ?static=1: every generation from the paged list, once, and no stream.
async function loadGenerations() {
  let token = '';
  do {
    const page = await api('GET', `/v1/jobs/${id}/generations?page_size=1000${token ? `&page_token=${token}` : ''}`);
    for (const g of page.generations) onGeneration(g, true);
    token = page.next_page_token || '';
  } while (token);
  updateChart();
  if (done > 0) showGeneration(done - 1);
}

function followEvents() {
  const source = new EventSource(authed(`/v1/jobs/${id}/events`));
  source.addEventListener('generation', (ev) => {
    const g = JSON.parse(ev.data);
    if (g.generation >= done) onGeneration(g);  // a reconnect replays nothing twice
  });
  source.addEventListener('state', (ev) => renderJob(JSON.parse(ev.data)));
  // a record the server cannot read (DATA_LOSS, naming it): said, and the stream goes on
  // (a connection's own errors come without data: EventSource reconnects by itself)
  source.addEventListener('error', (ev) => { if (ev.data) showError(JSON.parse(ev.data).error.message); });
  source.addEventListener('end', () => source.close());
  source.addEventListener('deleted', () => {
    source.close();
    showError(`${id} was deleted`);
    document.getElementById('content').hidden = true;
  });
}

// --- replays ---
const suite = document.getElementById('r-suite');
suite.addEventListener('change', () => {
  // the suite fixes arenas, swarm size, steps and seeds
  for (const f of ['r-custom', 'r-sizes']) document.getElementById(f).disabled = suite.checked;
  for (const i of document.querySelectorAll('#r-sizes input')) i.disabled = suite.checked;
});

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
    const baselines = [...document.querySelectorAll('input[name=r-baseline]:checked')].map((b) => b.value);
    const body = suite.checked ? { job: id, suite: document.getElementById('r-suite-name').value, baselines }
      : { job: id, arenas: chosen, trajectories: true,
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
        status.replaceChildren(`${r.id}: done · `,
          el('a', { href: `replay.html?id=${encodeURIComponent(r.id)}` }, 'its own page'),
          ' (listed on the jobs page)');
        showReplay(document.getElementById('replay-result'), await api('GET', `/v1/replays/${r.id}?view=BASIC`));
      });
    } catch (e) {
      status.textContent = '';
      for (const d of (e.details.length ? e.details : [{ field: '', description: e.message }]))
        errors.append(el('li', {}, d.field ? el('strong', {}, d.field) : '', d.field ? ': ' : '', d.description));
    }
  });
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
  // the job's result: its validation champion (evolution.validation), else its best genome
  validated = !!job.spec?.evolution?.validation;
  document.getElementById('genome').href = authed(`/v1/jobs/${id}/genomes/${validated ? 'champion' : 'best'}`);
  document.getElementById('fitness-png').href = authed(`/v1/jobs/${id}/fitness.png`);
  const b = job.spec?.arena?.bounds_m;
  if (b) {
    const w = b.x[1] - b.x[0], h = b.y[1] - b.y[0];
    if (w > 0 && h > 0) mapSize.longOverWidth = Math.max(w, h) / w;
  }
  // the replay form starts from what the job trained with
  // (a job that trains on several swarm sizes replays its largest by default)
  const robots = job.spec?.swarm?.robots ?? 4;
  document.getElementById('r-robots').value = String(Array.isArray(robots) ? Math.max(...robots) : robots);
  document.getElementById('r-steps').value = String(job.spec?.evaluation?.steps ?? 500);
  makeChart();
  if (job.spec?.evolution?.algorithm === 'map_elites') {
    archiveView = new ArchiveView(id, job.spec, () => ({
      arenas: [...document.querySelectorAll('input[name=arena]:checked')].map((i) => i.value),
      robots: Number(document.getElementById('r-robots').value) || undefined,
      steps: Number(document.getElementById('r-steps').value) || undefined }));
    archiveView.load().catch(showError);
  }
  if (staticMode) loadGenerations().then(loadValidations).catch(showError);
  else followEvents();
  loadValidations().catch(showError);
  setupReplay().catch(showError);
}
init();
