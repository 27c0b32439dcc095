// `make package`: assembles the npm package in target/package/stage/ from www/ (the element, the
// component, their types and the two optimised builds make web wrote; never www/lab-pkg/),
// this folder's package.json and README.md and the repository's LICENSE, runs `npm pack`
// there, and writes target/package/video-reflection-VERSION.tgz and size.json (the tarball's
// size, unpacked size and file count, and each build's .wasm as served and gzipped), whose
// figures it prints. The version is the crate's, from Cargo.toml.

import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const OUT = path.join(ROOT, 'target/package');
const STAGE = path.join(OUT, 'stage');
// Each build, and where video-reflection.js loads it.
const BUILDS = {
  'pkg-webgpu': 'WebGPU only: where the browser gives a WebGPU adapter',
  pkg: 'WebGPU and WebGL2: where it gives none, or with `backend="webgl2"`',
};

function fail(message) {
  console.error(`make package: ${message}`);
  process.exit(1);
}

function crateVersion() {
  const cargo = readFileSync(path.join(ROOT, 'Cargo.toml'), 'utf8');
  const section = cargo.slice(cargo.indexOf('\n[package]'));
  const version = /^version\s*=\s*"([^"]+)"/m.exec(section)?.[1];
  if (!version) fail('Cargo.toml has no [package] version');
  return version;
}

const template = JSON.parse(readFileSync(path.join(ROOT, 'package/package.json'), 'utf8'));
const manifest = { ...template, version: crateVersion() };

rmSync(STAGE, { recursive: true, force: true });
for (const file of manifest.files) {
  const from = path.join(ROOT, 'www', file);
  if (!existsSync(from)) fail(`www/${file} is missing: run make web`);
  mkdirSync(path.dirname(path.join(STAGE, file)), { recursive: true });
  copyFileSync(from, path.join(STAGE, file));
}

// The README's table of what a page downloads, measured on the files packed.
const wasmSizes = Object.fromEntries(
  Object.keys(BUILDS).map((build) => {
    const wasm = readFileSync(path.join(STAGE, build, 'video_reflection_bg.wasm'));
    return [build, { wasm_bytes: wasm.length, wasm_gzip_bytes: gzipSync(wasm, { level: 9 }).length }];
  }),
);
const kB = (bytes) => `${(bytes / 1000).toFixed(0)} kB`;
const table = [
  '| build | loaded | .wasm | gzipped |',
  '|---|---|---|---|',
  ...Object.entries(BUILDS).map(([build, where]) => `| \`${build}/\` | ${where} | ${kB(wasmSizes[build].wasm_bytes)} | ${kB(wasmSizes[build].wasm_gzip_bytes)} |`),
].join('\n');
const readme = readFileSync(path.join(ROOT, 'package/README.md'), 'utf8');
if (!readme.includes('{{SIZES}}')) fail('package/README.md has no {{SIZES}} placeholder');
writeFileSync(path.join(STAGE, 'README.md'), readme.replace('{{SIZES}}', table));
copyFileSync(path.join(ROOT, 'LICENSE'), path.join(STAGE, 'LICENSE'));
writeFileSync(path.join(STAGE, 'package.json'), `${JSON.stringify(manifest, null, 2)}\n`);

for (const old of readdirSync(OUT).filter((f) => f.endsWith('.tgz'))) rmSync(path.join(OUT, old));
const [packed] = JSON.parse(execFileSync('npm', ['pack', '--json', '--pack-destination', OUT], { cwd: STAGE, encoding: 'utf8' }));
const tarball = path.join(OUT, packed.filename);
const size = {
  tarball: packed.filename,
  tarball_bytes: statSync(tarball).size,
  unpacked_bytes: packed.unpackedSize,
  files: packed.entryCount,
  builds: wasmSizes,
};
writeFileSync(path.join(OUT, 'size.json'), `${JSON.stringify(size, null, 2)}\n`);
console.log(
  `${path.relative(ROOT, tarball)}: ${size.tarball_bytes} B packed, ${size.unpacked_bytes} B unpacked, ${size.files} files; ` +
    Object.entries(wasmSizes).map(([b, s]) => `${b}/ .wasm ${s.wasm_bytes} B, ${s.wasm_gzip_bytes} B gzipped`).join('; '),
);
