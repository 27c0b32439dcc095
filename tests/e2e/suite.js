// The shape the end-to-end test files share (page, canvas and video-fault tests): a test
// server for the repository, a browser per backend, and no page left open after a test.
// Browser set-up and pixel helpers are in browser.js; this file holds what needs node:test.

import { after, afterEach, before, describe } from 'node:test';
import { launch, ROOT } from './browser.js';
import { serve } from './server.js';

/** The backends to test, from E2E_BACKENDS (comma-separated; default both). */
export const BACKENDS = (process.env.E2E_BACKENDS || 'webgpu,webgl2').split(',');

/**
 * Serves the repository's root to the file's tests: started before them, closed after them.
 * Returns { url }, the origin, set once the tests start; each call serves another origin.
 */
export function serveRepository() {
  const site = { url: undefined };
  let server;
  before(async () => {
    server = await serve(ROOT);
    site.url = server.url;
  });
  after(async () => {
    await server?.close();
  });
  return site;
}

/**
 * After each test, closes the pages given to the returned `keepPage(page)` that are still
 * open, so that a failed test leaves no page behind to slow the next ones down (software
 * rendering). `keepPage` returns the page.
 */
export function closePagesAfterEach() {
  const open = new Set();
  afterEach(async () => {
    await Promise.all([...open].map((p) => p.close().catch(() => {})));
    open.clear();
  });
  return (page) => {
    open.add(page);
    page.on('close', () => open.delete(page));
    return page;
  };
}

/**
 * One `describe(`${label}, ${backend}`)` per backend of BACKENDS, with a browser for that
 * backend launched before its tests and closed after them. `body(backend, browser)` declares
 * the tests; they get the browser by calling `browser()`.
 */
export function describeEachBackend(label, body) {
  for (const backend of BACKENDS) {
    describe(`${label}, ${backend}`, () => {
      let browser;
      before(async () => {
        browser = await launch(backend);
      });
      after(async () => {
        await browser?.close();
      });
      body(backend, () => browser);
    });
  }
}
