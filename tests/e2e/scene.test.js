// A user's glTF scene in the page, on both backends (issue 24): the component's
// loadScene(address) reads www/scenes/paper-room.glb (make scenes) and draws it as it draws the
// built-in room; what was found is summarised; a file that is not glTF is refused with kind
// input and the scene kept; and a lost WebGL context is rebuilt with the glTF scene, not the
// built-in room. Run by `make test-e2e`.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { crc32, deflateSync } from 'node:zlib';
import path from 'node:path';
import { brightness, canvasPixels, meanDiff, openDemo, ROOT, waitFrames } from './browser.js';
import { closePagesAfterEach, describeEachBackend, serveRepository } from './suite.js';

const T = { timeout: 180_000 };
// Mean absolute RGB difference (0-255) between the built-in room and the same room read from
// its .glb, paused on one video frame: the same triangles, camera and light (natively, every
// method: 0.000, tests/scene_import.rs), so what differs is rounding at edges. A missing
// object or a floor of the wrong colour differs by tens.
const SAME_PICTURE = 1;
const PAPER_ROOM = '/www/scenes/paper-room.glb';

const server = serveRepository();
const keepPage = closePagesAfterEach();

async function open(browser) {
  const demo = await openDemo(browser, `${server.url}/index.html`);
  keepPage(demo.page);
  await demo.page.evaluate(() => document.getElementById('video').pause());
  await waitFrames(demo.page, 3);
  return demo;
}

/** What the view draws from: vertices, and whether the budget (the built-in room's) applies. */
async function drawn(page) {
  return page.evaluate(() => {
    const view = window.videoReflection.view;
    let budget = 'accepted';
    try {
      view.setVertexBudget(view.vertexBudget);
    } catch (err) {
      budget = `${err.kind}: ${err.message}`;
    }
    return { vertices: view.stats().vertexCount, budget };
  });
}

/** The page's messages, as text. */
async function messages(page) {
  return page.$$eval('#messages .message', (items) => items.map((i) => i.firstChild.textContent));
}

/** The committed showroom's two chunks: its glTF JSON, parsed, and its binary chunk. */
function showroomChunks() {
  const glb = readFileSync(path.join(ROOT, 'www/scenes/showroom.glb'));
  const jsonLength = glb.readUInt32LE(12);
  const binStart = 20 + jsonLength;
  return {
    document: JSON.parse(glb.subarray(20, binStart).toString('utf8')),
    // After the binary chunk's own header: its length and its type.
    bin: glb.subarray(binStart + 8, binStart + 8 + glb.readUInt32LE(binStart)),
  };
}

/** A .glb of `document` and `bin`, each chunk padded to 4 bytes as the format requires. */
function glbOf(document, bin) {
  const chunk = (data, type, pad) => {
    const padded = Buffer.concat([data, Buffer.alloc((4 - (data.length % 4)) % 4, pad)]);
    const header = Buffer.alloc(8);
    header.writeUInt32LE(padded.length, 0);
    header.write(type, 4, 'latin1');
    return Buffer.concat([header, padded]);
  };
  const body = Buffer.concat([chunk(Buffer.from(JSON.stringify(document), 'utf8'), 'JSON', 0x20), chunk(bin, 'BIN\0', 0)]);
  const header = Buffer.alloc(12);
  header.write('glTF', 0, 'latin1');
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + body.length, 8);
  return Buffer.concat([header, body]);
}

/** The showroom with its floor's mirror mark taken off, so that its wall mirror, which does
 * not face up, is the mirror drawn (as lab/src/showroom.rs's showroom_with_a_wall_mirror):
 * the .glb's bytes, as a list. */
function showroomWithAWallMirror() {
  const { document, bin } = showroomChunks();
  for (const node of document.nodes) if (node.name === 'floor') delete node.extras;
  return [...glbOf(document, bin)];
}

/** The showroom with a rough floor (its mirror mark's roughness 0.3): the .glb's bytes, as a
 * list. */
function roughShowroom() {
  const { document, bin } = showroomChunks();
  for (const node of document.nodes) if (node.name === 'floor') node.extras = { mirror: { roughness: 0.3, reflectivity: 0.6 } };
  return [...glbOf(document, bin)];
}

/** A PNG file of `width` x `height` RGBA8 `rgba` (rows top first), as an encoder writes one. */
function pngOf(width, height, rgba) {
  const chunk = (type, data) => {
    const out = Buffer.alloc(12 + data.length);
    out.writeUInt32BE(data.length, 0);
    out.write(type, 4, 'latin1');
    data.copy(out, 8);
    out.writeUInt32BE(crc32(out.subarray(4, 8 + data.length)), 8 + data.length);
    return out;
  };
  const header = Buffer.alloc(13);
  header.writeUInt32BE(width, 0);
  header.writeUInt32BE(height, 4);
  header.set([8, 6, 0, 0, 0], 8); // 8 bits, RGBA, deflate, no filter choice, no interlace
  const rows = [];
  for (let y = 0; y < height; y += 1) rows.push(Buffer.from([0]), Buffer.from(rgba.subarray(4 * width * y, 4 * width * (y + 1))));
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk('IHDR', header),
    chunk('IDAT', deflateSync(Buffer.concat(rows))),
    chunk('IEND', Buffer.alloc(0)),
  ]);
}

/** The showroom with its side walls' image replaced by `png`, appended to the binary chunk:
 * the .glb's bytes, as a list. */
function showroomWithWallImage(png) {
  const { document, bin } = showroomChunks();
  const offset = Math.ceil(bin.length / 4) * 4;
  const grown = Buffer.concat([bin, Buffer.alloc(offset - bin.length), png]);
  document.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: png.length });
  document.images[0] = { bufferView: document.bufferViews.length - 1, mimeType: 'image/png' };
  document.buffers[0].byteLength = grown.length;
  return [...glbOf(document, grown)];
}

/** The showroom with its side screen's mark taken off: a white panel on the wall, a solid like
 * any other, and the scene has one screen. The .glb's bytes, as a list. */
function showroomWithOneScreen() {
  const { document, bin } = showroomChunks();
  for (const node of document.nodes) if (node.name === 'Screen side') delete node.extras;
  return [...glbOf(document, bin)];
}

/** The showroom with no mirror: both marks taken off and the wall mirror's metal made
 * plain, so that no convention finds one. The .glb's bytes, as a list. */
function showroomWithoutAMirror() {
  const { document, bin } = showroomChunks();
  for (const node of document.nodes) delete node.extras?.mirror;
  for (const material of document.materials) material.pbrMetallicRoughness.metallicFactor = 0;
  return [...glbOf(document, bin)];
}

/** The showroom as a .gltf beside its .bin, written under target/e2e/gltf/ (the test server
 * serves the repository): the .glb's JSON with its buffer named by URI, and its binary chunk
 * as the file. Returns the two files' bytes and the .gltf's address. */
function showroomAsGltf() {
  const { document, bin } = showroomChunks();
  document.buffers[0].uri = 'showroom.bin';
  const gltf = Buffer.from(JSON.stringify(document), 'utf8');
  const folder = path.join(ROOT, 'target/e2e/gltf');
  mkdirSync(folder, { recursive: true });
  writeFileSync(path.join(folder, 'showroom.gltf'), gltf);
  writeFileSync(path.join(folder, 'showroom.bin'), bin);
  return { gltf: [...gltf], bin: [...bin], address: '/target/e2e/gltf/showroom.gltf' };
}

/** Drops a file named `name` holding `bytes` (an address to fetch them from, or a byte list)
 * on the page, as a user drags one from the desktop. */
async function drop(page, name, bytes) {
  await dropFiles(page, [[name, bytes]]);
}

/** Drops several files at once, `[[name, bytes], ...]` as `drop` takes one. */
async function dropFiles(page, files) {
  await page.evaluate(async (list) => {
    const transfer = new DataTransfer();
    for (const [n, b] of list) {
      const data = typeof b === 'string' ? await (await fetch(b)).arrayBuffer() : new Uint8Array(b);
      transfer.items.add(new File([data], n));
    }
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, cancelable: true }));
  }, files);
}

describeEachBackend('a glTF scene', (backend, browser) => {
  /** Loads the .glb `bytes` (a list) on `page`, moves the camera to `camera` (setCamera's
   * arguments), and draws it with each of `methods`: the summary and each method's image,
   * saved as `${backend}-${name}-${screens}-${method}.png`. */
  const drawSceneWith = async (page, bytes, camera, methods, name) => {
    const summary = await page.evaluate(async ([b, c]) => {
      const view = window.videoReflection.view;
      const s = await view.loadScene(new Uint8Array(b));
      view.setCamera(...c);
      return s;
    }, [bytes, camera]);
    const images = {};
    for (const method of methods) {
      await page.evaluate((m) => window.videoReflection.view.setMethod(m), method);
      await waitFrames(page, 3);
      images[method] = await canvasPixels(page, `${backend}-${name}-${summary.screens.length}-${method.replace('@', '')}.png`);
    }
    return { summary, images };
  };

  test('loadScene: the paper room from its .glb draws as the built-in room; a bad file is refused, the scene kept', T, async () => {
    const { page, errors } = await open(browser());
    const builtIn = await canvasPixels(page, `${backend}-scene-built-in.png`);
    const before = await drawn(page);
    assert.equal(before.budget, 'accepted', 'the built-in room takes a vertex budget');

    const summary = await page.evaluate((url) => window.videoReflection.view.loadScene(url), PAPER_ROOM);
    assert.deepEqual(summary, { screens: ['screen'], mirrors: ['floor'], vertices: before.vertices, notes: [] });
    await waitFrames(page, 3);
    const fromFile = await canvasPixels(page, `${backend}-scene-paper-room-glb.png`);
    const difference = meanDiff(builtIn, fromFile);
    console.log(`# ${backend}: the paper room's .glb against the built-in room: ${difference.toFixed(3)} of 255`);
    assert.ok(difference <= SAME_PICTURE, `the .glb draws as the built-in room (mean difference ${difference.toFixed(3)})`);
    const loaded = await drawn(page);
    assert.match(loaded.budget, /^input: vertexBudget: a glTF scene's vertices are its own/, 'the glTF scene is drawn, not the room');

    // Not glTF: refused by name, kind input; the glTF scene stays.
    const refused = await page.evaluate(() => window.videoReflection.view.loadScene(new Uint8Array([1, 2, 3])).then(
      () => 'resolved',
      (err) => `${err.kind}: ${err.message}`,
    ));
    assert.match(refused, /^input: not a glTF 2\.0 file/);
    await waitFrames(page, 2);
    assert.ok(meanDiff(fromFile, await canvasPixels(page)) <= SAME_PICTURE, 'the scene is kept');
    assert.match((await drawn(page)).budget, /glTF scene/);

    assert.deepEqual(await errors(), []);
    if (backend === 'webgl2') {
      // A lost context: the renderer is rebuilt with the glTF scene, not the built-in room.
      await page.evaluate(() => {
        window.loseContext = document.getElementById('scene').getContext('webgl2').getExtension('WEBGL_lose_context');
        window.loseContext.loseContext();
      });
      await page.waitForFunction(() => /WebGL context was lost/.test(document.getElementById('messages').textContent));
      await page.evaluate(() => window.loseContext.restoreContext());
      await page.waitForFunction(() => !/WebGL context was lost/.test(document.getElementById('messages').textContent), null, { timeout: 60_000 });
      await waitFrames(page, 3);
      const rebuilt = await drawn(page);
      assert.match(rebuilt.budget, /glTF scene/, 'rebuilt with the glTF scene');
      assert.equal(rebuilt.vertices, before.vertices);
      // Only what dropping the lost context's objects warns of (as any rebuild does: the
      // page's own lost-context test), no page error.
      const afterLoss = (await errors()).filter((e) => !/delete\w*: object does not belong to this context/.test(e));
      assert.deepEqual(afterLoss, []);
    }
  });

  test('the page: ?scene= draws a glTF scene, a dropped .glb is drawn, a bad one explained with the room kept, and back to the built-in room', T, async () => {
    const { page, errors } = await openDemo(browser(), `${server.url}/index.html?scene=${PAPER_ROOM.slice(1)}`);
    keepPage(page);
    const said = () => messages(page).then((m) => m.join(' | '));
    assert.match(await said(), /Scene www\/scenes\/paper-room\.glb: the video plays on "screen", reflected in "floor"; [\d,]+ vertices\./);
    assert.equal(await page.inputValue('#scene-choice'), PAPER_ROOM.slice(1));
    assert.equal(await page.isDisabled('#complexity'), true, 'a glTF scene has its own vertices');
    assert.match((await drawn(page)).budget, /glTF scene/);
    await page.waitForFunction(() => /[?&]scene=www%2Fscenes%2Fpaper-room\.glb(&|$)/.test(location.search));
    assert.doesNotMatch(await page.evaluate(() => location.search), /verts=/);

    // A dropped file that is not glTF: explained, the glTF scene kept.
    await drop(page, 'bad.glb', [1, 2, 3]);
    await page.waitForFunction(() => /Could not load the scene "bad\.glb"/.test(document.getElementById('messages').textContent));
    assert.match(await said(), /Could not load the scene "bad\.glb": not a glTF 2\.0 file.*The room drawn before is kept/);
    assert.match((await drawn(page)).budget, /glTF scene/);

    // The showroom from the panel: what it draws, said.
    await page.selectOption('#scene-choice', 'www/scenes/showroom.glb');
    await page.waitForFunction(() => /Scene www\/scenes\/showroom\.glb/.test(document.getElementById('messages').textContent));
    assert.match(await said(), /the video plays on "Screen main" and "Screen side", reflected in "floor" and "wall mirror"; [\d,]+ vertices\.(?! Left out)/);
    await page.waitForFunction(() => /[?&]scene=www%2Fscenes%2Fshowroom\.glb(&|$)/.test(location.search));
    const showroom = await canvasPixels(page, `${backend}-scene-showroom.png`);
    assert.ok(brightness(showroom).std > 20, 'the showroom is drawn');

    // Back to the built-in room from the panel.
    await page.selectOption('#scene-choice', '');
    await page.waitForFunction(() => !/[?&]scene=/.test(location.search));
    assert.equal((await drawn(page)).budget, 'accepted', 'the built-in room again');
    assert.equal(await page.isDisabled('#complexity'), false);

    // A dropped .glb: drawn, named in the panel, not in the address (a file has none).
    await drop(page, 'my-room.glb', PAPER_ROOM);
    await page.waitForFunction(() => /Scene "my-room\.glb"/.test(document.getElementById('messages').textContent));
    assert.match((await drawn(page)).budget, /glTF scene/);
    assert.equal(await page.inputValue('#scene-choice'), 'file');
    assert.equal(await page.$eval('#scene-choice', (s) => s.selectedOptions[0].textContent), '"my-room.glb"');
    await waitFrames(page, 3);
    assert.doesNotMatch(await page.evaluate(() => location.search), /scene=/);

    // A scene a method declines (the paper's equations over a wall mirror): chosen before,
    // it gives way to geometric, and the message says why; its radio is disabled, its reason
    // the tooltip; the API refuses it, naming the reason; back in a floor's room it is offered.
    await page.click('#method-geometric-paper');
    assert.equal(await page.evaluate(() => window.videoReflection.view.method), 'geometric-paper');
    await drop(page, 'wall-mirror.glb', showroomWithAWallMirror());
    await page.waitForFunction(() => /Scene "wall-mirror\.glb"/.test(document.getElementById('messages').textContent));
    assert.match(await said(), /reflected in "wall mirror".*geometric-paper cannot draw this scene \(the paper's equations are for a floor, and this scene's mirror does not face up\): geometric draws it/);
    assert.equal(await page.evaluate(() => window.videoReflection.view.method), 'geometric');
    assert.equal(await page.isChecked('#method-geometric'), true);
    assert.equal(await page.isDisabled('#method-geometric-paper'), true);
    assert.match(await page.getAttribute('label[for="method-geometric-paper"]', 'title'), /^Not for this scene: the paper's equations are for a floor/);
    assert.equal(await page.isDisabled('#method-stencil'), false);
    const refused = await page.evaluate(() => {
      try {
        window.videoReflection.view.setMethod('geometric-paper');
        return null;
      } catch (err) {
        return { kind: err.kind, message: err.message };
      }
    });
    assert.equal(refused?.kind, 'input');
    assert.match(refused.message, /geometric-paper cannot draw this scene: the paper's equations are for a floor/);
    assert.deepEqual(await page.evaluate(() => window.videoReflection.view.declinedMethods), {
      'geometric-floor': "it maps the floor to one screen's video, and this scene has several",
      'geometric-paper': "the paper's equations are for a floor, and this scene's mirror does not face up",
    });
    const wall = await canvasPixels(page, `${backend}-scene-wall-mirror.png`);
    assert.ok(brightness(wall).std > 20, 'the wall mirror scene is drawn');
    await page.selectOption('#scene-choice', '');
    await page.waitForFunction(() => !/[?&]scene=/.test(location.search));
    assert.equal(await page.isDisabled('#method-geometric-paper'), false);
    assert.deepEqual(await page.evaluate(() => window.videoReflection.view.declinedMethods), {});
    assert.deepEqual(await errors(), []);

    // The same scene and that method from the address: the method refused with its reason,
    // its radio disabled from the start.
    const folder = path.join(ROOT, 'target/e2e/gltf');
    mkdirSync(folder, { recursive: true });
    writeFileSync(path.join(folder, 'wall-mirror.glb'), Buffer.from(showroomWithAWallMirror()));
    const linked = await openDemo(browser(), `${server.url}/index.html?scene=target/e2e/gltf/wall-mirror.glb&method=geometric-paper`);
    keepPage(linked.page);
    assert.match((await messages(linked.page)).join(' | '), /The method "geometric-paper" in the URL cannot draw this scene: geometric-paper cannot draw this scene: the paper's equations are for a floor/);
    assert.equal(await linked.page.evaluate(() => window.videoReflection.view.method), 'geometric');
    assert.equal(await linked.page.isDisabled('#method-geometric-paper'), true);
  });

  test('several screens: the showroom\'s second screen and its reflection, drawn by every method that claims them as stencil draws them', T, async () => {
    const { page, errors } = await open(browser());
    // Seen from the right, so that the side screen and its reflection fill much of the frame.
    const drawEach = (bytes, methods) => drawSceneWith(page, bytes, [[2.2, 1.5, 3.2], [-3.6, 0.7, -1.2]], methods, 'screens');
    const methods = ['stencil', 'texture@1', 'geometric-occluders', 'geometric'];
    const two = await drawEach([...readFileSync(path.join(ROOT, 'www/scenes/showroom.glb'))], methods);
    assert.deepEqual(two.summary.screens, ['Screen main', 'Screen side']);
    assert.deepEqual(await page.evaluate(() => window.videoReflection.view.declinedMethods), {
      'geometric-floor': "it maps the floor to one screen's video, and this scene has several",
      'geometric-paper': "the paper's equations are for a floor, and this scene has other mirrors",
    });
    const one = await drawEach(showroomWithOneScreen(), ['stencil', 'geometric-occluders']);
    assert.deepEqual(one.summary.screens, ['Screen main']);
    // Where the side screen shows, directly or in the floor: the pixels stencil draws apart
    // from the same room with a white panel there, by more than rounding.
    const width = two.images.stencil.width;
    const a = two.images.stencil.data;
    const b = one.images.stencil.data;
    const second = Array.from({ length: a.length / 4 }, (_, i) => Math.max(...[0, 1, 2].map((c) => Math.abs(a[4 * i + c] - b[4 * i + c]))) > 40);
    const mask = (x, y) => second[y * width + x];
    const shown = second.filter(Boolean).length;
    assert.ok(shown > 2000, `the side screen and its reflection cover ${shown} px of the ${width}-wide frame`);
    const d = (x, y) => meanDiff(x, y, mask);
    // Every method draws the second screen there as stencil does (rounding, and the texture
    // method's resampling), far nearer than the same method does the one-screen room.
    const away = d(two.images['geometric-occluders'], one.images['geometric-occluders']);
    assert.ok(away > 20, `geometric-occluders draws the side screen: the one-screen room differs there by ${away.toFixed(2)}`);
    for (const method of methods.slice(1)) {
      const near = d(two.images.stencil, two.images[method]);
      assert.ok(near < 3, `${method} draws the second screen as stencil does (${near.toFixed(2)}; the one-screen room ${away.toFixed(2)})`);
    }
    // A rough floor under two screens: geometric reflects one screen there, so the change is
    // refused while it is shown, saying why, and the floor kept; a texture method draws it.
    const rough = await page.evaluate(async (b) => {
      const view = window.videoReflection.view;
      await view.loadScene(new Uint8Array(b));
      view.setMethod('geometric');
      let refused = null;
      try {
        view.setRoughness(0.3);
      } catch (err) {
        refused = `${err.kind}: ${err.message}`;
      }
      const kept = view.roughness;
      view.setMethod('texture@1');
      view.setRoughness(0.3);
      return { refused, kept, declined: view.declinedMethods, now: view.roughness };
    }, [...readFileSync(path.join(ROOT, 'www/scenes/showroom.glb'))]);
    assert.match(rough.refused, /^input: geometric cannot draw this scene: on a rough floor it reflects one screen, and this scene has several/);
    assert.equal(rough.kept, 0);
    assert.ok(Math.abs(rough.now - 0.3) < 1e-6, `the texture method takes the rough floor (${rough.now})`);
    assert.match(rough.declined.geometric, /on a rough floor it reflects one screen/);
    assert.deepEqual(await errors(), []);
  });

  test('several mirrors: the side screen seen in the showroom\'s wall mirror, drawn by every method that claims it as stencil draws it', T, async () => {
    const { page, errors } = await open(browser());
    // From the left, towards the wall mirror on the right wall, narrowed onto where it shows
    // the side screen on the left wall behind the eye (nor is that screen seen in the floor,
    // whose image of it is behind the eye too).
    const drawEach = (bytes, methods) => drawSceneWith(page, bytes, [[-2.6, 1.5, 0.0], [3.98, 1.55, -0.55], 25], methods, 'mirrors');
    const methods = ['stencil', 'texture@1', 'geometric-occluders', 'geometric'];
    const two = await drawEach([...readFileSync(path.join(ROOT, 'www/scenes/showroom.glb'))], methods);
    assert.deepEqual(two.summary.mirrors, ['floor', 'wall mirror']);
    const one = await drawEach(showroomWithOneScreen(), ['stencil', 'geometric']);
    // Where the side screen shows in the mirrors: the pixels stencil draws apart from the
    // room whose side screen is a white panel, by more than rounding.
    const width = two.images.stencil.width;
    const a = two.images.stencil.data;
    const b = one.images.stencil.data;
    const side = Array.from({ length: a.length / 4 }, (_, i) => Math.max(...[0, 1, 2].map((c) => Math.abs(a[4 * i + c] - b[4 * i + c]))) > 40);
    const mask = (x, y) => side[y * width + x];
    const shown = side.filter(Boolean).length;
    assert.ok(shown > 2000, `the side screen in the mirrors covers ${shown} px of the ${width}-wide frame`);
    // Above the horizon (the camera is all but level) the floor is not seen: those pixels are
    // the wall mirror's.
    const inWall = side.slice(0, width * Math.floor(a.length / 4 / width / 2)).filter(Boolean).length;
    assert.ok(inWall > 500, `the side screen in the wall mirror covers ${inWall} px above the horizon`);
    const d = (x, y) => meanDiff(x, y, mask);
    const away = d(two.images.geometric, one.images.geometric);
    assert.ok(away > 20, `geometric draws the side screen in the mirrors: the one-screen room differs there by ${away.toFixed(2)}`);
    for (const method of methods.slice(1)) {
      const near = d(two.images.stencil, two.images[method]);
      assert.ok(near < 3, `${method} draws the side screen in the mirrors as stencil does (${near.toFixed(2)}; the one-screen room ${away.toFixed(2)})`);
    }
    assert.deepEqual(await errors(), []);
  });

  test('a file the shown method cannot draw on its rough floor: the page switches to one that draws the floor rough, not to a mirror, and says so', T, async () => {
    const { page, errors } = await open(browser());
    const loaded = await page.evaluate(async (b) => {
      const view = window.videoReflection.view;
      view.setMethod('geometric');
      const summary = await view.loadScene(new Uint8Array(b));
      return { method: view.method, roughness: view.roughness, notes: summary.notes };
    }, roughShowroom());
    // geometric reflects one screen on a rough floor; stencil, next in the registry, would
    // draw the floor a mirror; texture@1 is the first that draws it rough.
    assert.equal(loaded.method, 'texture@1', loaded.notes.join('; '));
    assert.ok(Math.abs(loaded.roughness - 0.3) < 1e-6, `the file's roughness is kept (${loaded.roughness})`);
    assert.ok(
      loaded.notes.some((n) => /^geometric cannot draw this scene \(on a rough floor it reflects one screen, and this scene has several\): texture@1 draws it$/.test(n)),
      loaded.notes.join('; '),
    );
    assert.deepEqual(await errors(), []);
  });

  test('a .gltf with its .bin: from its address (the .bin fetched from beside it), given to loadScene, dropped together; without its .bin, refused by name', T, async () => {
    const gltf = showroomAsGltf();
    const { page, errors } = await open(browser());
    const summary = (files) => page.evaluate(([address, f]) => window.videoReflection.view.loadScene(address, f).then((s) => s.mirrors.join(), (err) => `${err.kind}: ${err.message}`), files);
    // From its address.
    assert.equal(await summary([gltf.address]), 'floor,wall mirror');
    await waitFrames(page, 2);
    const fromAddress = await canvasPixels(page, `${backend}-scene-gltf.png`);
    assert.ok(brightness(fromAddress).std > 20, 'the .gltf is drawn');
    // Its bytes and its .bin by URI, and the two as a list of files: the same picture.
    const given = await page.evaluate(async ([g, b]) => {
      const view = window.videoReflection.view;
      const a = await view.loadScene(new Uint8Array(g), { 'showroom.bin': new Uint8Array(b) });
      const c = await view.loadScene([new File([new Uint8Array(b)], 'showroom.bin'), new File([new Uint8Array(g)], 'showroom.gltf')]);
      return [a.screens.join(), c.screens.join()];
    }, [gltf.gltf, gltf.bin]);
    assert.deepEqual(given, ['Screen main,Screen side', 'Screen main,Screen side']);
    await waitFrames(page, 2);
    assert.ok(meanDiff(fromAddress, await canvasPixels(page)) <= SAME_PICTURE, 'the same scene from its bytes and files');
    // Without its .bin: the buffer named, the scene kept.
    const refused = await page.evaluate((g) => window.videoReflection.view.loadScene(new Uint8Array(g)).then(() => 'resolved', (err) => `${err.kind}: ${err.message}`), gltf.gltf);
    assert.match(refused, /^input: buffer 0 \(showroom\.bin\) is not among the files given/);
    const missing = await summary(['/target/e2e/gltf/nowhere.gltf']);
    assert.match(missing, /^input: the scene "\/target\/e2e\/gltf\/nowhere\.gltf" could not be fetched: HTTP 404/);

    // The page: both dropped together are drawn; the .gltf alone is explained, the scene kept.
    await page.evaluate(() => window.videoReflection.view.setScene(window.videoReflection.view.sceneJson()));
    await dropFiles(page, [['showroom.gltf', gltf.gltf], ['showroom.bin', gltf.bin]]);
    await page.waitForFunction(() => /Scene "showroom\.gltf": the video plays on "Screen main"/.test(document.getElementById('messages').textContent));
    await drop(page, 'alone.gltf', gltf.gltf);
    await page.waitForFunction(() => /Could not load the scene "alone\.gltf"/.test(document.getElementById('messages').textContent));
    assert.match((await messages(page)).join(' | '), /Could not load the scene "alone\.gltf": buffer 0 \(showroom\.bin\) is not among the files given: give the \.gltf with its \.bin files\. The room drawn before is kept/);
    // The browser logs the address that was not found; nothing else.
    assert.deepEqual((await errors()).filter((e) => !/status of 404 \(Not Found\)/.test(e)), []);
  });

  test('the showroom\'s textured walls: its images drawn; without them, or with one the browser cannot decode (named in the notes), the walls show their colour factor', T, async () => {
    const { page, errors } = await open(browser());
    const load = (bytes) => page.evaluate(async (list) => {
      const summary = await window.videoReflection.view.loadScene(new Uint8Array(list));
      return summary.notes;
    }, bytes);
    const { document, bin } = showroomChunks();
    assert.equal(document.images.length, 2, 'the showroom has two images');
    assert.deepEqual((await load([...glbOf(document, bin)])).filter((n) => /image/.test(n)), [], 'both images drawn');
    await waitFrames(page, 3);
    const textured = await canvasPixels(page, `${backend}-scene-showroom-textured.png`);

    const untextured = structuredClone(document);
    for (const material of untextured.materials) delete material.pbrMetallicRoughness.baseColorTexture;
    await load([...glbOf(untextured, bin)]);
    await waitFrames(page, 3);
    const plain = await canvasPixels(page, `${backend}-scene-showroom-untextured.png`);
    const images = meanDiff(textured, plain);
    console.log(`# ${backend}: the showroom with its images against without them: ${images.toFixed(3)} of 255`);
    // Natively the images change the walls' pixels by 11 on average, about half the view.
    assert.ok(images > 2, `the images show (mean difference ${images.toFixed(3)})`);

    // Five images, six layers with the white one: a square texture of six layers is a cube
    // map to WebGL2 unless the renderer makes it otherwise (src/render/video.rs).
    const five = structuredClone(document);
    for (const material of five.materials.filter((m) => /stands|ball|bench/.test(m.name))) {
      five.images.push({ ...five.images[1] });
      five.textures.push({ source: five.images.length - 1, sampler: 0 });
      material.pbrMetallicRoughness.baseColorTexture = { index: five.textures.length - 1 };
    }
    assert.equal(five.images.length, 5);
    assert.deepEqual((await load([...glbOf(five, bin)])).filter((n) => /image/.test(n)), [], 'five images drawn');
    await waitFrames(page, 3);
    const withFive = await canvasPixels(page, `${backend}-scene-showroom-five-images.png`);
    assert.ok(meanDiff(withFive, textured) > 0.3, 'the stands, ball and bench show the tiles');
    assert.ok(meanDiff(withFive, plain) > images, 'and the walls their images still');

    // Alpha is not drawn: the side walls' image of orange above teal texels, transparent or
    // opaque, draws the same (a 2D canvas would have read the transparent ones black). Its
    // two rows tell its top from its bottom.
    const texels = (alpha) => new Uint8Array([230, 120, 40, alpha, 230, 120, 40, alpha, 30, 140, 150, alpha, 30, 140, 150, alpha]);
    await load(showroomWithWallImage(pngOf(2, 2, texels(255))));
    await waitFrames(page, 3);
    const opaque = await canvasPixels(page, `${backend}-scene-showroom-opaque-texels.png`);
    await load(showroomWithWallImage(pngOf(2, 2, texels(0))));
    await waitFrames(page, 3);
    const transparent = await canvasPixels(page, `${backend}-scene-showroom-transparent-texels.png`);
    assert.ok(meanDiff(opaque, textured) > 1, 'the new image shows');
    assert.ok(meanDiff(opaque, transparent) <= SAME_PICTURE, `transparent texels keep their colour (${meanDiff(opaque, transparent).toFixed(3)})`);

    // The first image's bytes zeroed: not a PNG any more.
    const broken = Buffer.from(bin);
    const view = document.bufferViews[document.images[0].bufferView];
    broken.fill(0, view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength);
    const notes = await load([...glbOf(document, broken)]);
    assert.ok(notes.some((n) => /^image `image 0` is not drawn \(the browser cannot decode it/.test(n)), `the notes name the image: ${JSON.stringify(notes)}`);
    await waitFrames(page, 3);
    const withBroken = await canvasPixels(page, `${backend}-scene-showroom-broken-image.png`);
    // The other image still drawn (the back wall), the broken one's walls in their colour.
    assert.ok(meanDiff(withBroken, plain) > 0.3 && meanDiff(withBroken, textured) > 0.3, 'one image drawn, not the other');
    assert.deepEqual(await errors(), []);
  });

  test('a scene without a mirror: drawn without a reflection, only none offered, the message saying how to mark one; back in the built-in room every method is', T, async () => {
    const { page, errors } = await open(browser());
    await drop(page, 'no-mirror.glb', showroomWithoutAMirror());
    await page.waitForFunction(() => /Scene "no-mirror\.glb"/.test(document.getElementById('messages').textContent));
    const said = (await messages(page)).join(' | ');
    assert.match(said, /the video plays on "Screen main" and "Screen side", with no mirror to reflect it;.*no mirror found: the scene is drawn without a reflection/);
    assert.match(said, /geometric cannot draw this scene \(the scene has no mirror, so there is no reflection to draw\): none draws it/);
    assert.equal(await page.evaluate(() => window.videoReflection.view.method), 'none');
    assert.equal(await page.isChecked('#method-none'), true);
    for (const method of ['stencil', 'geometric', 'geometric-occluders']) {
      assert.equal(await page.isDisabled(`#method-${method}`), true, `${method} is not offered`);
    }
    const declined = await page.evaluate(() => window.videoReflection.view.declinedMethods);
    assert.deepEqual(new Set(Object.values(declined)), new Set(['the scene has no mirror, so there is no reflection to draw']));
    assert.equal('none' in declined, false);
    const drawn = await canvasPixels(page, `${backend}-scene-no-mirror.png`);
    assert.ok(brightness(drawn).std > 20, 'the scene is drawn');
    await page.selectOption('#scene-choice', '');
    await page.waitForFunction(() => !/[?&]scene=/.test(location.search));
    assert.deepEqual(await page.evaluate(() => window.videoReflection.view.declinedMethods), {});
    assert.equal(await page.isDisabled('#method-geometric'), false);
    assert.deepEqual(await errors(), []);
  });

  test('<video-reflection scene>: the attribute draws a glTF scene; a file that fails is an error event, the scene kept; without it, the built-in room; switched while the video plays', T, async () => {
    const page = await browser().newPage({ viewport: { width: 640, height: 400 } });
    keepPage(page);
    const address = `${server.url}/element-scene.html`;
    await page.route(address, (route) => route.fulfill({ contentType: 'text/html', body: `<!doctype html><body>
      <video-reflection src="/www/media/sample.webm" scene="${PAPER_ROOM}" backend="${backend}" style="width: 320px; height: 200px"></video-reflection>
      <script type="module">
        import '/www/video-reflection-element.js';
        const room = document.querySelector('video-reflection');
        window.events = [];
        room.addEventListener('sceneload', (e) => window.events.push(['sceneload', e.detail.screens, e.detail.mirrors]));
        room.addEventListener('error', (e) => window.events.push(['error', e.detail.kind, e.detail.attribute, e.detail.message]));
      </script></body>` }));
    await page.goto(address);
    await page.waitForFunction(() => window.events?.length >= 1, null, { timeout: 90_000 });
    const budget = () => page.evaluate(() => {
      const view = document.querySelector('video-reflection').view;
      try {
        view.setVertexBudget(view.vertexBudget);
        return 'accepted';
      } catch (err) {
        return err.kind;
      }
    });
    assert.deepEqual(await page.evaluate(() => window.events), [['sceneload', ['screen'], ['floor']]]);
    assert.equal(await budget(), 'input', 'the glTF scene is drawn');

    await page.evaluate(() => { document.querySelector('video-reflection').scene = '/www/scenes/missing.glb'; });
    await page.waitForFunction(() => window.events.length >= 2);
    const [kind, attribute, message] = (await page.evaluate(() => window.events[1])).slice(1);
    assert.deepEqual([kind, attribute], ['input', 'scene']);
    assert.match(message, /scene="\/www\/scenes\/missing\.glb": the scene "\/www\/scenes\/missing\.glb" could not be fetched: HTTP 404.*kept the scene drawn/);
    assert.equal(await budget(), 'input', 'the glTF scene is kept');

    await page.evaluate(() => document.querySelector('video-reflection').removeAttribute('scene'));
    await page.waitForFunction(() => {
      const view = document.querySelector('video-reflection').view;
      try {
        view.setVertexBudget(view.vertexBudget);
        return true;
      } catch {
        return false;
      }
    });
    assert.equal(await budget(), 'accepted', 'the built-in room without the attribute');

    // A scene switched while the video plays: drawn, and the video goes on uploading frames.
    const playing = await page.evaluate(async () => {
      const room = document.querySelector('video-reflection');
      const video = room.view.video;
      if (video.paused) await video.play();
      const before = room.view.stats().uploads;
      room.scene = '/www/scenes/showroom.glb';
      return { before, paused: video.paused };
    });
    assert.equal(playing.paused, false, 'the video plays');
    await page.waitForFunction(() => window.events.some((e) => e[0] === 'sceneload' && e[1][0] === 'Screen main'), null, { timeout: 60_000 });
    await page.waitForFunction((n) => document.querySelector('video-reflection').view.stats().uploads >= n + 3, playing.before, { timeout: 60_000 });
    assert.equal(await budget(), 'input', 'the showroom is drawn');
    assert.deepEqual((await page.evaluate(() => window.events)).filter((e) => e[0] === 'error').length, 1, 'no error but the missing file');
  });
});
