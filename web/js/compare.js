// The compare page: the fitness curves of two or more jobs on one chart.
import { api, el, ensureAccess } from './api.js';

const palette = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
const params = new URLSearchParams(location.search);
let chosen = new Set((params.get('ids') || '').split(',').filter(Boolean));
const cache = new Map();  // job id -> generations
let chart = null;

async function generations(id) {
  if (cache.has(id)) return cache.get(id);
  const out = [];
  let token = '';
  do {
    const page = await api('GET', `/v1/jobs/${id}/generations?page_size=1000${token ? `&page_token=${token}` : ''}`);
    out.push(...page.generations);
    token = page.next_page_token || '';
  } while (token);
  cache.set(id, out);
  return out;
}

async function draw() {
  const ids = [...chosen];
  history.replaceState(null, '', `compare.html?ids=${ids.join(',')}`);
  const mean = document.getElementById('show-mean').checked;
  const all = await Promise.all(ids.map(generations));
  const n = Math.max(0, ...all.map((g) => g.length));
  const x = [...Array(n).keys()];
  const data = [x];
  const series = [{ label: 'generation' }];
  ids.forEach((id, k) => {
    const g = all[k];
    const colour = palette[k % palette.length];
    data.push(x.map((i) => (i < g.length ? g[i].best : null)));
    series.push({ label: `${id} best`, stroke: colour, width: 2 });
    if (mean) {
      data.push(x.map((i) => (i < g.length ? g[i].mean : null)));
      series.push({ label: `${id} mean`, stroke: colour, width: 1.5, dash: [6, 4] });
    }
  });
  const box = document.getElementById('chart');
  if (chart) chart.destroy();
  chart = new uPlot({ width: Math.max(300, box.clientWidth), height: 380, scales: { x: { time: false } },
    axes: [{ label: 'generation' }, { label: 'fitness' }], series }, data, box);
}

async function init() {
  try {
    await ensureAccess();
    const jobs = (await api('GET', '/v1/jobs?page_size=1000')).jobs.filter((j) => j.generation > 0);
    if (chosen.size === 0) jobs.slice(-2).forEach((j) => chosen.add(j.id));
    document.getElementById('choices').replaceChildren(...jobs.map((j) => el('label', {},
      el('input', { type: 'checkbox', value: j.id, checked: chosen.has(j.id), onchange: (ev) => {
        if (ev.target.checked) chosen.add(j.id); else chosen.delete(j.id);
        draw().catch((e) => { document.getElementById('error').textContent = e.message; });
      } }), ` ${j.id} · ${j.name} (${j.generation} gen.)`)));
    document.getElementById('show-mean').addEventListener('change', () => draw());
    await draw();
  } catch (e) { document.getElementById('error').textContent = e.message; }
}
init();
