// Talking to swarmmapd: JSON in and out, AIP-193 errors turned into messages and field details,
// and the server's token (when it has one) asked for once and kept for the browser session.
const TOKEN_KEY = 'swarmmap.token';

export function token() { return sessionStorage.getItem(TOKEN_KEY) || ''; }

// EventSource and <img> cannot send headers: the token goes in the query (GET only).
export function authed(url) {
  const t = token();
  if (!t) return url;
  return `${url}${url.includes('?') ? '&' : '?'}access_token=${encodeURIComponent(t)}`;
}

// Asks for the token in a modal dialog; true if one was given.
function askToken(message) {
  return new Promise((resolve) => {
    const input = el('input', { type: 'password', id: 'token-input', autocomplete: 'off', size: 48,
      'aria-label': 'API token' });
    const dialog = el('dialog', { id: 'token-dialog' },
      el('form', { method: 'dialog' },
        el('p', {}, message),
        el('label', {}, 'token ', input),
        el('menu', {}, el('button', { value: 'cancel', type: 'submit' }, 'cancel'),
          el('button', { value: 'ok', type: 'submit', id: 'token-ok' }, 'use token'))));
    dialog.addEventListener('close', () => {
      const t = input.value.trim();
      dialog.remove();
      if (dialog.returnValue === 'ok' && t) {
        sessionStorage.setItem(TOKEN_KEY, t);
        resolve(true);
      } else resolve(false);
    });
    document.body.append(dialog);
    dialog.showModal();
  });
}

let asking = null;  // one dialog for all the requests that need it at once
function askOnce(message) {
  if (!asking) asking = askToken(message).finally(() => { asking = null; });
  return asking;
}

// Before a page reads anything: when the server wants the token for reads too, have it.
export async function ensureAccess() {
  const a = await api('GET', '/v1/auth');
  if (a.token_required.reads && !a.authenticated) {
    if (token()) sessionStorage.removeItem(TOKEN_KEY);  // a stale one
    if (await askOnce('This server needs its API token to be read.')) return ensureAccess();
    throw new Error('this server needs its API token');
  }
}

export async function api(method, path, body, retried = false) {
  const init = { method, headers: {} };
  // the server takes POSTs only as JSON, also actions without a body (a defence against other
  // pages' cross-site form posts)
  if (method === 'POST') init.headers['Content-Type'] = 'application/json';
  if (body !== undefined) {
    init.body = typeof body === 'string' ? body : JSON.stringify(body);
    init.headers['Content-Type'] = 'application/json';
  }
  if (token()) init.headers.Authorization = `Bearer ${token()}`;
  const res = await fetch(path, init);
  const text = await res.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch { data = null; }
  if (res.status === 401 && !retried) {
    const message = token() ? 'The token was refused: enter the server\'s API token.'
      : 'This action needs the server\'s API token.';
    if (token()) sessionStorage.removeItem(TOKEN_KEY);
    if (await askOnce(message)) return api(method, path, body, true);
  }
  if (!res.ok) {
    const e = (data && data.error) || {};
    const err = new Error(e.message || `${res.status} ${res.statusText}`);
    err.status = res.status;
    err.details = e.details || [];
    throw err;
  }
  return data;
}

// ?static=1 renders a page once from plain GETs, without the live event streams (a screenshot
// tool's virtual time never ends while a stream is open).
export const staticMode = new URLSearchParams(location.search).has('static');

// A p-value, one way everywhere: 3 significant digits, in exponent form below 0.001.
export function fmtP(p) {
  if (p === undefined || p === null || Number.isNaN(p)) return '–';
  return p < 0.001 ? p.toExponential(2) : p.toPrecision(3);
}

export function fmt(x, digits = 4) {
  if (x === undefined || x === null || Number.isNaN(x)) return '–';
  return Number(x).toFixed(digits);
}

export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== undefined && c !== null)
    e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

// The size to ask a map picture for: the width its place shows it at (in device pixels, in steps
// of 64 so that pictures are shared by similar windows, 128 to 2048), never scaled up. `size` is
// the picture's long side: for a tall arena that is its height, so the width asked for is scaled
// by the last picture's long side over its width (longOverWidth, 1 until one came).
export class PictureSize {
  constructor(img, fallbackWidth) {
    this.img = img;
    this.fallbackWidth = fallbackWidth;
    this.longOverWidth = 1;
    this.asked = 0;
  }

  needed() { return (this.img.parentElement?.clientWidth || this.fallbackWidth) * (window.devicePixelRatio || 1); }

  next() {
    this.asked = Math.min(2048, Math.max(128, Math.ceil((this.needed() * this.longOverWidth) / 64) * 64));
    return this.asked;
  }

  // After a picture loaded: its shape learnt; true when it is narrower than its place (another
  // shape than assumed) and should be asked for once more.
  learn() {
    this.longOverWidth = Math.max(1, this.asked / this.img.naturalWidth);
    return this.img.naturalWidth < 0.98 * this.needed() && this.asked < 2048;
  }
}

// An SVG element (plots): attributes as given, text inside.
export function svg(tag, attrs = {}, text = '') {
  const e = document.createElementNS('http://www.w3.org/2000/svg', tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

export function stateBadge(state) { return el('span', { class: `state ${state}` }, state); }

// The actions a job's state allows (the server enforces the same transitions).
export function legalActions(state) {
  const out = [];
  if (state === 'QUEUED' || state === 'RUNNING') out.push('pause');
  if (state === 'PAUSED') out.push('resume');
  if (state === 'QUEUED' || state === 'RUNNING' || state === 'PAUSED') out.push('cancel');
  if (state !== 'RUNNING') out.push('delete');
  return out;
}

export async function act(id, action) {
  if (action === 'delete') return api('DELETE', `/v1/jobs/${id}`);
  return api('POST', `/v1/jobs/${id}:${action}`);
}

export function actionButtons(job, onDone, onError) {
  return el('div', { class: 'actions' }, legalActions(job.state).map((a) => el('button', {
    type: 'button', class: a === 'delete' || a === 'cancel' ? 'danger' : '',
    'aria-label': `${a} ${job.id}`,
    onclick: async () => {
      if (a === 'delete' && !confirm(`Delete ${job.id} and its history?`)) return;
      try { await act(job.id, a); onDone(a); } catch (e) { onError(e); }
    },
  }, a)));
}
