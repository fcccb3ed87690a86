// illum explorer, 5 of 5: the scanline profile, scenes, upload, export, and the start.
'use strict';

// ---------------------------------------------------------------------------------------
// Scanline profile
// ---------------------------------------------------------------------------------------

async function profileRow(row) {
  const h = S.doc.image?.height ?? keyDefault('image', 'height') ?? 600;
  row = Math.max(0, Math.min(h - 1, Math.round(row)));
  S.profileRow = row;
  $('profile-row').value = row;
  $('profile-row-num').value = row;
  drawOverlay();
  try {
    const res = await apiJson('/api/profile', stateBody({ row }));
    if (S.profileRow !== row) return;
    S.profileData = res;
    drawProfile();
  } catch (e) {
    $('profile-info').textContent = String(e.message || e);
  }
}

function channelValue(rgb, ch) {
  if (ch === 'Y') return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
  return rgb[Number(ch)];
}

function drawProfile() {
  const d = S.profileData;
  const c = $('profile-plot');
  if (!d) {
    const ctx0 = c.getContext('2d');
    c.width = Math.max(200, c.clientWidth);
    c.height = 300;
    ctx0.fillStyle = '#0f1114';
    ctx0.fillRect(0, 0, c.width, c.height);
    ctx0.fillStyle = '#9aa1ad';
    ctx0.font = '13px system-ui, sans-serif';
    ctx0.textAlign = 'center';
    ctx0.fillText('Shift-click a row of the image, or press Plot.', c.width / 2, c.height / 2);
    return;
  }
  const dpr = window.devicePixelRatio || 1;
  const W = Math.max(200, Math.round(c.clientWidth * dpr));
  const H = Math.round(300 * dpr);
  c.width = W;
  c.height = H;
  const ctx = c.getContext('2d');
  ctx.fillStyle = '#0f1114';
  ctx.fillRect(0, 0, W, H);
  if (!d) return;
  const ch = $('profile-channel').value;
  const series = { gouraud: d.gouraud.map((p) => channelValue(p, ch)), phong: d.phong.map((p) => channelValue(p, ch)) };
  const slope = Object.fromEntries(Object.entries(series).map(([k, v]) => [k, v.map((x, i) => (i + 1 < v.length ? v[i + 1] - x : 0))]));
  const [x0, x1] = S.profileZoom || [0, d.width - 1];
  const pad = { l: 46 * dpr, r: 10 * dpr, t: 14 * dpr, gap: 22 * dpr, b: 22 * dpr };
  const plotH = (H - pad.t - pad.gap - pad.b) * 0.5;
  const areas = [
    { title: 'I (linear)', y: pad.t, data: series },
    { title: 'slope ΔI/Δx', y: pad.t + plotH + pad.gap, data: slope },
  ];
  const X = (i) => pad.l + ((i - x0) / Math.max(1, x1 - x0)) * (W - pad.l - pad.r);
  ctx.font = `${11 * dpr}px system-ui, sans-serif`;
  for (const a of areas) {
    let lo = Infinity, hi = -Infinity;
    for (const v of Object.values(a.data)) for (let i = x0; i <= x1; i++) { lo = Math.min(lo, v[i]); hi = Math.max(hi, v[i]); }
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    if (a !== areas[0]) {
      // The silhouettes' jumps would flatten the slope's small steps (the Mach bands):
      // the range is that of all but the largest 2 % of |slope|, and the spikes clip.
      const mags = [];
      for (const v of Object.values(a.data)) for (let i = x0; i < x1; i++) mags.push(Math.abs(v[i]));
      mags.sort((p, q) => p - q);
      const q = mags[Math.floor(mags.length * 0.98)] || 0;
      if (q > 0 && q * 1.6 < Math.max(-lo, hi)) { lo = Math.max(lo, -1.6 * q); hi = Math.min(hi, 1.6 * q); a.clipped = true; }
    }
    if (a === areas[0]) lo = Math.min(0, lo);
    if (hi - lo < 1e-6) { hi += 1e-3; lo -= 1e-3; }
    const m = (hi - lo) * 0.06;
    lo -= a === areas[0] ? 0 : m;
    hi += m;
    const Y = (v) => a.y + plotH - ((v - lo) / (hi - lo)) * plotH;
    ctx.strokeStyle = '#2a2e36';
    ctx.lineWidth = 1;
    ctx.strokeRect(pad.l, a.y, W - pad.l - pad.r, plotH);
    ctx.fillStyle = '#9aa1ad';
    ctx.textAlign = 'right';
    ctx.fillText(fmt(hi, 3), pad.l - 4 * dpr, a.y + 9 * dpr);
    ctx.fillText(fmt(lo, 3), pad.l - 4 * dpr, a.y + plotH);
    if (lo < 0 && hi > 0) {
      ctx.strokeStyle = '#3a404c';
      ctx.beginPath();
      ctx.moveTo(pad.l, Y(0));
      ctx.lineTo(W - pad.r, Y(0));
      ctx.stroke();
      ctx.fillText('0', pad.l - 4 * dpr, Y(0) + 4 * dpr);
    }
    ctx.textAlign = 'left';
    ctx.fillText(a.title + (a.clipped ? ' (spikes clipped)' : ''), pad.l + 6 * dpr, a.y + 12 * dpr);
    ctx.save();
    ctx.beginPath();
    ctx.rect(pad.l, a.y, W - pad.l - pad.r, plotH);
    ctx.clip();
    // Gouraud drawn wider underneath, so it shows where the curves coincide.
    for (const [name, col, lw] of [['gouraud', '#ffa657', 2.6], ['phong', '#6cb4ff', 1.2]]) {
      const v = a.data[name];
      ctx.strokeStyle = col;
      ctx.lineWidth = lw * dpr;
      ctx.beginPath();
      for (let i = x0; i <= x1; i++) {
        const x = X(i), y = Y(v[i]);
        if (i === x0) ctx.moveTo(x, y);
        else ctx.lineTo(x, y);
      }
      ctx.stroke();
    }
    ctx.restore();
  }
  ctx.fillStyle = '#9aa1ad';
  ctx.textAlign = 'center';
  const ticks = 6;
  for (let k = 0; k <= ticks; k++) {
    const i = Math.round(x0 + ((x1 - x0) * k) / ticks);
    ctx.fillText(String(i), X(i), H - 6 * dpr);
  }
  S.profileGeom = { X, x0, x1, padL: pad.l, padR: pad.r, W, dpr };
  $('profile-info').textContent = `row ${d.row}, columns ${x0}–${x1} of ${d.width}: Gouraud's slope jumps at polygon edges (Mach bands); Phong's is continuous. Drag to zoom, double-click to reset.`;
}

function setupProfileZoom() {
  const c = $('profile-plot');
  let start = null;
  const colAt = (ev) => {
    const g = S.profileGeom;
    if (!g) return null;
    const r = c.getBoundingClientRect();
    const x = (ev.clientX - r.left) * g.dpr;
    return Math.round(g.x0 + ((x - g.padL) / (g.W - g.padL - g.padR)) * (g.x1 - g.x0));
  };
  c.addEventListener('mousedown', (ev) => { start = colAt(ev); });
  c.addEventListener('mouseup', (ev) => {
    const end = colAt(ev);
    if (start !== null && end !== null && Math.abs(end - start) >= 4 && S.profileData) {
      const w = S.profileData.width;
      S.profileZoom = [Math.max(0, Math.min(start, end)), Math.min(w - 1, Math.max(start, end))];
      drawProfile();
    }
    start = null;
  });
  c.addEventListener('dblclick', () => { S.profileZoom = null; drawProfile(); });
}

// After a change, the inspected pixel and the profiled row follow the new state.
let followTimer = 0;
function scheduleFollowUps() {
  clearTimeout(followTimer);
  followTimer = setTimeout(() => {
    if (S.inspect && S.view.kind === 'image') inspectPixel(S.inspect.x, S.inspect.y);
    if (S.profileRow !== null && S.profileData) profileRow(S.profileRow);
  }, 300);
}

// ---------------------------------------------------------------------------------------
// Scenes, upload, export
// ---------------------------------------------------------------------------------------

function setDocument(origin, doc) {
  S.origin = origin;
  S.doc = normalise(doc || {});
  S.stash = {};
  S.inspect = null;
  S.inspectResult = null;
  S.profileData = null;
  S.profileZoom = null;
  $('inspect-out').textContent = 'Click a pixel of the image.';
  const sel = $('scene-select');
  if (![...sel.options].some((o) => o.value === origin)) sel.append(el('option', { value: origin }, origin));
  sel.value = origin;
  const h = S.doc.image?.height ?? keyDefault('image', 'height') ?? 600;
  for (const id of ['profile-row', 'profile-row-num']) $(id).max = h - 1;
  changed({ rebuild: true });
}

async function loadScene(origin) {
  try {
    const r = await apiJson('/api/scene?origin=' + encodeURIComponent(origin));
    setDocument(r.origin, r.scene);
    setStatus(`loaded ${r.origin}`);
  } catch (e) {
    setStatus(String(e.message || e), true);
  }
}

async function uploadFiles(files) {
  const out = {};
  for (const f of files) out[f.name] = await f.text();
  try {
    const r = await apiJson('/api/upload', { files: out });
    setDocument(r.origin, r.scene);
    setStatus(`uploaded ${r.origin}`);
  } catch (e) {
    setStatus(String(e.message || e), true);
  }
}

async function exportToml() {
  try {
    const text = await (await api('/api/export', stateBody())).text();
    const base = S.origin.split('/').pop().replace(/\.(toml|json)$/, '');
    const a = el('a', { href: URL.createObjectURL(new Blob([text], { type: 'text/plain' })), download: `${base}.toml` });
    document.body.append(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
    setStatus(`exported ${base}.toml`);
  } catch (e) {
    setStatus(String(e.message || e), true);
  }
}

// ---------------------------------------------------------------------------------------
// Start
// ---------------------------------------------------------------------------------------

function wireStage() {
  for (const b of document.querySelectorAll('#views button[data-view]')) b.addEventListener('click', () => setView(b.dataset.view));
  const methods = S.schema.methods || ['flat', 'gouraud', 'phong', 'fast-phong'];
  for (const id of ['diff-a', 'diff-b']) {
    const sel = $(id);
    for (const m of methods) sel.append(el('option', { value: m }, METHOD_NAMES[m] || m));
    sel.value = id === 'diff-a' ? S.view.a : S.view.b;
    sel.addEventListener('change', () => { S.view[id === 'diff-a' ? 'a' : 'b'] = sel.value; S.version++; requestRender(); saveHash(); });
  }
  const gain = $('diff-gain');
  gain.value = S.view.gain;
  $('diff-gain-out').textContent = S.view.gain;
  gain.addEventListener('input', () => {
    S.view.gain = Number(gain.value);
    $('diff-gain-out').textContent = gain.value;
    drawDiffScale();
    S.version++;
    requestRender();
    saveHash();
  });
  $('image').addEventListener('click', (ev) => {
    const p = pixelAt(ev);
    if (ev.shiftKey || ev.altKey) return profileRow(p.y);
    if (S.view.kind !== 'image') return setStatus('the inspector reads the image view: switch to Image');
    inspectPixel(p.x, p.y);
  });
  const row = $('profile-row');
  const num = $('profile-row-num');
  row.addEventListener('input', () => { num.value = row.value; profileRow(Number(row.value)); });
  num.addEventListener('change', () => profileRow(Number(num.value)));
  $('profile-go').addEventListener('click', () => profileRow(Number(row.value)));
  $('profile-channel').addEventListener('change', drawProfile);
  setupProfileZoom();
  drawProfile();
  window.addEventListener('resize', () => { fitCanvas(); drawOverlay(); drawProfile(); });
  $('scene-select').addEventListener('change', (e) => loadScene(e.target.value));
  $('upload').addEventListener('change', (e) => { if (e.target.files.length) uploadFiles([...e.target.files]); e.target.value = ''; });
  $('export').addEventListener('click', exportToml);
  $('copy-link').addEventListener('click', async () => {
    saveHash();
    try { await navigator.clipboard.writeText(location.href); setStatus('link copied'); } catch { setStatus('the link is the address bar\'s URL'); }
  });
}

async function init() {
  try {
    S.schema = await apiJson('/api/schema');
    for (const k of S.schema.keys) (S.keys[k.section] ||= []).push(k);
    S.scenes = await apiJson('/api/scenes');
  } catch (e) {
    setStatus('cannot reach the server: ' + (e.message || e), true);
    return;
  }
  const sel = $('scene-select');
  for (const s of S.scenes) sel.append(el('option', { value: s.origin }, s.name));
  const fromHash = readHash();
  if (fromHash?.view) {
    const v = fromHash.view;
    if (['image', 'methods', 'diff'].includes(v.kind)) S.view.kind = v.kind;
    if (v.a) S.view.a = v.a;
    if (v.b) S.view.b = v.b;
    if (isNum(v.gain)) S.view.gain = v.gain;
  }
  wireStage();
  if (fromHash) setDocument(fromHash.origin, fromHash.scene);
  else await loadScene(S.scenes[0]?.origin ?? 'default.toml');
  setView(S.view.kind);
}

// For tests and the console: the state and whether the image shows it.
window.illum = {
  get state() { return { origin: S.origin, scene: clone(S.doc), view: viewSpec() }; },
  get version() { return S.version; },
  settled() { return !S.inflight && S.drawn.version === S.version && S.drawn.scale === 1; },
  get error() { return S.lastError; },
  get inspected() { return clone(S.inspectResult); },
  get profiled() { return clone(S.profileData); },
  inspect: (x, y) => inspectPixel(x, y),
  profile: (row) => profileRow(row),
};

init();
