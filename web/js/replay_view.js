// A replay's result, shown on the job page that ran it and on the replay's own page: the
// generalisation matrix with each run's map (and its player), or a suite's benchmark tables and
// plots.
import { authed, el, fmt, fmtP, PictureSize } from './api.js';
import { openPlayer } from './player.js';
import { coverageOverTime, coverageAgainstConnected } from './bench_plots.js';

// The benchmark's metrics, with which way is better (the paired table colours a significant row
// by whether the genome is better or worse there, not by significance alone: `report` losing
// every run to braitenberg was shaded green).
// (then the field's: AutoMoDe's LCN in m² over the run and at its end, Explore-Bench's overlap
// rate, and its times to 50% and 90% coverage: runs that reached it, median of those; then the
// map's precision and the localisation's error, shown only when a run mapped from beliefs)
export const METRICS = [
  { key: 'coverage', label: 'coverage', higher: true },
  { key: 'occupied_recall', label: 'occupied recall', higher: true },
  { key: 'connected_fraction', label: 'connected', higher: true,
    title: 'the share of the run in which every robot could reach every other over R&B links' },
  { key: 'coverage_while_connected', label: 'coverage while connected', higher: true },
  { key: 'lcn_mean_m2', label: 'LCN mean m²', higher: true, title: LCN_TITLE('averaged over the run') },
  { key: 'lcn_final_m2', label: 'LCN final m²', higher: true, title: LCN_TITLE('at the end of the run') },
  { key: 'overlap_rate', label: 'overlap', higher: false,
    title: 'Explore-Bench\'s overlap rate: the share of cells seen that more than one robot saw (lower is better)' },
  { key: 'occupied_precision', label: 'occupied precision', higher: true },
  { key: 'pose_error_mean_m', label: 'pose error mean m', higher: false, pose: true },
  { key: 'pose_error_final_m', label: 'pose error final m', higher: false, pose: true },
  { key: 'layer_intervention', label: 'layer share', higher: false, layer: true,
    title: 'the share of robot-steps in which the connectivity layer changed the controller\'s command' },
];
function LCN_TITLE(when) {
  return `LCN (AutoMoDe, Francesca et al. 2014): the area covered by the largest connected group of robots, each a disc of radius 0.25 m, linked within the R&B range; ${when}`;
}
const byKey = Object.fromEntries(METRICS.map((m) => [m.key, m]));

function timeCell(t) {
  if (!t) return el('td', { class: 'time' }, '–');
  return el('td', { class: 'time' }, t.reached ? `${t.reached}/${t.runs} · ${fmt(t.median_s, 0)} s` : `0/${t.runs}`);
}

// The held-out benchmark of a suite replay: each contender's overall mean ± std, and the paired
// tests of the genome against each baseline, a significant row coloured by its direction.
function showBenchmark(box, r) {
  const b = r.result.benchmark;
  // (every run on the true poses: the pose errors are all 0, ten columns of 0.000 and p = 1)
  // (no run under a connectivity layer: its share is a column of 0.000)
  const shown = METRICS.filter((m) => (!m.pose || b.localised) && (!m.layer || b.layered));
  const runs = b.arenas.length * b.seeds.length;
  const overall = el('table', { id: 'benchmark' }, el('caption', { class: 'muted' },
    `Suite ${r.result.suite}: ${b.arenas.length} arenas × ${b.seeds.length} seeds, mean ± std over the ${runs} runs of each controller`
    + (b.localised ? '' : ' (every run mapped from the true poses: no pose error to show)')),
  el('thead', {}, el('tr', {}, el('th', {}, 'controller'),
    shown.map((m) => el('th', { class: 'num', title: m.title }, m.label, m.title ? el('sup', { 'aria-hidden': 'true' }, ' ?') : '')),
    el('th', { title: 'runs that reached 50% coverage, and the median time of those' }, 'T50'),
    el('th', { title: 'runs that reached 90% coverage, and the median time of those' }, 'T90'))),
  el('tbody', {}, b.contenders.map((c) => el('tr', {}, el('td', {}, c), shown.map((m) =>
    el('td', { class: 'num' }, `${fmt(b.overall[c][m.key].mean, 3)} ± ${fmt(b.overall[c][m.key].std, 3)}`)),
  timeCell(b.time_to_coverage?.[c]?.t50_s), timeCell(b.time_to_coverage?.[c]?.t90_s)))));
  const rows = b.comparisons.filter((c) => (!byKey[c.metric]?.pose || b.localised)
    && (!byKey[c.metric]?.layer || b.layered));
  const paired = el('table', { id: 'benchmark-paired' }, el('caption', { class: 'muted' },
    `${b.contenders[0]} against each, paired by arena and seed (two-sided exact p, in exponent form below 0.001; bold: p < 0.05; `,
    el('span', { class: 'better-key' }, 'green'), `: ${b.contenders[0]} significantly better, `,
    el('span', { class: 'worse-key' }, 'red'), ': significantly worse)'),
  el('thead', {}, el('tr', {}, ['against', 'metric', 'mean difference', 'wins / losses', 'Wilcoxon p', 'sign test p']
    .map((h, k) => el('th', k > 1 ? { class: 'num' } : {}, h)))),
  el('tbody', {}, rows.map((c) => {
    const p = c.wilcoxon.p_two_sided;
    const s = c.sign_test_p;
    const m = byKey[c.metric] || { higher: true, label: c.metric };
    const cell = (v) => el('td', { class: 'num' }, v < 0.05 ? el('strong', {}, fmtP(v)) : fmtP(v));
    // better: the difference (genome - other) points the way the metric is better
    const better = m.higher ? c.mean_difference > 0 : c.mean_difference < 0;
    const significant = p < 0.05 || s < 0.05;
    return el('tr', { class: significant && c.mean_difference !== 0 ? (better ? 'better' : 'worse') : '' },
      el('td', {}, c.against), el('td', { title: m.title }, m.label),
      el('td', { class: 'num' }, (c.mean_difference >= 0 ? '+' : '') + fmt(c.mean_difference, 3)),
      el('td', { class: 'num' }, `${c.wins} / ${c.losses}`), cell(p), cell(s));
  })));
  const plots = el('div', { class: 'bench-plots' });
  box.replaceChildren(el('h3', {}, `${r.id}`), el('div', { class: 'table-scroll' }, overall),
    el('div', { class: 'table-scroll' }, paired), plots);
  plots.append(coverageOverTime(b), coverageAgainstConnected(b));
}

// A picture of a run's map, asked for at the width its place in the grid has, so that the scale
// bar stays readable (a tall arena's first picture is asked for once more at the size that fits).
function mapPicture(r, k, run) {
  const img = el('img', { alt: `map of ${run.arena} seed ${run.seed}`, loading: 'lazy' });
  const size = new PictureSize(img, 300);
  const ask = () => { img.src = authed(`/v1/replays/${r.id}/map.png?run=${k}&size=${size.next()}`); };
  img.addEventListener('load', () => { if (size.learn()) ask(); });
  requestAnimationFrame(ask);
  return img;
}

// "arena · seed 3", and for a branch what it ran from which step
function runLabel(run) {
  const b = run.branch;
  return `${run.arena} · seed ${run.seed}` + (b ? ` · branch ${b.index} at step ${b.from_step}: ${b.controller}` : '');
}

// A replay that has SUCCEEDED (its BASIC view), or a word on why there is nothing to show.
export function showReplay(box, r) {
  if (r.state !== 'SUCCEEDED') {
    box.replaceChildren(el('p', { class: r.state === 'FAILED' ? 'errors' : 'muted' }, `${r.id}: ${r.state} ${r.error || ''}`));
    return;
  }
  if (r.result.benchmark) { showBenchmark(box, r); return; }
  const cols = ['coverage', 'occupied_precision', 'occupied_recall', 'connected_fraction', 'fitness'];
  // (the beliefs' error, when the robots mapped from odometry)
  if ((r.request?.localisation ?? 'ground_truth') !== 'ground_truth') cols.push('pose_error_mean_m');
  const head = el('tr', {}, el('th', {}, 'arena'), el('th', { class: 'num' }, 'seeds'),
    cols.map((c) => el('th', { class: 'num' }, c.replaceAll('_', ' '))));
  const matrix = el('table', { id: 'matrix' }, el('caption', { class: 'muted' },
    'Generalisation matrix: means over the seeds'), el('thead', {}, head),
  el('tbody', {}, r.result.matrix.map((m) => el('tr', {}, el('td', {}, m.arena),
    el('td', { class: 'num' }, m.seeds), cols.map((c) => el('td', { class: 'num' }, fmt(m.mean[c], 3)))))));
  const player = el('div', { id: 'player', class: 'player' });
  const maps = el('div', { class: 'replay-maps' }, r.result.runs.map((run, k) => el('figure', {},
    mapPicture(r, k, run),
    el('figcaption', { class: 'muted' }, `${runLabel(run)} · coverage ${fmt(run.coverage, 3)} `,
      el('button', { type: 'button', class: 'play-run', 'aria-label': `play ${run.arena} seed ${run.seed}`,
        onclick: () => openPlayer(player, r.id, k, runLabel(run), run).catch((e) => {
          player.replaceChildren(el('p', { class: 'errors' }, e.message || String(e)));
        }) }, '▶ play'), ' ',
      el('a', { class: 'recording', href: authed(`/v1/replays/${r.id}/runs/${k}/recording.mcap`), download: '',
        title: 'the run as an MCAP file of ROS 2 messages (Foxglove, ros2 bag play)',
        'aria-label': `download the recording of ${run.arena} seed ${run.seed}` }, '⬇ MCAP')))));
  box.replaceChildren(el('h3', {}, `${r.id}`), el('div', { class: 'table-scroll' }, matrix), maps, player);
}
