// A MAP-Elites job's archive on the job page: a heatmap of quality over two descriptors (the
// best over a third), live; hovering a cell shows its figures, clicking it shows its genome's
// map and runs the replay player on it; the Pareto front of two chosen values is outlined;
// QD-score and filled share per generation are drawn beside it.
import { api, authed, el, fmt, svg } from './api.js';
import { showReplay } from './replay_view.js';

// viridis at nine stops, linearly between them (as the server's archive.png)
const STOPS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];
function viridis(t) {
  const u = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * 8;
  const k = Math.min(7, Math.floor(u));
  const f = u - k;
  const c = STOPS[k].map((v, i) => Math.round(v + f * (STOPS[k + 1][i] - v)));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

// The cells no other cell beats in both values (both maximised).
export function paretoFront(cells, a, b) {
  return cells.filter((c) => !cells.some((d) => d !== c && value(d, a) >= value(c, a) &&
    value(d, b) >= value(c, b) && (value(d, a) > value(c, a) || value(d, b) > value(c, b))));
}
function value(c, name) { return name === 'quality' ? c.quality : c.descriptors[name]; }

export class ArchiveView {
  constructor(jobId, spec, replayForm) {
    this.id = jobId;
    this.spec = spec;
    this.replayForm = replayForm;  // () => {arenas, robots, steps}: what the replay form says
    this.card = document.getElementById('archive-card');
    this.card.hidden = false;
    const names = ['quality', ...spec.evolution.archive.descriptors];
    // (default: coverage and connected fraction, else the first two descriptors)
    const a = names.includes('coverage') ? 'coverage' : names[1];
    const b = names.includes('connected_fraction') && a !== 'connected_fraction' ? 'connected_fraction'
      : names.find((n) => n !== a && n !== 'quality') ?? 'quality';
    for (const [sel, pick] of [['front-a', a], ['front-b', b]]) {
      const s = document.getElementById(sel);
      s.replaceChildren(...names.map((n) => el('option', { value: n, selected: n === pick }, n)));
      s.addEventListener('change', () => this.draw());
    }
    this.qd = [[], [], []];  // generation, QD-score, filled share (%)
    this.chart = new uPlot({
      width: 420, height: 220, scales: { x: { time: false }, pct: { range: [0, 100] } },
      axes: [{ label: 'generation' }, { label: 'QD-score' }, { side: 1, scale: 'pct', label: 'filled %', grid: { show: false } }],
      series: [{ label: 'generation' }, { label: 'QD-score', stroke: '#1f77b4', width: 2 },
        { label: 'filled %', stroke: '#ff7f0e', width: 2, scale: 'pct' }],
    }, this.qd, document.getElementById('qd-chart'));
    this.pending = false;
  }

  // one generation's figures (from the list or the event stream)
  onGeneration(g) {
    if (g.qd_score === undefined) return;
    this.qd[0].push(g.generation);
    this.qd[1].push(g.qd_score);
    this.qd[2].push(100 * g.filled_share);
    this.chart.setData(this.qd);
    this.refreshSoon();
  }

  // the archive again, at most once a second while the job runs
  refreshSoon() {
    if (this.pending) return;
    this.pending = true;
    setTimeout(() => { this.pending = false; this.load().catch((e) => this.status(e.message)); }, 1000);
  }

  async load() {
    this.archive = await api('GET', `/v1/jobs/${this.id}/archive`);
    this.draw();
  }

  status(text) { document.getElementById('archive-status').textContent = text; }

  draw() {
    const a = this.archive;
    if (!a) return;
    const d = a.archive.descriptors, bins = a.archive.bins, ranges = a.archive.ranges;
    const cols = bins[0], rows = bins.length > 1 ? bins[1] : 1;
    document.getElementById('archive-caption').textContent =
      `generation ${a.generation}: ${a.filled} of ${a.cell_count} cells filled (${fmt(100 * a.filled_share, 1)}%), QD-score ${fmt(a.qd_score, 4)}`;
    // the best quality per (first, second) bin pair
    const shown = new Map();
    for (const c of a.cells) {
      const k = c.bin[0] * rows + (c.bin.length > 1 ? c.bin[1] : 0);
      if (!shown.has(k) || shown.get(k).quality < c.quality) shown.set(k, c);
    }
    const qs = a.cells.map((c) => c.quality);
    const lo = Math.min(...qs), hi = Math.max(...qs) > lo ? Math.max(...qs) : lo + 1;
    const front = new Set(paretoFront(a.cells, document.getElementById('front-a').value,
      document.getElementById('front-b').value).map((c) => c.index));
    const W = 480, H = 400, L = 56, B = 44, T = 12, R = 70;
    const cw = (W - L - R) / cols, ch = (H - B - T) / rows;
    const plot = svg('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, id: 'archive-svg' });
    for (const [k, c] of shown) {
      const x = Math.floor(k / rows), y = k % rows;
      const r = svg('rect', { x: L + x * cw, y: T + (rows - 1 - y) * ch, width: cw, height: ch,
        fill: viridis((c.quality - lo) / (hi - lo)), class: 'archive-cell', 'data-index': c.index,
        stroke: front.has(c.index) ? '#d62728' : 'none',
        'stroke-width': 2 });
      const text = `cell ${c.index}: quality ${fmt(c.quality, 4)}, ` +
        Object.entries(c.descriptors).map(([n, v]) => `${n} ${fmt(v, 3)}`).join(', ') +
        ` (generation ${c.generation}, ${c.evaluations} evaluation${c.evaluations === 1 ? '' : 's'})`;
      r.append(svg('title', {}, text));
      r.addEventListener('mouseenter', () => this.status(text));
      r.addEventListener('click', () => this.pick(c, text));
      plot.append(r);
    }
    plot.append(svg('rect', { x: L, y: T, width: W - L - R, height: H - B - T, fill: 'none', stroke: '#666' }));
    const [x0, x1] = ranges[0], [y0, y1] = ranges.length > 1 ? ranges[1] : [0, 1];
    for (let k = 0; k <= 4; ++k) {
      plot.append(svg('text', { x: L + k * (W - L - R) / 4, y: H - B + 16, 'text-anchor': 'middle', 'font-size': 11 },
        fmt(x0 + k * (x1 - x0) / 4, 3)));
      if (rows > 1) plot.append(svg('text', { x: L - 6, y: H - B - k * (H - B - T) / 4 + 4, 'text-anchor': 'end', 'font-size': 11 },
        fmt(y0 + k * (y1 - y0) / 4, 3)));
    }
    plot.append(svg('text', { x: (L + W - R) / 2, y: H - 8, 'text-anchor': 'middle', 'font-size': 12 }, d[0]));
    if (rows > 1) plot.append(svg('text', { x: 12, y: (T + H - B) / 2, 'text-anchor': 'middle', 'font-size': 12,
      transform: `rotate(-90 12 ${(T + H - B) / 2})` }, d[1]));
    // the colour scale
    for (let k = 0; k < 32; ++k)
      plot.append(svg('rect', { x: W - R + 14, y: T + (H - B - T) * (1 - (k + 1) / 32), width: 14,
        height: (H - B - T) / 32 + 0.5, fill: viridis((k + 0.5) / 32) }));
    plot.append(svg('text', { x: W - R + 32, y: T + 10, 'font-size': 11 }, fmt(hi, 3)));
    plot.append(svg('text', { x: W - R + 32, y: H - B, 'font-size': 11 }, fmt(lo, 3)));
    plot.append(svg('text', { x: W - R + 8, y: H - B + 16, 'font-size': 11 }, 'quality'));
    document.getElementById('archive').replaceChildren(plot);
  }

  // a cell clicked: its figures, its genome file, and a replay of it with the player
  async pick(cell, text) {
    const out = document.getElementById('archive-pick');
    const genomeUrl = authed(`/v1/jobs/${this.id}/archive/cells/${cell.index}/genome`);
    const status = el('span', { class: 'muted', role: 'status' }, 'replaying…');
    out.replaceChildren(el('p', {}, text, ' · ', el('a', { href: genomeUrl, download: '' }, 'its genome file')), status);
    try {
      const genome = await api('GET', `/v1/jobs/${this.id}/archive/cells/${cell.index}/genome`);
      const f = this.replayForm();
      const r = await api('POST', '/v1/replays', { genome, arenas: f.arenas, robots: f.robots,
        steps: f.steps, seeds: [1], trajectories: true });
      const source = new EventSource(authed(`/v1/replays/${r.id}/events`));
      source.addEventListener('end', async () => {
        source.close();
        status.textContent = `${r.id}: done`;
        const box = el('div', { id: 'archive-replay' });
        out.append(box);
        showReplay(box, await api('GET', `/v1/replays/${r.id}?view=BASIC`));
        box.querySelector('.play-run')?.click();  // (the player, on the cell's run)
      });
    } catch (e) { status.textContent = e.message; }
  }
}
