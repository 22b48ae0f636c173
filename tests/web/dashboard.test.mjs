// Browser test of the dashboard: a real swarmmapd with a temporary data directory, Debian's
// Chromium driven by playwright-core. Submits a quick job from the form, waits for the chart to
// show every generation and the map image to load (and not be blank), checks that a bad spec's
// error appears next to its field, runs a replay and the held-out benchmark, draws an NSGA-II
// job's Pareto front, opens the compare page, and saves screenshots;
// then, on a server with a token, that the dashboard asks for it once and works with it.
// Any console error fails the test. Usage: node dashboard.test.mjs SWARMMAPD WEB_ROOT SHOTS_DIR
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, mkdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const [swarmmapd, webRoot, shots] = process.argv.slice(2);
if (!swarmmapd || !webRoot || !shots) {
  console.error('usage: node dashboard.test.mjs SWARMMAPD WEB_ROOT SCREENSHOTS_DIR');
  process.exit(2);
}
mkdirSync(shots, { recursive: true });
const dataDir = mkdtempSync(join(tmpdir(), 'swarmmap-dashboard-'));
const failures = [];
const consoleErrors = [];
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}

function startServer(dir = dataDir, extra = []) {
  return new Promise((resolve, reject) => {
    const proc = spawn(swarmmapd, ['--port', '0', '--data-dir', dir, '--web-root', webRoot,
      '--dds', 'off', '--workers', '2', ...extra], { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    const timer = setTimeout(() => reject(new Error(`swarmmapd did not start: ${out}`)), 30000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve({ proc, base: `http://127.0.0.1:${m[1]}` }); }
    });
    proc.on('exit', (code) => reject(new Error(`swarmmapd exited with ${code}: ${out}`)));
  });
}

// Distinct colours in an <img> (through a canvas): a blank or failed image has one or none.
async function imageColours(page, selector) {
  return page.$eval(selector, (img) => {
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let k = 0; k < d.length; k += 4 * 7) seen.add((d[k] << 16) | (d[k + 1] << 8) | d[k + 2]);
    return seen.size;
  });
}

let server;
let tokenServer;
let browser;
try {
  server = await startServer();
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking'],
  });
  const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  // (the missing job's own 404 is expected: any other error fails)
  page.on('console', (m) => {
    if (m.type() === 'error' && !(m.location()?.url || '').includes('job-999999'))
      consoleErrors.push(`${page.url()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => consoleErrors.push(`${page.url()}: ${e.message}`));

  // --- jobs page: submit the quick preset from the form ---
  await page.goto(`${server.base}/`);
  await page.waitForSelector('#preset option[value="quick"]', { state: 'attached' });
  check(await page.$eval('#preset', (s) => s.value) === 'quick', 'the presets fill the form, quick first');
  check((await page.$eval('#spec', (t) => JSON.parse(t.value).name)) === 'quick', 'the editor holds the preset');
  await page.waitForSelector('#live:has-text("live")');
  await page.click('#submit-button');
  await page.waitForSelector('#new-job', { timeout: 20000 });
  const jobId = await page.$eval('#new-job', (a) => a.textContent);
  check(/^job-\d+$/.test(jobId), `the form submitted ${jobId}`);
  await page.waitForSelector(`tr[data-job="${jobId}"]`, { timeout: 20000 });
  check(true, 'the list shows it (live, from the event stream)');
  await page.waitForFunction(() => /^jobs 1–1 of 1, newest first \(live\)$/.test(document.getElementById('page-info').textContent));
  check(true, 'the list says what it shows: jobs 1–1 of 1, newest first');

  // --- job page: the chart fills up, the map loads ---
  await page.click('#new-job');
  await page.waitForSelector('#chart canvas');
  await page.waitForFunction(() => document.getElementById('chart-count').textContent === '8 generations',
    null, { timeout: 120000 });
  check(true, 'the chart shows all 8 generations');
  await page.waitForFunction(() => {
    const i = document.getElementById('map');
    return i.complete && i.naturalWidth > 0 && i.src.includes('generation=7');
  }, null, { timeout: 30000 });
  const colours = await imageColours(page, '#map');
  check(colours > 4, `the map image is not blank (${colours} colours)`);
  await page.waitForSelector('#state .state.SUCCEEDED', { timeout: 30000 });
  check(true, 'the state badge follows the job to SUCCEEDED');
  check((await page.$$eval('#metrics dd', (d) => d.length)) === 5, 'the metrics are listed');
  // one meaning of "best": the map shows a generation's best genome and says which; the download
  // is the job's best generation's, and says which
  const mapTitle = await page.$eval('#map-title', (h) => h.textContent);
  check(mapTitle.startsWith("Shared map of generation 7's best genome"), `the map says whose it is ("${mapTitle}")`);
  const gens = await page.evaluate(async (j) => (await fetch(`/v1/jobs/${j}/generations`)).json(), jobId);
  let bestGen = 0;
  gens.generations.forEach((g, k) => { if (g.best > gens.generations[bestGen].best) bestGen = k; });
  const download = await page.$eval('#genome', (a) => a.textContent);
  check(download.includes(`generation ${bestGen},`), `the download names the job's best generation (${download})`);
  await page.click('#show-best');
  await page.waitForFunction((b) => document.getElementById('map').src.includes(`generation=${b}&`) &&
    document.getElementById('metrics-title').textContent.includes(`generation ${b}`), bestGen);
  check(true, `"show the job's best" shows generation ${bestGen}'s map and metrics`);
  const apiBest = await page.evaluate(async (j) => (await fetch(`/v1/jobs/${j}/metrics?generation=best`)).json(), jobId);
  check(apiBest.generation === bestGen, 'and the API\'s generation=best is the same generation');
  // the map fills its card at its own resolution (it was 311 px, scaled)
  await page.waitForFunction(() => document.getElementById('map').complete);
  const fit = await page.$eval('#map', (i) => ({ natural: i.naturalWidth, shown: i.clientWidth,
    card: i.parentElement.clientWidth }));
  check(fit.shown > 0.8 * fit.card && fit.natural >= fit.shown,
    `the map fills its card without upscaling (${fit.shown} px shown of ${fit.card}, ${fit.natural} px picture)`);
  // the chart's legend shows the latest values without hovering
  const legend = await page.$$eval('.u-legend .u-value', (v) => v.map((x) => x.textContent));
  check(legend.length >= 4 && legend.every((v) => v !== '--'), `the legend shows values without hovering (${legend.join(' ')})`);
  // the replay form starts from what the job trained with (quick: 3 robots, 300 steps)
  check(await page.$eval('#r-robots', (i) => i.value) === '3' && await page.$eval('#r-steps', (i) => i.value) === '300',
    'the replay form starts with the job\'s swarm size and steps');
  const genomeHref = await page.$eval('#genome', (a) => a.getAttribute('href'));
  const genome = await page.evaluate(async (h) => (await fetch(h)).json(), genomeHref);
  check(Array.isArray(genome.genes) && genome.genes.length === 43, 'the genome download is the genome file');
  // beside the map, the shown generation's recording: an MCAP file (Foxglove, rosbag2)
  const mcapMagic = async (h) => page.evaluate(async (u) => {
    const r = await fetch(u);
    const b = new Uint8Array(await r.arrayBuffer());
    return [r.status, r.headers.get('content-disposition'), Array.from(b.slice(0, 8))];
  }, h);
  const recHref = await page.$eval('#recording', (a) => a.getAttribute('href'));
  check(recHref === `/v1/jobs/${jobId}/generations/${bestGen}/recording.mcap`,
    `the recording link is the shown generation's (${recHref})`);
  const [recStatus, recName, recHead] = await mcapMagic(recHref);
  check(recStatus === 200 && recName.includes('.mcap') &&
    JSON.stringify(recHead) === JSON.stringify([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]),
    `the recording link downloads an MCAP file (${recStatus}, ${recName})`);
  // the slider shows an earlier generation's map
  await page.$eval('#generation', (s) => { s.value = '2'; s.dispatchEvent(new Event('input')); });
  await page.waitForFunction(() => document.getElementById('map').src.includes('generation=2'));
  await page.screenshot({ path: join(shots, 'job.png'), fullPage: true });
  // the fitness card spans the page, its chart filling it (it sat beside the tall map card, 60%
  // empty)
  const card = await page.$eval('#chart', (c) => {
    const s = c.closest('section').getBoundingClientRect();
    return { chart: c.getBoundingClientRect().height, card: s.height, width: s.width,
      main: document.querySelector('main').clientWidth };
  });
  check(card.width > 0.9 * (card.main - 40) && card.chart > 0.6 * card.card,
    `the fitness card spans the page and its chart fills it (${Math.round(card.chart)} of ${Math.round(card.card)} px)`);

  // the slider moved twice quickly: the metrics shown are the last one's (they raced before)
  await page.$eval('#generation', (s) => {
    s.value = '3'; s.dispatchEvent(new Event('input'));
    s.value = '5'; s.dispatchEvent(new Event('input'));
  });
  await page.waitForFunction(() => document.getElementById('metrics-title').textContent.includes('generation 5'));
  check(true, 'moving the slider twice shows the metrics of the second generation');
  check((await page.$$('.legend li')).length === 4, 'the map has a colour legend');

  // --- reopening the finished job: one picture, not one per past generation ---
  const pictures = [];
  const countPictures = (r) => { if (r.url().includes('/map.png')) pictures.push(r.url()); };
  page.on('request', countPictures);
  await page.goto(`${server.base}/job.html?id=${jobId}`);
  await page.waitForFunction(() => document.getElementById('chart-count').textContent === '8 generations');
  await page.waitForFunction(() => document.getElementById('metrics-title').textContent.includes('generation 7'));
  page.off('request', countPictures);
  check(pictures.length === 1, `opening a job of 8 generations asks for ${pictures.length} map picture(s) (1)`);

  // --- a job that does not exist: a message, no broken picture, no buttons ---
  await page.goto(`${server.base}/job.html?id=job-999999`);
  await page.waitForFunction(() => document.getElementById('error').textContent.includes('no such job'));
  check(await page.$eval('#content', (c) => c.hidden), 'a missing job shows only its message');
  await page.goto(`${server.base}/job.html?id=${jobId}`);
  await page.waitForSelector('#chart canvas');

  // --- a replay from the job page ---
  await page.fill('#r-seeds', '1,2');
  await page.fill('#r-steps', '200');
  await page.click('#replay-button');
  await page.waitForSelector('#matrix tbody tr', { timeout: 60000 });
  const rows = await page.$$eval('#matrix tbody tr', (r) => r.map((x) => x.textContent));
  check(rows.length === 1 && rows[0].startsWith('env_c_central'), `the generalisation matrix (${rows.length} row)`);
  await page.waitForFunction(() => [...document.querySelectorAll('.replay-maps img')]
    .every((i) => i.complete && i.naturalWidth > 0), null, { timeout: 30000 });
  check((await page.$$('.replay-maps img')).length === 2, 'a replay map per seed');
  const runRecs = await page.$$eval('.replay-maps a.recording', (a) => a.map((x) => x.getAttribute('href')));
  check(runRecs.length === 2 && runRecs.every((h, k) => h.endsWith(`/runs/${k}/recording.mcap`)),
    `a recording link beside each replay map (${runRecs.join(', ')})`);
  const [runStatus, , runHead] = await mcapMagic(runRecs[1]);
  check(runStatus === 200 && runHead[1] === 0x4d && runHead[4] === 0x50, 'and it downloads the run\'s MCAP file');
  // each asked for at the width it is shown (a 220 px thumbnail in a wide card, its scale bar
  // unreadable, before)
  const thumbs = await page.$$eval('.replay-maps img', (i) => i.map((x) => [x.naturalWidth, x.clientWidth]));
  check(thumbs.every(([n, w]) => w >= 250 && n >= w * 0.9),
    `replay maps fill their cells at their own resolution (${thumbs.map((t) => t.join('/')).join(', ')} px)`);
  const firstReplay = await page.$eval('#replay-result h3', (h) => h.textContent);
  check(await page.$eval('#replay-status a', (a) => a.getAttribute('href')) === `replay.html?id=${firstReplay}`,
    'the finished replay links to its own page');
  // the player: a run's robots moving on its map, from the recorded poses
  await page.click('.play-run');
  await page.waitForSelector('#player-canvas');
  await page.waitForFunction(() => /step [1-9][0-9]* \//.test(document.getElementById('player-clock').textContent),
    null, { timeout: 20000 });
  await page.click('#player-play');  // pause, then scrub
  await page.$eval('#player-time', (s) => { s.value = '10'; s.dispatchEvent(new Event('input')); });
  const before = await page.$eval('#player-canvas', (c) => c.toDataURL());
  await page.$eval('#player-time', (s) => { s.value = '150'; s.dispatchEvent(new Event('input')); });
  const after = await page.$eval('#player-canvas', (c) => c.toDataURL());
  check(before !== after, 'the replay player shows the robots moving (another step, another picture)');
  const clockText = await page.$eval('#player-clock', (c) => c.textContent);
  check(/^step 150 \/ 199 · 15\.0 s$/.test(clockText), `its clock says which recorded step it shows (${clockText})`);
  await page.screenshot({ path: join(shots, 'replay.png'), fullPage: true });

  // --- the held-out benchmark from the same form: a suite replay's tables ---
  await page.check('#r-suite');
  check(await page.$eval('#r-seeds', (i) => i.disabled), 'the suite fixes seeds, steps and robots');
  await page.click('#replay-button');
  await page.waitForSelector('#benchmark tbody tr', { timeout: 180000 });
  const contenders = await page.$$eval('#benchmark tbody tr td:first-child', (t) => t.map((x) => x.textContent));
  check(JSON.stringify(contenders) === JSON.stringify(['genome', 'braitenberg', 'random', 'cohesive']),
    `the benchmark table lists the genome and the baselines (${contenders.join(', ')})`);
  const bench = await page.$eval('#replay-result h3', (h) => h.textContent);
  const stored = await page.evaluate(async (rid) => (await fetch(`/v1/replays/${rid}`)).json(), bench);
  // on the true poses the two pose-error metrics are all 0: not shown (10 columns of 0.000 before)
  const b = stored.result.benchmark;
  const metricCount = b.localised ? 10 : 8;
  check(b.localised === false, 'a ground-truth benchmark says so (localised: false)');
  const heads = await page.$$eval('#benchmark thead th', (t) => t.map((x) => x.textContent));
  check(!heads.some((h) => h.includes('pose')), `no pose-error columns on the true poses (${heads.length} headings)`);
  const lcnTitle = await page.$eval('#benchmark thead th[title*="LCN"]', (t) => t.getAttribute('title'));
  check(/largest connected group/.test(lcnTitle), 'the LCN heading explains LCN in its tooltip');
  const cells = await page.$$eval('#benchmark tbody td.num', (t) => t.map((x) => x.textContent));
  check(cells.length === 4 * metricCount && cells.every((c) => /^\d\.\d{3} ± \d\.\d{3}$/.test(c)),
    `each of ${metricCount} metrics as mean ± std (${cells[0]})`);
  const wraps = await page.$$eval('#benchmark tbody td', (t) => t.filter((x) => x.getClientRects().length > 1
    || x.scrollHeight > 1.8 * parseFloat(getComputedStyle(x).lineHeight || '18')).length);
  check(wraps === 0, `no benchmark cell wraps onto more lines (${wraps})`);
  const times = await page.$$eval('#benchmark tbody td.time', (t) => t.map((x) => x.textContent));
  check(times.length === 8 && times.every((c) => /^\d+\/\d+( · \d+ s)?$/.test(c)),
    `T50 and T90 as runs reached and median (${times[0]}, ${times[1]})`);
  const pairs = await page.$$eval('#benchmark-paired tbody tr', (r) => r.length);
  check(pairs === 3 * metricCount, `a paired test per baseline and metric (${pairs})`);
  // a significant row is coloured by direction: green where the genome is better, red where worse
  // (`report` losing every run to braitenberg was shaded green)
  const lower = new Set(['overlap', 'pose error mean m', 'pose error final m']);
  const coloured = await page.$$eval('#benchmark-paired tbody tr', (r) => r.map((x) => ({
    cls: x.className, metric: x.children[1].textContent, diff: Number(x.children[2].textContent) })));
  const wrong = coloured.filter((r) => (r.cls === 'better' || r.cls === 'worse')
    && ((r.diff > 0) !== !lower.has(r.metric)) !== (r.cls === 'worse'));
  check(coloured.some((r) => r.cls) && wrong.length === 0,
    `significant rows coloured by direction (${coloured.filter((r) => r.cls === 'better').length} better, `
    + `${coloured.filter((r) => r.cls === 'worse').length} worse, ${wrong.length} wrong)`);
  // the two plots of the field: coverage over time and coverage against connected fraction
  const lines = await page.$$eval('#coverage-over-time path.mean-line', (p) => p.length);
  check(lines === 4, `coverage over time: a mean line per controller (${lines})`);
  const dots = await page.$$eval('#coverage-vs-connected circle.run-dot', (c) => c.length);
  const squares = await page.$$eval('#coverage-vs-connected rect.mean-marker', (c) => c.length);
  check(dots === b.runs.length && squares === 4, `coverage against connected: ${dots} runs, ${squares} means`);
  const shownP = await page.$eval('#benchmark-paired tbody tr td:nth-child(5)', (t) => t.textContent);
  check(Number(shownP) === Number(stored.result.benchmark.comparisons[0].wilcoxon.p_two_sided.toPrecision(3)),
    `the table shows the recorded p-values (${shownP})`);
  // p-values one way: 3 digits, exponent form below 0.001; both tests marked at p < 0.05
  const ps = await page.$$eval('#benchmark-paired tbody tr td:nth-child(n+5)', (t) => t.map((x) => x.textContent));
  check(ps.every((p) => (Number(p) < 0.001 ? /^\d\.\d\de-\d+$/ : /^(0\.\d{3,}|1\.00)$/).test(p)),
    `the p-values are written one way (${ps.slice(0, 4).join(', ')}, ...)`);
  const signMarked = await page.$$eval('#benchmark-paired tbody tr td:nth-child(6)', (t) => t.every((x) =>
    (Number(x.textContent) < 0.05) === (x.querySelector('strong') !== null)));
  check(signMarked, 'a sign-test p < 0.05 is marked as the Wilcoxon one is');
  await page.screenshot({ path: join(shots, 'benchmark.png'), fullPage: true });
  await page.uncheck('#r-suite');

  // --- the replays: listed on the jobs page, newest first, each with a page that survives reload ---
  await page.goto(`${server.base}/index.html`);
  await page.waitForSelector('#replays tbody tr');
  const listedReplays = await page.$$eval('#replays tbody tr', (r) => r.map((x) => x.dataset.replay));
  check(listedReplays[0] === bench && listedReplays.includes(firstReplay),
    `the replays list, newest first (${listedReplays.join(', ')})`);
  const summaries = await page.$$eval('#replays tbody tr td:nth-child(2)', (t) => t.map((x) => x.textContent));
  check(/suite heldout/.test(summaries[0]) && /env_c_central x 2 seeds/.test(summaries[1]),
    `each says what it ran (${summaries.join(' | ')})`);
  await page.click(`#replays a[href="replay.html?id=${firstReplay}"]`);
  await page.waitForSelector('#matrix tbody tr');
  await page.reload();
  await page.waitForSelector('#matrix tbody tr');
  check((await page.$$('.replay-maps img')).length === 2, 'a replay\'s page shows its result again after a reload');
  await page.screenshot({ path: join(shots, 'replay_page.png'), fullPage: true });
  await page.goto(`${server.base}/replay.html?id=${bench}`);
  await page.waitForSelector('#benchmark tbody tr');
  check(true, 'a suite replay\'s page shows its benchmark');

  // --- the player branches a run at the step it shows: a replay of that run, on its own page ---
  await page.goto(`${server.base}/replay.html?id=${firstReplay}`);
  await page.waitForSelector('.play-run');
  await page.click('.play-run');
  await page.waitForSelector('#player-branch-go');
  await page.click('#player-play');  // pause, then go to step 99 (the state after step 100)
  await page.$eval('#player-time', (s) => { s.value = '99'; s.dispatchEvent(new Event('input')); });
  await page.selectOption('#player-branch-then', 'frontier');
  await Promise.all([page.waitForURL((u) => u.searchParams.get('id') !== firstReplay),
    page.click('#player-branch-go')]);
  await page.waitForSelector('#matrix tbody tr', { timeout: 60000 });
  const branched = await page.$$eval('.replay-maps figcaption', (f) => f.map((x) => x.textContent));
  check(branched.length === 2 && /seed 1 · coverage/.test(branched[0])
    && /seed 1 · branch 1 at step 100: frontier/.test(branched[1]),
  `the branch runs the seed's run and its branch from step 100 (${branched.join(' | ')})`);
  await page.click('.replay-maps figure:nth-child(2) .play-run');
  await page.waitForFunction(() => /a branch of run 0 from step 100/.test(
    document.getElementById('player-branch')?.textContent || ''), null, { timeout: 20000 });
  check(true, 'and plays the branch, saying what it is');
  await page.screenshot({ path: join(shots, 'replay_branch.png'), fullPage: true });

  // --- an NSGA-II job: its page draws each generation's Pareto front ---
  const nsga = await page.evaluate(async () => (await fetch('/v1/jobs', { method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ schema_version: 1, name: 'front', arena: 'environment_1', swarm: { robots: 3 },
      sensors: { rab: { enabled: true, range_m: 0.6 } }, controller: { hidden: 3 },
      evolution: { algorithm: 'nsga2', population: 12, generations: 3 },
      evaluation: { trials: 2, steps: 200 }, fitness: { name: 'report_final' } }) })).json());
  await page.goto(`${server.base}/job.html?id=${nsga.id}`);
  await page.waitForSelector('#state .state.SUCCEEDED', { timeout: 60000 });
  await page.waitForFunction(() => document.getElementById('pareto-caption').textContent.startsWith('generation 2'),
    null, { timeout: 30000 });
  const points = await page.$$eval('#pareto circle.front-point', (c) => c.length);
  const listed = await page.$$eval('#pareto-table tbody tr', (r) => r.length);
  const metrics = await page.evaluate(async (jid) => (await fetch(`/v1/jobs/${jid}/metrics?generation=2`)).json(), nsga.id);
  check(points > 0 && points === listed && points === metrics.pareto_front.length,
    `the Pareto front: ${points} points drawn and listed, as recorded`);
  await page.$eval('#generation', (s) => { s.value = '0'; s.dispatchEvent(new Event('input')); });
  await page.waitForFunction(() => document.getElementById('pareto-caption').textContent.startsWith('generation 0'));
  check(true, 'the slider shows an earlier generation\'s front');
  await page.screenshot({ path: join(shots, 'pareto.png'), fullPage: true });
  await page.goto(`${server.base}/job.html?id=${jobId}`);
  await page.waitForFunction(() => document.getElementById('metrics-title').textContent.includes('generation 7'));
  check(await page.$eval('#pareto-card', (c) => c.hidden), 'a GA job has no Pareto card');

  // --- a map_elites job: the archive's heatmap, a cell's figures on hover, its replay on click ---
  const qd = await page.evaluate(async () => (await fetch('/v1/jobs', { method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ schema_version: 1, name: 'dash-map-elites', seed: 3, arena: 'environment_1',
      swarm: { robots: 3 }, sensors: { rab: { enabled: true, range_m: 0.6 } },
      evolution: { algorithm: 'map_elites', population: 12, generations: 3,
        archive: { descriptors: ['connected_fraction', 'path_length_m'], bins: [6, 6] } },
      evaluation: { trials: 1, steps: 200 }, fitness: { name: 'report_final' } }) })).json());
  await page.goto(`${server.base}/job.html?id=${qd.id}`);
  await page.waitForSelector('#state .state.SUCCEEDED', { timeout: 60000 });
  await page.waitForFunction(() => document.getElementById('archive-caption').textContent.startsWith('generation 2'),
    null, { timeout: 30000 });
  const served = await page.evaluate(async (jid) => (await fetch(`/v1/jobs/${jid}/archive`)).json(), qd.id);
  const drawn = await page.$$eval('#archive rect.archive-cell', (r) => r.length);
  check(drawn > 0 && drawn === served.filled, `the archive: ${drawn} cells drawn, ${served.filled} filled`);
  const outlined = await page.$$eval('#archive rect.archive-cell[stroke="#d62728"]', (r) => r.length);
  check(outlined > 0 && outlined <= drawn, `its Pareto front outlined (${outlined} cells)`);
  const first = await page.$('#archive rect.archive-cell');
  await first.hover();
  await page.waitForFunction(() => document.getElementById('archive-status').textContent.startsWith('cell '));
  check(true, 'hovering a cell shows its figures');
  await first.click();
  await page.waitForSelector('#archive-replay', { timeout: 60000 });
  await page.waitForFunction(() => document.querySelector('#archive-pick [role=status]').textContent.endsWith('done'));
  check(await page.$$eval('#archive-replay .replay-maps img', (i) => i.length) > 0,
    "clicking a cell replays its genome and shows its map");
  await page.waitForFunction(() => document.querySelector('#archive-replay .player')?.children.length > 0,
    null, { timeout: 30000 });
  check(true, 'and runs the replay player on it');
  const qdPoints = await page.evaluate(async (jid) => (await (await fetch(`/v1/jobs/${jid}/generations`)).json())
    .generations.filter((g) => g.qd_score !== undefined).length, qd.id);
  check(qdPoints === 3, 'QD-score and filled share for each of its 3 generations');
  await page.screenshot({ path: join(shots, 'archive.png'), fullPage: true });

  // --- a bad spec: the error next to its field ---
  await page.goto(`${server.base}/index.html`);
  await page.waitForSelector('#preset option[value="quick"]', { state: 'attached' });
  // the editor's hints come from the job schema: the field at the caret, its object's keys
  await page.waitForFunction(() => document.getElementById('spec').value.includes('"population"'));
  await page.$eval('#spec', (t) => {
    t.focus();
    const at = t.value.indexOf('"population"') + '"population": '.length;  // in its value
    t.setSelectionRange(at, at);
    t.dispatchEvent(new Event('keyup'));
  });
  await page.waitForSelector('#spec-hints p[data-path="evolution.population"]');
  const hint = await page.$eval('#spec-hints', (h) => h.textContent);
  check(/Genomes per generation/.test(hint) && /evolution takes: algorithm, population, elite/.test(hint),
    `the editor hints at the field under the caret from the job schema ("${hint.slice(0, 80)}…")`);
  await page.$eval('#spec', (t) => {
    t.value = t.value.replace('"evolution"', '"evolutoin"');
    t.dispatchEvent(new Event('input'));
  });
  await page.waitForSelector('#spec-hints .unknown-keys');
  check((await page.$eval('#spec-hints .unknown-keys', (p) => p.textContent)).includes('evolutoin'),
    'and names the keys the schema does not know');
  await page.selectOption('#preset', 'quick');
  await page.fill('#f-population', '-3');
  await page.click('#submit-button');
  await page.waitForFunction(() => document.getElementById('err-evolution.population').textContent !== '');
  const msg = await page.$eval('#err-evolution.population'.replace('.', '\\.'), (e) => e.textContent);
  check(/must be in/.test(msg), `the population error shows next to its field ("${msg}")`);
  check(await page.$eval('#f-population', (i) => i.getAttribute('aria-invalid')) === 'true',
    'the field is marked invalid');
  await page.fill('#spec', '{"schema_version": 1, "arena": "atlantis"}');
  await page.click('#submit-button');
  await page.waitForSelector('#spec-errors li[data-field="arena"]');
  check(true, 'an error on a field without its own input is listed by path under the editor');
  await page.screenshot({ path: join(shots, 'jobs-with-errors.png'), fullPage: true });

  // --- accessibility basics: every control has a label ---
  const unlabelled = await page.$$eval('input, select, textarea', (els) => els.filter((e) =>
    !e.labels?.length && !e.getAttribute('aria-label')).map((e) => e.id || e.name));
  check(unlabelled.length === 0, `every form control is labelled (${unlabelled.join(', ')})`);
  await page.reload();
  await page.keyboard.press('Tab');
  check(await page.evaluate(() => document.activeElement?.tagName === 'A'), 'Tab reaches the navigation');

  // --- compare page ---
  await page.goto(`${server.base}/compare.html?ids=${jobId}`);
  await page.waitForSelector('#chart canvas');
  check(await page.$eval(`#choices input[value="${jobId}"]`, (i) => i.checked), 'the compare page charts the job');
  await page.screenshot({ path: join(shots, 'compare.png'), fullPage: true });

  // --- the job list: newest first, 50 a page, older pages on demand ---
  await page.evaluate(async () => {
    for (let k = 0; k < 51; ++k)
      await fetch('/v1/jobs', { method: 'POST', headers: { 'Content-Type': 'application/json' },
        body: JSON.stringify({ schema_version: 1, name: `tiny-${k}`, arena: 'empty',
          evolution: { population: 4, elite: 1, generations: 1 }, evaluation: { trials: 1, steps: 5 },
          fitness: { name: 'report_final' } }) });
  });
  await page.goto(`${server.base}/`);
  await page.waitForFunction(() => document.getElementById('page-info').textContent.startsWith('jobs 1–50 of 54'));
  const firstRow = await page.$eval('#jobs tbody tr', (r) => r.dataset.job);
  check(firstRow === 'job-000054', `the newest job comes first (${firstRow})`);
  await page.click('#older');
  await page.waitForFunction(() => document.getElementById('page-info').textContent.startsWith('jobs 51–54 of 54'));
  const lastRows = await page.$$eval('#jobs tbody tr', (r) => r.map((x) => x.dataset.job));
  check(JSON.stringify(lastRows) === JSON.stringify(['job-000004', 'job-000003', 'job-000002', 'job-000001']),
    `the older page holds the oldest (${lastRows.join(', ')})`);
  check(await page.$eval('#older', (b) => b.disabled), 'and there is nothing older');
  await page.click('#newer');
  await page.waitForFunction(() => document.getElementById('page-info').textContent.startsWith('jobs 1–50 of 54'));
  check(true, 'Newer goes back to the first page');

  // --- ?static=1: a screenshot tool's virtual time ends (the live streams kept it going) ---
  for (const [name, path] of [['static-jobs', '/?static=1'], ['static-job', `/job.html?id=${jobId}&static=1`]]) {
    const file = join(shots, `${name}.png`);
    const ended = await new Promise((resolve) => {
      const p = spawn('/usr/bin/chromium', ['--headless', '--no-sandbox', '--disable-gpu',
        '--window-size=1366,1400', '--virtual-time-budget=10000', `--screenshot=${file}`, `${server.base}${path}`],
      { stdio: 'ignore' });
      const timer = setTimeout(() => { p.kill('SIGKILL'); resolve(false); }, 90000);
      p.on('exit', () => { clearTimeout(timer); resolve(true); });
    });
    check(ended && existsSync(file), `chromium --virtual-time-budget renders ${path} once and ends`);
  }
  await page.goto(`${server.base}/job.html?id=${jobId}&static=1`);
  await page.waitForFunction(() => document.getElementById('chart-count').textContent === '8 generations' &&
    document.getElementById('metrics-title').textContent.includes('generation 7'));
  check(true, 'the static job page reads every generation without the stream');

  // --- a server with a token for reads and writes: asked for once, kept for the session ---
  const tokenDir = join(dataDir, 'token-server');
  mkdirSync(tokenDir);
  writeFileSync(join(tokenDir, 'token'), 'dashboard-test-token-0123456789\n', { mode: 0o600 });
  tokenServer = await startServer(tokenDir, ['--token-file', join(tokenDir, 'token'), '--auth-reads']);
  const tpage = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  tpage.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(`${tpage.url()}: ${m.text()}`); });
  tpage.on('pageerror', (e) => consoleErrors.push(`${tpage.url()}: ${e.message}`));
  await tpage.goto(`${tokenServer.base}/`);
  await tpage.waitForSelector('#token-dialog[open]');
  check(true, 'a server that wants its token for reads: the dashboard asks for it');
  await tpage.fill('#token-input', 'dashboard-test-token-0123456789');
  await tpage.click('#token-ok');
  await tpage.waitForSelector('#preset option[value="quick"]', { state: 'attached' });
  await tpage.waitForSelector('#live:has-text("live")');
  check(true, 'with the token it reads presets and the live job list');
  await tpage.click('#submit-button');
  await tpage.waitForSelector('#new-job', { timeout: 20000 });
  const tokenJob = await tpage.$eval('#new-job', (a) => a.textContent);
  await tpage.waitForSelector(`tr[data-job="${tokenJob}"]`, { timeout: 20000 });
  check(true, `and submits with it (${tokenJob}), without asking again`);
  await tpage.click('#new-job');
  await tpage.waitForSelector('#chart canvas');
  check((await tpage.$$('#token-dialog')).length === 0, 'another page of the session does not ask again');

  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? `: ${consoleErrors.join(' | ')}` : ''}`);
} catch (e) {
  failures.push(String(e.stack || e));
  console.log(`FAIL ${e.stack || e}`);
} finally {
  if (browser) await browser.close();
  if (server) server.proc.kill('SIGTERM');
  if (tokenServer) tokenServer.proc.kill('SIGTERM');
  rmSync(dataDir, { recursive: true, force: true });
}
console.log(failures.length ? `${failures.length} failure(s)` : 'all dashboard checks passed');
process.exit(failures.length ? 1 : 0);
