// illum explorer, 3 of 5: the lecture's equations in MathML, with the current values.
'use strict';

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
  lim.push('no light behind it (γ ≥ 90°)');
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
    s += `<div class="subst">normals at the vertices, interpolated ${esc(eff(path, 'interpolation') === 'screen' ? 'in screen space (the lecture\'s recurrences)' : 'perspective-correctly')}, renormalised</div>`;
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
