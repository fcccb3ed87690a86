// illum explorer, 4 of 5: rendering (latest wins), the difference map, the pixel inspector.
'use strict';

// ---------------------------------------------------------------------------------------
// Rendering: latest wins, progressive for the ray tracer
// ---------------------------------------------------------------------------------------

function viewSpec() {
  const v = { kind: S.view.kind };
  if (v.kind === 'diff') Object.assign(v, { a: S.view.a, b: S.view.b, gain: S.view.gain });
  return v;
}
const progressive = () => (S.doc.render?.renderer ?? 'raster') === 'raytrace';

function requestRender() {
  if (!S.inflight) sendRender();
}

async function sendRender() {
  const version = S.version;
  let scale = 1;
  if (progressive()) scale = S.drawn.version === version && S.drawn.scale > 1 ? S.drawn.scale / 2 : 8;
  if (S.drawn.version === version && S.drawn.scale === scale) return;
  const view = viewSpec();
  const body = stateBody({ view: { ...view, scale }, session: S.session, seq: ++S.seq });
  S.inflight = true;
  const t0 = performance.now();
  let superseded = false;
  try {
    const r = await fetch('/api/render', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
    if (r.status === 204) {
      // The server saw a newer request of this session: nothing to draw. (With one
      // request in flight this should not happen; if the state is still this one, ask
      // again, a few times at most.)
      superseded = (S.superseded = (S.superseded || 0) + 1) <= 3;
    } else if (!r.ok) {
      S.drawn = { ...S.drawn, version, scale: 1 };
      S.lastError = await r.text();
      setStatus(S.lastError, true);
    } else {
      const w = Number(r.headers.get('X-Width'));
      const h = Number(r.headers.get('X-Height'));
      const buf = new Uint8ClampedArray(await r.arrayBuffer());
      drawImage(buf, w, h, scale, view.kind);
      S.drawn = { version, scale, kind: view.kind, width: w * scale, height: h * scale };
      if (S.lastError) { S.lastError = null; setStatus(''); }
      showTiming(r.headers.get('X-Render-Ms'), performance.now() - t0, w, h, scale);
      if (view.kind === 'diff') showDiffStats(r.headers.get('X-Diff-Max'), r.headers.get('X-Diff-Mean'));
    }
  } catch (e) {
    S.drawn = { ...S.drawn, version, scale: 1 };
    setStatus(String(e.message || e), true);
  } finally {
    S.inflight = false;
  }
  // The newest state, or the next refinement of the same one; never a stale state.
  if (!superseded) S.superseded = 0;
  if (S.version !== version || superseded || (progressive() && scale > 1 && S.drawn.version === version)) sendRender();
  else markSettled();
}

function markSettled() {
  const c = $('image');
  c.dataset.version = String(S.drawn.version);
  c.dataset.scale = String(S.drawn.scale);
  c.dataset.kind = S.drawn.kind ?? '';
}

const scratch = document.createElement('canvas');
function drawImage(rgba, w, h, scale, kind) {
  const c = $('image');
  const W = w * scale;
  const H = h * scale;
  if (c.width !== W || c.height !== H) {
    c.width = W;
    c.height = H;
  }
  const ctx = c.getContext('2d', { willReadFrequently: true });
  const img = new ImageData(rgba, w, h);
  if (scale === 1) ctx.putImageData(img, 0, 0);
  else {
    scratch.width = w;
    scratch.height = h;
    scratch.getContext('2d').putImageData(img, 0, 0);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(scratch, 0, 0, W, H);
  }
  c.classList.toggle('coarse', scale > 1);
  fitCanvas();
  $('overlay').setAttribute('viewBox', `0 0 ${W} ${H}`);
  drawMethodLabels(kind, W);
  drawOverlay();
}

// The image as large as its box allows: whole-number magnification (pixels kept
// square and sharp) for a small image, scaled down to fit for a large one.
function fitCanvas() {
  const c = $('image');
  const box = $('image-box');
  const availW = box.clientWidth - 14;
  const availH = Math.max(200, window.innerHeight - 190);
  const s = Math.min(availW / c.width, availH / c.height);
  const k = s >= 2 ? Math.min(8, Math.floor(s)) : Math.min(1, s);
  c.style.width = `${Math.floor(c.width * k)}px`;
  c.style.height = `${Math.floor(c.height * k)}px`;
  c.classList.toggle('magnified', k >= 2);
}

function drawMethodLabels(kind, W) {
  const box = $('method-labels');
  box.replaceChildren();
  if (kind === 'diff') {
    box.append(el('span', { style: 'left:0' }, `|${METHOD_NAMES[S.view.a]} − ${METHOD_NAMES[S.view.b]}| · ${S.view.gain}`));
    return;
  }
  if (kind !== 'methods') return;
  const methods = S.schema.methods || ['flat', 'gouraud', 'phong', 'fast-phong'];
  const n = methods.length;
  const panel = (W - 4 * (n - 1)) / n;
  methods.forEach((m, i) => box.append(el('span', { style: `left:${(100 * i * (panel + 4)) / W}%` }, METHOD_NAMES[m] || m)));
}

// The frame rate while the state keeps changing (a drag): frames drawn over the last
// two seconds; the last rate stays shown once the image is idle.
function showTiming(serverMs, totalMs, w, h, scale) {
  const now = performance.now();
  S.frames.push(now);
  while (S.frames.length && now - S.frames[0] > 2000) S.frames.shift();
  if (S.frames.length >= 2) S.fps = ((S.frames.length - 1) * 1000) / (now - S.frames[0]);
  S.timing = { serverMs, totalMs, w, h, scale };
  updateTiming();
}
function updateTiming() {
  const t = S.timing;
  if (!t) return;
  const idle = !S.frames.length || performance.now() - S.frames[S.frames.length - 1] > 2000;
  const fps = S.fps ? `${S.fps.toFixed(1)} fps${idle ? ' (last drag)' : ''}` : '— fps';
  $('timing').textContent = `render ${t.serverMs ?? '?'} ms · round trip ${Math.round(t.totalMs)} ms · ${fps} · ${t.w}×${t.h}${t.scale > 1 ? ` · 1/${t.scale}, refining` : ''}`;
}
setInterval(updateTiming, 500);

// ---------------------------------------------------------------------------------------
// Difference map
// ---------------------------------------------------------------------------------------

function colourScale(t) {
  const stops = [[0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 1, 0], [1, 1, 1]];
  t = Math.min(1, Math.max(0, t)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(t));
  const f = t - i;
  return stops[i].map((a, c) => Math.round(255 * (a + (stops[i + 1][c] - a) * f)));
}
function drawDiffScale() {
  const c = $('diff-scale');
  const ctx = c.getContext('2d');
  const img = ctx.createImageData(c.width, c.height);
  for (let x = 0; x < c.width; x++) {
    const [r, g, b] = colourScale(x / (c.width - 1));
    for (let y = 0; y < c.height; y++) img.data.set([r, g, b, 255], 4 * (y * c.width + x));
  }
  ctx.putImageData(img, 0, 0);
  const ticks = $('diff-ticks');
  ticks.replaceChildren();
  const full = 255 / S.view.gain;
  for (let k = 0; k <= 4; k++) ticks.append(el('span', { style: `left:${k * 25}%` }, fmt(full * k / 4, 3)));
}
function showDiffStats(max, mean) {
  $('diff-stats').innerHTML = `|A − B| in 1/255: max <b id="diff-max">${esc(fmt(Number(max), 4))}</b> · mean <b id="diff-mean">${esc(fmt(Number(mean), 4))}</b> <span class="muted">(scale: 0 … ${esc(fmt(255 / S.view.gain, 3))} at gain ${S.view.gain})</span>`;
}

function setView(kind) {
  S.view.kind = kind;
  for (const b of document.querySelectorAll('#views button[data-view]')) b.classList.toggle('active', b.dataset.view === kind);
  $('diff-controls').hidden = kind !== 'diff';
  $('diff-legend').hidden = kind !== 'diff';
  if (kind === 'diff') drawDiffScale();
  if (kind !== 'image') { S.inspect = null; S.inspectResult = null; }
  S.version++;
  requestRender();
  saveHash();
  drawOverlay();
}

// ---------------------------------------------------------------------------------------
// Pixel inspector
// ---------------------------------------------------------------------------------------

// The frame's pixel under a mouse event (the display stage may have grown the image:
// halftone cells).
function pixelAt(ev) {
  const c = $('image');
  const r = c.getBoundingClientRect();
  const x = Math.floor(((ev.clientX - r.left) / r.width) * c.width);
  const y = Math.floor(((ev.clientY - r.top) / r.height) * c.height);
  const fw = S.doc.image?.width ?? keyDefault('image', 'width') ?? c.width;
  const g = Math.max(1, Math.round(c.width / fw));
  return { cx: x, cy: y, x: Math.floor(x / g), y: Math.floor(y / g), g };
}

async function inspectPixel(x, y) {
  S.inspect = { x, y };
  const version = S.version;
  try {
    const res = await apiJson('/api/inspect', stateBody({ x, y }));
    if (S.version !== version && S.inspect && (S.inspect.x !== x || S.inspect.y !== y)) return;
    S.inspectResult = res;
    showInspect(res);
  } catch (e) {
    $('inspect-out').textContent = String(e.message || e);
  }
  drawOverlay();
}

// The document's material of a named object (a mesh's parts are NAME/PART).
function materialOf(objectName) {
  const objs = S.doc.objects || [];
  const o = objs.find((x) => x.name === objectName)
    || objs.find((x) => x.name === undefined && x.primitive === objectName)
    || objs.find((x) => objectName && objectName.startsWith((x.name ?? '\u0000') + '/'));
  const name = o?.material ?? 'default';
  return S.doc.materials?.[name];
}

function canvasPixel(x, y) {
  const c = $('image');
  const g = Math.max(1, Math.round(c.width / (S.doc.image?.width ?? c.width)));
  const d = c.getContext('2d').getImageData(x * g, y * g, 1, 1).data;
  return [d[0], d[1], d[2]];
}

function showInspect(r) {
  const out = $('inspect-out');
  out.replaceChildren();
  const [px, py] = r.pixel || [S.inspect?.x, S.inspect?.y];
  const cv = S.drawn.kind === 'image' && S.drawn.scale === 1 ? canvasPixel(px, py) : null;
  const sw = (rgb) => el('span', { class: 'swatch', style: `background:rgb(${rgb.map((c) => Math.round(c)).join(',')})` });
  const head = el('div', {}, el('b', {}, `pixel (${px}, ${py})`), r.hit ? ` · ${r.object} · ${r.method}` : ' · no surface (background)');
  out.append(head);
  const tbl = el('table', {});
  const row = (label, math, value, cls = '') => el('tr', { class: cls }, el('th', {}, label), el('td', { html: math || '' }), el('td', { html: value }));
  const mm = (x) => M.math(x, false);
  // A formula, then its numbers on a second line (MathML does not wrap).
  const lines = (...rows) => rows.map((x) => `<div>${mm(x)}</div>`).join('');
  if (r.hit) {
    tbl.append(row('point', '', esc(fmt(r.point))), row('N, V', '', `N = ${esc(fmt(r.N))}<br>V = ${esc(fmt(r.V))}`));
    const a = r.ambient || {};
    tbl.append(row('ambient', mm(M.row(sym.ka, sym.Ia, M.mo('='), mval(a.ka), M.mo('·'), mval(a.Ia))), `<span class="num" id="insp-ambient">${esc(fmt(a.term))}</span>`));
    const spec = specularForm() === 'phong' ? 'V·R' : 'N·H';
    for (const l of r.lights || []) {
      const i = l.index + 1;
      tbl.append(el('tr', { class: 'light-head' }, el('th', { colspan: 3 }, `light ${i} · ${l.type}${l.d !== undefined && l.d !== null ? ` · d = ${fmt(l.d)}` : ''}`)));
      const src = S.doc.lights?.[l.index] || {};
      if (l.type === 'directional' || !isNum(l.d)) tbl.append(row('f(d)', mm(M.row(M.mi('f'), M.mo('='), M.mn('1'))) + '<div class="muted">at infinity</div>', esc(fmt(l.f_d))));
      else {
        const a = src.attenuation ?? keyDefault('lights', 'attenuation') ?? [1, 0, 0];
        const d = M.mn(fmt(l.d));
        const den = M.row(mval(a[0]), M.mo('+'), mval(a[1]), M.mo('·'), d, M.mo('+'), mval(a[2]), M.mo('·'), M.sup(d, M.mn('2')));
        const fr = M.frac(M.mn('1'), den);
        const clamp = src.attenuation_clamp ?? keyDefault('lights', 'attenuation_clamp') ?? true;
        tbl.append(row('f(d)', mm(M.row(M.mi('f'), M.paren(d), M.mo('='), clamp !== false ? M.row(M.mi('min'), M.paren(M.row(M.mn('1'), M.mo(','), fr))) : fr)) + `<div class="muted">a₀ a₁ a₂ = ${esc(a.map((x) => fmt(x)).join(', '))}</div>`, esc(fmt(l.f_d))));
      }
      if (l.spot) {
        const sp = l.spot;
        const cut = [];
        cut.push(sp.in_cone === false ? '<span class="cut">outside the cone: cut</span>' : '<span class="pass">in the cone</span>');
        cut.push(sp.in_flaps === false ? '<span class="cut">outside the flaps: cut</span>' : '<span class="pass">inside the flaps</span>');
        tbl.append(row('spot', mm(M.row(M.sup(M.mi('cos'), mval(sp.exponent)), M.mi('γ'), M.mo('='), M.sup(mval(sp.cos_gamma), mval(sp.exponent)))), `${esc(fmt(sp.factor))}<br>${cut.join('<br>')}`));
      }
      tbl.append(row('shadow', '', l.shadow === 1 || l.shadow === undefined ? '1 (lit)' : l.shadow === 0 ? '<span class="cut">0 (in shadow)</span>' : esc(fmt(l.shadow))));
      // k_d and k_s, or (as the server may give them) the products k_d I_l and k_s I_l.
      const NL = M.paren(M.row(M.mi('N'), M.mo('·'), M.mi('L')));
      const cosPhi = M.paren(M.mt(spec));
      const ns = l.ns ?? materialOf(r.object)?.ns ?? keyDefault('materials', 'ns');
      const nsM = isNum(ns) ? M.mn(fmt(ns)) : sym.ns;
      const power = isNum(l.cos_phi_ns) ? l.cos_phi_ns : isNum(l.cos_phi) && isNum(ns) ? Math.pow(Math.max(0, l.cos_phi), ns) : null;
      const powerM = M.row(M.sup(cosPhi, sym.ns), M.mo('='), M.sup(mval(l.cos_phi), nsM), power !== null ? M.row(M.mo('='), mval(power)) : '');
      if (l.kd_Il !== undefined) {
        // The server's diffuse and specular include f(d), the spot factor and the shadow.
        const scale = M.row(M.mi('f'), M.mo('·'), l.spot ? M.row(M.mi('spot'), M.mo('·')) : '', M.mi('shadow'), M.mo('·'));
        const scaleV = M.row(mval(l.f_d), M.mo('·'), l.spot ? M.row(mval(l.spot.factor), M.mo('·')) : '', mval(l.shadow ?? 1), M.mo('·'));
        tbl.append(row('diffuse', lines(M.row(scale, sym.kd, sym.Il, NL), M.row(M.mo('='), scaleV, mval(l.kd_Il), M.mo('·'), mval(l.n_dot_l))), esc(fmt(l.diffuse))));
        const w = l.fresnel;
        const wM = w ? M.row(M.frac(M.row(M.mi('w'), M.paren(M.mi('θ'))), M.row(M.mi('w'), M.paren(M.mn('0')))), M.mo('·')) : '';
        tbl.append(row('specular', lines(M.row(scale, wM, sym.ks, sym.Il, M.sup(cosPhi, sym.ns)), powerM) + `<div class="muted">k_s I_l = ${esc(fmt(l.ks_Il))}</div>`, esc(fmt(l.specular))));
        if (w) tbl.append(row('w(θ)', lines(M.row(M.mi('cos'), M.mi('θ'), M.mo('='), M.mt(spec === 'N·H' ? 'L·H' : 'N·L'), M.mo('='), mval(w.cos_theta)), M.row(M.frac(M.row(M.mi('w'), M.paren(M.mi('θ'))), M.row(M.mi('w'), M.paren(M.mn('0')))), M.mo('='), M.frac(mval(w.w_theta), mval(w.w_0)))), `<span id="insp-fresnel-${l.index}">${esc(fmt(w.weight))}</span>`));
      } else {
        tbl.append(row('diffuse', lines(M.row(sym.kd, NL), M.row(M.mo('='), mval(l.kd), M.mo('·'), mval(l.n_dot_l))), esc(fmt(l.diffuse))));
        tbl.append(row('specular', lines(M.row(sym.ks, M.sup(cosPhi, sym.ns)), powerM) + `<div class="muted">k_s = ${esc(fmt(l.ks))}</div>`, esc(fmt(l.specular))));
      }
      const lightTerm = M.row(M.mi('f'), M.mo('·'), M.mi('spot'), M.mo('·'), M.mi('shadow'), M.mo('·'), sym.Il, M.brack(M.mi('diff'), M.mo('+'), M.mi('spec')));
      tbl.append(row(`term ${i}`, mm(l.kd_Il !== undefined ? M.row(M.mi('diffuse'), M.mo('+'), M.mi('specular')) : lightTerm) + `<div class="muted">I_l = ${esc(fmt(l.Il))}</div>`, `<span class="num light-term" data-light="${l.index}">${esc(fmt(l.term))}</span>`, 'light-total'));
    }
    tbl.append(row('sum I', mm(M.row(sym.I, M.mo('='), sym.ka, sym.Ia, M.mo('+'), M.mo('∑'), M.mt('terms'))), `<span class="num" id="insp-sum">${esc(fmt(r.sum, 4))}</span>`, 'total'));
  }
  const disp = r.displayed || [];
  tbl.append(row('rendered', '<span class="muted">linear, before the display stage</span>', `<span id="insp-rendered">${esc(fmt(r.rendered, 4))}</span>`));
  tbl.append(row('displayed', '<span class="muted">0..255, after the display stage</span>', `${sw(disp).outerHTML}<span id="insp-displayed">${esc(disp.join(', '))}</span>`));
  if (cv) {
    const same = cv.every((c, i) => c === disp[i]);
    tbl.append(row('canvas', '<span class="muted">the pixel on this page</span>', `<span id="insp-canvas">${cv.join(', ')}</span> <span class="${same ? 'pass' : 'cut'}">${same ? '= displayed' : '≠ displayed'}</span>`));
  }
  out.append(tbl);
}

const VEC_COLOURS = { N: '#ffffff', V: '#5ee0ff', L: '#ffd84d', R: '#ff6bd6', H: '#7ee787' };
function drawOverlay() {
  const svg = $('overlay');
  const c = $('image');
  const k = c.width / (c.getBoundingClientRect().width || c.width);
  const parts = [];
  parts.push('<defs>' + Object.entries(VEC_COLOURS).map(([n, col]) => `<marker id="ah-${n}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="5" markerHeight="5" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="${col}"/></marker>`).join('') + '</defs>');
  const r = S.inspectResult;
  if (S.view.kind === 'image' && r) {
    const g = Math.max(1, Math.round(c.width / (S.doc.image?.width ?? c.width)));
    const P = (p) => [(p[0] + 0.0) * g, (p[1] + 0.0) * g];
    const sw = 2.2 * k;
    const arrow = (from, to, name, label) => {
      const [x0, y0] = P(from);
      const [x1, y1] = P(to);
      parts.push(`<line x1="${x0}" y1="${y0}" x2="${x1}" y2="${y1}" stroke="#000" stroke-opacity=".6" stroke-width="${sw + 2 * k}"/>`);
      parts.push(`<line x1="${x0}" y1="${y0}" x2="${x1}" y2="${y1}" stroke="${VEC_COLOURS[name]}" stroke-width="${sw}" marker-end="url(#ah-${name})"/>`);
      const dx = x1 - x0, dy = y1 - y0, len = Math.hypot(dx, dy) || 1;
      parts.push(`<text x="${x1 + (dx / len) * 10 * k}" y="${y1 + (dy / len) * 10 * k + 4 * k}" fill="${VEC_COLOURS[name]}" text-anchor="middle" style="font-size:${13 * k}px;stroke-width:${3 * k}px">${esc(label)}</text>`);
    };
    if (r.hit && r.screen) {
      const s = r.screen;
      const p = s.point;
      if (s.N) arrow(p, s.N, 'N', 'N');
      if (s.V) arrow(p, s.V, 'V', 'V');
      (s.lights || []).forEach((l, i) => {
        const n = (s.lights.length > 1) ? String(i + 1) : '';
        if (l.L) arrow(p, l.L, 'L', 'L' + n);
        if (l.R) arrow(p, l.R, 'R', 'R' + n);
        if (l.H) arrow(p, l.H, 'H', 'H' + n);
      });
      const [x, y] = P(p);
      parts.push(`<circle cx="${x}" cy="${y}" r="${3.5 * k}" fill="none" stroke="#fff" stroke-width="${1.5 * k}"/>`);
    } else if (r.pixel) {
      const [x, y] = P(r.pixel);
      parts.push(`<circle cx="${x + 0.5 * g}" cy="${y + 0.5 * g}" r="${5 * k}" fill="none" stroke="#fff" stroke-dasharray="${3 * k}" stroke-width="${1.5 * k}"/>`);
    }
  }
  if (S.view.kind === 'image' && S.profileRow !== null) {
    const g = Math.max(1, Math.round(c.width / (S.doc.image?.width ?? c.width)));
    const y = (S.profileRow + 0.5) * g;
    parts.push(`<line x1="0" x2="${c.width}" y1="${y}" y2="${y}" stroke="#ffa657" stroke-opacity=".8" stroke-dasharray="${6 * k} ${4 * k}" stroke-width="${1.2 * k}"/>`);
    parts.push(`<text x="${6 * k}" y="${y - 5 * k}" fill="#ffa657" style="font-size:${12 * k}px;stroke-width:${3 * k}px">row ${S.profileRow}</text>`);
  }
  svg.innerHTML = parts.join('');
}
