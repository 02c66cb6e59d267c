#!/usr/bin/env node
// Opens an exvis HTML page in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core) and checks it as a person would look at it.
//
//   node web/check_page.js PAGE.html --screenshot OUT.png [options]
//     --canvases N        at least N <canvas> elements must draw something (default 1)
//     --slider SELECTOR   move this range input to its middle and to its end, checking that the
//                         canvases change
//     --click SELECTOR    click this element (repeatable, in order) before the screenshot
//     --wait-for EXPR     a JavaScript expression that must become true (default:
//                         window.EXVIS_READY === true)
//     --eval EXPR         evaluate EXPR after the clicks and print its JSON value as "eval"
//     --download          accept one download triggered by the clicks; print its text as
//                         "download"
//     --timeout MS        per-step limit (default 20000)
// Prints one JSON object; exits 1 with the reasons when a console error, a page error, a blank
// canvas, an unchanged slider view or a time-out is seen.
'use strict';

const path = require('path');
const fs = require('fs');
const { chromium } = require(path.join(__dirname, 'node_modules', 'playwright-core'));

function parseArgs(argv) {
  const o = { page: null, screenshot: null, canvases: 1, slider: null, clicks: [], waitFor: null,
              evals: [], download: false, timeout: 20000 };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(`${a} needs a value`);
      return argv[++i];
    };
    if (a === '--screenshot') o.screenshot = next();
    else if (a === '--canvases') o.canvases = Number(next());
    else if (a === '--slider') o.slider = next();
    else if (a === '--click') o.clicks.push(next());
    else if (a === '--wait-for') o.waitFor = next();
    else if (a === '--eval') o.evals.push(next());
    else if (a === '--download') o.download = true;
    else if (a === '--timeout') o.timeout = Number(next());
    else if (a === '-h' || a === '--help') o.help = true;
    else if (a.startsWith('--')) throw new Error(`unknown option ${a}`);
    else if (o.page === null) o.page = a;
    else throw new Error(`unexpected argument ${a}`);
  }
  if (!o.help && (o.page === null || o.screenshot === null)) {
    throw new Error('usage: node web/check_page.js PAGE.html --screenshot OUT.png [options]');
  }
  if (!Number.isInteger(o.canvases) || o.canvases < 0) throw new Error('--canvases: expected a count');
  if (!Number.isInteger(o.timeout) || o.timeout <= 0) {
    throw new Error('--timeout: expected milliseconds (a positive integer)');
  }
  return o;
}

// For every <canvas> on the page: its size and how many distinct colours a downscaled copy has
// (a blank or single-colour canvas has one). WebGL canvases are read through drawImage after a
// requestAnimationFrame; the viewer draws only on input, so its renderer keeps the drawing
// buffer (preserveDrawingBuffer) for this read to see the last frame.
async function canvasStats(page) {
  return page.evaluate(async () => {
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const out = [];
    for (const c of document.querySelectorAll('canvas')) {
      const probe = document.createElement('canvas');
      probe.width = 64;
      probe.height = 64;
      const g = probe.getContext('2d');
      let colours = 0;
      let digest = 0;
      try {
        g.drawImage(c, 0, 0, 64, 64);
        const px = g.getImageData(0, 0, 64, 64).data;
        const seen = new Set();
        for (let i = 0; i < px.length; i += 4) {
          const key = (px[i] >> 3) << 10 | (px[i + 1] >> 3) << 5 | (px[i + 2] >> 3);
          seen.add(key * 256 + px[i + 3]);
          digest = (digest * 31 + px[i] + 7 * px[i + 1] + 13 * px[i + 2]) >>> 0;
        }
        colours = seen.size;
      } catch (e) {
        colours = -1;
      }
      out.push({ id: c.id || null, width: c.width, height: c.height, colours, digest });
    }
    return out;
  });
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  if (o.help) {
    const text = fs.readFileSync(__filename, 'utf8').split('\n').slice(1, 19);
    console.log(text.map((l) => l.replace(/^\/\/ ?/, '')).join('\n'));
    return 0;
  }
  const problems = [];
  const consoleErrors = [];
  const browser = await chromium.launch({
    executablePath: process.env.EXVIS_CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const result = { page: o.page, screenshot: o.screenshot };
  try {
    const context = await browser.newContext({ viewport: { width: 1400, height: 900 },
                                               acceptDownloads: o.download });
    const page = await context.newPage();
    page.setDefaultTimeout(o.timeout);
    page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
    page.on('pageerror', (e) => consoleErrors.push(String(e)));
    page.on('requestfailed', (r) => consoleErrors.push(`request failed: ${r.url()}`));
    const url = /^[a-z]+:\/\//.test(o.page) ? o.page : 'file://' + path.resolve(o.page);
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForFunction(o.waitFor || 'window.EXVIS_READY === true', null,
                               { timeout: o.timeout });
    const before = await canvasStats(page);
    result.canvases = before;
    const drawn = before.filter((c) => c.colours > 1);
    if (drawn.length < o.canvases) {
      problems.push(`${drawn.length} of ${before.length} canvases draw something; expected at ` +
                    `least ${o.canvases}`);
    }
    if (o.slider) {
      const slider = page.locator(o.slider);
      const [min, max] = await slider.evaluate((e) => [Number(e.min), Number(e.max)]);
      result.slider = { min, max, moves: [] };
      for (const value of [Math.round((min + max) / 2), max]) {
        await slider.evaluate((e, v) => {
          e.value = String(v);
          e.dispatchEvent(new Event('input', { bubbles: true }));
          e.dispatchEvent(new Event('change', { bubbles: true }));
        }, value);
        const after = await canvasStats(page);
        const changed = after.filter((c, i) => before[i] && c.digest !== before[i].digest).length;
        result.slider.moves.push({ value, changed_canvases: changed });
        if (changed === 0) problems.push(`moving ${o.slider} to ${value} changed no canvas`);
      }
    }
    let downloadPromise = null;
    if (o.download) downloadPromise = page.waitForEvent('download', { timeout: o.timeout });
    for (const selector of o.clicks) await page.locator(selector).first().click();
    if (downloadPromise) {
      const d = await downloadPromise;
      const file = await d.path();
      result.download = { name: d.suggestedFilename(), text: fs.readFileSync(file, 'utf8') };
    }
    if (o.evals.length) {
      result.eval = [];
      for (const e of o.evals) result.eval.push(await page.evaluate(e));
    }
    await page.screenshot({ path: o.screenshot, fullPage: true });
  } catch (e) {
    problems.push(String(e && e.message ? e.message : e));
  } finally {
    await browser.close();
  }
  for (const e of consoleErrors) problems.push(`console: ${e}`);
  result.console_errors = consoleErrors;
  result.ok = problems.length === 0;
  result.problems = problems;
  console.log(JSON.stringify(result, null, 1));
  return result.ok ? 0 : 1;
}

main().then((code) => process.exit(code), (e) => {
  console.error(`check_page.js: ${e && e.message ? e.message : e}`);
  process.exit(2);
});
