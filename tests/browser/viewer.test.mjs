// SPDX-License-Identifier: MIT
// The report's WebGL viewer in a real browser: headless Chromium (Debian's /usr/bin/chromium)
// driven by playwright-core opens a report written by `glossprint report`, finds no console
// error and no request for anything outside the file, moves the slider and drags the print, and
// checks that what the viewer draws at three half angles matches `glossprint render` for the
// same frames, read back from the canvas. It also measures the viewer's frame rate.
//
//   node tests/browser/viewer.test.mjs PATH/TO/glossprint
//
// Exit 77 (skipped) when Chromium or playwright-core is missing, unless CI=true: then it fails.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';

const CHROMIUM = process.env.GP_CHROMIUM || '/usr/bin/chromium';
const GLOSSPRINT_ARG = process.argv[2] || process.env.GLOSSPRINT;
const GLOSSPRINT = GLOSSPRINT_ARG && path.resolve(GLOSSPRINT_ARG);
// The agreement the viewer must reach with the C renderer, in 8-bit sRGB levels: the tables'
// interpolation in log(alpha) and float32 arithmetic leave well under one level before the
// canvas rounds to 8 bits, so a pixel may differ by one level where the two round differently.
const MAX_LEVELS = 1;
const MAX_MEAN_LEVELS = 0.05;
// Between the dense frames the viewer interpolates D and S linearly in the half angle.
const OFF_GRID_MAX_LEVELS = 3;

function unavailable(why) {
  if (process.env.CI === 'true') {
    console.error(`viewer.test: ${why} (CI=true: failing instead of skipping)`);
    process.exit(1);
  }
  console.log(`viewer.test: skipped: ${why}`);
  process.exit(77);
}

if (!GLOSSPRINT || !fs.existsSync(GLOSSPRINT)) {
  console.error('viewer.test: usage: node viewer.test.mjs PATH/TO/glossprint');
  process.exit(1);
}
if (!fs.existsSync(CHROMIUM)) unavailable(`${CHROMIUM} is missing (apt-get install chromium)`);
let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  unavailable('playwright-core is missing (npm ci in tests/browser)');
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'gp-browser-'));
after(() => fs.rmSync(work, { recursive: true, force: true }));

// An uncompressed 8-bit RGBA TIFF with the fourth sample an extra one: the ink map's format.
function writeInkTiff(file, width, height, inks) {
  const entries = [
    [256, 4, 1, width], [257, 4, 1, height], [258, 3, 4, 0], [259, 3, 1, 1], [262, 3, 1, 2],
    [273, 4, 1, 0], [277, 3, 1, 4], [278, 4, 1, height], [279, 4, 1, inks.length],
    [284, 3, 1, 1], [338, 3, 1, 0]];
  const ifdSize = 2 + entries.length * 12 + 4;
  const bitsAt = 8 + ifdSize, dataAt = bitsAt + 8;
  const buf = Buffer.alloc(dataAt + inks.length);
  buf.write('II', 0, 'latin1');
  buf.writeUInt16LE(42, 2);
  buf.writeUInt32LE(8, 4);
  buf.writeUInt16LE(entries.length, 8);
  entries.forEach(([tag, type, count, value], i) => {
    const at = 10 + i * 12;
    if (tag === 258) value = bitsAt;
    if (tag === 273) value = dataAt;
    buf.writeUInt16LE(tag, at);
    buf.writeUInt16LE(type, at + 2);
    buf.writeUInt32LE(count, at + 4);
    if (type === 3 && count === 1) buf.writeUInt16LE(value, at + 8);
    else buf.writeUInt32LE(value, at + 8);
  });
  for (let i = 0; i < 4; i++) buf.writeUInt16LE(8, bitsAt + 2 * i);
  Buffer.from(inks).copy(buf, dataAt);
  fs.writeFileSync(file, buf);
}

// Inks that cover every channel on and between the gamut's levels, with runs of repeats.
function testInks(width, height) {
  const inks = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const i = (y * width + x) * 4, bx = x >> 1;
      inks[i] = Math.round(bx * 255 / (width / 2 - 1));
      inks[i + 1] = Math.round(y * 255 / (height - 1));
      inks[i + 2] = (bx * 37 + y * 11) % 256;
      inks[i + 3] = Math.round(((bx + y) % 32) * 255 / 31);
    }
  return inks;
}

// A PNG reader for what gp_image_write writes: 8-bit RGB, not interlaced.
function readPng(file) {
  const b = fs.readFileSync(file);
  assert.equal(b.toString('latin1', 1, 4), 'PNG');
  let at = 8, width = 0, height = 0;
  const idat = [];
  while (at < b.length) {
    const len = b.readUInt32BE(at), type = b.toString('latin1', at + 4, at + 8);
    const body = b.subarray(at + 8, at + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      assert.equal(body[8], 8, 'PNG bit depth');
      assert.equal(body[9], 2, 'PNG colour type RGB');
      assert.equal(body[12], 0, 'PNG interlace');
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    at += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat)), bpp = 3, stride = width * bpp;
  const out = new Uint8Array(width * height * bpp);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= bpp ? out[y * stride + x - bpp] : 0;
      const up = y > 0 ? out[(y - 1) * stride + x] : 0;
      const c = y > 0 && x >= bpp ? out[(y - 1) * stride + x - bpp] : 0;
      let v = src[x];
      if (f === 1) v += a;
      else if (f === 2) v += up;
      else if (f === 3) v += (a + up) >> 1;
      else if (f === 4) {
        const p = a + up - c, pa = Math.abs(p - a), pb = Math.abs(p - up), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : (pb <= pc ? up : c);
      }
      out[y * stride + x] = v & 255;
    }
  }
  return { width, height, data: out };
}

function compare(png, canvas) {
  assert.equal(canvas.width, png.width);
  assert.equal(canvas.height, png.height);
  let max = 0, sum = 0, over = 0;
  const n = png.width * png.height;
  for (let i = 0; i < n; i++)
    for (let c = 0; c < 3; c++) {
      const d = Math.abs(png.data[i * 3 + c] - canvas.data[i * 4 + c]);
      max = Math.max(max, d);
      sum += d;
      if (d > 1) over++;
    }
  return { max, mean: sum / (3 * n), over };
}

function run(args) {
  return execFileSync(GLOSSPRINT, args, { cwd: work, stdio: ['ignore', 'pipe', 'pipe'] });
}

// A print's few inks: 256 of testInks' repeated over the map (prints repeat their inks, and
// with few of them the viewer evaluates their gamut samples in the inks' pass).
function paletteInks(width, height) {
  const palette = testInks(64, 4), inks = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const k = ((x >> 2) * 7 + y * 13) % 256;
      inks.set(palette.subarray(k * 4, k * 4 + 4), (y * width + x) * 4);
    }
  return inks;
}

const W = 160, H = 96;
const inkmaps = { many: path.join(work, 'inks.tif'), few: path.join(work, 'few.tif') };
writeInkTiff(inkmaps.many, W, H, testInks(W, H));
writeInkTiff(inkmaps.few, W, H, paletteInks(W, H));
// Two viewings: the default (light moves, one exposure for all frames: bright near the mirror
// direction, dark beyond) at three frames near the mirror, and the print turning under a fixed
// light with per-frame normalization (every frame bright) at three frames across the sweep.
// Each viewer path is checked: a samples' pass (many inks), the inks evaluating their samples
// (few inks), and the single pass of GPUs without float render targets.
const CASES = [
  { name: 'light', viewing: [], frames: [0, 1, 2], offGrid: 3.3, inks: 'many', hash: '',
    path: 'samples' },
  { name: 'tilt', viewing: ['--scenario', 'tilt', '--normalize', 'frame'], frames: [0, 7, 15],
    offGrid: 12.345, inks: 'few', hash: '', path: 'inks' },
  { name: 'single', viewing: ['--scenario', 'tilt'], frames: [0, 1, 19], offGrid: 1.7,
    inks: 'many', hash: '#single-pass', path: 'single' }];
for (const c of CASES) {
  const inkmap = inkmaps[c.inks];
  c.report = path.join(work, `${c.name}.html`);
  run(['report', inkmap, '-o', c.report, '--quiet', ...c.viewing]);
  for (const t of c.frames)
    run(['render', inkmap, '--frame', String(t), '-o', path.join(work, `${c.name}${t}.png`), ...c.viewing]);
  run(['render', inkmap, '--half-angle', String(c.offGrid), '-o', path.join(work, `${c.name}-off.png`), ...c.viewing]);
}

// The frame rate on a real print: the bundled photograph (1024 x 512) printed by
// `glossprint print` (measured, never asserted).
const BUNDLED = path.join(path.dirname(new URL(import.meta.url).pathname), '..', '..', 'data',
                          'courtyard.exr');
const BIG = { inks: path.join(work, 'courtyard.tif'), report: path.join(work, 'courtyard.html') };
run(['print', BUNDLED, '-o', BIG.inks, '--quiet']);
run(['report', BIG.inks, '-o', BIG.report, '--quiet']);

function meanLevel(png) {
  let s = 0;
  for (const v of png.data) s += v;
  return s / png.data.length;
}

async function launch() {
  const profile = fs.mkdtempSync(path.join(work, 'profile-'));
  return chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1200, height: 900 },
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--no-first-run', '--force-color-profile=srgb']
  });
}

for (const c of CASES)
test(`the viewer matches glossprint render (${c.name})`, { timeout: 300000 }, async () => {
  const context = await launch();
  try {
    const page = await context.newPage();
    const problems = [], requests = [];
    page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push(`${m.type()}: ${m.text()}`); });
    page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
    page.on('request', (r) => { if (!/^(file|data|blob):/.test(r.url())) requests.push(r.url()); });
    await page.goto('file://' + c.report + c.hash);
    const info = await page.evaluate(async () => {
      const v = await window.glossprintViewer.ready;
      return { error: v.error, twoPass: v.twoPass, samplesPass: v.samplesPass, range: v.range,
               frames: v.frames, inks: v.distinctInks, renderer: v.renderer };
    });
    assert.equal(info.error, null, `the viewer failed: ${info.error}`);
    const took = !info.twoPass ? 'single' : (info.samplesPass ? 'samples' : 'inks');
    assert.equal(took, c.path, 'the viewer took another path');
    assert.deepEqual(info.range, [0, 45]);

    // The slider moves the light: the half angle and the picture change.
    const before = await page.evaluate(() => Array.from(window.glossprintViewer.readPixels().data.slice(0, 4 * 160 * 8)));
    await page.locator('#gp-half-angle').fill('500');
    const h = await page.evaluate(() => window.glossprintViewer.halfAngle());
    assert.ok(Math.abs(h - 22.5) < 1e-9, `slider at 500/1000 gives half angle ${h}`);
    assert.match(await page.locator('#gp-readout').textContent(), /half angle 22\.50/);
    const afterSlide = await page.evaluate(() => Array.from(window.glossprintViewer.readPixels().data.slice(0, 4 * 160 * 8)));
    assert.notDeepEqual(afterSlide, before);
    // So does dragging across the print.
    const box = await page.locator('#gp-canvas').boundingBox();
    await page.mouse.move(box.x + box.width * 0.5, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.25, box.y + box.height / 2, { steps: 4 });
    await page.mouse.up();
    const dragged = await page.evaluate(() => window.glossprintViewer.halfAngle());
    assert.ok(dragged < h - 5, `dragging left moves the half angle from ${h} to ${dragged}`);

    const draw = (a) => page.evaluate((ha) => {
      window.glossprintViewer.setHalfAngle(ha);
      const p = window.glossprintViewer.readPixels();
      return { width: p.width, height: p.height, data: Array.from(p.data) };
    }, a);
    const results = [];
    for (const t of c.frames) {
      const ha = info.frames[t], png = readPng(path.join(work, `${c.name}${t}.png`));
      const d = compare(png, await draw(ha));
      results.push({ frame: t, half_angle: +ha.toFixed(3), mean_level: +meanLevel(png).toFixed(1), ...d });
      assert.ok(d.max <= MAX_LEVELS && d.mean <= MAX_MEAN_LEVELS,
                `frame ${t} (${ha} degrees): max ${d.max}, mean ${d.mean.toFixed(4)} levels`);
    }
    const off = compare(readPng(path.join(work, `${c.name}-off.png`)), await draw(c.offGrid));
    assert.ok(off.max <= OFF_GRID_MAX_LEVELS, `half angle ${c.offGrid} (between frames): max ${off.max}`);

    const fps = await page.evaluate(() => window.glossprintViewer.frameRate(60));
    assert.deepEqual(problems, [], 'console errors or warnings');
    assert.deepEqual(requests, [], 'the report fetched something');
    console.log(`viewer.test ${c.name}: ` + JSON.stringify({
      renderer: info.renderer, path: took, distinct_inks: info.inks, size: [W, H],
      frames: results, off_grid: { half_angle: c.offGrid, ...off }, fps: fps.fps,
      draw_ms: fps.drawMs }));
  } finally {
    await context.close();
  }
});

test('frame rate on the bundled photograph\'s print', { timeout: 300000 }, async () => {
  const context = await launch();
  try {
    const page = await context.newPage();
    const problems = [];
    page.on('pageerror', (e) => problems.push(e.message));
    await page.goto('file://' + BIG.report);
    const info = await page.evaluate(async () => {
      const v = await window.glossprintViewer.ready;
      const c = document.getElementById('gp-canvas');
      return { error: v.error, inks: v.distinctInks, size: [c.width, c.height] };
    });
    assert.equal(info.error, null);
    const fps = await page.evaluate(() => window.glossprintViewer.frameRate(60));
    assert.deepEqual(problems, []);
    console.log('viewer.test courtyard: ' + JSON.stringify({ size: info.size,
      html_bytes: fs.statSync(BIG.report).size, distinct_inks: info.inks, fps: fps.fps,
      draw_ms: fps.drawMs }));
  } finally {
    await context.close();
  }
});
