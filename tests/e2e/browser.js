// Shared set-up for the end-to-end tests: Debian's Chromium driven by playwright-core, with
// the flags of shared/PLATFORM.md. `webgpu` gives SwiftShader's WebGPU adapter; `webgl2`
// launches without --enable-unsafe-webgpu, so navigator.gpu exists but yields no adapter and
// the page must fall back to WebGL2 by itself.

import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const OUT_DIR = process.env.E2E_OUT ? path.resolve(process.env.E2E_OUT) : path.join(ROOT, 'target/e2e');

const COMMON = [
  '--enable-unsafe-swiftshader',
  '--enable-features=Vulkan',
  '--use-vulkan=swiftshader',
  '--use-angle=swiftshader',
  '--autoplay-policy=no-user-gesture-required',
  '--use-fake-ui-for-media-stream',
  '--use-fake-device-for-media-stream',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
  '--disable-background-timer-throttling',
  '--disable-renderer-backgrounding',
  '--disable-backgrounding-occluded-windows',
];

export async function launch(backend) {
  const args = backend === 'webgpu' ? ['--enable-unsafe-webgpu', ...COMMON] : COMMON;
  return chromium.launch({ executablePath: CHROMIUM, headless: true, args });
}

/** A browser with WebGL switched off and no WebGPU adapter: nothing to draw with. */
export async function launchWithout3d() {
  return chromium.launch({ executablePath: CHROMIUM, headless: true, args: [...COMMON, '--disable-webgl', '--disable-3d-apis'] });
}

/** Decodes a PNG buffer to { width, height, data: RGBA Uint8Array }. */
export function decodePng(buffer) {
  const png = PNG.sync.read(buffer);
  return { width: png.width, height: png.height, data: png.data };
}

export function saveScreenshot(name, buffer) {
  mkdirSync(OUT_DIR, { recursive: true });
  const file = path.join(OUT_DIR, name);
  writeFileSync(file, buffer);
  return file;
}

/** Mean absolute difference of RGB over the pixels of `mask(x, y)`, 0..255. */
export function meanDiff(a, b, mask) {
  let sum = 0;
  let n = 0;
  for (let y = 0; y < a.height; y += 1) {
    for (let x = 0; x < a.width; x += 1) {
      if (mask && !mask(x, y)) continue;
      const i = 4 * (y * a.width + x);
      sum += Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
      n += 3;
    }
  }
  return n ? sum / n : 0;
}

/** Mean RGB brightness and its spread over `mask`. */
export function brightness(img, mask) {
  let sum = 0;
  let sq = 0;
  let n = 0;
  for (let y = 0; y < img.height; y += 1) {
    for (let x = 0; x < img.width; x += 1) {
      if (mask && !mask(x, y)) continue;
      const i = 4 * (y * img.width + x);
      const v = (img.data[i] + img.data[i + 1] + img.data[i + 2]) / 3;
      sum += v;
      sq += v * v;
      n += 1;
    }
  }
  const mean = n ? sum / n : 0;
  return { mean, std: n ? Math.sqrt(Math.max(0, sq / n - mean * mean)) : 0, n };
}

/** Whether (x, y) is inside the convex polygon `poly` ([[x, y], ...]) shrunk by `margin` px. */
export function insidePolygon(poly, margin = 0) {
  const n = poly.length;
  // Signed area tells the winding.
  let area = 0;
  for (let i = 0; i < n; i += 1) {
    const [x0, y0] = poly[i];
    const [x1, y1] = poly[(i + 1) % n];
    area += x0 * y1 - x1 * y0;
  }
  const sign = Math.sign(area) || 1;
  const edges = poly.map(([x0, y0], i) => {
    const [x1, y1] = poly[(i + 1) % n];
    const len = Math.hypot(x1 - x0, y1 - y0) || 1;
    return { x0, y0, dx: (x1 - x0) / len, dy: (y1 - y0) / len };
  });
  return (x, y) => {
    const px = x + 0.5;
    const py = y + 0.5;
    return edges.every((e) => sign * (e.dx * (py - e.y0) - e.dy * (px - e.x0)) >= margin);
  };
}
