#!/usr/bin/env node
// Opens a bench's report.html in headless Chromium and checks it as a reader would see it:
//   - no console error, uncaught exception or failed load (the browser's log and network events);
//   - every image the page shows exists and decodes (naturalWidth > 0), every link it holds to a
//     file or directory exists, and there is a link to every run of results.json beside it;
//   - clicking the ∫G header of a table reorders its rows, into a sorted order (and clicking it
//     again into the opposite order);
//   - a screenshot is not blank (the variance of its grey levels).
// Prints the measurements as JSON (page and image sizes, load times in the browser) and exits 1
// on a failed check, 2 when the browser cannot be started (e.g. not installed).
//
// Usage: node scripts/report-browser.mjs REPORT.html [--screenshot OUT.png] [--json OUT.json]
// The browser: $CHROMIUM, default /usr/bin/chromium (Debian's chromium; scripts/install-deps.sh).
// It is driven over the DevTools protocol on a pipe (--remote-debugging-pipe), so no npm package
// is needed.
import {spawn} from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {fileURLToPath, pathToFileURL} from 'node:url';

const args = process.argv.slice(2);
const option = name => {
  const i = args.indexOf(name);
  return i >= 0 ? args.splice(i, 2)[1] : undefined;
};
const screenshotPath = option('--screenshot');
const jsonPath = option('--json');
if (args.length !== 1) {
  console.error('usage: node report-browser.mjs REPORT.html [--screenshot OUT.png] [--json OUT.json]');
  process.exit(2);
}
const page = path.resolve(args[0]);
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(page)) {
  console.error(`report-browser: no page ${page}`);
  process.exit(1);
}
if (!fs.existsSync(chromium)) {
  console.error(`report-browser: no browser at ${chromium}: install it (scripts/install-deps.sh ` +
                'installs Debian\'s chromium), or set CHROMIUM');
  process.exit(2);
}

// ---- the browser and the DevTools protocol over its pipe (messages end with a NUL byte) ----
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'report-browser-'));
const browser = spawn(chromium, [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--remote-debugging-pipe',
  `--user-data-dir=${profile}`, '--no-first-run', '--no-default-browser-check',
  '--disable-extensions', '--hide-scrollbars', '--mute-audio', '--disable-dev-shm-usage',
  'about:blank',
], {stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'], detached: true});  // its own group
const exited = new Promise(resolve => browser.on('exit', resolve));
// the browser and its helper processes (its process group, which only it is in)
// (no pid when the spawn failed: then nothing is signalled, never a group of -0 or -1)
const killBrowser = () => {
  if (!(browser.pid > 0)) return;
  try { process.kill(-browser.pid, 'SIGKILL'); } catch (e) { /* gone */ }
};
let browserLog = '';
browser.stderr.on('data', d => { browserLog = (browserLog + d).slice(-4000); });
let nextId = 1, input = Buffer.alloc(0);
const pending = new Map(), listeners = new Set();
browser.stdio[4].on('data', chunk => {
  input = Buffer.concat([input, chunk]);
  for (let end; (end = input.indexOf(0)) >= 0; input = input.subarray(end + 1)) {
    const m = JSON.parse(input.subarray(0, end).toString('utf8'));
    if (m.id && pending.has(m.id)) {
      const p = pending.get(m.id);
      pending.delete(m.id);
      if (m.error) p.reject(new Error(`${p.method}: ${m.error.message}`)); else p.resolve(m.result);
    } else {
      for (const l of listeners) l(m);
    }
  }
});
browser.on('exit', code => {
  for (const p of pending.values()) p.reject(new Error(`the browser exited (${code}): ${browserLog}`));
  pending.clear();
});
function send(method, params = {}, sessionId = undefined) {
  const id = nextId++;
  browser.stdio[3].write(JSON.stringify({id, method, params, sessionId}) + '\0');
  return new Promise((resolve, reject) => pending.set(id, {resolve, reject, method}));
}
function once(method, sessionId) {
  return new Promise(resolve => {
    const l = m => {
      if (m.method === method && m.sessionId === sessionId) { listeners.delete(l); resolve(m.params); }
    };
    listeners.add(l);
  });
}
const sleep = ms => new Promise(r => setTimeout(r, ms));

// The navigation's DOMContentLoaded and load ends (ms after its start), once load has ended.
const kLoadTimes = `(async () => {
  const n = () => performance.getEntriesByType('navigation')[0];
  while (!(n().loadEventEnd > 0)) await new Promise(r => setTimeout(r, 10));
  return {dom_content_loaded_ms: n().domContentLoadedEventEnd, load_ms: n().loadEventEnd};
})()`;

const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); return ok; };

async function main() {
  const {targetId} = await send('Target.createTarget', {url: 'about:blank'});
  const {sessionId: s} = await send('Target.attachToTarget', {targetId, flatten: true});
  const errors = [];
  listeners.add(m => {
    if (m.sessionId !== s) return;
    const p = m.params;
    if (m.method === 'Runtime.exceptionThrown') {
      errors.push('exception: ' + (p.exceptionDetails.exception?.description || p.exceptionDetails.text));
    } else if (m.method === 'Runtime.consoleAPICalled' && ['error', 'assert'].includes(p.type)) {
      errors.push('console.' + p.type + ': ' + p.args.map(a => a.value ?? a.description).join(' '));
    } else if (m.method === 'Log.entryAdded' && p.entry.level === 'error') {
      errors.push('log: ' + p.entry.text + (p.entry.url ? ' ' + p.entry.url : ''));
    } else if (m.method === 'Network.loadingFailed') {
      errors.push('load failed: ' + p.errorText);
    }
  });
  for (const d of ['Runtime', 'Log', 'Page', 'Network']) await send(d + '.enable', {}, s);
  await send('Emulation.setDeviceMetricsOverride',
             {width: 1280, height: 1000, deviceScaleFactor: 1, mobile: false}, s);
  const eval_ = async (expression) => {
    const r = await send('Runtime.evaluate', {expression, awaitPromise: true, returnByValue: true}, s);
    if (r.exceptionDetails) throw new Error('evaluate: ' + JSON.stringify(r.exceptionDetails));
    return r.result.value;
  };

  // 1. load it; the browser's own timings (ms from the navigation's start)
  const loaded = once('Page.loadEventFired', s);
  await send('Page.navigate', {url: pathToFileURL(page).href}, s);
  await loaded;
  const timing = await eval_(kLoadTimes);

  // the same page again, its files now in the browser's cache
  const reloaded = once('Page.loadEventFired', s);
  await send('Page.reload', {}, s);
  await reloaded;
  const again = await eval_(kLoadTimes);
  timing.reload_dom_content_loaded_ms = again.dom_content_loaded_ms;
  timing.reload_load_ms = again.load_ms;

  // 2. every image: loaded eagerly (the page loads the ones off screen lazily) and decoded
  const images = await eval_(`(async () => {
    const t0 = performance.now(), imgs = [...document.images];
    for (const i of imgs) i.loading = 'eager';
    await Promise.all(imgs.map(i => i.decode().catch(() => null)));
    return {ms: performance.now() - t0, count: imgs.length,
            bad: imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src),
            links: [...document.links].map(a => a.href)};
  })()`);
  const figuresDir = path.join(path.dirname(page), 'figures');  // a bench without figures: none
  check(images.count > 0 || !fs.existsSync(figuresDir), 'the page shows none of figures/');
  check(images.bad.length === 0, 'images that do not decode: ' + images.bad.join(', '));
  const linkFiles = images.links.filter(h => h.startsWith('file:')).map(h => fileURLToPath(h.split('#')[0]));
  const missing = linkFiles.filter(f => !fs.existsSync(f));
  check(missing.length === 0, 'links to nothing: ' + missing.join(', '));
  const resultsJson = path.join(path.dirname(page), 'results.json');
  if (fs.existsSync(resultsJson)) {
    const runs = JSON.parse(fs.readFileSync(resultsJson, 'utf8'));
    const linked = new Set(linkFiles.map(f => path.basename(f.replace(/\/$/, ''))));
    const unlinked = runs.filter(r => !linked.has(r.name)).map(r => r.name);
    check(unlinked.length === 0, 'runs without a link: ' + unlinked.join(', '));
  }

  // 3. sorting: click the ∫G header of the first table with two different ∫G values
  const sort = await clickSort(s, eval_);

  // 4. a screenshot of the top of the page, not blank
  await eval_('window.scrollTo(0, 0)');
  await sleep(100);
  const shot = await send('Page.captureScreenshot', {format: 'png'}, s);
  if (screenshotPath) fs.writeFileSync(screenshotPath, Buffer.from(shot.data, 'base64'));
  const pixels = await eval_(`(async () => {
    const img = new Image();
    img.src = 'data:image/png;base64,${shot.data}';
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let sum = 0, sq = 0, n = d.length / 4;
    for (let i = 0; i < d.length; i += 4) {
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      sum += y; sq += y * y;
    }
    const mean = sum / n;
    return {width: c.width, height: c.height, mean, variance: sq / n - mean * mean};
  })()`);
  // A blank or one-colour page has variance 0; dark text and figures on white give hundreds
  // (grey levels 0-255). 100 (a standard deviation of 10 levels) separates them safely.
  check(pixels.variance > 100, `the screenshot looks blank (grey-level variance ${pixels.variance})`);

  check(errors.length === 0, 'console errors: ' + errors.join(' | '));
  const pageBytes = fs.statSync(page).size;
  let imageBytes = 0;
  for (const src of new Set(await eval_('[...document.images].map(i => i.src)'))) {
    const file = src.startsWith('file:') ? fileURLToPath(src) : null;
    if (file && fs.existsSync(file)) imageBytes += fs.statSync(file).size;
  }
  return {page: args[0], page_bytes: pageBytes, images: images.count,
          image_bytes: imageBytes, ...timing, all_images_decoded_ms: images.ms,
          links: linkFiles.length, sort, screenshot: pixels, errors};
}

// Clicks (mouse events at its centre) the ∫G header of the first table whose ∫G values are not
// all equal; checks the rows moved into sorted order, then the opposite order on a second click.
async function clickSort(s, eval_) {
  const state = `(() => {
    const t = window.__sortTable;
    const c = [...t.tHead.rows[0].cells].findIndex(th => th.textContent.includes('∫G'));
    return [...t.tBodies[0].rows].map(tr => ({
      name: tr.textContent, v: tr.cells[c].title === '' ? null : Number(tr.cells[c].title)}));
  })()`;
  const found = await eval_(`(() => {
    for (const t of document.querySelectorAll('table')) {
      const c = [...t.tHead.rows[0].cells].findIndex(th => th.textContent.includes('∫G'));
      if (c < 0) continue;
      const v = [...t.tBodies[0].rows].map(tr => tr.cells[c].title).filter(x => x !== '');
      if (new Set(v).size < 2) continue;
      window.__sortTable = t;
      const th = t.tHead.rows[0].cells[c];
      th.scrollIntoView({block: 'center'});
      const r = th.getBoundingClientRect();
      return {x: r.x + r.width / 2, y: r.y + r.height / 2, header: th.textContent};
    }
    return null;
  })()`);
  if (!check(found !== null, 'no table with two different ∫G values to sort')) return null;
  const click = async () => {
    for (const type of ['mousePressed', 'mouseReleased']) {
      await send('Input.dispatchMouseEvent',
                 {type, x: found.x, y: found.y, button: 'left', clickCount: 1}, s);
    }
    await sleep(50);
  };
  // sorted in direction dir (1 ascending, -1 descending), the rows without a value last
  const sorted = (rows, dir) => {
    const v = rows.map(r => r.v), k = v.findIndex(x => x === null);
    const head = k < 0 ? v : v.slice(0, k);
    return (k < 0 || v.slice(k).every(x => x === null)) &&
           head.every((x, i) => i === 0 || dir * (x - head[i - 1]) >= 0);
  };
  const before = await eval_(state);
  await click();
  const first = await eval_(state);
  await click();
  const second = await eval_(state);
  const names = rows => rows.map(r => r.name).join('\n');
  const dir = sorted(first, 1) && !sorted(first, -1) ? 1 : -1;
  check(names(first) !== names(before), 'clicking the ∫G header did not reorder the rows');
  check(sorted(first, dir), 'after a click on ∫G the rows are not sorted by it: ' +
        JSON.stringify(first.map(r => r.v)));
  check(sorted(second, -dir) && names(second) !== names(first),
        'a second click on ∫G does not sort the other way: ' + JSON.stringify(second.map(r => r.v)));
  return {header: found.header, rows: before.length, before: before.map(r => r.v),
          after_click: first.map(r => r.v), after_second_click: second.map(r => r.v)};
}

const timer = setTimeout(() => {
  console.error('report-browser: timed out after 90 s\n' + browserLog);
  killBrowser();
  process.exit(1);
}, 90000);
let status = 0;
try {
  const result = await main();
  result.failures = failures;
  const text = JSON.stringify(result, null, 1);
  if (jsonPath) fs.writeFileSync(jsonPath, text + '\n');
  console.log(text);
  if (failures.length) {
    console.error('report-browser: FAILED\n  ' + failures.join('\n  '));
    status = 1;
  } else {
    console.error('report-browser: all checks passed');
  }
} catch (e) {
  console.error('report-browser: ' + e.message + '\n' + browserLog);
  status = 2;
}
clearTimeout(timer);
try { send('Browser.close').catch(() => null); } catch (e) { /* exited */ }
await Promise.race([exited, sleep(5000)]);
killBrowser();
fs.rmSync(profile, {recursive: true, force: true, maxRetries: 10, retryDelay: 100});
process.exit(status);
