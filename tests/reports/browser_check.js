// Loads a clearstep HTML report in headless Chromium through playwright-core and prints one JSON
// line: console errors, page errors, network requests other than file:/data:/blob:, the 3D
// view's status, and what the time slider and the "Worst instant" button do.
// Usage: node browser_check.js PLAYWRIGHT_CORE_DIR CHROMIUM_EXECUTABLE URL
'use strict';
const [, , playwrightDir, executable, url] = process.argv;
const { chromium } = require(playwrightDir);

(async () => {
  const browser = await chromium.launch({
    executablePath: executable,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--enable-unsafe-swiftshader'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const result = { errors: [], requests: [] };
    page.on('console', (m) => { if (m.type() === 'error') result.errors.push(m.text()); });
    page.on('pageerror', (e) => result.errors.push(String(e)));
    page.on('request', (r) => {
      const u = r.url();
      if (!/^(file|data|blob):/.test(u)) result.requests.push(u);
    });
    await page.goto(url, { waitUntil: 'load' });
    result.view3d = await page.getAttribute('body', 'data-view3d');
    result.message = await page.textContent('#view3d-msg');
    if (result.view3d === 'ok') {
      const canvas = () => page.$eval('#view3d canvas', (c) => c.toDataURL('image/png'));
      result.startFrame = await page.getAttribute('#view3d', 'data-frame');
      result.sliderValue = await page.$eval('#view3d-slider', (s) => s.value);
      result.startLabel = await page.textContent('#view3d-time');
      const startImage = await canvas();
      await page.$eval('#view3d-slider', (s) => {
        s.value = '0';
        s.dispatchEvent(new Event('input'));
      });
      result.frameAfterSlide = await page.getAttribute('#view3d', 'data-frame');
      result.labelAfterSlide = await page.textContent('#view3d-time');
      result.canvasChanged = (await canvas()) !== startImage;
      await page.click('#view3d-focus');
      result.frameAfterFocus = await page.getAttribute('#view3d', 'data-frame');
      result.canvasRestored = (await canvas()) === startImage;
    }
    console.log(JSON.stringify(result));
  } finally {
    await browser.close();
  }
})().catch((e) => {
  console.log(JSON.stringify({ fatal: String(e && e.stack ? e.stack : e) }));
  process.exit(1);
});
