// illum explorer, 2 of 5: the controls, generated from GET /api/schema.
'use strict';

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
