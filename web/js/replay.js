// A replay's own page (replay.html?id=replay-000001): what it ran, its state (live until it
// ends) and its result, so that a replay made over REST or on an earlier visit can be found and
// reloaded.
import { api, authed, el, ensureAccess, stateBadge, staticMode } from './api.js';
import { showReplay } from './replay_view.js';

const id = new URLSearchParams(location.search).get('id');
const errorBox = document.getElementById('error');
function showError(e) { errorBox.textContent = e.message || String(e); }

function render(r) {
  document.title = `swarmmap · ${r.id}`;
  document.getElementById('title').textContent = r.id;
  document.getElementById('state').replaceChildren(stateBadge(r.state));
  document.getElementById('subject').textContent = r.summary || '';
  const t = [r.create_time && `created ${new Date(r.create_time).toLocaleString()}`,
    r.end_time && `ended ${new Date(r.end_time).toLocaleString()}`,
    r.queue_position && `#${r.queue_position} in the replay queue`].filter(Boolean);
  document.getElementById('times').textContent = t.join(' · ');
  document.getElementById('request').textContent = JSON.stringify(r.request, null, 2);
  document.getElementById('about').hidden = false;
  document.getElementById('result-card').hidden = false;
  showReplay(document.getElementById('replay-result'), r);
}

async function init() {
  if (!id) { showError('no replay id in the address (replay.html?id=replay-000001)'); return; }
  let r;
  try {
    await ensureAccess();
    r = await api('GET', `/v1/replays/${encodeURIComponent(id)}?view=BASIC`);
  } catch (e) {
    showError(e.status === 404 ? `${id}: no such replay (it may have been deleted)` : e);
    return;
  }
  render(r);
  if (staticMode || r.state === 'SUCCEEDED' || r.state === 'FAILED' || r.state === 'CANCELLED') return;
  const source = new EventSource(authed(`/v1/replays/${encodeURIComponent(id)}/events`));
  source.addEventListener('state', (ev) => render(JSON.parse(ev.data)));
  source.addEventListener('error', (ev) => { if (ev.data) showError(JSON.parse(ev.data).error.message); });
  source.addEventListener('end', async () => {
    source.close();
    try { render(await api('GET', `/v1/replays/${encodeURIComponent(id)}?view=BASIC`)); } catch (e) { showError(e); }
  });
}
init();
