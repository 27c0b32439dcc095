// Every sample scene we ship (www/scenes/*.glb, written by `make scenes`) passes the Khronos
// glTF validator (npm's gltf-validator) with no error and no warning; and the check is not
// vacuous: the same file with its position accessor's bounds wrong, or cut short, fails it.
// Run by `make test-scenes` (part of `make test`).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';

const SCENES = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../www/scenes');
const files = readdirSync(SCENES).filter((f) => f.endsWith('.glb')).sort();

async function report(bytes) {
  return validator.validateBytes(new Uint8Array(bytes));
}

function problems(result) {
  return result.issues.messages.filter((m) => m.severity <= 1).map((m) => `${m.code} at ${m.pointer}: ${m.message}`);
}

test('there are sample scenes to check', () => {
  assert.ok(files.includes('paper-room.glb'), `www/scenes/ holds ${files.join(', ') || 'nothing'}: run make scenes`);
});

for (const file of files) {
  test(`${file} passes the Khronos validator`, async () => {
    const result = await report(readFileSync(path.join(SCENES, file)));
    console.log(`# ${file}: ${result.issues.numErrors} errors, ${result.issues.numWarnings} warnings, ${result.issues.numInfos} infos (validator ${validator.version()})`);
    assert.deepEqual(problems(result), []);
  });
}

test('the validator refuses a broken copy of a sample scene', async () => {
  const bytes = readFileSync(path.join(SCENES, 'paper-room.glb'));
  // The JSON chunk: its length at byte 12, its text from byte 20.
  const jsonLength = bytes.readUInt32LE(12);
  const document = JSON.parse(bytes.subarray(20, 20 + jsonLength).toString('utf8'));
  document.accessors[0].max = document.accessors[0].max.map((v) => v - 1);
  let text = Buffer.from(JSON.stringify(document));
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const rest = bytes.subarray(20 + jsonLength);
  const header = Buffer.alloc(20);
  header.write('glTF', 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(20 + text.length + rest.length, 8);
  header.writeUInt32LE(text.length, 12);
  header.write('JSON', 16);
  const wrongBounds = await report(Buffer.concat([header, text, rest]));
  assert.ok(wrongBounds.issues.numErrors > 0, 'wrong accessor bounds are an error');
  const cut = await report(bytes.subarray(0, bytes.length - 1000));
  assert.ok(cut.issues.numErrors > 0, 'a file cut short is an error');
});
