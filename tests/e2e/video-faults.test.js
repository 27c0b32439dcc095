// Video faults in the demo page, on both backends (WebGPU and WebGL2), in Debian's Chromium:
// an unsupported codec, a download that stalls, the end of the video, seeks, a resolution
// change mid-stream, and frame sync (the screen and its reflection show the same video frame
// in every rendered frame) while a clip plays, pauses, seeks and loops, and a same-origin
// address that redirects to another origin without CORS. (A 404 and a plain cross-origin
// address without CORS are in page.test.js.)
//
// The clips are tests/e2e/media/*, made by make-clips.sh there. frame-numbers.webm shows
// its frame number (10 fps, frames 0..59) as 8 black or white blocks (its top half); a probe
// renders a frame, copies the canvas in the same task and reads the number back at the
// screen and at its reflection, mapping the blocks' centres through the corners the App
// reports (screenCornersPx, reflectionCornersPx: the reflection's corners are labelled by
// the screen corner they mirror, so the mirroring needs no special case).
//
// Run: node --test tests/e2e/video-faults.test.js (E2E_BACKENDS=webgpu or webgl2 for one).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { statSync } from 'node:fs';
import { openDemo, ROOT, saveScreenshot, waitFrames } from './browser.js';
import { closePagesAfterEach, describeEachBackend, serveRepository } from './suite.js';

const CLIP = '/tests/e2e/media/frame-numbers.webm';
const CLIP_BYTES = statSync(path.join(ROOT, CLIP)).size;
const FFV1 = '/tests/e2e/media/unsupported-ffv1.mkv';
const FPS = 10;
const LAST_FRAME = 59;
const VIEWPORT = { width: 640, height: 400 };
const T = { timeout: 120_000 };
// A bit reads as 1 above mid-grey; a read whose samples come closer than this to mid-grey
// (0..255, averaged over R, G, B) is ambiguous and fails the test.
const MIN_MARGIN = 40;

const server = serveRepository();
const other = serveRepository(); // a second origin that sends no CORS headers

// --- the page -------------------------------------------------------------------------

const keepPage = closePagesAfterEach();

/**
 * The demo page, ready (browser.js's openDemo), with the probe installed; `page.problems()`
 * resolves to what went wrong in it: page errors, console errors, GPU validation errors
 * (browser.js's watchErrors).
 */
async function open(browser) {
  const { page, errors } = await openDemo(browser, `${server.url}/index.html?method=geometric`, VIEWPORT);
  keepPage(page);
  page.problems = errors;
  await page.keyboard.press('h'); // the panel covers nothing of the canvas
  await page.evaluate(installProbe);
  return page;
}

const messages = (page) => page.$$eval('#messages .message', (items) => items.map((i) => i.textContent.replace(/×$/, '')));
const sleep = (page, ms) => page.evaluate((t) => new Promise((r) => setTimeout(r, t)), ms);

/** Only the room's walls, the floor a perfect mirror: the reflection is the video itself. */
async function bareRoom(page) {
  await page.evaluate(() => {
    const view = window.videoReflection.view;
    const scene = JSON.parse(view.sceneJson());
    Object.assign(scene, { pillars: [], benches: [] });
    scene.floor.reflectivity = 1;
    view.setScene(scene);
  });
}

/** Loads `url` through the panel's address field. */
async function loadUrl(page, url) {
  await page.keyboard.press('h');
  await page.fill('#video-url', url);
  await page.press('#video-url', 'Enter');
  await page.keyboard.press('h');
}

/** The frame-number clip, loaded through the panel, with its first frame on the screen. */
async function loadClip(page, { loop }) {
  await loadUrl(page, `${server.url}${CLIP}`);
  await page.waitForFunction(() => document.getElementById('video').readyState >= 2, null, { timeout: 30_000 });
  await page.evaluate((on) => {
    if (document.getElementById('loop').checked !== on) document.getElementById('loop').click();
  }, loop);
  assert.equal(await page.evaluate(() => document.getElementById('video').loop), loop);
  await waitFrames(page, 2);
}

const video = (page) =>
  page.evaluate(() => {
    const v = document.getElementById('video');
    return { t: v.currentTime, paused: v.paused, ended: v.ended, readyState: v.readyState, width: v.videoWidth, height: v.videoHeight };
  });

/** Seeks through the panel's slider; resolves once the element has presented a frame from
 * the new time on (requestVideoFrameCallback's mediaTime, within a second of it: the
 * callbacks come at animation frames, late when drawing is slow; the one for a seek can come
 * before 'seeked'). Each seek here lands more than a second away from any frame playing. */
async function seek(page, t) {
  await page.evaluate(
    (time) =>
      new Promise((resolve, reject) => {
        const v = document.getElementById('video');
        const timer = setTimeout(() => reject(new Error(`no frame 10 s after seeking to ${time} (at ${v.currentTime}, readyState ${v.readyState})`)), 10_000);
        let seeked = false;
        let presented = false;
        const done = () => {
          if (seeked && presented) resolve(clearTimeout(timer));
        };
        v.addEventListener('seeked', () => {
          seeked = true;
          done();
        }, { once: true });
        const onFrame = (_, meta) => {
          if (meta.mediaTime >= time - 0.11 && meta.mediaTime <= time + 1) {
            presented = true;
            done();
          } else v.requestVideoFrameCallback(onFrame);
        };
        v.requestVideoFrameCallback(onFrame);
        const slider = document.getElementById('seek');
        slider.value = String(time);
        slider.dispatchEvent(new Event('input', { bubbles: true }));
        slider.dispatchEvent(new Event('change', { bubbles: true }));
      }),
    t,
  );
}

// --- the in-page probe ----------------------------------------------------------------

// Runs in the page: window.probe.read() draws one frame (App.frame, as the loop does), copies
// the canvas in the same task (before the browser presents it; both WebGPU and WebGL2
// canvases are readable then) and samples it at texture coordinates (u, v) of the screen and
// of its reflection, mapped through the homography of the quad's four corners.
// probe.record(methods) draws and reads every animation frame (the component's own loop
// stopped, so no frame goes unread), alternating the methods; probe.stop() returns the reads.
function installProbe() {
  const view = window.videoReflection.view;
  const canvas = document.getElementById('scene');
  const element = document.getElementById('video');
  const copy = document.createElement('canvas');
  const context = copy.getContext('2d', { willReadFrequently: true });
  // The unit square's corners (0,0) (1,0) (1,1) (0,1) to quad = [tl, tr, br, bl] (Heckbert).
  const homography = ([[x0, y0], [x1, y1], [x2, y2], [x3, y3]]) => {
    const dx1 = x1 - x2, dx2 = x3 - x2, dx3 = x0 - x1 + x2 - x3;
    const dy1 = y1 - y2, dy2 = y3 - y2, dy3 = y0 - y1 + y2 - y3;
    const det = dx1 * dy2 - dx2 * dy1;
    const g = (dx3 * dy2 - dx2 * dy3) / det;
    const h = (dx1 * dy3 - dx3 * dy1) / det;
    const [a, b, d, e] = [x1 - x0 + g * x1, x3 - x0 + h * x3, y1 - y0 + g * y1, y3 - y0 + h * y3];
    return (u, v) => {
      const w = g * u + h * v + 1;
      return [(a * u + b * v + x0) / w, (d * u + e * v + y0) / w];
    };
  };
  // The 3x3 mean around a pixel, sRGB.
  const sample = (image, [x, y]) => {
    const out = [0, 0, 0];
    const cx = Math.round(x - 0.5), cy = Math.round(y - 0.5);
    for (let j = -1; j <= 1; j += 1) {
      for (let i = -1; i <= 1; i += 1) {
        const px = Math.min(image.width - 1, Math.max(0, cx + i));
        const py = Math.min(image.height - 1, Math.max(0, cy + j));
        const k = 4 * (py * image.width + px);
        for (let c = 0; c < 3; c += 1) out[c] += image.data[k + c] / 9;
      }
    }
    return out.map(Math.round);
  };
  // The centres of the clip's 8 blocks, in its top half: bit b (0 = most significant) at
  // column b % 4, row b / 4.
  const BITS = Array.from({ length: 8 }, (_, b) => [((b % 4) + 0.5) / 4, (Math.floor(b / 4) + 0.5) / 4]);
  const decode = (colours) => {
    let n = 0;
    let margin = 255;
    for (const [r, g, b] of colours) {
      const v = (r + g + b) / 3;
      n = 2 * n + (v > 127.5 ? 1 : 0);
      margin = Math.min(margin, Math.abs(v - 127.5));
    }
    return { n, margin };
  };
  const draw = () => {
    view.renderFrame();
    copy.width = canvas.width;
    copy.height = canvas.height;
    context.drawImage(canvas, 0, 0);
    return context.getImageData(0, 0, copy.width, copy.height);
  };
  const at = (image, points) => {
    const screen = homography(view.screenCornersPx());
    const reflection = homography(view.reflectionCornersPx());
    return {
      screen: points.map(([u, v]) => sample(image, screen(u, v))),
      reflection: points.map(([u, v]) => sample(image, reflection(u, v))),
    };
  };
  // The number in the element's own picture (drawn on a 2D canvas), for comparison; null
  // where there is none, or where its pixels are another origin's (the canvas is tainted
  // then for good: the next read takes a new one).
  let own = document.createElement('canvas');
  let ownContext = own.getContext('2d', { willReadFrequently: true });
  const elementNumber = () => {
    if (element.readyState < 2 || !element.videoWidth) return null;
    [own.width, own.height] = [element.videoWidth, element.videoHeight];
    ownContext.drawImage(element, 0, 0);
    let image;
    try {
      image = ownContext.getImageData(0, 0, own.width, own.height);
    } catch {
      own = document.createElement('canvas');
      ownContext = own.getContext('2d', { willReadFrequently: true });
      return null;
    }
    return decode(BITS.map(([u, v]) => sample(image, [u * own.width, v * own.height]))).n;
  };
  const read = () => {
    const image = draw();
    const { screen, reflection } = at(image, BITS);
    const s = decode(screen);
    const r = decode(reflection);
    return {
      screen: s.n,
      reflection: r.n,
      margin: Math.min(s.margin, r.margin),
      t: element.currentTime,
      paused: element.paused,
      seeking: element.seeking,
      method: view.method,
      framesDrawn: view.stats().framesDrawn,
      element: elementNumber(),
    };
  };
  let recording = null;
  window.probe = {
    read,
    colours: (points) => at(draw(), points),
    mark(label) {
      if (recording) recording.marks.push({ label, at: recording.reads.length });
    },
    readsSinceMark: () => recording.reads.length - (recording.marks.at(-1)?.at ?? 0),
    lastScreen: () => recording.reads.at(-1)?.screen,
    record(methods) {
      view.stop();
      recording = { reads: [], marks: [], errors: [] };
      const run = recording;
      const step = () => {
        if (recording !== run) return;
        try {
          view.setMethod(methods[run.reads.length % methods.length]);
          run.reads.push(read());
        } catch (err) {
          run.errors.push(String(err));
        }
        requestAnimationFrame(step);
      };
      requestAnimationFrame(step);
    },
    stop() {
      const run = recording;
      recording = null;
      view.start();
      return run;
    },
  };
}

const read = (page) => page.evaluate(() => window.probe.read());

/** A read of the clip that is unambiguous, the same number at the screen and reflection. */
async function readNumber(page, what) {
  const r = await read(page);
  assert.ok(r.margin >= MIN_MARGIN, `${what}: an ambiguous read (margin ${r.margin} < ${MIN_MARGIN}): ${JSON.stringify(r)}`);
  assert.equal(r.reflection, r.screen, `${what}: the screen shows frame ${r.screen}, its reflection ${r.reflection}`);
  return r;
}

/** The frame the clip shows at time t (its frames start at n / FPS). */
const frameAt = (t) => Math.min(LAST_FRAME, Math.floor(t * FPS + 1e-6));

// --- the tests, once per backend --------------------------------------------------------

describeEachBackend('video faults', (backend, browser) => {
  /** The demo in the bare room, the clip paused on a frame read at the screen and its reflection. */
  async function pausedOnAGoodFrame() {
    const page = await open(browser());
    await bareRoom(page);
    await loadClip(page, { loop: true });
    await page.evaluate(() => document.getElementById('video').pause());
    await waitFrames(page, 2);
    return { page, good: await readNumber(page, 'before') };
  }


  test('frame sync: the screen and its reflection show the same frame while the clip plays, pauses, seeks and loops', T, async () => {
    const page = await open(browser());
    await bareRoom(page);
    await loadClip(page, { loop: true });
    // Half speed: on the software renderer a frame takes 100-200 ms to draw and read, and
    // each video frame should be seen in a few of them.
    await page.evaluate(() => {
      const v = document.getElementById('video');
      v.pause();
      v.playbackRate = 0.5;
    });
    await seek(page, 0);
    await page.evaluate(() => window.probe.record(['geometric', 'stencil', 'texture@0.5', 'geometric-occluders']));
    await page.evaluate(() => document.getElementById('video').play());
    const mark = (label) => page.evaluate((l) => window.probe.mark(l), label);
    const readsMore = (n) => page.waitForFunction((k) => window.probe.readsSinceMark() >= k, n, { timeout: 30_000 });
    const until = (t) => page.waitForFunction((x) => document.getElementById('video').currentTime >= x, t, { timeout: 30_000 });
    await until(0.8); // playing from the start
    await mark('pause');
    await page.evaluate(() => document.getElementById('video').pause());
    await readsMore(8);
    await mark('seek paused');
    await seek(page, 2.35);
    await mark('seeked paused');
    await readsMore(5);
    await mark('play');
    await page.evaluate(() => document.getElementById('video').play());
    await until(2.8);
    await mark('seek playing');
    await seek(page, 4.05);
    await mark('seeked playing');
    await until(4.6);
    await mark('seek to the end');
    await seek(page, 5.6);
    await mark('looping');
    // The element's currentTime returns to 0 before the first frame is decoded again, so
    // wait for the wrapped frame itself to reach the screen, then a few frames more.
    await page.waitForFunction(() => window.probe.lastScreen() <= 12, null, { timeout: 30_000 });
    await readsMore((await page.evaluate(() => window.probe.readsSinceMark())) + 3);
    const { reads, marks, errors } = await page.evaluate(() => window.probe.stop());
    saveScreenshot(`${backend}-frame-sync.png`, await page.locator('#scene').screenshot());

    assert.deepEqual(errors, [], 'drawing threw');
    const phase = (label) => {
      const i = marks.findIndex((m) => m.label === label);
      return reads.slice(marks[i].at, i + 1 < marks.length ? marks[i + 1].at : reads.length);
    };
    const summary = marks.map((m, i) => `${m.label}: ${[...new Set(phase(m.label).map((r) => r.screen))].join(',')}`).join(' | ');
    console.log(`${backend}: ${reads.length} frames read; ${summary}`);
    assert.ok(reads.length >= 25, `frames kept coming (${reads.length} read)`);
    // 1. Every rendered frame: the same, unambiguous number at the screen and its reflection.
    const methods = new Set();
    reads.forEach((r, i) => {
      methods.add(r.method);
      assert.ok(r.margin >= MIN_MARGIN, `frame ${i} (${r.method}): an ambiguous read, margin ${r.margin}`);
      assert.equal(r.reflection, r.screen, `frame ${i} (${r.method}, t ${r.t.toFixed(3)}): the screen shows frame ${r.screen}, its reflection ${r.reflection}`);
    });
    assert.deepEqual([...methods].sort(), ['geometric', 'geometric-occluders', 'stencil', 'texture@0.5']);
    // 2. Playing from the start, the numbers advance and never go back.
    const playing = reads.slice(0, marks[0].at).map((r) => r.screen);
    assert.ok(playing.every((n, i) => i === 0 || n >= playing[i - 1]), `playing: went backwards: ${playing}`);
    assert.ok(playing.at(-1) - playing[0] >= 5, `playing: the clip advanced (${playing[0]} -> ${playing.at(-1)})`);
    // 3. Paused: one picture, the frame at currentTime (the reads of the first half of the
    // phase may still catch the frame presented as the pause took effect).
    const paused = phase('pause').slice(-4);
    assert.ok(paused.length >= 3 && paused.every((r) => r.screen === paused[0].screen), `paused: ${paused.map((r) => r.screen)}`);
    // The element's own picture, and the frame at currentTime (within one: a frame's time
    // and currentTime are rounded differently, e.g. 0.9996 for frame 10).
    assert.equal(paused[0].screen, paused[0].element, 'paused: the frame the element shows');
    assert.ok(Math.abs(paused[0].screen - frameAt(paused[0].t)) <= 1, `paused at t ${paused[0].t}: ${paused[0].screen}`);
    // 4. Seeking while paused shows the frame at the new time (2.35 s: frame 23) and holds it.
    const seekedPaused = phase('seeked paused').slice(1);
    assert.ok(seekedPaused.length >= 3, 'frames were drawn after the seek');
    for (const r of seekedPaused) assert.ok(r.screen === frameAt(2.35) && r.element === r.screen, `after the seek to 2.35 s: ${JSON.stringify(r)}`);
    // 5. Seeking while playing: from the new time on, never the old frames.
    const seekedPlaying = phase('seeked playing').slice(1);
    assert.ok(seekedPlaying.every((r) => r.screen >= frameAt(4.05) && Math.abs(r.screen - frameAt(r.t)) <= 3), `after the seek to 4.05 s: ${seekedPlaying.map((r) => `${r.screen}@${r.t.toFixed(2)}`)}`);
    // 6. The loop: from the last frames back to the first ones, once, and on from there.
    const looping = reads.slice(marks.find((m) => m.label === 'looping').at - 1).map((r) => r.screen);
    const wraps = looping.filter((n, i) => i > 0 && n < looping[i - 1]);
    assert.equal(wraps.length, 1, `looping: one wrap from the end to the start: ${looping}`);
    assert.ok(looping.some((n) => n >= LAST_FRAME - 3) && looping.at(-1) <= 12, `looping: ${looping}`);
    assert.deepEqual(await page.problems(), []);
  });

  test('the end of the video (loop off): the last frame stays, the page says it ended, the scene keeps rendering', T, async () => {
    const page = await open(browser());
    await bareRoom(page);
    await loadClip(page, { loop: false });
    await seek(page, 5.5);
    await page.evaluate(() => document.getElementById('video').play());
    await page.waitForFunction(() => document.getElementById('video').ended, null, { timeout: 10_000 });
    await page.waitForFunction(() => /ended/i.test(document.getElementById('messages').textContent), null, { timeout: 5_000 });
    const text = (await messages(page)).join(' ');
    assert.match(text, /video has ended/i, text);
    // The element presents its last frame around 'ended' (its frame callback can come a
    // little after): within a second the screen shows it, and it stays.
    const seen = [];
    for (const t0 = Date.now(); Date.now() - t0 < 3000; ) {
      const r = await read(page);
      seen.push(r);
      if (r.screen === LAST_FRAME) break;
    }
    assert.equal(seen.at(-1).screen, LAST_FRAME, `the last frame reaches the screen: ${JSON.stringify(seen)}`);
    const first = await readNumber(page, 'at the end');
    assert.equal(first.screen, LAST_FRAME, 'the last frame stays on the screen');
    assert.equal(first.element, LAST_FRAME, 'as the element itself shows it');
    await waitFrames(page, 5); // the scene keeps rendering (or this times out)
    const later = await readNumber(page, 'five frames after the end');
    assert.equal(later.screen, LAST_FRAME);
    // Play starts it again, and the message goes.
    await page.evaluate(() => document.getElementById('video').play());
    await page.waitForFunction(() => !/ended/i.test(document.getElementById('messages').textContent), null, { timeout: 5_000 });
    assert.deepEqual(await page.problems(), []);
  });

  test('a download that stalls: the page says it is waiting, the last good frame stays, the scene keeps rendering', T, async () => {
    const page = await open(browser());
    await bareRoom(page);
    // The first half of the file, then nothing.
    const stallAt = Math.floor(CLIP_BYTES / 2);
    await loadUrl(page, `${server.url}/stall/${stallAt}${CLIP}`);
    await page.waitForFunction(() => /waiting for|stalled/i.test(document.getElementById('messages').textContent), null, { timeout: 30_000 });
    const text = (await messages(page)).join(' ');
    assert.match(text, /waiting for (more )?data|stalled/i, text);
    const v = await video(page);
    assert.ok(v.readyState <= 2, `playback is held up (readyState ${v.readyState})`);
    const first = await readNumber(page, 'stalled');
    assert.ok(first.screen >= 10, `a second or more played before the stall (frame ${first.screen})`);
    assert.equal(first.screen, first.element, 'the screen shows the frame the element shows');
    // The element's clock runs on past its last decoded frame before it notices (seen: 0.4 s).
    assert.ok(Math.abs(first.screen - frameAt(v.t)) <= 6, `the screen shows about the frame at currentTime ${v.t} (${first.screen})`);
    await sleep(page, 1000);
    await waitFrames(page, 5); // the scene keeps rendering (or this times out)
    const later = await readNumber(page, 'still stalled');
    assert.equal(later.screen, first.screen, 'the last good frame stays');
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined);
    assert.deepEqual(await page.problems(), []);
  });

  test('an unsupported codec (FFV1 in Matroska): a clear message, the last good frame stays, the scene keeps rendering', T, async () => {
    const { page, good } = await pausedOnAGoodFrame();
    await loadUrl(page, `${server.url}${FFV1}`);
    await page.waitForSelector('#messages .message.error', { timeout: 30_000 });
    const text = (await messages(page)).join(' ');
    assert.match(text, /unsupported-ffv1\.mkv/, text);
    assert.match(text, /cannot play it/, text);
    assert.match(text, /WebM|MP4/, 'says which formats work');
    assert.match(text, /the browser() says: .*no supported streams/i, 'passes on what the browser() said');
    assert.match(text, /screen keeps its last picture/, text);
    assert.equal((await messages(page)).length, 1, `one message for one fault: ${text}`);
    const v = await video(page);
    const after = await readNumber(page, 'after the failure');
    assert.equal(after.screen, good.screen, 'the last good frame stays on the screen');
    await waitFrames(page, 5); // the scene keeps rendering (or this times out)
    const later = await readNumber(page, 'five frames later');
    assert.equal(later.screen, good.screen, 'and stays');
    assert.equal(v.width, 0, 'the element has no picture of its own');
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined);
    assert.deepEqual(await page.problems(), []);
  });

  test('a same-origin address that redirects to another origin without CORS: the cross-origin message, the last good frame stays, the scene keeps rendering, nothing uncaught', T, async () => {
    const { page, good } = await pausedOnAGoodFrame();
    // What the component reports, with its kind.
    await page.evaluate(() => {
      window.reported = [];
      window.videoReflection.view.addEventListener('error', (e) => window.reported.push({ message: e.detail.message, kind: e.detail.kind, fatal: e.detail.fatal }));
    });
    // This origin's address, answered by a 302 to the clip on the other origin, which sends
    // no Access-Control-Allow-Origin: the page asks for no CORS (the address is its own
    // origin's), the element follows the redirect and its pixels are another origin's.
    const address = `${server.url}/redirect?to=${encodeURIComponent(`${other.url}${CLIP}`)}`;
    await loadUrl(page, address);
    await page.waitForFunction((src) => {
      const v = document.getElementById('video');
      return v.currentSrc === src && v.readyState >= 2;
    }, address, { timeout: 30_000 });
    // The premise: currentSrc is still this origin's address, and the element is tainted.
    const element = await page.evaluate(() => {
      const v = document.getElementById('video');
      const context = document.createElement('canvas').getContext('2d');
      context.drawImage(v, 0, 0);
      let read = 'readable';
      try {
        context.getImageData(0, 0, 1, 1);
      } catch (err) {
        read = err.name;
      }
      return { currentSrc: v.currentSrc, crossOrigin: v.crossOrigin, read };
    });
    assert.deepEqual(element, { currentSrc: address, crossOrigin: null, read: 'SecurityError' }, 'the element followed the redirect and is tainted');
    await page.waitForFunction(() => /another origin/.test(document.getElementById('messages').textContent) || document.body.dataset.error, null, { timeout: 30_000 });
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined, 'the page did not stop');
    const text = (await messages(page)).join(' ');
    assert.match(text, /frames cannot be used/, text);
    assert.ok(text.includes(`the video at ${address} is from another origin`), `names the address: ${text}`);
    assert.match(text, /Access-Control-Allow-Origin/, text);
    assert.match(text, /crossorigin/, text);
    assert.equal((await messages(page)).length, 1, `one message for one fault: ${text}`);
    const reported = await page.evaluate(() => window.reported);
    assert.deepEqual(reported.map((r) => [r.kind, r.fatal]), [['video', false]], JSON.stringify(reported));
    const s = await page.evaluate(() => window.videoReflection.view.stats());
    assert.match(s.videoError, /another origin/);
    // The screen keeps its last good picture and the scene keeps rendering.
    const after = await readNumber(page, 'after the redirect');
    assert.equal(after.screen, good.screen, 'the last good frame stays on the screen');
    assert.equal(after.element, null, 'the element itself is unreadable');
    await waitFrames(page, 5); // the scene keeps rendering (or this times out)
    const later = await readNumber(page, 'five frames later');
    assert.equal(later.screen, good.screen, 'and stays');
    assert.equal((await page.evaluate(() => window.videoReflection.view.stats())).uploads, s.uploads, 'no frame of the tainted video was uploaded');
    // A readable video again (a new load, so a new verdict): its frames are used, the message goes.
    await loadClip(page, { loop: true });
    await page.waitForFunction((n) => window.videoReflection.view.stats().uploads > n, s.uploads, { timeout: 10_000 });
    await page.waitForFunction(() => !document.querySelector('#messages .message'), null, { timeout: 5_000 });
    await page.evaluate(() => document.getElementById('video').pause());
    await waitFrames(page, 2);
    const again = await readNumber(page, 'the clip again');
    assert.equal(again.screen, again.element, 'the screen shows the clip again');
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined);
    assert.deepEqual(await page.problems(), [], 'no panic, exception or console error');
  });

  test('a resolution change mid-stream: the video texture follows the new size, the picture is right, no validation error', T, async () => {
    const page = await open(browser());
    await bareRoom(page);
    // A canvas's captureStream() feeds the page's video element, as the webcam does; the
    // canvas shows a 4x2 grid of colours and is resized while it streams.
    await page.evaluate(() => {
      const source = document.createElement('canvas');
      const context = source.getContext('2d');
      window.source = { canvas: source, palette: [] };
      const paint = () => {
        const { palette } = window.source;
        const [w, h] = [source.width, source.height];
        palette.forEach((colour, i) => {
          context.fillStyle = `rgb(${colour})`;
          context.fillRect(((i % 4) * w) / 4, (Math.floor(i / 4) * h) / 2, w / 4, h / 2);
        });
      };
      window.source.show = (width, height, palette) => {
        source.width = width;
        source.height = height;
        window.source.palette = palette;
        paint();
      };
      window.source.timer = setInterval(paint, 30); // a stream gets a frame per paint
      window.source.show(160, 90, [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255], [255, 255, 0], [0, 255, 255], [255, 0, 255], [0, 0, 0]]);
      const video = document.getElementById('video');
      video.srcObject = source.captureStream();
      video.play();
      window.videoReflection.view.setVideo(video);
    });
    const CELLS = Array.from({ length: 8 }, (_, i) => [((i % 4) + 0.5) / 4, (Math.floor(i / 4) + 0.5) / 2]);
    const palettes = [
      [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255], [255, 255, 0], [0, 255, 255], [255, 0, 255], [0, 0, 0]],
      [[0, 0, 0], [255, 0, 255], [0, 255, 255], [255, 255, 0], [255, 255, 255], [0, 0, 255], [0, 255, 0], [255, 0, 0]],
      [[255, 255, 0], [0, 0, 0], [255, 0, 0], [0, 255, 255], [0, 255, 0], [255, 255, 255], [255, 0, 255], [0, 0, 255]],
    ];
    // Up, with another aspect (4:1), then down to a small 4:3.
    const sizes = [[160, 90], [640, 160], [64, 48]];
    for (const [i, [width, height]] of sizes.entries()) {
      await page.evaluate(([w, h, p]) => window.source.show(w, h, p), [width, height, palettes[i]]);
      await page.waitForFunction(([w, h]) => {
        const v = document.getElementById('video');
        return v.videoWidth === w && v.videoHeight === h;
      }, [width, height], { timeout: 10_000 });
      await waitFrames(page, 4);
      const { screen, reflection } = await page.evaluate((cells) => window.probe.colours(cells), CELLS);
      saveScreenshot(`${backend}-resolution-${width}x${height}.png`, await page.locator('#scene').screenshot());
      // Each cell's centre shows its own colour: the whole new frame fills the screen,
      // neither cropped to nor stretched from the old size. Allowed: 40 per channel (the
      // stream's YUV 4:2:0 round trip and the texture filtering near small cells).
      for (const [where, colours] of [['screen', screen], ['reflection', reflection]]) {
        colours.forEach((c, k) => {
          const expected = palettes[i][k];
          const off = Math.max(...c.map((x, j) => Math.abs(x - expected[j])));
          assert.ok(off <= 40, `${width}x${height}, ${where} cell ${k}: ${c} for ${expected} (off by ${off})`);
        });
      }
    }
    const s = await page.evaluate(() => window.videoReflection.view.stats());
    assert.equal(s.videoError, null);
    assert.ok(s.uploads >= 6, `frames were uploaded (${s.uploads})`);
    assert.deepEqual(await messages(page), []);
    await page.evaluate(() => clearInterval(window.source.timer));
    assert.deepEqual(await page.problems(), [], 'no validation error or other error was logged');
  });
});
