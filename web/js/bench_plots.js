// A benchmark's two plots as SVG, as swarmmap benchmark --plots draws them: coverage over time
// per contender (the mean over its runs, a band of one standard deviation), and coverage against
// connected fraction (a dot per run, a square per contender's mean).
import { el, fmt, svg } from './api.js';

// The CLI's palette (render/benchmark_charts.cc), contender by contender.
const PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#17becf'];

// A frame with axes from 0 to xMax and 0 to 1, ticks and labels; returns the plot and the
// value-to-pixel maps.
function frame(xMax, xLabel, yLabel, label) {
  const W = 520, H = 320, L = 50, B = 42, T = 12, R = 12;
  const x = (v) => L + (v / xMax) * (W - L - R);
  const y = (v) => H - B - v * (H - B - T);
  const plot = svg('svg', { viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': label });
  plot.append(svg('rect', { x: L, y: T, width: W - L - R, height: H - B - T, fill: 'none', stroke: '#999' }));
  for (const t of [0, 0.25, 0.5, 0.75, 1]) {
    plot.append(svg('line', { x1: L, x2: W - R, y1: y(t), y2: y(t), stroke: '#eee' }));
    plot.append(svg('text', { x: L - 6, y: y(t) + 4, 'text-anchor': 'end', 'font-size': 11 }, String(t)));
    const xv = t * xMax;
    plot.append(svg('text', { x: x(xv), y: H - B + 16, 'text-anchor': 'middle', 'font-size': 11 },
      String(Math.round(xv * 100) / 100)));
  }
  plot.append(svg('text', { x: (L + W - R) / 2, y: H - 6, 'text-anchor': 'middle', 'font-size': 12 }, xLabel));
  plot.append(svg('text', { x: 12, y: (T + H - B) / 2, 'text-anchor': 'middle', 'font-size': 12,
    transform: `rotate(-90 12 ${(T + H - B) / 2})` }, yLabel));
  return { plot, x, y };
}

function legend(contenders) {
  return el('p', { class: 'plot-legend' }, contenders.map((c, k) => el('span', {},
    el('span', { class: 'swatch', style: `background: ${PALETTE[k % PALETTE.length]}` }), ` ${c} `)));
}

// Runs of contender c, in the JSON's order (runs[] lists every contender's in turn).
const runsOf = (b, c) => b.runs.filter((r) => r.contender === c);

export function coverageOverTime(b) {
  const curves = b.contenders.map((c) => runsOf(b, c).map((r) => r.coverage_curve || []));
  const n = Math.max(0, ...curves.flat().map((v) => v.length));
  const dt = b.curve_interval_s || 1;
  const figure = el('figure', { class: 'bench-plot', id: 'coverage-over-time' });
  if (n === 0) {
    figure.append(el('figcaption', { class: 'muted' }, 'No coverage curves (a replay made before they were kept).'));
    return figure;
  }
  const { plot, x, y } = frame(n * dt, 'time (s)', 'coverage', 'coverage over time per controller');
  curves.forEach((runs, k) => {
    const colour = PALETTE[k % PALETTE.length];
    const mean = [], lo = [], hi = [];
    for (let i = 0; i < n; ++i) {
      // (a run cut short holds its last value)
      const v = runs.filter((r) => r.length).map((r) => r[Math.min(i, r.length - 1)]);
      if (!v.length) continue;
      const m = v.reduce((a, b2) => a + b2, 0) / v.length;
      const sd = v.length > 1 ? Math.sqrt(v.reduce((a, b2) => a + (b2 - m) ** 2, 0) / (v.length - 1)) : 0;
      mean.push([(i + 1) * dt, m]); lo.push([(i + 1) * dt, Math.max(0, m - sd)]); hi.push([(i + 1) * dt, Math.min(1, m + sd)]);
    }
    const band = [...hi, ...lo.reverse()].map(([t, v], i) => `${i ? 'L' : 'M'} ${x(t)} ${y(v)}`).join(' ') + ' Z';
    plot.append(svg('path', { d: band, fill: colour, 'fill-opacity': 0.15, stroke: 'none' }));
    const line = mean.map(([t, v], i) => `${i ? 'L' : 'M'} ${x(t)} ${y(v)}`).join(' ');
    const path = svg('path', { d: line, fill: 'none', stroke: colour, 'stroke-width': 2, class: 'mean-line' });
    path.append(svg('title', {}, `${b.contenders[k]}: coverage ${fmt(mean[mean.length - 1]?.[1], 3)} at ${fmt(n * dt, 0)} s`));
    plot.append(path);
  });
  figure.append(plot, legend(b.contenders), el('figcaption', { class: 'muted' },
    `Coverage over time: each controller's mean over its ${runsOf(b, b.contenders[0]).length} runs, with a band of one standard deviation.`));
  return figure;
}

export function coverageAgainstConnected(b) {
  const { plot, x, y } = frame(1, 'connected fraction', 'coverage', 'coverage against connected fraction, a dot per run');
  const means = [];
  b.contenders.forEach((c, k) => {
    const colour = PALETTE[k % PALETTE.length];
    const runs = runsOf(b, c);
    for (const r of runs) {
      const dot = svg('circle', { cx: x(r.connected_fraction), cy: y(r.coverage), r: 2.5, fill: colour, 'fill-opacity': 0.6, class: 'run-dot' });
      dot.append(svg('title', {}, `${c}, ${r.arena} seed ${r.seed}: coverage ${fmt(r.coverage, 3)}, connected ${fmt(r.connected_fraction, 3)}`));
      plot.append(dot);
    }
    if (runs.length) {
      const mx = runs.reduce((a, r) => a + r.connected_fraction, 0) / runs.length;
      const my = runs.reduce((a, r) => a + r.coverage, 0) / runs.length;
      means.push({ c, colour, mx, my });
    }
  });
  for (const m of means) {
    const sq = svg('rect', { x: x(m.mx) - 6, y: y(m.my) - 6, width: 12, height: 12, fill: m.colour, stroke: '#111', class: 'mean-marker' });
    sq.append(svg('title', {}, `${m.c}: mean coverage ${fmt(m.my, 3)}, mean connected ${fmt(m.mx, 3)}`));
    plot.append(sq);
  }
  return el('figure', { class: 'bench-plot', id: 'coverage-vs-connected' }, plot, legend(b.contenders),
    el('figcaption', { class: 'muted' }, 'Coverage against connected fraction: a dot per run, a square per controller\'s mean.'));
}
