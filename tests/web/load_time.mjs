// Measures the dashboard's load time against a server holding 100 finished jobs: from navigation
// to the jobs list showing all 100 rows, in Chromium, median of 7 loads. A benchmark, not a test:
// it prints the figures. Usage: node load_time.mjs SWARMMAPD WEB_ROOT
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const [swarmmapd, webRoot] = process.argv.slice(2);
const dataDir = mkdtempSync(join(tmpdir(), 'swarmmap-load-'));
const proc = spawn(swarmmapd, ['--port', '0', '--data-dir', dataDir, '--web-root', webRoot, '--dds', 'off'],
  { stdio: ['ignore', 'pipe', 'inherit'] });
const base = await new Promise((resolve) => {
  let out = '';
  proc.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/127\.0\.0\.1:(\d+)\//);
    if (m) resolve(`http://127.0.0.1:${m[1]}`);
  });
});
// 100 tiny jobs (one generation of two one-step trials), each finished in milliseconds
const spec = { schema_version: 1, arena: 'empty', swarm: { robots: 1 },
  evolution: { population: 2, elite: 0, generations: 1 }, evaluation: { trials: 1, steps: 1 } };
for (let k = 0; k < 100; ++k)
  await fetch(`${base}/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ ...spec, name: `load-${k}` }) });
for (;;) {
  const list = await (await fetch(`${base}/v1/jobs?filter=state=SUCCEEDED&page_size=1`)).json();
  if (list.total_size === 100) break;
  await new Promise((r) => setTimeout(r, 100));
}
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking'] });
const times = [];
const wall = [];
for (let k = 0; k < 7; ++k) {
  const page = await browser.newPage();
  // the page notes when its list is complete (measuring from outside would add the driver's
  // round trips)
  await page.addInitScript(() => {
    new MutationObserver((_, obs) => {
      if (document.querySelectorAll('#jobs tbody tr').length === 100) {
        window.__listDone = performance.now();
        obs.disconnect();
      }
    }).observe(document, { childList: true, subtree: true });
  });
  const t0 = Date.now();
  await page.goto(`${base}/index.html`);
  await page.waitForFunction(() => window.__listDone !== undefined);
  // from the navigation's start, as the page itself measures it
  times.push(Math.round(await page.evaluate(() => window.__listDone)));
  wall.push(Date.now() - t0);
  await page.close();
}
times.sort((a, b) => a - b);
wall.sort((a, b) => a - b);
console.log(`jobs page with 100 finished jobs: list complete ${times[3]} ms after navigation start ` +
  `(median of 7; min ${times[0]}, max ${times[6]}); with the browser's page set-up ${wall[3]} ms`);
await browser.close();
proc.kill('SIGTERM');
rmSync(dataDir, { recursive: true, force: true });
