// Opens a run's report.html in Debian's headless Chromium through playwright-core and checks
// its 3D replay: no console errors or page errors; the replay ready; moving the slider moves
// the vehicles: two screenshots of the 3D view at different times differ where the vehicles
// (and the target and its ball) are drawn at either time, and nowhere else. Writes the two
// screenshots and a full-page one into OUT_DIR and prints a JSON line of what it measured.
// usage: node replay_check.cjs REPORT_HTML OUT_DIR T0 T1
'use strict';
const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');
const { PNG } = require('pngjs');

const [report, outDir, t0Arg, t1Arg] = process.argv.slice(2);
const kNear = 45;        // [px] a moved pixel within this of a moving thing is its own
const kChannel = 24;     // a pixel differs when a channel moves by more than this
const kMaxStray = 0.002; // of the view's pixels may differ away from every moving thing (antialiasing)

function fail(message, extra = {}) {
  console.log(JSON.stringify({ ok: false, message, ...extra }));
  process.exit(1);
}

(async () => {
  const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
  const browser = await chromium.launch({
    executablePath,
    args: ['--headless=new', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--ignore-gpu-blocklist', '--disable-dev-shm-usage'],
  });
  const errors = [];
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => errors.push(`page: ${e.message}`));
    page.on('requestfailed', (r) => errors.push(`request: ${r.url().slice(0, 80)} ${r.failure()?.errorText}`));
    await page.goto('file://' + path.resolve(report));
    await page.waitForFunction(() => window.replay && window.replay.ready, null, { timeout: 60000 });
    const t0 = Number(t0Arg), t1 = Number(t1Arg);
    const bursts = await page.evaluate(([a, b]) => window.replay.balloonBurstsBetween(a, b), [t0, t1]);
    if (bursts !== 0) fail(`a balloon bursts between ${t0} and ${t1} s: choose other times`);
    const view = page.locator('#replay-3d');
    const slide = async (t) => {
      await page.$eval('#replay-time', (el, v) => {
        el.value = String(v);
        el.dispatchEvent(new Event('input', { bubbles: true }));
      }, t);
      const shown = await page.evaluate(() => window.replay.time());
      if (Math.abs(shown - t) > 0.06) fail(`the slider set ${t} s, the replay shows ${shown} s`);
      return PNG.sync.read(await view.screenshot({ path: path.join(outDir, `replay_${t}s.png`) }));
    };
    // The view must not move between the two: no vehicle followed, no trails (they grow).
    await page.selectOption('#replay-follow', '');
    await page.setChecked('#replay-trails', false);
    const a = await slide(t0), b = await slide(t1);
    const things = [...(await page.evaluate((t) => window.replay.project(t), t0)),
                    ...(await page.evaluate((t) => window.replay.project(t), t1))];
    if (a.width !== b.width || a.height !== b.height) fail('the two screenshots differ in size');
    let changed = 0, stray = 0, blank = true;
    const near = (x, y) => things.some((p) => Math.hypot(p.x - x, p.y - y) <= kNear);
    for (let y = 0; y < a.height; ++y)
      for (let x = 0; x < a.width; ++x) {
        const i = 4 * (y * a.width + x);
        if (a.data[i] !== a.data[0] || a.data[i + 1] !== a.data[1]) blank = false;
        const d = Math.max(Math.abs(a.data[i] - b.data[i]), Math.abs(a.data[i + 1] - b.data[i + 1]),
                           Math.abs(a.data[i + 2] - b.data[i + 2]));
        if (d <= kChannel) continue;
        ++changed;
        if (!near(x, y)) ++stray;
      }
    // Each moving thing that moved on the screen changed pixels about it.
    const moved = [];
    const p0 = await page.evaluate((t) => window.replay.project(t), t0);
    const p1 = await page.evaluate((t) => window.replay.project(t), t1);
    for (let k = 0; k < p0.length; ++k) {
      const dist = Math.hypot(p0[k].x - p1[k].x, p0[k].y - p1[k].y);
      if (dist < 6 || p0[k].x < 0 || p0[k].x > a.width || p0[k].y < 0 || p0[k].y > a.height) continue;
      let around = 0;
      for (let y = Math.max(0, Math.round(p1[k].y) - 12); y < Math.min(a.height, Math.round(p1[k].y) + 12); ++y)
        for (let x = Math.max(0, Math.round(p1[k].x) - 12); x < Math.min(a.width, Math.round(p1[k].x) + 12); ++x) {
          const i = 4 * (y * a.width + x);
          if (Math.max(Math.abs(a.data[i] - b.data[i]), Math.abs(a.data[i + 1] - b.data[i + 1]),
                       Math.abs(a.data[i + 2] - b.data[i + 2])) > kChannel) ++around;
        }
      moved.push({ id: p0[k].id, screen_px: Math.round(dist), changed_px_around: around });
    }
    await page.screenshot({ path: path.join(outDir, 'report_page.png'), fullPage: false });
    // A click on the first marked event (capture, pop, fault) of the timeline jumps there.
    const mark = await page.evaluate(() => {
      const e = window.replay.events().find((x) => x.mark !== 'none');
      return e ? { t: e.t, x: window.replay.timelineX(e.t) } : null;
    });
    let jump = null;
    if (mark) {
      await page.locator('#replay-timeline').click({ position: { x: mark.x, y: 10 } });
      jump = { event_t: mark.t, shown_t: await page.evaluate(() => window.replay.time()) };
      if (Math.abs(jump.shown_t - mark.t) > 1e-6) fail('a click on an event did not jump to it', { jump });
    }
    const result = { ok: true, size: [a.width, a.height], changed, stray, moved, errors, jump };
    if (blank) fail('the 3D view is one colour: nothing was drawn', result);
    if (errors.length) fail('the page reported errors', result);
    if (changed === 0) fail('moving the slider changed nothing in the 3D view', result);
    if (stray > kMaxStray * a.width * a.height) fail('pixels changed away from every moving thing', result);
    const still = moved.filter((m) => m.changed_px_around === 0);
    if (!moved.length || still.length) fail('a vehicle that moved on the screen left its pixels as they were', result);
    console.log(JSON.stringify(result));
  } finally {
    await browser.close();
  }
})().catch((e) => fail(String(e && e.stack || e)));
