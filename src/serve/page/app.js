// illum explorer: edits a scene document (the scene file's keys as JSON), renders it
// through the server's API (docs/explorer-api.md), and shows the lecture's terms.
// Plain script, no framework: the controls are generated from GET /api/schema.
'use strict';

// ---------------------------------------------------------------------------------------
// State
// ---------------------------------------------------------------------------------------

const S = {
  schema: null,          // GET /api/schema
  keys: {},              // section -> [KEY]
  scenes: [],            // GET /api/scenes
  origin: 'default.toml',
  doc: {},               // the scene document
  version: 0,            // bumped on every change of doc or view
  view: { kind: 'image', a: 'phong', b: 'gouraud', gain: 8 },
  session: randomId(),
  seq: 0,
  inflight: false,
  drawn: { version: -1, scale: 0, kind: null, width: 0, height: 0 },
  lastError: null,
  frames: [],            // completion times, for the fps
  stash: {},             // keys hidden by a choice (light type, primitive), to restore
  inspect: null,         // {x, y} of the inspected pixel
  inspectResult: null,
  profileRow: null,
  profileData: null,
  profileZoom: null,     // [x0, x1] or null
  open: new Set(['sec:ambient', 'sec:lights', 'sec:materials', 'sec:render', 'sec:display']),
};

// Lecture order of the sections, and their headings.
const SECTIONS = [
  ['ambient', 'Ambient light'],
  ['lights', 'Light sources'],
  ['materials', 'Surfaces: materials'],
  ['render', 'Polygon-rendering methods'],
  ['camera', 'Viewer: camera'],
  ['objects', 'Objects'],
  ['display', 'Displaying light intensities'],
  ['trace', 'Transparency: the ray tracer'],
  ['image', 'Image'],
  ['spectral', 'Spectral colour'],
];

// Sub-groups inside an item, by the lecture's sections. A key not named here (a new key)
// goes to the last group, so it still appears.
const SUBGROUPS = {
  lights: [
    ['Source', ['type', 'position', 'direction', 'target', 'intensity', 'spectrum']],
    ['Attenuation f(d)', ['attenuation', 'attenuation_clamp']],
    ['Warn spotlight', ['exponent', 'cone', 'flaps']],
    ['Shadows', ['shadows', 'shadow_map_size', 'shadow_bias', 'shadow_slope_bias', 'pcf']],
  ],
  materials: [
    ['Reflection', ['ka', 'kd', 'ks', 'colour', 'specular_colour', 'ns', 'illum', 'spectrum', 'specular_spectrum']],
    ['Transparency and mirrors', ['kt', 'eta', 'kr', 'tf', 'fresnel', 'roughness', 'emission']],
  ],
  objects: [
    ['Shape', ['name', 'primitive', 'mesh', 'material']],
    ['Transform', ['translate', 'rotate', 'scale']],
    ['Primitive parameters', ['segments', 'rings', 'subdivisions', 'capped', 'major', 'minor', 'sides', 'level']],
    ['Rendering', ['normals', 'weld', 'shading', 'back_faces', 'cast_shadows', 'receive_shadows']],
  ],
  display: [
    ['Transfer curve', ['transfer', 'gamma', 'levels', 'i0']],
    ['Halftone and dither', ['method', 'pattern', 'bayer', 'serpentine', 'output_levels', 'grey']],
  ],
};
const OTHER = 'More';

// What a new light of each type starts with, and what a type change fills in when
// missing (the schema has no default for a required key).
const LIGHT_TEMPLATES = {
  point: { type: 'point', position: [2, 4, 3], intensity: 0.8 },
  directional: { type: 'directional', direction: [-1, -1, -1], intensity: 0.5 },
  spot: { type: 'spot', position: [0, 5, 2], target: [0, 0, 0], intensity: 1, exponent: 10, cone: 30 },
};
const FILL = { gamma: 2.2, levels: 8, i0: 0.01 };
// Structured editors for tables the schema gives no fields for.
const TABLE_FIELDS = {
  flaps: ['x', 'y', 'z'].map((n) => ({ name: n, symbol: n, kind: { type: 'vector', len: 2, min: null, max: null }, default: null, doc: `no light outside this ${n} range of the light's frame` })),
};
const METHOD_NAMES = { flat: 'flat', gouraud: 'Gouraud', phong: 'Phong', 'fast-phong': 'fast Phong' };

const $ = (id) => document.getElementById(id);
function randomId() {
  const a = new Uint8Array(8);
  crypto.getRandomValues(a);
  return Array.from(a, (b) => b.toString(16).padStart(2, '0')).join('');
}
function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (k === 'html') e.innerHTML = v;
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined && c !== false) e.append(c);
  return e;
}
const clone = (v) => (v === undefined ? undefined : JSON.parse(JSON.stringify(v)));
const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
function round(v, digits = 4) {
  if (!isNum(v)) return v;
  if (v === 0) return 0;
  return +v.toPrecision(digits);
}
function fmt(v, digits = 3) {
  if (v === null || v === undefined) return '—';
  if (typeof v === 'boolean') return v ? 'true' : 'false';
  if (Array.isArray(v)) {
    if (v.length === 3 && v.every((x) => x === v[0])) return fmt(v[0], digits);
    return '(' + v.map((x) => fmt(x, digits)).join(', ') + ')';
  }
  if (!isNum(v)) return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e4 || a < 1e-3) return v.toExponential(2);
  return String(+v.toFixed(Math.max(0, digits - Math.max(0, Math.floor(Math.log10(a))))));
}

// ---------------------------------------------------------------------------------------
// The API
// ---------------------------------------------------------------------------------------

async function api(path, body) {
  const opts = body === undefined ? {} : { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) };
  const r = await fetch(path, opts);
  if (!r.ok) throw new Error((await r.text()) || `${r.status} ${r.statusText}`);
  return r;
}
const apiJson = async (path, body) => (await api(path, body)).json();
const stateBody = (extra = {}) => ({ origin: S.origin, scene: S.doc, ...extra });

function setStatus(text, error = false) {
  const s = $('status');
  s.textContent = text;
  s.classList.toggle('error', error);
  s.title = text;
}

// ---------------------------------------------------------------------------------------
// The document: tables, keys, defaults, visibility
// ---------------------------------------------------------------------------------------

// A table path: ['ambient'], ['lights', 0], ['materials', 'gold'], ['objects', 2].
function getTable(path, create = false) {
  let t = S.doc;
  for (let i = 0; i < path.length; i++) {
    const p = path[i];
    if (t[p] === undefined || t[p] === null) {
      if (!create) return undefined;
      t[p] = {};
    }
    t = t[p];
  }
  return t;
}
function getValue(path, name) {
  const t = getTable(path);
  return t ? t[name] : undefined;
}
function removeValue(path, name) {
  const t = getTable(path);
  if (!t) return;
  delete t[name];
  if (path.length === 1 && Object.keys(t).length === 0) delete S.doc[path[0]];
  changed();
}
const sectionOf = (path) => path[0];
const keysOf = (section) => S.keys[section] || [];

// The values that decide `applies`: the item's choice keys (a light's type, an object's
// primitive, the display's transfer and method), "mesh" for a mesh object.
function appliesValues(path) {
  const section = sectionOf(path);
  const t = getTable(path) || {};
  const vals = new Set();
  for (const k of keysOf(section)) {
    if (k.kind.type !== 'choice') continue;
    const v = t[k.name] ?? k.default;
    if (v !== null && v !== undefined) vals.add(v);
  }
  if (section === 'objects' && t.mesh !== undefined) vals.add('mesh');
  return vals;
}
// Spectra mean something only in a spectral scene (one with a [spectral] table).
const SPECTRAL_ONLY = new Set(['spectrum', 'specular_spectrum']);
function visible(key, path) {
  if (SPECTRAL_ONLY.has(key.name) && key.section !== 'spectral' && !S.doc.spectral) return false;
  if (!key.applies) return true;
  const vals = appliesValues(path);
  return key.applies.some((a) => vals.has(a));
}
// A key name may have one entry per group of primitives (subdivisions: icosphere, plane).
const nameVisible = (section, name, path) => keysOf(section).some((k) => k.name === name && visible(k, path));

// A choice changed (light type, primitive, transfer, method): keys that no longer apply
// leave the document (kept aside to come back), keys that apply again return, and a
// required key without a default is filled in.
function choiceChanged(path) {
  const section = sectionOf(path);
  const t = getTable(path, true);
  const id = JSON.stringify(path);
  const stash = (S.stash[id] ||= {});
  const names = new Set(keysOf(section).filter((k) => k.applies).map((k) => k.name));
  for (const name of names) {
    if (nameVisible(section, name, path)) {
      if (!(name in t) && name in stash) {
        t[name] = stash[name];
        delete stash[name];
      }
    } else if (name in t) {
      stash[name] = t[name];
      delete t[name];
    }
  }
  if (section === 'lights') {
    const tpl = LIGHT_TEMPLATES[t.type] || {};
    const needsPos = keysOf('lights').some((k) => k.name === 'position' && visible(k, path));
    if (needsPos && t.position === undefined) t.position = clone(tpl.position || [0, 4, 2]);
    const dirKey = keysOf('lights').find((k) => k.name === 'direction');
    if (dirKey && visible(dirKey, path) && t.direction === undefined && t.target === undefined) {
      t.direction = clone(tpl.direction || [0, -1, 0]);
    }
  }
  for (const k of keysOf(section)) {
    if (k.applies && visible(k, path) && !(k.name in t) && (k.example !== undefined || FILL[k.name] !== undefined) && k.default === null) {
      t[k.name] = clone(k.example ?? FILL[k.name]);
    }
  }
}

// A material is in form 2 (scalar k with S_d, S_s) or spectral when it has a colour or
// a spectrum; then k_a, k_d, k_s are single numbers.
function materialScalar(name) {
  const m = S.doc.materials?.[name] || {};
  return ['colour', 'color', 'specular_colour', 'specular_color', 'spectrum', 'specular_spectrum'].some((k) => k in m);
}
const vec3 = (v) => (Array.isArray(v) ? v.slice(0, 3) : [v, v, v]);
const maxOf = (v) => Math.max(...vec3(v));
function toForm2(m) {
  const kd = vec3(m.kd ?? 0.8);
  const kdS = maxOf(kd) || 1;
  const sd = kd.map((c) => round(c / kdS));
  const out = { ...m };
  out.kd = round(kdS);
  if (m.ka !== undefined) {
    const ka = vec3(m.ka);
    const ratios = ka.map((c, i) => (sd[i] > 0 ? c / sd[i] : null)).filter((r) => r !== null);
    out.ka = round(ratios.length ? ratios.reduce((a, b) => a + b, 0) / ratios.length : maxOf(ka));
  }
  const ks = vec3(m.ks ?? 0);
  const ksS = maxOf(ks);
  out.ks = round(ksS);
  out.colour = sd;
  out.specular_colour = ksS > 0 ? ks.map((c) => round(c / ksS)) : [1, 1, 1];
  return out;
}
function toForm1(m) {
  const sd = vec3(m.colour ?? m.color ?? 1);
  const ss = vec3(m.specular_colour ?? m.specular_color ?? 1);
  const out = { ...m };
  for (const k of ['colour', 'color', 'specular_colour', 'specular_color']) delete out[k];
  const mul = (k, s) => vec3(k).map((c, i) => round(c * s[i]));
  out.kd = mul(m.kd ?? 0.8, sd);
  if (m.ka !== undefined) out.ka = mul(m.ka, sd);
  if (m.ks !== undefined) out.ks = mul(m.ks, ss);
  return out;
}

// The document as loaded: `color` spelt as the schema spells it.
function normalise(doc) {
  const names = new Set(keysOf('materials').map((k) => k.name));
  for (const m of Object.values(doc.materials || {})) {
    for (const [us, uk] of [['color', 'colour'], ['specular_color', 'specular_colour']]) {
      if (us in m && !names.has(us) && names.has(uk)) {
        m[uk] = m[us];
        delete m[us];
      }
    }
  }
  return doc;
}

// Every change of the document or of the view comes through here.
let hashTimer = 0;
function changed({ rebuild = false } = {}) {
  S.version++;
  if (rebuild) buildControls();
  updateEquations();
  requestRender();
  clearTimeout(hashTimer);
  hashTimer = setTimeout(saveHash, 250);
  scheduleFollowUps();
}

// ---------------------------------------------------------------------------------------
// The URL: '#' + base64url of {origin, scene, view}
// ---------------------------------------------------------------------------------------

function b64urlEncode(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}
function b64urlDecode(s) {
  const bin = atob(s.replace(/-/g, '+').replace(/_/g, '/'));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}
function saveHash() {
  const v = { kind: S.view.kind, a: S.view.a, b: S.view.b, gain: S.view.gain };
  const h = '#' + b64urlEncode(JSON.stringify({ origin: S.origin, scene: S.doc, view: v }));
  history.replaceState(null, '', h);
}
function readHash() {
  if (location.hash.length < 2) return null;
  try {
    const st = JSON.parse(b64urlDecode(location.hash.slice(1)));
    if (st && typeof st.origin === 'string' && st.scene && typeof st.scene === 'object') return st;
  } catch (e) {
    console.warn('ignoring a malformed #state', e);
  }
  return null;
}

// ---------------------------------------------------------------------------------------
// Controls generated from the schema
// ---------------------------------------------------------------------------------------

function buildControls() {
  const groups = $('groups');
  const scroll = $('controls').scrollTop;
  groups.replaceChildren();
  S.eqs = [];
  const known = new Set(SECTIONS.map((s) => s[0]));
  const sections = [...SECTIONS, ...Object.keys(S.keys).filter((s) => !known.has(s)).map((s) => [s, s])];
  for (const [section, title] of sections) {
    if (!S.keys[section]) continue;
    let body;
    if (section === 'lights') body = buildLights();
    else if (section === 'materials') body = buildMaterials();
    else if (section === 'objects') body = buildObjects();
    else body = buildTableBody(section, [section]);
    groups.append(details('sec:' + section, el('span', {}, title), body, sectionBadge(section)));
  }
  updateEquations();
  $('controls').scrollTop = scroll;
}

function sectionBadge(section) {
  if (section === 'lights') return el('span', { class: 'muted' }, String((S.doc.lights || []).length));
  if (section === 'materials') return el('span', { class: 'muted' }, String(Object.keys(S.doc.materials || {}).length));
  if (section === 'objects') return el('span', { class: 'muted' }, String((S.doc.objects || []).length));
  return null;
}

function details(id, summary, body, extra = null, cls = 'group') {
  const d = el('details', { class: cls, 'data-id': id }, el('summary', {}, summary, extra ? el('span', { class: 'sum-extra' }, extra) : null), el('div', { class: 'body' }, body));
  if (S.open.has(id)) d.open = true;
  d.addEventListener('toggle', () => (d.open ? S.open.add(id) : S.open.delete(id)));
  return d;
}

// An equation block whose MathML is recomputed after every change.
function equationBlock(fn) {
  const e = el('div', { class: 'equation' });
  S.eqs.push({ e, fn });
  return e;
}
function updateEquations() {
  $('equation-main').innerHTML = mainEquation();
  for (const { e, fn } of S.eqs || []) {
    try {
      e.innerHTML = fn() || '';
    } catch (err) {
      e.textContent = '';
      console.warn(err);
    }
  }
}

// The rows of one table (a section's, a light's, a material's, an object's), in
// sub-groups where the section has them.
function buildTableBody(section, path, skip = []) {
  const body = [];
  if (section === 'spectral' && !S.doc.spectral) body.push(el('div', { class: 'note' }, 'An RGB scene: giving a key here adds [spectral], making the scene spectral (the lecture\'s third colour form; intensities become luminances).'));
  const eq = SECTION_EQUATIONS[section];
  if (eq) body.push(equationBlock(() => eq(path)));
  const keys = keysOf(section).filter((k) => !skip.includes(k.name) && visible(k, path));
  const sub = SUBGROUPS[section];
  if (!sub) {
    for (const k of keys) body.push(makeRow(k, path));
    return body;
  }
  const placed = new Set();
  const groups = [...sub.map(([t, names]) => [t, keys.filter((k) => names.includes(k.group ?? k.name) || k.group === t)]), [OTHER, []]];
  for (const [, list] of groups) list.forEach((k) => placed.add(k.name));
  groups[groups.length - 1][1] = keys.filter((k) => !placed.has(k.name));
  for (const [title, list] of groups) {
    if (!list.length) continue;
    const subEq = SUBGROUP_EQUATIONS[section + ':' + title];
    body.push(el('div', { class: 'subhead' }, title));
    if (subEq) body.push(equationBlock(() => subEq(path)));
    for (const k of list) body.push(makeRow(k, path));
  }
  return body;
}

function buildLights() {
  const lights = S.doc.lights || [];
  const out = [equationBlock(lightsEquation)];
  lights.forEach((l, i) => {
    const path = ['lights', i];
    const remove = el('button', { title: 'remove this light', onclick: (e) => { e.preventDefault(); removeLight(i); } }, '✕');
    out.push(details(`light:${i}`, el('span', {}, `Light ${i + 1}`, el('span', { class: 'muted' }, ` · ${l.type ?? '?'}`)), buildTableBody('lights', path), remove, 'group item'));
  });
  const typeKey = keysOf('lights').find((k) => k.name === 'type');
  const types = typeKey?.kind.options || Object.keys(LIGHT_TEMPLATES);
  const sel = el('select', { id: 'add-light-type' }, types.map((t) => el('option', { value: t }, t)));
  const max = S.schema.limits?.max_lights ?? 16;
  out.push(el('div', { class: 'add-bar' }, el('button', { id: 'add-light', disabled: lights.length >= max, onclick: () => addLight(sel.value) }, '+ light'), sel));
  return out;
}
function addLight(type) {
  (S.doc.lights ||= []).push(clone(LIGHT_TEMPLATES[type] || { type }));
  const i = S.doc.lights.length - 1;
  choiceChanged(['lights', i]);
  S.open.add(`light:${i}`);
  changed({ rebuild: true });
}
function removeLight(i) {
  S.doc.lights.splice(i, 1);
  S.stash = {};
  changed({ rebuild: true });
}

function buildMaterials() {
  const mats = S.doc.materials || {};
  const out = [];
  for (const name of Object.keys(mats)) {
    const path = ['materials', name];
    const scalar = materialScalar(name);
    const form = el('div', { class: 'form-switch' },
      el('button', { class: scalar ? '' : 'active', title: 'per-channel vectors (k_aR, k_aG, k_aB) …', onclick: () => { mats[name] = toForm1(mats[name]); changed({ rebuild: true }); } }, 'form 1: k vectors'),
      el('button', { class: scalar ? 'active' : '', title: 'scalar k with the surface colours S_d, S_s', onclick: () => { if (!scalar) { mats[name] = toForm2(mats[name]); changed({ rebuild: true }); } } }, 'form 2: k · S_d, S_s'));
    const used = (S.doc.objects || []).filter((o) => o.material === name).length;
    const remove = el('button', { title: `remove this material (${used} object${used === 1 ? '' : 's'} use it)`, onclick: (e) => { e.preventDefault(); removeMaterial(name); } }, '✕');
    const body = [form, ...buildTableBody('materials', path, scalar ? [] : ['colour', 'specular_colour'])];
    out.push(details(`mat:${name}`, el('span', {}, name, el('span', { class: 'muted' }, used ? ` · ${used} object${used === 1 ? '' : 's'}` : '')), body, remove, 'group item'));
  }
  const input = el('input', { type: 'text', id: 'add-material-name', placeholder: 'name', size: 10 });
  out.push(el('div', { class: 'add-bar' }, el('button', { id: 'add-material', onclick: () => addMaterial(input.value.trim()) }, '+ material'), input));
  return out;
}
function addMaterial(name) {
  const mats = (S.doc.materials ||= {});
  if (!name) {
    let i = 1;
    while (mats[`material${i}`]) i++;
    name = `material${i}`;
  }
  if (mats[name]) return setStatus(`a material called ${name} exists`, true);
  mats[name] = { kd: [0.6, 0.6, 0.6], ks: 0.4, ns: 32 };
  S.open.add(`mat:${name}`);
  changed({ rebuild: true });
}
function removeMaterial(name) {
  delete S.doc.materials[name];
  for (const o of S.doc.objects || []) if (o.material === name) delete o.material;
  if (!Object.keys(S.doc.materials).length) delete S.doc.materials;
  changed({ rebuild: true });
}

function buildObjects() {
  const objs = S.doc.objects || [];
  const out = [];
  objs.forEach((o, i) => {
    const path = ['objects', i];
    const remove = el('button', { title: 'remove this object', onclick: (e) => { e.preventDefault(); removeObject(i); } }, '✕');
    const what = o.primitive ?? (o.mesh ? o.mesh.split('/').pop() : '?');
    out.push(details(`obj:${i}`, el('span', {}, o.name ?? `object ${i + 1}`, el('span', { class: 'muted' }, ` · ${what}`)), buildTableBody('objects', path), remove, 'group item'));
  });
  const primKey = keysOf('objects').find((k) => k.name === 'primitive');
  const sel = el('select', { id: 'add-object-primitive' }, (primKey?.kind.options || ['sphere']).map((p) => el('option', { value: p }, p)));
  const max = S.schema.limits?.max_objects ?? 64;
  out.push(el('div', { class: 'add-bar' }, el('button', { id: 'add-object', disabled: objs.length >= max, onclick: () => addObject(sel.value) }, '+ object'), sel));
  return out;
}
function addObject(primitive) {
  const objs = (S.doc.objects ||= []);
  const mats = Object.keys(S.doc.materials || {});
  const o = { name: `${primitive}${objs.length + 1}`, primitive, translate: [0, 0.5, 0], scale: 0.5 };
  if (mats.length) o.material = mats[0];
  objs.push(o);
  S.open.add(`obj:${objs.length - 1}`);
  changed({ rebuild: true });
}
function removeObject(i) {
  S.doc.objects.splice(i, 1);
  S.stash = {};
  changed({ rebuild: true });
}

// One key: label (name, symbol, unit; the doc as tooltip), its editor, a reset button.
function makeRow(key, path) {
  const value = getValue(path, key.name);
  const unset = value === undefined;
  const shown = unset ? displayDefault(key, path) : value;
  const row = el('div', { class: 'row' + (unset ? ' unset' : ''), 'data-key': `${path.join('.')}.${key.name}`, 'data-name': key.name });
  const tip = [key.doc, key.unit ? `unit: ${key.unit}` : '', `default: ${key.default === null ? 'none / depends on other keys' : JSON.stringify(key.default)}`].filter(Boolean).join('\n');
  const unit = key.unit && key.unit !== key.name ? key.unit : '';
  const label = el('label', { title: tip }, key.name, key.symbol ? el('span', { class: 'sym' }, key.symbol) : null, unit ? el('span', { class: 'unit' }, unit) : null);
  // write(undefined) removes the key.
  const write = (v, structural = false) => {
    if (v === undefined) {
      const t = getTable(path);
      if (t) delete t[key.name];
      row.classList.add('unset');
    } else {
      getTable(path, true)[key.name] = v;
      row.classList.remove('unset');
    }
    if (structural || key.kind.type === 'choice' || ['primitive', 'mesh', 'name'].includes(key.name)) {
      choiceChanged(path);
      changed({ rebuild: true });
    } else changed();
  };
  const reset = el('button', { class: 'reset', title: 'reset: remove the key (its default applies)', onclick: () => {
    removeValue(path, key.name);
    if (key.kind.type === 'choice') choiceChanged(path);
    buildControls();
  } }, '↺');
  row.append(label, el('div', { class: 'ctl' }, editorFor(key, path, shown, write, unset)), reset);
  return row;
}

// What a key shows while absent: its default, or (default depends on other keys) the
// value it takes from them where the page can tell.
function displayDefault(key, path) {
  if (key.default !== null && key.default !== undefined) return clone(key.default);
  const t = getTable(path) || {};
  if (sectionOf(path) === 'materials' && key.name === 'ka' && t.kd !== undefined) return clone(t.kd);
  return null;
}

function editorFor(key, path, value, write, unset) {
  const kind = key.kind || { type: 'text' };
  switch (kind.type) {
    case 'number': return numberEditor(kind, value, key.default, write);
    case 'vector': return vectorEditor(key, value, write);
    case 'colour': return colourEditor(key, path, value, write);
    case 'bool': return el('input', { type: 'checkbox', checked: !!value, onchange: (e) => write(e.target.checked) });
    case 'choice': return choiceEditor(key, value, write, unset);
    case 'table': return tableEditor(key, value, write);
    case 'text':
      if (sectionOf(path) === 'objects' && key.name === 'material') return materialSelect(value, write, unset);
      return anyEditor(value, write);
    default: return anyEditor(value, write);
  }
}

// A slider's range: the key's own where finite, else a soft one around the value. A
// key bounded below only (coefficients, exponents) gets a cubic slider, fine near 0.
function sliderRange(kind, def, value) {
  let lo = kind.min ?? null;
  let hi = kind.max ?? null;
  const ref = Math.max(Math.abs(isNum(def) ? def : 0), Math.abs(isNum(value) ? value : 0), 1);
  let curve = 1;
  if (Array.isArray(kind.slider)) [lo, hi] = kind.slider;
  else if (lo === null && hi === null) { lo = -Math.max(10, 3 * ref); hi = -lo; }
  else if (hi === null) { hi = lo + Math.max(4 * ref, 2); curve = lo === 0 ? 3 : 1; }
  else if (lo === null) lo = hi - Math.max(4 * ref, 2);
  if (hi - lo > 1e4) curve = 3;
  // A small value in a range from 0 (a black level I_0 of 0.01 in (0, 1)): cubic too.
  const small = isNum(value) && value > 0 ? value : isNum(def) && def > 0 ? def : null;
  if (lo === 0 && small !== null && small < 0.05 * (hi - lo)) curve = 3;
  return { lo, hi, curve };
}
function numberEditor(kind, value, def, write, compact = false) {
  const v = isNum(value) ? value : isNum(def) ? def : kind.min ?? 0;
  let r = sliderRange(kind, def, v);
  const N = 1000;
  const toT = (x) => Math.round(N * Math.pow(Math.min(1, Math.max(0, (x - r.lo) / (r.hi - r.lo))), 1 / r.curve));
  const fromT = (t) => {
    let x = r.lo + (r.hi - r.lo) * Math.pow(t / N, r.curve);
    x = kind.integer ? Math.round(x) : round(x, 3);
    // An open bound (a cone's 0, I_0's 0 and 1) is approached, never reached.
    const eps = kind.integer ? 1 : round((r.hi - r.lo) / N, 2);
    if (kind.min_exclusive && x <= kind.min) x = round(kind.min + eps, 3);
    if (kind.max_exclusive && x >= kind.max) x = round(kind.max - eps, 3);
    return x;
  };
  const slider = el('input', { type: 'range', min: 0, max: N, step: 1, value: toT(v) });
  const box = el('input', { type: 'number', value: isNum(value) ? v : isNum(def) ? v : '', placeholder: 'auto', step: kind.integer ? 1 : 'any', min: kind.min ?? undefined, max: kind.max ?? undefined });
  slider.addEventListener('input', () => {
    const x = fromT(+slider.value);
    box.value = x;
    write(x);
  });
  box.addEventListener('change', () => {
    let x = Number(box.value);
    if (box.value === '' || !Number.isFinite(x)) return;
    if (kind.integer) x = Math.round(x);
    if (x > r.hi || x < r.lo) r = sliderRange({ ...kind, slider: [Math.min(r.lo, x), Math.max(r.hi, x * (x > 0 ? 1.5 : 1))] }, def, x);
    slider.value = toT(x);
    write(x);
  });
  if (compact) return [slider, box];
  return [slider, box];
}
function componentNames(key) {
  const len = key.kind.len || 3;
  const sym = (key.symbol || '').split(/\s+/).filter(Boolean);
  if (sym.length === len) return sym;
  return len === 3 ? ['x', 'y', 'z'] : len === 2 ? ['min', 'max'] : Array.from({ length: len }, (_, i) => String(i));
}
function vectorEditor(key, value, write) {
  const len = key.kind.len || 3;
  const cur = Array.isArray(value) ? value.slice() : Array.from({ length: len }, () => (isNum(value) ? value : 0));
  const names = componentNames(key);
  const kind = { type: 'number', min: key.kind.min ?? null, max: key.kind.max ?? null };
  const def = Array.isArray(key.default) ? key.default : [];
  const grid = el('div', { class: 'vec' });
  for (let i = 0; i < len; i++) {
    const [slider, box] = numberEditor(kind, cur[i], def[i] ?? null, (x) => {
      cur[i] = x;
      write(cur.slice());
    });
    grid.append(el('span', {}, names[i]), slider, box);
  }
  return grid;
}
function toHex(rgb) {
  return '#' + rgb.map((c) => Math.round(Math.min(1, Math.max(0, c)) * 255).toString(16).padStart(2, '0')).join('');
}
const fromHex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);
// A colour (or intensity) key: a number (a grey) or [R, G, B]. RGB: a picker for the
// hue times a multiplier (intensities may exceed 1) and the exact numbers; grey: a slider.
function colourEditor(key, path, value, write) {
  const scalarOnly = sectionOf(path) === 'materials' && ['ka', 'kd', 'ks'].includes(key.name) && materialScalar(path[1]);
  const v = value ?? 0;
  const isRgb = Array.isArray(v) && !v.every((c) => c === v[0]);
  const wrap = el('div', { class: 'ctl' });
  const rgbBox = el('input', { type: 'checkbox', title: 'three channels (R, G, B) rather than one grey' });
  rgbBox.checked = isRgb && !scalarOnly;
  rgbBox.disabled = scalarOnly;
  const numberKind = { type: 'number', min: key.kind.min ?? 0, max: key.kind.max ?? null, min_exclusive: key.kind.min_exclusive, max_exclusive: key.kind.max_exclusive };
  const render = () => {
    wrap.replaceChildren();
    const cur = getValue(path, key.name) ?? v;
    if (!rgbBox.checked) {
      const g = Array.isArray(cur) ? maxOf(cur) : cur;
      wrap.append(...numberEditor(numberKind, g, isNum(key.default) ? key.default : null, (x) => write(x)));
    } else {
      let rgb = vec3(cur).map(Number);
      let m = Math.max(...rgb);
      const base = () => (m > 0 ? rgb.map((c) => c / m) : [0, 0, 0]);
      const picker = el('input', { type: 'color', value: toHex(base()), title: 'colour (times the multiplier)' });
      const mult = el('input', { type: 'number', class: 'mult', min: 0, step: 'any', value: round(m > 0 ? m : 1, 4), title: 'multiplier (the largest channel)' });
      const exact = el('input', { type: 'text', class: 'rgb', value: rgb.map((c) => round(c, 4)).join(', '), title: 'R, G, B' });
      const put = (next) => {
        rgb = next.map((c) => round(c, 4));
        m = Math.max(...rgb);
        exact.value = rgb.join(', ');
        write(rgb.slice());
      };
      picker.addEventListener('input', () => put(fromHex(picker.value).map((c) => c * (Number(mult.value) || 1))));
      mult.addEventListener('change', () => {
        const k = Number(mult.value);
        if (!Number.isFinite(k) || k < 0) return;
        put(m > 0 ? rgb.map((c) => (c / m) * k) : fromHex(picker.value).map((c) => c * k));
      });
      exact.addEventListener('change', () => {
        const parts = exact.value.split(/[\s,;]+/).filter(Boolean).map(Number);
        if (parts.length === 1) parts.push(parts[0], parts[0]);
        if (parts.length !== 3 || parts.some((c) => !Number.isFinite(c))) return;
        put(parts);
        mult.value = round(m, 4);
        picker.value = toHex(base());
      });
      wrap.append(picker, el('span', { class: 'x' }, '×'), mult, exact);
    }
  };
  rgbBox.addEventListener('change', () => {
    const cur = getValue(path, key.name) ?? v;
    write(rgbBox.checked ? vec3(cur) : maxOf(cur));
    render();
  });
  render();
  return [wrap, el('label', { class: 'small', title: rgbBox.title }, rgbBox, 'RGB')];
}
function choiceEditor(key, value, write, unset) {
  const sel = el('select', {});
  // An empty choice removes the key; not for one that says what the item is.
  const required = key.required === true || (value !== undefined && value !== null && ['type', 'primitive'].includes(key.name));
  if (key.default === null && !required) sel.append(el('option', { value: '' }, '(default)'));
  for (const o of key.kind.options || []) sel.append(el('option', { value: o }, o));
  sel.value = value ?? '';
  sel.addEventListener('change', () => write(sel.value === '' ? undefined : sel.value, true));
  return sel;
}
function materialSelect(value, write, unset) {
  const sel = el('select', {}, el('option', { value: '' }, unset ? '(default material)' : '(default material)'));
  for (const n of Object.keys(S.doc.materials || {})) sel.append(el('option', { value: n }, n));
  sel.value = value ?? '';
  sel.addEventListener('change', () => write(sel.value === '' ? undefined : sel.value, true));
  return sel;
}
// Text, spectra and anything the page has no editor for: a text box holding the value
// (JSON where it is not a plain string).
function anyEditor(value, write) {
  const box = el('input', { type: 'text', class: 'wide', value: value === null || value === undefined ? '' : typeof value === 'string' ? value : JSON.stringify(value) });
  box.addEventListener('change', () => {
    const t = box.value.trim();
    if (t === '') return write(undefined);
    let v = t;
    if (/^[[{\d.-]/.test(t) || t === 'true' || t === 'false') {
      try { v = JSON.parse(t); } catch { v = t; }
    }
    write(v);
  });
  return box;
}
// A nested table (Warn's flaps): one sub-row per field, each optional.
function tableEditor(key, value, write) {
  const fields = key.kind.fields || TABLE_FIELDS[key.name];
  if (!fields) return anyEditor(value, write);
  const cur = value && typeof value === 'object' ? clone(value) : {};
  const box = el('div', { class: 'table' });
  const rebuild = () => {
    box.replaceChildren();
    for (const f of fields) {
      const on = cur[f.name] !== undefined;
      const check = el('input', { type: 'checkbox', checked: on, title: `give ${key.name}.${f.name}` });
      check.addEventListener('change', () => {
        if (check.checked) cur[f.name] = f.default ?? (f.kind.type === 'vector' && f.kind.len === 2 ? [-1, 1] : 0);
        else delete cur[f.name];
        write(Object.keys(cur).length ? clone(cur) : undefined);
        rebuild();
      });
      const ed = on ? (f.kind.type === 'vector' ? vectorEditor(f, cur[f.name], (v) => { cur[f.name] = v; write(clone(cur)); }) : editorFor(f, [], cur[f.name], (v) => { cur[f.name] = v; write(clone(cur)); }, false)) : el('span', { class: 'muted' }, 'not limited');
      box.append(el('div', { class: 'row' + (on ? '' : ' unset') }, el('label', { title: f.doc || '' }, check, ' ', f.name), el('div', { class: 'ctl' }, ed), el('span')));
    }
  };
  rebuild();
  return box;
}

// ---------------------------------------------------------------------------------------
// Equations (MathML), with the current values substituted
// ---------------------------------------------------------------------------------------

const M = {
  mi: (x) => `<mi>${esc(x)}</mi>`,
  mn: (x) => `<mn>${esc(x)}</mn>`,
  mo: (x) => `<mo>${esc(x)}</mo>`,
  mt: (x) => `<mtext>${esc(x)}</mtext>`,
  row: (...a) => `<mrow>${a.join('')}</mrow>`,
  sub: (a, b) => `<msub>${a}${b}</msub>`,
  sup: (a, b) => `<msup>${a}${b}</msup>`,
  subsup: (a, b, c) => `<msubsup>${a}${b}${c}</msubsup>`,
  frac: (a, b) => `<mfrac>${a}${b}</mfrac>`,
  under: (a, b, c) => `<munderover>${a}${b}${c}</munderover>`,
  paren: (x) => `<mrow><mo>(</mo>${x}<mo>)</mo></mrow>`,
  brack: (...x) => `<mrow><mo>[</mo>${x.join('')}<mo>]</mo></mrow>`,
  mspace: () => '<mspace width="1.2em"></mspace>',
  math: (x, block = true, cls = '') => `<math${block ? ' display="block"' : ''}${cls ? ` class="${cls}"` : ''}>${x}</math>`,
};
function esc(s) {
  return String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}
const sym = {
  I: M.mi('I'),
  Ia: M.sub(M.mi('I'), M.mi('a')),
  Il: M.sub(M.mi('I'), M.mi('l')),
  Ili: M.sub(M.mi('I'), M.row(M.mi('l'), M.mi('i'))),
  ka: M.sub(M.mi('k'), M.mi('a')),
  kd: M.sub(M.mi('k'), M.mi('d')),
  ks: M.sub(M.mi('k'), M.mi('s')),
  kt: M.sub(M.mi('k'), M.mi('t')),
  ns: M.sub(M.mi('n'), M.mi('s')),
  Sd: M.sub(M.mi('S'), M.mi('d')),
  Ss: M.sub(M.mi('S'), M.mi('s')),
  dot: (a, b) => M.paren(M.row(M.mi(a), M.mo('·'), b)),
};
// A value as MathML: a number, or an (R, G, B) triple.
function mval(v) {
  if (v === undefined || v === null) return M.mi('—');
  if (Array.isArray(v)) {
    if (v.length && v.every((x) => x === v[0])) return M.mn(fmt(v[0]));
    return M.paren(v.map((x) => M.mn(fmt(x))).join(M.mo(',')));
  }
  if (typeof v === 'boolean') return M.mt(String(v));
  if (isNum(v)) return M.mn(fmt(v));
  return M.mt(typeof v === 'string' ? v : JSON.stringify(v));
}
const eff = (path, name) => {
  const v = getValue(path, name);
  if (v !== undefined) return v;
  const k = keysOf(sectionOf(path)).find((x) => x.name === name);
  return k ? k.default : undefined;
};
const specularForm = () => (S.doc.render?.specular ?? keyDefault('render', 'specular') ?? 'blinn');
function keyDefault(section, name) {
  return keysOf(section).find((k) => k.name === name)?.default;
}
function specTerm(i = true, values = null) {
  const idx = i ? M.mi('i') : '';
  const base = specularForm() === 'phong'
    ? M.paren(M.row(M.mi('V'), M.mo('·'), i ? M.sub(M.mi('R'), idx) : M.mi('R')))
    : M.paren(M.row(M.mi('N'), M.mo('·'), i ? M.sub(M.mi('H'), idx) : M.mi('H')));
  return M.sup(base, values ? mval(values) : sym.ns);
}
function nlTerm(i = true) {
  return M.paren(M.row(M.mi('N'), M.mo('·'), i ? M.sub(M.mi('L'), M.mi('i')) : M.mi('L')));
}
function mainEquation() {
  const n = (S.doc.lights || []).length;
  const sum = M.under(M.mo('∑'), M.row(M.mi('i'), M.mo('='), M.mn('1')), M.mn(String(n)));
  const fd = M.row(M.mi('f'), M.paren(M.sub(M.mi('d'), M.mi('i'))));
  return M.math(M.row(sym.I, M.mo('='), sym.ka, sym.Ia, M.mo('+'), sum, fd, sym.Ili,
    M.brack(M.row(sym.kd, nlTerm(), M.mo('+'), sym.ks, specTerm()))))
    + `<div class="subst">${n} light${n === 1 ? '' : 's'}, ${specularForm() === 'phong' ? 'R = 2(N·L)N − L (Phong\'s V·R form)' : 'H = (L + V)/|L + V| (the halfway vector)'}, ${S.doc.render?.shading ?? keyDefault('render', 'shading') ?? 'phong'} shading</div>`;
}
function lightsEquation() {
  const lights = S.doc.lights || [];
  const fd = M.row(M.mi('f'), M.paren(M.mi('d')), M.mo('='), M.mi('min'), M.paren(M.row(M.mn('1'), M.mo(','), M.frac(M.mn('1'), M.row(M.sub(M.mi('a'), M.mn('0')), M.mo('+'), M.sub(M.mi('a'), M.mn('1')), M.mi('d'), M.mo('+'), M.sub(M.mi('a'), M.mn('2')), M.sup(M.mi('d'), M.mn('2')))))));
  const warn = M.row(sym.Il, M.sup(M.mi('cos'), M.mi('p')), M.mi('γ'));
  const kinds = lights.map((l) => l.type ?? '?').join(', ');
  return M.math(M.row(fd, M.mspace(), warn)) + `<div class="subst">${lights.length} light${lights.length === 1 ? '' : 's'}${kinds ? ': ' + esc(kinds) : ''} (Warn's spot: I_l cos^p γ toward the point; directional lights are not attenuated)</div>`;
}
function attenuationEq(path) {
  const t = getTable(path) || {};
  if (t.type === 'directional') return M.math(M.row(M.mi('f'), M.paren(M.mi('d')), M.mo('='), M.mn('1'))) + '<div class="subst">a directional light lies at infinity: not attenuated</div>';
  const a = eff(path, 'attenuation') || [1, 0, 0];
  const clamp = eff(path, 'attenuation_clamp') !== false;
  const denom = M.row(mval(a[0]), M.mo('+'), mval(a[1]), M.mi('d'), M.mo('+'), mval(a[2]), M.sup(M.mi('d'), M.mn('2')));
  const fr = M.frac(M.mn('1'), denom);
  return M.math(M.row(M.mi('f'), M.paren(M.mi('d')), M.mo('='), clamp ? M.row(M.mi('min'), M.paren(M.row(M.mn('1'), M.mo(','), fr))) : fr))
    + `<div class="subst">${clamp ? 'limited to 1 (the lecture\'s min)' : 'unclamped (OpenGL\'s form)'}</div>`;
}
function spotEq(path) {
  const t = getTable(path) || {};
  if (t.type !== 'spot') return '';
  const p = eff(path, 'exponent') ?? 0;
  const cone = t.cone;
  const I = eff(path, 'intensity');
  let s = M.math(M.row(sym.Il, M.sup(M.row(M.mi('cos')), mval(p)), M.mi('γ'), M.mo('='), mval(I), M.mo('·'), M.sup(M.mi('cos'), mval(p)), M.mi('γ')));
  const lim = [];
  lim.push(cone !== undefined ? `no light where γ &gt; δ = ${fmt(cone)}°` : 'no cone');
  if (t.flaps) lim.push('flaps: ' + Object.entries(t.flaps).map(([k, v]) => `${k} ∈ [${v.map((x) => fmt(x)).join(', ')}]`).join(', '));
  else lim.push('no flaps');
  return s + `<div class="subst">${lim.join('; ')}</div>`;
}
function sourceEq(path) {
  const t = getTable(path) || {};
  const I = eff(path, 'intensity');
  const parts = [`${t.type ?? '?'} source`, `I_l = ${fmt(I)}`];
  if (t.position) parts.push(`at ${fmt(t.position)}`);
  if (t.direction) parts.push(`direction ${fmt(t.direction)}`);
  if (t.target) parts.push(`toward ${fmt(t.target)}`);
  return `<div class="subst">${esc(parts.join(', '))}</div>`;
}
function shadowEq(path) {
  const on = eff(path, 'shadows');
  return `<div class="subst">${on ? `shadow map ${eff(path, 'shadow_map_size') ?? ''}² (the hidden-surface method from the light), bias ${fmt(eff(path, 'shadow_bias'))}, PCF ${(2 * (eff(path, 'pcf') ?? 1) + 1)}² kernel` : 'no shadows from this light'}</div>`;
}
function materialEq(path) {
  const t = getTable(path) || {};
  const kd = t.kd ?? keyDefault('materials', 'kd') ?? 0.8;
  const ka = t.ka ?? kd;
  const ks = t.ks ?? keyDefault('materials', 'ks') ?? 0;
  const ns = t.ns ?? keyDefault('materials', 'ns') ?? 32;
  const Ia = S.doc.ambient?.intensity ?? keyDefault('ambient', 'intensity') ?? 0;
  const n = (S.doc.lights || []).length;
  const sum = M.subsup(M.mo('∑'), M.row(M.mi('i'), M.mo('='), M.mn('1')), M.mn(String(n)));
  const fd = M.row(M.mi('f'), M.paren(M.sub(M.mi('d'), M.mi('i'))));
  const scalar = materialScalar(path[1]);
  const symbolic = scalar
    ? M.row(sym.ka, sym.Sd, sym.Ia, M.mo('+'), sum, fd, sym.Ili, M.brack(M.row(sym.kd, sym.Sd, nlTerm(), M.mo('+'), sym.ks, sym.Ss, specTerm())))
    : M.row(sym.ka, sym.Ia, M.mo('+'), sum, fd, sym.Ili, M.brack(M.row(sym.kd, nlTerm(), M.mo('+'), sym.ks, specTerm())));
  const Sd = t.colour ?? t.color;
  const Ss = t.specular_colour ?? t.specular_color;
  let terms;
  if (scalar) {
    terms = M.row(mval(ka), sym.Sd, mval(Ia), M.mo('+'), sum, fd, sym.Ili,
      M.brack(M.row(mval(kd), sym.Sd, nlTerm(), M.mo('+'), mval(ks), sym.Ss, specTerm(true, ns))));
  } else {
    terms = M.row(mval(ka), mval(Ia), M.mo('+'), sum, fd, sym.Ili,
      M.brack(M.row(mval(kd), nlTerm(), M.mo('+'), mval(ks), specTerm(true, ns))));
  }
  let s = M.math(M.row(sym.I, M.mo('='), symbolic)) + M.math(M.row(M.mo('='), terms), true, 'values');
  const notes = [`n_s = ${fmt(ns)}`];
  if (scalar) notes.push(`S_d = ${fmt(Sd ?? [1, 1, 1])}`, `S_s = ${fmt(Ss ?? [1, 1, 1])}`);
  if (t.ka === undefined) notes.push('k_a defaults to k_d');
  if (t.illum !== undefined) notes.push(`illum ${t.illum}${t.illum === 0 ? ' (unlit: k_d)' : t.illum === 1 ? ' (no specular term)' : ''}`);
  return s + `<div class="subst">${esc(notes.join(', '))}</div>`;
}
function transparencyEq(path) {
  const t = getTable(path) || {};
  const kt = t.kt ?? 0;
  const eta = t.eta ?? 1;
  let s = M.math(M.row(sym.I, M.mo('='), M.paren(M.row(M.mn('1'), M.mo('−'), mval(kt))), M.sub(M.mi('I'), M.mi('refl')), M.mo('+'), mval(kt), M.sub(M.mi('I'), M.mi('trans'))));
  s += M.math(M.row(M.mi('sin'), M.sub(M.mi('θ'), M.mi('r')), M.mo('='), M.frac(M.sub(M.mi('η'), M.mi('i')), mval(eta)), M.mi('sin'), M.sub(M.mi('θ'), M.mi('i'))));
  return s;
}
function ambientEq(path) {
  const Ia = eff(path, 'intensity') ?? 0;
  return M.math(M.row(M.sub(M.mi('I'), M.mi('amb')), M.mo('='), sym.ka, sym.Ia, M.mo('='), sym.ka, M.mo('·'), mval(Ia)))
    + '<div class="subst">no spatial or directional character: the same on every surface</div>';
}
function renderEq(path) {
  const m = eff(path, 'shading') ?? 'phong';
  const spec = eff(path, 'specular') ?? 'blinn';
  let s = '';
  if (m === 'flat') s = M.math(M.row(M.mi('I'), M.mo('='), M.mi('I'), M.paren(M.row(M.mt('centroid'), M.mo(','), M.sub(M.mi('N'), M.mt('face'))))));
  else if (m === 'gouraud') {
    s = M.math(M.row(M.sub(M.mi('I'), M.mi('p')), M.mo('='), M.frac(M.row(M.sub(M.mi('x'), M.mn('5')), M.mo('−'), M.sub(M.mi('x'), M.mi('p'))), M.row(M.sub(M.mi('x'), M.mn('5')), M.mo('−'), M.sub(M.mi('x'), M.mn('4')))), M.sub(M.mi('I'), M.mn('4')), M.mo('+'), M.frac(M.row(M.sub(M.mi('x'), M.mi('p')), M.mo('−'), M.sub(M.mi('x'), M.mn('4'))), M.row(M.sub(M.mi('x'), M.mn('5')), M.mo('−'), M.sub(M.mi('x'), M.mn('4')))), M.sub(M.mi('I'), M.mn('5'))));
    s += `<div class="subst">intensities at the vertices, interpolated ${esc(eff(path, 'interpolation') === 'screen' ? 'in screen space (the lecture\'s recurrences: Mach bands)' : 'perspective-correctly')}</div>`;
  } else {
    s = M.math(M.row(M.mi('N'), M.mo('='), M.frac(M.row(M.mi('y'), M.mo('−'), M.sub(M.mi('y'), M.mn('2'))), M.row(M.sub(M.mi('y'), M.mn('1')), M.mo('−'), M.sub(M.mi('y'), M.mn('2')))), M.sub(M.mi('N'), M.mn('1')), M.mo('+'), M.frac(M.row(M.sub(M.mi('y'), M.mn('1')), M.mo('−'), M.mi('y')), M.row(M.sub(M.mi('y'), M.mn('1')), M.mo('−'), M.sub(M.mi('y'), M.mn('2')))), M.sub(M.mi('N'), M.mn('2'))));
    if (m === 'fast-phong') s += `<div class="subst">Bishop &amp; Weimer's Taylor series; exact Phong where vertex normals differ by more than ${fmt(eff(path, 'fast_phong_max_angle'))}°</div>`;
  }
  if (spec === 'phong') s += M.math(M.row(M.mi('R'), M.mo('='), M.row(M.mn('2'), M.paren(M.row(M.mi('N'), M.mo('·'), M.mi('L'))), M.mi('N'), M.mo('−'), M.mi('L')), M.mo(','), M.sub(M.mi('I'), M.mi('spec')), M.mo('='), sym.ks, sym.Il, M.sup(M.paren(M.row(M.mi('V'), M.mo('·'), M.mi('R'))), sym.ns)));
  else s += M.math(M.row(M.mi('H'), M.mo('='), M.frac(M.row(M.mi('L'), M.mo('+'), M.mi('V')), M.row(M.mo('|'), M.mi('L'), M.mo('+'), M.mi('V'), M.mo('|'))), M.mo(','), M.sub(M.mi('I'), M.mi('spec')), M.mo('='), sym.ks, sym.Il, M.sup(M.paren(M.row(M.mi('N'), M.mo('·'), M.mi('H'))), sym.ns)));
  return s;
}
function cameraEq(path) {
  return `<div class="subst">V: the unit vector from the surface point to the eye ${esc(fmt(eff(path, 'eye')))} (a local viewer)</div>`;
}
function transferEq(path) {
  const tr = eff(path, 'transfer') ?? 'linear';
  const code = M.mi('c');
  if (tr === 'gamma') {
    const g = eff(path, 'gamma');
    return M.math(M.row(code, M.mo('='), M.mn('255'), M.mo('·'), M.sup(M.mi('I'), M.row(M.mn('1'), M.mo('/'), mval(g)))));
  }
  if (tr === 'srgb') return M.math(M.row(code, M.mo('='), M.mn('255'), M.mo('·'), M.mt('sRGB'), M.paren(M.mi('I'))));
  if (tr === 'levels') {
    const n = eff(path, 'levels');
    const i0 = eff(path, 'i0');
    const i0s = Array.isArray(i0) ? i0[0] : i0;
    const r = isNum(n) && isNum(i0s) ? Math.pow(1 / i0s, 1 / n) : null;
    const Ik = M.sub(M.mi('I'), M.mi('k'));
    const I0 = M.sub(M.mi('I'), M.mn('0'));
    return M.math(M.row(Ik, M.mo('='), M.sup(M.mi('r'), M.mi('k')), I0, M.mo(','), M.mi('r'), M.mo('='), M.sup(M.paren(M.frac(M.mn('1'), I0)), M.row(M.mn('1'), M.mo('/'), M.mi('n'))), M.mo('='), M.sup(M.paren(M.frac(M.mn('1'), mval(i0))), M.row(M.mn('1'), M.mo('/'), mval(n))), M.mo('='), mval(r)))
      + M.math(M.row(Ik, M.mo('='), M.sup(I0, M.row(M.paren(M.row(M.mi('n'), M.mo('−'), M.mi('k'))), M.mo('/'), M.mi('n'))), M.mo(','), M.mi('k'), M.mo('='), M.mn('0'), M.mo('…'), mval(n)))
      + `<div class="subst">${isNum(n) ? n + 1 : '?'} levels, I_0 = ${esc(fmt(i0))} (the display's black level)</div>`;
  }
  return M.math(M.row(code, M.mo('='), M.mi('round'), M.paren(M.row(M.mn('255'), M.mo('·'), M.mi('clamp'), M.paren(M.row(M.mi('I'), M.mo(','), M.mn('0'), M.mo(','), M.mn('1')))))));
}
function ditherEq(path) {
  const m = eff(path, 'method') ?? 'none';
  if (m === 'halftone') {
    const n = eff(path, 'pattern') ?? 3;
    return M.math(M.row(M.mi('n'), M.mo('×'), M.mi('n'), M.mo('='), mval(n), M.mo('×'), mval(n), M.mt(' cells: '), M.sup(M.mi('n'), M.mn('2')), M.mo('+'), M.mn('1'), M.mo('='), mval(n * n + 1), M.mt(' levels on a bilevel device')));
  }
  if (m === 'ordered') return `<div class="subst">ordered dither with a ${esc(String(eff(path, 'bayer') ?? 4))}² Bayer matrix</div>`;
  if (m === 'none') return '<div class="subst">each pixel to its nearest level</div>';
  return `<div class="subst">error diffusion (${esc(m)})${eff(path, 'serpentine') ? ', serpentine' : ''}</div>`;
}
// The object's transform M = T · R_z · R_y · R_x · S with its values.
function transformEq(path) {
  const t = getTable(path) || {};
  const tr = t.translate ?? [0, 0, 0];
  const rot = t.rotate ?? [0, 0, 0];
  const sc = t.scale ?? 1;
  const R = (axis, a) => M.row(M.sub(M.mi('R'), M.mi(axis)), M.paren(M.row(mval(a), M.mo('°'))));
  return M.math(M.row(M.mi('M'), M.mo('='), M.mi('T'), M.paren(mval(tr)), M.mo('·'), R('z', rot[2]), R('y', rot[1]), R('x', rot[0]), M.mo('·'), M.mi('S'), M.paren(mval(sc))));
}

const SECTION_EQUATIONS = {
  ambient: ambientEq,
  render: renderEq,
  camera: cameraEq,
  trace: () => M.math(M.row(sym.I, M.mo('='), M.paren(M.row(M.mn('1'), M.mo('−'), sym.kt)), M.sub(M.mi('I'), M.mi('refl')), M.mo('+'), sym.kt, M.sub(M.mi('I'), M.mi('trans')))) + '<div class="subst">used with render.renderer = "raytrace"</div>',
  spectral: () => M.math(M.row(M.sub(M.mi('I'), M.mi('λ')), M.mo('='), sym.ka, M.sub(M.mi('S'), M.mi('dλ')), M.sub(M.mi('I'), M.mi('aλ')), M.mo('+'), M.mo('∑'), M.mi('f'), M.paren(M.sub(M.mi('d'), M.mi('i'))), M.sub(M.mi('I'), M.mi('lλi')), M.brack(M.row(sym.kd, M.sub(M.mi('S'), M.mi('dλ')), nlTerm(), M.mo('+'), sym.ks, M.sub(M.mi('S'), M.mi('sλ')), specTerm())))),
};
const SUBGROUP_EQUATIONS = {
  'lights:Source': sourceEq,
  'lights:Attenuation f(d)': attenuationEq,
  'lights:Warn spotlight': spotEq,
  'lights:Shadows': shadowEq,
  'materials:Reflection': materialEq,
  'materials:Transparency and mirrors': transparencyEq,
  'display:Transfer curve': transferEq,
  'objects:Transform': transformEq,
  'display:Halftone and dither': ditherEq,
};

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
        tbl.append(row('specular', lines(M.row(scale, sym.ks, sym.Il, M.sup(cosPhi, sym.ns)), powerM) + `<div class="muted">k_s I_l = ${esc(fmt(l.ks_Il))}</div>`, esc(fmt(l.specular))));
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
