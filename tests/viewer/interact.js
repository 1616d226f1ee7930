// Drives a `fragkit view` page in Debian's Chromium as a person would (playwright-core, from
// the viewer's npm packages): a click on the load curve's peak marker, the play button, the
// arrow keys; prints what the page reports after each, and every console error, as JSON.
//   NODE_PATH=build/release/viewer/node_modules node interact.js PAGE.html
const { chromium } = require('playwright-core');

(async () => {
  const page_path = process.argv[2];
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    // This machine's closed network and root user (the env notes' flags), WebGL in software.
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
      '--disable-sync'],
  });
  const out = { errors: [] };
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    page.on('console', (m) => { if (m.type() === 'error') out.errors.push(m.text()); });
    page.on('pageerror', (e) => out.errors.push(String(e)));
    await page.goto('file://' + page_path);
    const status = async () => JSON.parse((await page.textContent('#fk-status')) || '{}');
    await page.waitForFunction(() => (document.getElementById('fk-status').textContent || '').includes('"ready":true'));
    out.start = await status();
    out.peak_time = await page.evaluate(() => JSON.parse(document.getElementById('fragkit-data').textContent).peak.time);
    // The peak marker: the curve's first circle.
    const mark = await page.locator('#curve circle').first().boundingBox();
    await page.mouse.click(mark.x + mark.width / 2, mark.y + mark.height / 2);
    await page.waitForTimeout(300);
    out.after_click = await status();
    await page.keyboard.press('ArrowRight');
    await page.waitForTimeout(300);
    out.after_arrow = await status();
    await page.click('#play');
    await page.waitForTimeout(2500);
    out.after_play = await status();
  } finally {
    await browser.close();
  }
  console.log(JSON.stringify(out));
})().catch((e) => { console.error(e); process.exit(1); });
