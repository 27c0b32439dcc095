// A tiny static file server for the end-to-end tests: serves the repository root on
// 127.0.0.1 at a free port, with byte ranges (so <video> can seek) and no CORS headers (so
// a second server is "another origin that refuses").
//
// `/stall/<n>/<path>` serves <path> as a download that stops: the bytes of the range asked
// for that lie before offset n, then nothing more, the connection held open (the headers
// promise the whole range) until the client gives up or the server closes.
//
// `/redirect?to=<address>` answers 302 Found to <address> (e.g. another server's video: the
// element follows it, and its currentSrc stays this server's address).

import { createServer } from 'node:http';
import { createReadStream, promises as fs } from 'node:fs';
import path from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.webm': 'video/webm',
  '.mp4': 'video/mp4',
  '.mkv': 'video/x-matroska',
  '.png': 'image/png',
  '.ts': 'text/plain; charset=utf-8',
};

/** Sends bytes start..=end of `file`, or only those before `stallAt`, then holds the line. */
function send(req, res, file, start, end, stallAt) {
  if (req.method === 'HEAD') res.end();
  else if (end < stallAt) createReadStream(file, { start, end }).pipe(res);
  else if (start < stallAt) createReadStream(file, { start, end: stallAt - 1 }).pipe(res, { end: false });
  // else: nothing at all; the response stays open
}

/** Starts serving `root`; resolves to { url, close() }. */
export function serve(root) {
  const base = path.resolve(root);
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://localhost');
      if (url.pathname === '/redirect') {
        const to = url.searchParams.get('to');
        if (to) res.writeHead(302, { location: to, 'cache-control': 'no-store' }).end();
        else res.writeHead(400, { 'content-type': 'text/plain' }).end('redirect: no ?to=');
        return;
      }
      const stall = /^\/stall\/(\d+)(\/.*)$/.exec(url.pathname);
      const stallAt = stall ? Number(stall[1]) : Infinity;
      const file = path.join(base, decodeURIComponent(stall ? stall[2] : url.pathname));
      if (!file.startsWith(base)) {
        res.writeHead(403).end();
        return;
      }
      let target = file;
      let stat = await fs.stat(target).catch(() => null);
      if (stat && stat.isDirectory()) {
        target = path.join(target, 'index.html');
        stat = await fs.stat(target).catch(() => null);
      }
      if (!stat || !stat.isFile()) {
        res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
        return;
      }
      const type = TYPES[path.extname(target)] || 'application/octet-stream';
      const headers = { 'content-type': type, 'accept-ranges': 'bytes', 'cache-control': 'no-store' };
      const range = /^bytes=(\d*)-(\d*)$/.exec(req.headers.range || '');
      if (range) {
        const start = range[1] ? Number(range[1]) : Math.max(0, stat.size - Number(range[2]));
        const end = range[1] && range[2] ? Math.min(Number(range[2]), stat.size - 1) : stat.size - 1;
        if (start > end || start >= stat.size) {
          res.writeHead(416, { 'content-range': `bytes */${stat.size}` }).end();
          return;
        }
        res.writeHead(206, { ...headers, 'content-range': `bytes ${start}-${end}/${stat.size}`, 'content-length': end - start + 1 });
        send(req, res, target, start, end, stallAt);
        return;
      }
      res.writeHead(200, { ...headers, 'content-length': stat.size });
      send(req, res, target, 0, stat.size - 1, stallAt);
    } catch (err) {
      res.writeHead(500).end(String(err));
    }
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({
        url: `http://127.0.0.1:${port}`,
        close: () => new Promise((done) => { server.closeAllConnections?.(); server.close(done); }),
      });
    });
  });
}

// `node tests/e2e/server.js [root]`: serve by hand.
if (import.meta.url === `file://${process.argv[1]}`) {
  serve(process.argv[2] || '.').then((s) => console.log(`serving on ${s.url}`));
}
