#!/usr/bin/env node
// three.js in Debian's headless Chromium, as a user's browser would load a
// glb: a small HTTP server on 127.0.0.1 (random free port) serves page.html,
// three.js from node_modules and the files; puppeteer-core drives the
// browser. One browser and one page for a whole run: the Draco decoder is
// compiled once and each further file costs a load and a frame.
//
//   node browser.mjs FILE.glb|FILE.gltf... [--screenshot PATH]
//
// prints one JSON line per file (triangles per node name, the non-background
// pixels of the screenshot, console errors); exit 1 when a file fails to load,
// logs an error, or renders blank. --screenshot PATH saves the picture (with
// several files PATH is a directory and each is saved as NAME.png there).
// Also a module: run_checks.mjs uses openBrowser().
import http from 'node:http';
import { readFile, writeFile, mkdir, access } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const threeDir = path.join(here, 'node_modules', 'three');

// The view is small: the check is "something drew", and SwiftShader renders
// on the CPU.
const VIEW = { width: 480, height: 360 };
// Not blank: at least this share of the pixels differs from the background.
const MIN_DRAWN_SHARE = 0.002;

// Loading, decoding and drawing one file (a few hundred ms here).
const LOAD_TIMEOUT_MS = 60000;

// Debian's headless shell first (what setup.sh installs), then full Chromium.
const BROWSERS = ['/usr/bin/chromium-headless-shell', '/usr/bin/chromium'];

const MIME = {
  '.html': 'text/html', '.mjs': 'text/javascript', '.js': 'text/javascript',
  '.wasm': 'application/wasm', '.json': 'application/json',
  '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream',
  '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg', '.webp': 'image/webp',
};

async function findBrowser() {
  const wanted = process.env.AAM_CHROMIUM ? [process.env.AAM_CHROMIUM] : BROWSERS;
  for (const b of wanted) {
    try { await access(b); return b; } catch { /* next */ }
  }
  throw new Error(`no headless Chromium (looked for ${wanted.join(', ')}); scripts/setup.sh installs chromium-headless-shell`);
}

// Resolves a URL path below root, or null when it would leave it.
function below(root, rel) {
  const p = path.resolve(root, '.' + path.posix.normalize('/' + rel));
  return p === root || p.startsWith(root + path.sep) ? p : null;
}

// /page.html, /page.mjs; /three/... from node_modules/three; /model/N/NAME
// the N-th registered file and, for a .gltf, what lies beside it.
function startServer(models) {
  const server = http.createServer(async (req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname);
    let file = null;
    if (url === '/page.html' || url === '/page.mjs') file = path.join(here, url.slice(1));
    else if (url.startsWith('/three/')) file = below(threeDir, url.slice('/three/'.length));
    else {
      const m = /^\/model\/(\d+)\/(.+)$/.exec(url);
      if (m && models[Number(m[1])]) file = below(path.dirname(models[Number(m[1])]), m[2]);
    }
    try {
      if (!file) throw new Error('not served');
      const body = await readFile(file);
      res.writeHead(200, { 'Content-Type': MIME[path.extname(file).toLowerCase()] || 'application/octet-stream' });
      res.end(body);
    } catch {
      res.writeHead(404).end();
    }
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => resolve(server)); // port 0: a free one
  });
}

export async function openBrowser() {
  await access(path.join(threeDir, 'package.json')).catch(() => {
    throw new Error(`${threeDir} is missing: run scripts/setup.sh (npm ci in tests/web)`);
  });
  const models = [];
  const server = await startServer(models);
  const origin = `http://127.0.0.1:${server.address().port}`;
  let browser;
  try {
    browser = await puppeteer.launch({
      executablePath: await findBrowser(),
      headless: 'shell',
      // No GPU here: WebGL runs on SwiftShader. No network either: the
      // background services' connections would only be refused.
      args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
             '--disable-background-networking', '--disable-component-update', '--disable-sync',
             '--disable-quic', '--no-first-run', '--disable-dev-shm-usage',
             `--window-size=${VIEW.width},${VIEW.height}`],
      defaultViewport: VIEW,
      timeout: 60000, // starting may be slow while ctest runs the C++ suites beside
    });
  } catch (e) {
    server.close();
    throw e;
  }
  const page = await browser.newPage();
  // What the page says while a file loads (three.js reports failed textures,
  // unknown extensions and decoder errors on the console).
  let log = [];
  page.on('console', (m) => {
    // A failed fetch is already said by the response handler below.
    if (m.text().startsWith('Failed to load resource')) return;
    if (m.type() === 'error' || m.type() === 'warn') log.push(`${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => log.push(`error: ${e.message}`));
  page.on('requestfailed', (r) => log.push(`error: request failed ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) log.push(`error: HTTP ${r.status()} for ${r.url().replace(origin, '')}`); });
  await page.goto(`${origin}/page.html`);
  await page.waitForFunction('window.pageReady === true', { timeout: 30000 });
  if (log.some((l) => l.startsWith('error'))) throw new Error(`the check page did not start: ${log.join('; ')}`);

  // Loads one file; never throws for a bad file, the result says what failed.
  async function load(file, { screenshot = null } = {}) {
    models.push(path.resolve(file));
    const url = `/model/${models.length - 1}/${encodeURIComponent(path.basename(file))}`;
    log = [];
    const result = { file, ok: false, perNode: {}, total: 0, drawn: 0, pixels: 0, log: [] };
    try {
      // A decoder that never answers must not hang the run.
      let timer;
      const timeout = new Promise((_, reject) => {
        timer = setTimeout(() => reject(new Error(`no answer from the page in ${LOAD_TIMEOUT_MS / 1000} s`)), LOAD_TIMEOUT_MS);
      });
      const r = await Promise.race([page.evaluate((u) => window.loadModel(u), url), timeout])
        .finally(() => clearTimeout(timer));
      // Names sorted: the same file prints the same line.
      const perNode = Object.fromEntries(Object.entries(r.perNode).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0)));
      Object.assign(result, { perNode, total: r.total });
      const shot = await page.screenshot({ type: 'png', encoding: 'base64' });
      if (screenshot) {
        await mkdir(path.dirname(path.resolve(screenshot)), { recursive: true });
        await writeFile(screenshot, Buffer.from(shot, 'base64'));
      }
      const c = await page.evaluate((d) => window.countNonBackground(d), `data:image/png;base64,${shot}`);
      result.drawn = c.differing;
      result.pixels = c.pixels;
    } catch (e) {
      log.push(`error: ${e.message.split('\n')[0]}`);
    }
    result.log = log;
    result.blank = result.drawn < MIN_DRAWN_SHARE * Math.max(result.pixels, 1);
    result.ok = !log.some((l) => l.startsWith('error')) && !result.blank;
    return result;
  }

  async function close() {
    await browser.close().catch(() => {});
    server.close();
  }
  return { load, close };
}

async function main(argv) {
  const files = [];
  let shot = null;
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === '--screenshot') shot = argv[++i];
    else files.push(argv[i]);
  }
  if (files.length === 0 || (argv.includes('--screenshot') && !shot)) {
    console.error('usage: node browser.mjs FILE.glb|FILE.gltf... [--screenshot PATH]');
    return 2;
  }
  const session = await openBrowser();
  let failed = false;
  try {
    for (const f of files) {
      const to = shot && (files.length === 1 ? shot : path.join(shot, path.basename(f).replace(/\.[^.]*$/, '') + '.png'));
      const r = await session.load(f, { screenshot: to });
      if (!r.ok) failed = true;
      console.log(JSON.stringify(r));
    }
  } finally {
    await session.close();
  }
  return failed ? 1 : 0;
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  process.exitCode = await main(process.argv.slice(2));
}
