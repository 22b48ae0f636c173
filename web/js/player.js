// Plays a replay run back: the run's map (without paths) and its robots moving on it, from the
// poses the replay recorded (GET /v1/replays/{id}/runs/{k}/trajectory), at a chosen speed; and
// branches it at the step shown: a replay of that run whose branch goes on from the run's state
// there with other controllers or other noise (the request's "branch"), opened on its own page.
import { api, authed, el, staticMode } from './api.js';

// what a branch can run from the step on: the run's own controllers with the noise drawn anew,
// or a baseline with the run's noise going on
const BASELINES = ['braitenberg', 'random', 'cohesive', 'frontier', 'frontier_connected', 'frontier_tethered'];
const BRANCH_CHOICES = [['', 'its own, other noise'], ...BASELINES.map((b) => [b, b])];

// The request of run `run` of replay `replayId` alone, branched at `step` (the replay's own
// resolved request: the same genome or spec, arena, seed, steps and robots).
async function branchRequest(replayId, run, step, then) {
  const r = await api('GET', `/v1/replays/${encodeURIComponent(replayId)}`);
  const q = { ...r.request };
  q.arenas = [q.arenas[run.arena_index]];
  q.seeds = [run.seed];
  q.branch = then ? { from_step: step, then } : { from_step: step, branches: 1 };
  return q;
}

// the server's robot colours (render/gl_renderer.cc), so that the player matches the pictures
const COLOURS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2',
  '#17becf', '#bcbd22', '#7f7f7f'];
const TRAIL_STEPS = 60;

let current = null;  // the player on screen: one at a time

export async function openPlayer(box, replayId, k, label, run = {}) {
  if (current) current.stop();
  const [t, img] = await Promise.all([
    api('GET', `/v1/replays/${replayId}/runs/${k}/trajectory`),
    new Promise((resolve, reject) => {
      const i = new Image();
      i.onload = () => resolve(i);
      i.onerror = () => reject(new Error('the run\'s map picture did not load'));
      i.src = authed(`/v1/replays/${replayId}/map.png?run=${k}&size=512&paths=0`);
    })]);
  const poses = t.trajectory.poses;  // [step][robot] = [x, y, yaw]
  const m = t.map;
  const wM = m.width * m.resolution_m, hM = m.height * m.resolution_m;
  const ppm = Math.max(img.naturalWidth, img.naturalHeight) / Math.max(wM, hM);
  const px = (x, y) => [(x - m.origin_m[0]) * ppm, (m.origin_m[1] + hM - y) * ppm];
  const radius = Math.max(3, t.robot_radius_m * ppm);

  const canvas = el('canvas', { id: 'player-canvas', width: img.naturalWidth, height: img.naturalHeight,
    'aria-label': `${label}: the robots moving on the map` });
  const time = el('input', { type: 'range', id: 'player-time', min: 0, max: poses.length - 1, value: 0,
    step: 1, 'aria-label': 'step' });
  const speed = el('select', { id: 'player-speed', 'aria-label': 'speed' },
    [1, 4, 16, 64].map((s) => el('option', { value: s, selected: s === 4 }, `${s}x`)));
  const play = el('button', { type: 'button', id: 'player-play' }, 'pause');
  const clock = el('span', { class: 'muted', id: 'player-clock' });
  const ctx = canvas.getContext('2d');

  function draw(step) {
    ctx.drawImage(img, 0, 0);
    const robots = poses[step] ? poses[step].length : 0;
    for (let r = 0; r < robots; ++r) {
      const colour = COLOURS[r % COLOURS.length];
      ctx.strokeStyle = colour;
      ctx.globalAlpha = 0.6;
      ctx.lineWidth = 2;
      ctx.beginPath();
      for (let s = Math.max(0, step - TRAIL_STEPS); s <= step; ++s) {
        const [x, y] = px(poses[s][r][0], poses[s][r][1]);
        if (s === Math.max(0, step - TRAIL_STEPS)) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      }
      ctx.stroke();
      ctx.globalAlpha = 1;
      const [x, y, yaw] = [...px(poses[step][r][0], poses[step][r][1]), poses[step][r][2]];
      ctx.fillStyle = colour;
      ctx.beginPath();
      ctx.arc(x, y, radius, 0, 2 * Math.PI);
      ctx.fill();
      ctx.strokeStyle = '#1a1a1a';
      ctx.lineWidth = 1;
      ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.lineTo(x + radius * Math.cos(yaw), y - radius * Math.sin(yaw));
      ctx.lineWidth = 2;
      ctx.stroke();
    }
    time.value = String(step);
    clock.textContent = `step ${step} / ${poses.length - 1} · ${(step * t.step_s).toFixed(1)} s`;
  }

  let step = 0;
  let playing = true;
  let last = null;
  let frame = 0;
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      step += ((now - last) / 1000) * Number(speed.value) / t.step_s;
      if (step >= poses.length - 1) { step = poses.length - 1; playing = false; play.textContent = 'play'; }
    }
    last = now;
    draw(Math.floor(step));
    if (playing) frame = requestAnimationFrame(tick);
  }
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? 'pause' : 'play';
    if (playing) {
      if (step >= poses.length - 1) step = 0;
      last = null;
      frame = requestAnimationFrame(tick);
    }
  });
  time.addEventListener('input', () => { step = Number(time.value); draw(step); });
  // a branch starts from a recorded step of a run that is not itself a branch
  const branchBox = el('div', { class: 'player-controls', id: 'player-branch' });
  if (!staticMode && !run.branch && run.arena_index !== undefined) {
    const then = el('select', { id: 'player-branch-then', 'aria-label': 'the branch\'s controllers' },
      BRANCH_CHOICES.map(([v, text]) => el('option', { value: v }, text)));
    const status = el('span', { class: 'muted', id: 'player-branch-status' });
    const go = el('button', { type: 'button', id: 'player-branch-go' }, 'branch here');
    go.addEventListener('click', async () => {
      // poses[s] is the state after step s + 1: the branch goes on from there
      const at = Math.min(Math.max(1, Math.floor(step) + 1), poses.length - 1);
      go.disabled = true;
      status.textContent = `branching at step ${at}…`;
      try {
        const made = await api('POST', '/v1/replays', await branchRequest(replayId, run, at, then.value));
        location.href = `replay.html?id=${encodeURIComponent(made.id)}`;
      } catch (e) {
        status.textContent = e.message || String(e);
        go.disabled = false;
      }
    });
    branchBox.append(el('span', {}, 'from this step on: '), then, go, status);
  } else if (run.branch) {
    branchBox.append(el('span', { class: 'muted' },
      `a branch of run ${run.branch.of_run} from step ${run.branch.from_step}: ${run.branch.controller}, ${run.branch.noise} noise`));
  }
  box.replaceChildren(el('h3', {}, `Playing ${label}`), canvas,
    el('div', { class: 'player-controls' }, play, speed, time, clock), branchBox);
  current = { stop: () => { playing = false; cancelAnimationFrame(frame); } };
  draw(0);
  frame = requestAnimationFrame(tick);
}
