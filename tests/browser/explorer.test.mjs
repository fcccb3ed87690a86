// The explorer page (`illum serve`) in Debian's chromium, driven by playwright-core.
// Run: cargo build && cd tests/browser && npm ci && npm test (README.md). ILLUM_BIN names
// the binary (default ../../target/debug/illum), CHROMIUM the browser (/usr/bin/chromium).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import { createInterface } from 'node:readline';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const BIN = path.resolve(here, process.env.ILLUM_BIN || '../../target/debug/illum');
const ROOT = path.resolve(here, '../..');
// SCREENSHOTS=dir saves the pictures elsewhere (the default refreshes the committed ones).
const SHOTS = path.resolve(process.env.SCREENSHOTS || path.join(ROOT, 'docs/images/explorer'));
const TMP = fs.mkdtempSync(path.join(os.tmpdir(), 'illum-browser-'));
const VIEWPORT = { width: 1500, height: 1250 };

let server;
let browser;
let page;
let url;
const renders = { inflight: 0, maxInflight: 0, bodies: [] };

// ----------------------------------------------------------------------------------------
// The server and the browser
// ----------------------------------------------------------------------------------------

function startServer() {
  return new Promise((resolve, reject) => {
    // From the repository's root: the served folder (--root) is the working directory.
    const child = spawn(BIN, ['serve', '--port', '0'], { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
    let stderr = '';
    child.stderr.on('data', (d) => { stderr += d; });
    const timer = setTimeout(() => reject(new Error(`illum serve printed no URL in 60 s; stderr:\n${stderr}`)), 60000);
    child.on('error', (e) => { clearTimeout(timer); reject(new Error(`cannot start ${BIN}: ${e.message}`)); });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`illum serve exited with ${code}; stderr:\n${stderr}`)); });
    const lines = createInterface({ input: child.stdout });
    lines.once('line', (line) => {
      clearTimeout(timer);
      const m = line.match(/^(http:\/\/127\.0\.0\.1:\d+\/)/);
      if (!m) return reject(new Error(`illum serve's first line is not its URL: ${line}`));
      lines.on('line', () => {});
      resolve({ child, url: m[1] });
    });
  });
}

function stopServer() {
  if (server && server.exitCode === null) server.kill('SIGTERM');
}
process.on('exit', stopServer);

before(async () => {
  assert.ok(fs.existsSync(BIN), `no binary at ${BIN}: run cargo build (or set ILLUM_BIN)`);
  fs.mkdirSync(SHOTS, { recursive: true });
  const started = await startServer();
  server = started.child;
  url = started.url;
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const context = await browser.newContext({ viewport: VIEWPORT, acceptDownloads: true, deviceScaleFactor: 1 });
  page = await context.newPage();
  page.on('pageerror', (e) => console.error('page error:', e.message));
  page.on('console', (m) => { if (m.type() === 'error') console.error('console:', m.text()); });
  // At most one /api/render in flight (latest wins), counted from the browser's side.
  page.on('request', (r) => {
    if (!r.url().endsWith('/api/render')) return;
    renders.inflight++;
    renders.maxInflight = Math.max(renders.maxInflight, renders.inflight);
    renders.bodies.push(JSON.parse(r.postData()));
  });
  const done = (r) => { if (r.url().endsWith('/api/render')) renders.inflight--; };
  page.on('requestfinished', done);
  page.on('requestfailed', done);
  await page.goto(url);
  await settled();
});

after(async () => {
  try {
    if (browser) await browser.close();
  } finally {
    stopServer();
    fs.rmSync(TMP, { recursive: true, force: true });
  }
});

// ----------------------------------------------------------------------------------------
// Helpers
// ----------------------------------------------------------------------------------------

// The image shows the current state at full resolution, and nothing is in flight.
async function settled(timeout = 60000) {
  await page.waitForFunction(() => window.illum && window.illum.settled(), null, { timeout, polling: 50 });
  const err = await page.evaluate(() => window.illum.error);
  assert.equal(err, null, `the server refused the state: ${err}`);
}

// The canvas as {width, height, rgb (Buffer)}.
async function canvasRgb() {
  const { width, height, b64 } = await page.evaluate(() => {
    const c = document.getElementById('image');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const rgb = new Uint8Array((d.length / 4) * 3);
    for (let i = 0, j = 0; i < d.length; i += 4, j += 3) { rgb[j] = d[i]; rgb[j + 1] = d[i + 1]; rgb[j + 2] = d[i + 2]; }
    let s = '';
    for (let i = 0; i < rgb.length; i += 0x8000) s += String.fromCharCode(...rgb.subarray(i, i + 0x8000));
    return { width: c.width, height: c.height, b64: btoa(s) };
  });
  return { width, height, rgb: Buffer.from(b64, 'base64') };
}

function readPpm(file) {
  const b = fs.readFileSync(file);
  const m = b.toString('latin1', 0, 64).match(/^P6\s+(\d+)\s+(\d+)\s+(\d+)\s/);
  assert.ok(m, `${file} is not a binary PPM`);
  assert.equal(m[3], '255');
  return { width: +m[1], height: +m[2], rgb: b.subarray(m[0].length) };
}

// The control row of a key: data-key is the table path and the key, e.g.
// "materials.porcelain.ns", "render.shading", "lights.0.exponent".
async function openGroup(id) {
  const d = page.locator(`details[data-id="${id}"]`);
  if (!(await d.evaluate((e) => e.open))) await d.locator(':scope > summary').click();
}
const row = (key) => page.locator(`.row[data-key="${key}"]`);

async function shot(name) {
  await page.waitForTimeout(150);
  await page.screenshot({ path: path.join(SHOTS, name) });
}

async function clickPixel(x, y, modifiers = []) {
  const box = await page.locator('#image').boundingBox();
  const { w, h } = await page.evaluate(() => ({ w: document.getElementById('image').width, h: document.getElementById('image').height }));
  await page.mouse.move(box.x + ((x + 0.5) * box.width) / w, box.y + ((y + 0.5) * box.height) / h);
  for (const m of modifiers) await page.keyboard.down(m);
  await page.mouse.down();
  await page.mouse.up();
  for (const m of modifiers) await page.keyboard.up(m);
}

const numbers = (text) => (text.match(/-?\d+(\.\d+)?(e-?\d+)?/g) || []).map(Number);

// ----------------------------------------------------------------------------------------
// The tests, in order, on one page
// ----------------------------------------------------------------------------------------

test('the page loads a scene and draws it; the controls come from the schema', async () => {
  const { keys } = await (await fetch(url + 'api/schema')).json();
  assert.ok(keys.length > 30, `the schema has ${keys.length} keys`);
  const img = await canvasRgb();
  assert.ok(img.width > 0 && img.height > 0);
  assert.ok(img.rgb.some((v) => v > 40), 'the image is not all dark');
  // Every key of the always-present sections has a row.
  for (const k of keys.filter((k) => ['render', 'camera', 'image'].includes(k.section) && !k.applies)) {
    assert.equal(await row(`${k.section}.${k.name}`).count(), 1, `no control for ${k.section}.${k.name}`);
  }
  const math = await page.locator('#equation-main math').count();
  assert.ok(math >= 1, 'the model equation is shown in MathML');
});

let material;
test('n_s of a material, through its control, changes the image (at most one render in flight)', async () => {
  const state = await page.evaluate(() => window.illum.state);
  const used = state.scene.objects.map((o) => o.material).filter((m) => m && (state.scene.materials[m].ks ?? 0) !== 0);
  material = used.includes('porcelain') ? 'porcelain' : used[0];
  assert.ok(material, 'a shiny material is used by an object');
  await openGroup('sec:materials');
  await openGroup(`mat:${material}`);
  const before = await canvasRgb();
  const ns = row(`materials.${material}.ns`);
  await ns.scrollIntoViewIfNeeded();
  // Drag the slider (many states, latest wins), then type an exact value.
  const slider = ns.locator('input[type=range]');
  const box = await slider.boundingBox();
  const beforeDrag = renders.bodies.length;
  await page.mouse.move(box.x + box.width * 0.6, box.y + box.height / 2);
  await page.mouse.down();
  for (let i = 0; i < 12; i++) await page.mouse.move(box.x + box.width * (0.6 - i * 0.04), box.y + box.height / 2, { steps: 2 });
  await page.mouse.up();
  await settled();
  const dragged = renders.bodies.slice(beforeDrag);
  assert.ok(dragged.length >= 2, `the drag rendered continuously (${dragged.length} renders)`);
  // Latest wins: the last render sent is the state the page ended with.
  assert.deepEqual(dragged.at(-1).scene, (await page.evaluate(() => window.illum.state)).scene);
  const num = ns.locator('input[type=number]');
  await num.fill('4');
  await num.press('Enter');
  await settled();
  const state2 = await page.evaluate(() => window.illum.state);
  assert.equal(state2.scene.materials[material].ns, 4);
  const after = await canvasRgb();
  assert.equal(after.rgb.length, before.rgb.length);
  assert.ok(!after.rgb.equals(before.rgb), 'n_s = 4 changed no pixel');
  assert.ok(renders.maxInflight <= 1, `${renders.maxInflight} renders were in flight at once`);
  const seqs = renders.bodies.map((b) => b.seq);
  assert.ok(seqs.every((s, i) => i === 0 || s > seqs[i - 1]), 'seq increases');
  assert.ok(renders.bodies.every((b) => b.session === renders.bodies[0].session && b.session), 'one session id');
  await page.locator('#stage').evaluate((e) => e.scrollTo(0, 0));
  await shot('main.png');
});

test('the exported TOML renders, through illum render, exactly the canvas', async () => {
  const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#export').click()]);
  const toml = path.join(TMP, 'exported.toml');
  await download.saveAs(toml);
  const text = fs.readFileSync(toml, 'utf8');
  assert.match(text, /ns = 4\b/, 'the export holds the edited n_s');
  const out = path.join(TMP, 'out.ppm');
  execFileSync(BIN, ['render', toml, '-o', out], { stdio: ['ignore', 'ignore', 'inherit'] });
  const ppm = readPpm(out);
  const img = await canvasRgb();
  assert.deepEqual([ppm.width, ppm.height], [img.width, img.height]);
  let differing = 0;
  for (let i = 0; i < img.rgb.length; i++) if (img.rgb[i] !== ppm.rgb[i]) differing++;
  assert.equal(differing, 0, `${differing} channel values differ between the canvas and illum render`);
});

test('the state is kept in the URL: a link reproduces the view', async () => {
  const href = page.url();
  assert.match(href, /#[A-Za-z0-9_-]+$/);
  const state = await page.evaluate(() => window.illum.state);
  const other = await page.context().newPage();
  await other.goto(href);
  await other.waitForFunction(() => window.illum && window.illum.settled(), null, { timeout: 60000 });
  const state2 = await other.evaluate(() => window.illum.state);
  assert.deepEqual(state2, state);
  await other.close();
});

test('switching the shading method changes the image; methods side by side', async () => {
  await openGroup('sec:render');
  const before = await canvasRgb();
  const sel = row('render.shading').locator('select');
  await sel.selectOption('flat');
  await settled();
  const flat = await canvasRgb();
  assert.ok(!flat.rgb.equals(before.rgb), 'flat shading looks like Phong');
  await sel.selectOption('gouraud');
  await settled();
  const gouraud = await canvasRgb();
  assert.ok(!gouraud.rgb.equals(flat.rgb));
  assert.equal((await page.evaluate(() => window.illum.state)).scene.render.shading, 'gouraud');
  // interpolation is read by every method but flat: shown under Gouraud and Phong, set
  // aside under flat (a scene file with it and only flat objects is an error), back when
  // an interpolating method returns.
  await row('render.interpolation').locator('select').selectOption('screen');
  await settled();
  await sel.selectOption('phong');
  await settled();
  let state = await page.evaluate(() => window.illum);
  assert.equal(state.state.scene.render.interpolation, 'screen', 'interpolation kept under Phong');
  await sel.selectOption('flat');
  await settled();
  state = await page.evaluate(() => window.illum);
  assert.equal(state.error, null, `no error under flat: ${state.error}`);
  assert.equal(state.state.scene.render.interpolation, undefined, 'interpolation set aside');
  assert.equal(await row('render.interpolation').count(), 0, 'no interpolation control under flat');
  await sel.selectOption('gouraud');
  await settled();
  state = await page.evaluate(() => window.illum);
  assert.equal(state.state.scene.render.interpolation, 'screen', 'interpolation back with Gouraud');
  await row('render.interpolation').locator('select').selectOption('perspective');
  await settled();
  await page.locator('#views button[data-view=methods]').click();
  await settled();
  const m = await canvasRgb();
  assert.equal(m.width, 4 * before.width + 12, 'four panels with 4 px gaps');
  assert.equal(m.height, before.height);
  assert.equal(await page.locator('#method-labels span').count(), 4);
  await page.locator('details[data-id="sec:render"]').evaluate((e) => e.scrollIntoView());
  await shot('methods.png');
});

test('the difference map shows its colour scale, max and mean', async () => {
  await page.locator('#views button[data-view=diff]').click();
  await page.locator('#diff-a').selectOption('phong');
  await page.locator('#diff-b').selectOption('gouraud');
  await settled();
  await page.waitForFunction(() => document.getElementById('diff-max'));
  const max = Number(await page.locator('#diff-max').textContent());
  const mean = Number(await page.locator('#diff-mean').textContent());
  assert.ok(Number.isFinite(max) && max > 0, `X-Diff-Max shown: ${max}`);
  assert.ok(Number.isFinite(mean) && mean > 0 && mean <= max, `X-Diff-Mean shown: ${mean}`);
  assert.ok(await page.locator('#diff-legend').isVisible(), 'the colour scale is drawn');
  const last = renders.bodies.at(-1).view;
  assert.equal(last.kind, 'diff');
  assert.deepEqual([last.a, last.b], ['phong', 'gouraud']);
  await shot('difference.png');
});

test('the pixel inspector: terms, vectors, and the displayed value is the canvas pixel', async () => {
  await page.locator('#views button[data-view=image]').click();
  await settled();
  const { scene } = await page.evaluate(() => window.illum.state);
  const w = scene.image?.width ?? 800;
  const h = scene.image?.height ?? 600;
  // A pixel on an object: the centre of the image (the teapot in the default scene), or
  // the first non-background pixel along the middle row.
  await clickPixel(Math.floor(w / 2), Math.floor(h * 0.55));
  await page.waitForSelector('#insp-displayed');
  // The pixel the page inspected (the mouse's position is in whole CSS pixels).
  const [x, y] = await page.evaluate(() => window.illum.inspected.pixel);
  if (!(await page.locator('#insp-sum').count())) {
    throw new Error('the pixel at the centre hit no surface');
  }
  const sum = numbers(await page.locator('#insp-sum').textContent());
  assert.ok(sum.length >= 1 && sum.every(Number.isFinite), 'the sum is shown');
  const terms = await page.locator('.light-term').allTextContents();
  assert.equal(terms.length, scene.lights.length, 'one term per light');
  assert.ok(terms.every((t) => numbers(t).length >= 1));
  const text = await page.locator('#inspect-out').textContent();
  for (const word of ['f(d)', 'diffuse', 'specular', 'shadow', 'ambient', 'rendered', 'displayed']) assert.ok(text.includes(word), `the inspector shows ${word}`);
  const shown = numbers(await page.locator('#insp-displayed').textContent());
  const px = await page.evaluate(([x, y]) => Array.from(document.getElementById('image').getContext('2d').getImageData(x, y, 1, 1).data.slice(0, 3)), [x, y]);
  assert.deepEqual(shown, px, 'displayed equals the canvas pixel');
  assert.ok((await page.locator('#overlay line').count()) >= 2 * (2 + 3 * scene.lights.length) - 1, 'the vectors are drawn');
  // A taller window for the picture, so the whole table shows; a spot's controls beside it.
  const spot = scene.lights.findIndex((l) => l.type === 'spot');
  if (spot >= 0) {
    await openGroup('sec:lights');
    await openGroup(`light:${spot}`);
    await page.locator(`details[data-id="light:${spot}"]`).evaluate((e) => e.scrollIntoView());
  }
  await page.setViewportSize({ width: VIEWPORT.width, height: 1800 });
  await shot('inspector.png');
  await page.setViewportSize(VIEWPORT);
});

test('the scanline profile plots Gouraud against Phong', async () => {
  // The shipped Mach-band scene (coarse facets under Gouraud), chosen in the scene list.
  const scenes = await (await fetch(url + 'api/scenes')).json();
  const mach = scenes.find((s) => s.name === 'mach-bands');
  assert.ok(mach, 'mach-bands is among the shipped scenes');
  await page.locator('#scene-select').selectOption(mach.origin);
  await page.waitForFunction((o) => window.illum.state.origin === o, mach.origin);
  await settled();
  const { scene } = await page.evaluate(() => window.illum.state);
  const h = scene.image?.height ?? 600;
  const rowY = Math.floor(h * 0.375);
  await clickPixel(10, rowY, ['Shift']);
  await page.waitForFunction((r) => /^row \d+,/.test(document.getElementById('profile-info').textContent), rowY, { timeout: 60000 });
  const picked = await page.evaluate(() => window.illum.profiled.row);
  assert.ok(Math.abs(picked - rowY) <= 1, `shift-click picked row ${picked}, not ${rowY}`);
  const lit = await page.evaluate(() => {
    const c = document.getElementById('profile-plot');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let orange = 0, blue = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] > 200 && d[i + 1] > 120 && d[i + 1] < 200 && d[i + 2] < 120) orange++;
      if (d[i] < 140 && d[i + 1] > 140 && d[i + 2] > 200) blue++;
    }
    return { orange, blue };
  });
  assert.ok(lit.orange > 100 && lit.blue > 100, `both curves drawn: ${JSON.stringify(lit)}`);
  const prof = await page.evaluate(() => window.illum.profiled);
  assert.equal(prof.gouraud.length, prof.width);
  assert.equal(prof.phong.length, prof.width);
  assert.ok(prof.gouraud.some((g, i) => g.some((c, k) => Math.abs(c - prof.phong[i][k]) > 1e-4)), 'Gouraud and Phong differ along the row');
  const r = await page.locator('#profile-row-num').inputValue();
  assert.equal(Number(r), picked);
  // Drag across the plot: columns 30 to 250 (the cylinder), as the scene's comment does.
  const plot = await page.locator('#profile-plot').boundingBox();
  const colX = (c) => plot.x + 46 + (c / (prof.width - 1)) * (plot.width - 56);
  await page.mouse.move(colX(30), plot.y + 100);
  await page.mouse.down();
  await page.mouse.move(colX(250), plot.y + 100, { steps: 5 });
  await page.mouse.up();
  await page.waitForFunction(() => /columns (2[0-9]|3[0-9])–2(4|5)\d/.test(document.getElementById('profile-info').textContent));
  await shot('profile.png');
});

test("a value the server refuses is reported, and a choice removes the keys it no longer allows", async () => {
  await openGroup('sec:display');
  await row('display.transfer').locator('select').selectOption('gamma');
  await settled();
  assert.equal((await page.evaluate(() => window.illum.state)).scene.display.gamma, 2.2, 'gamma filled in');
  const before = await canvasRgb();
  const gamma = row('display.gamma').locator('input[type=number]');
  await gamma.fill('-1');
  await gamma.press('Enter');
  await page.waitForFunction(() => window.illum.error !== null && window.illum.settled());
  const status = await page.locator('#status').textContent();
  assert.match(status, /gamma/, `the error names the key: ${status}`);
  assert.ok((await canvasRgb()).rgb.equals(before.rgb), 'the last good image stays');
  await row('display.transfer').locator('select').selectOption('linear');
  await settled();
  const display = (await page.evaluate(() => window.illum.state)).scene.display ?? {};
  assert.equal(display.gamma, undefined, 'gamma left with its transfer curve');
});

test('add a light, change its type, remove it', async () => {
  await openGroup('sec:lights');
  const n = (await page.evaluate(() => window.illum.state)).scene.lights.length;
  await page.locator('#add-light-type').selectOption('spot');
  await page.locator('#add-light').click();
  await settled();
  let lights = (await page.evaluate(() => window.illum.state)).scene.lights;
  assert.equal(lights.length, n + 1);
  assert.equal(lights[n].type, 'spot');
  assert.equal(await row(`lights.${n}.cone`).count(), 1, 'a spot shows its cone');
  await row(`lights.${n}.type`).locator('select').selectOption('point');
  await settled();
  lights = (await page.evaluate(() => window.illum.state)).scene.lights;
  assert.equal(lights[n].type, 'point');
  assert.equal(lights[n].cone, undefined, 'the cone left with the spot');
  assert.equal(await row(`lights.${n}.cone`).count(), 0, "a point light's controls hide the cone");
  await page.locator(`details[data-id="light:${n}"] > summary button`).click();
  await settled();
  assert.equal((await page.evaluate(() => window.illum.state)).scene.lights.length, n);
});

test('upload a scene with its OBJ', async () => {
  const dir = path.join(TMP, 'up');
  fs.mkdirSync(dir);
  fs.writeFileSync(path.join(dir, 'tet.obj'), 'v 0 1 0\nv -1 -0.5 0.8\nv 1 -0.5 0.8\nv 0 -0.5 -1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n');
  fs.writeFileSync(path.join(dir, 'tet.toml'), '[image]\nwidth = 160\nheight = 120\n\n[[lights]]\ntype = "point"\nposition = [2, 3, 4]\n\n[[objects]]\nmesh = "tet.obj"\n');
  await page.locator('#upload').setInputFiles([path.join(dir, 'tet.toml'), path.join(dir, 'tet.obj')]);
  await page.waitForFunction(() => window.illum.state.origin.startsWith('upload/'));
  await settled();
  const img = await canvasRgb();
  assert.deepEqual([img.width, img.height], [160, 120]);
  assert.ok(img.rgb.some((v) => v > 40), 'the uploaded mesh is lit');
});

test('the ray tracer refines progressively: scale 8, 4, 2, 1', async () => {
  await openGroup('sec:render');
  const from = renders.bodies.length;
  await row('render.renderer').locator('select').selectOption('raytrace');
  await settled(120000);
  const scales = renders.bodies.slice(from).map((b) => b.view.scale);
  assert.deepEqual(scales.slice(-4), [8, 4, 2, 1]);
  const img = await canvasRgb();
  assert.deepEqual([img.width, img.height], [160, 120]);
});
