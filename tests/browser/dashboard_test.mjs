// Loads the dashboard in headless Chromium (Debian's, through playwright-core) while a short
// episode runs, and fails unless a person would see it working:
//   - the page loads and runs with no console error, page error or failed request, and asks no
//     host but the monitor;
//   - the CO2 chart's latest simulated time strictly increases between two reads 3 s apart;
//   - the AV and the human series both have data (a non-zero CO2 rate each) and the numbers
//     show the AV / human split;
//   - the health table lists the simulator up, and the IDM reference is named;
//   - the stored run can be selected and draws its charts from the database;
// then saves a full-page screenshot.
//   node dashboard_test.mjs URL SCREENSHOT.png [CHROMIUM]
import { chromium } from 'playwright-core';

const [url, screenshot, executable = '/usr/bin/chromium'] = process.argv.slice(2);
if (!url || !screenshot) {
  console.error('usage: node dashboard_test.mjs URL SCREENSHOT.png [CHROMIUM]');
  process.exit(2);
}
const origin = new URL(url).origin;
const problems = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok' : 'FAILED'}: ${what}`);
  if (!ok) problems.push(what);
};

const browser = await chromium.launch({
  executablePath: executable,
  // Root in CI and containers: Chromium's sandbox needs namespaces those may not give.
  args: ['--no-sandbox', '--disable-dev-shm-usage'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1100 } });
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => {
    // The event stream is cut when the page closes; anything else failing is a fault.
    if (!r.url().endsWith('/api/events')) problems.push(`request failed: ${r.url()}`);
  });
  page.on('request', (r) => {
    if (!r.url().startsWith(origin) && !r.url().startsWith('data:')) {
      problems.push(`request to another host: ${r.url()}`);
    }
  });

  const started = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  const chart = async () => page.$eval('#chart-rate', (el) => ({
    latest: Number(el.dataset.latestTime || NaN),
    points: Number(el.dataset.points || 0),
    avMax: Number(el.dataset.avMax || 0),
    humanMax: Number(el.dataset.humanMax || 0),
  }));
  // Both classes drawn: wait until AVs have entered (20 % of the studied approach's vehicles).
  try {
    await page.waitForFunction(() => {
      const el = document.getElementById('chart-rate');
      return Number(el.dataset.points || 0) >= 2 && Number(el.dataset.avMax || 0) > 0 &&
        Number(el.dataset.humanMax || 0) > 0;
    }, null, { timeout: 60000, polling: 200 });
  } catch (e) {
    throw new Error(`the CO2 chart never had two points with AV and human CO2: ${JSON.stringify(await chart())}`);
  }
  console.log(`charts filled after ${Date.now() - started} ms`);

  const first = await chart();
  const framesBefore = Number(await page.$eval('body', (b) => b.dataset.frames || 0));
  const t0 = Date.now();
  await page.waitForTimeout(3000);
  const second = await chart();
  const framesAfter = Number(await page.$eval('body', (b) => b.dataset.frames || 0));
  const seconds = (Date.now() - t0) / 1000;
  check(second.latest > first.latest,
    `latest chart time advances: ${first.latest} s then ${second.latest} s of simulated time`);
  check(framesAfter - framesBefore >= 2,
    `live frames arrive: ${framesAfter - framesBefore} in ${seconds.toFixed(1)} s ` +
    `(one every ${((1000 * seconds) / Math.max(framesAfter - framesBefore, 1)).toFixed(0)} ms)`);
  check(second.avMax > 0 && second.humanMax > 0,
    `AV and human series drawn: max rate AV ${second.avMax.toFixed(2)} g/s, human ${second.humanMax.toFixed(2)} g/s`);
  const split = await page.textContent('#kpi-rate-split');
  check(/AV \d/.test(split) && /human \d/.test(split), `AV / human split shown: "${split}"`);
  const legend = await page.$$eval('#chart-rate .u-legend .u-series .u-label', (ls) => ls.map((l) => l.textContent));
  check(legend.includes('AV') && legend.includes('human') && legend.includes('total'),
    `chart legend: ${legend.join(', ')}`);
  const services = await page.$$eval('#services tbody tr', (rows) => rows.map((r) => r.innerText));
  check(services.some((r) => r.startsWith('simulator') && r.includes('up')),
    `simulator up in the health table: ${JSON.stringify(services)}`);
  check((await page.textContent('#policy')).includes('nominal'), 'policy name and version shown');
  check((await page.textContent('#baseline-note')).includes('IDM baseline of a0001-p20'),
    'IDM reference line of the scenario named');
  const approaches = await page.$$eval('#approaches tbody tr', (rows) => rows.length);
  check(approaches > 0, `approach table: ${approaches} rows`);

  // The screenshot of the live view, then the same episode as a stored run.
  await page.screenshot({ path: screenshot, fullPage: true });
  const episode = await page.textContent('#episode-id');
  await page.selectOption('#run-select', episode);
  await page.waitForFunction(() => document.getElementById('connection').textContent !== 'live' ||
    document.getElementById('episode-status').textContent !== 'running', null, { timeout: 10000 });
  await page.waitForFunction(() => Number(document.getElementById('chart-cumulative').dataset.points || 0) > 0,
    null, { timeout: 10000 });
  const stored = await page.$eval('#chart-cumulative', (el) => Number(el.dataset.points));
  check(stored > 0, `stored run ${episode} selectable: ${stored} points from the database`);
  await page.close();
} catch (e) {
  problems.push(`error: ${e.message}`);
} finally {
  await browser.close();
}
if (problems.length > 0) {
  console.error(`${problems.length} problems:\n  ${problems.join('\n  ')}`);
  process.exit(1);
}
