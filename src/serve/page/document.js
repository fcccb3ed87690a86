// illum explorer: edits a scene document (the scene file's keys as JSON), renders it
// through the server's API (docs/explorer-api.md), and shows the lecture's terms.
// Plain script, no framework: the controls are generated from GET /api/schema.
// illum explorer, 1 of 5: the state, the API, the document the page edits, the URL.
// The five scripts share one global scope, loaded in order by index.html.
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
    ['Area light', ['size', 'radius', 'samples']],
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
  area: { type: 'area', position: [0, 4, 0], direction: [0, -1, 0], size: [1, 1], intensity: 30, samples: 4 },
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
    // An area light is a rectangle or a disc: `size` unless it has a `radius`.
    if (t.type === 'area' && t.size === undefined && t.radius === undefined) t.size = clone(tpl.size);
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
