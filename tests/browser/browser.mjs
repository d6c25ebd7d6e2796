// Headless Debian Chromium through playwright-core, with the flags that work on a machine with
// no network but the package registries (docs/EXPLORER.md): without the background-networking
// flags Chromium keeps trying to reach Google's services. As root it needs --no-sandbox.
import { chromium } from "playwright-core";

export const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";

export async function launch() {
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    chromiumSandbox: false, // adds --no-sandbox (CI runs as root)
    args: ["--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--disable-default-apps",
      "--disable-extensions", "--metrics-recording-only", "--no-default-browser-check"],
  });
}

/** Open a page file, recording console errors, page errors and every request that is not the
 * page itself (a self-contained page makes none). Resolves when the explorer says it is ready. */
export async function openPage(browser, file, viewport = { width: 1600, height: 1000 }) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const url = new URL(`file://${file}`).href;
  const problems = { console: [], page: [], requests: [] };
  page.on("console", (m) => { if (m.type() === "error") problems.console.push(m.text()); });
  page.on("pageerror", (e) => problems.page.push(String(e)));
  page.on("request", (r) => { if (r.url() !== url) problems.requests.push(r.url()); });
  const t0 = Date.now();
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction(() => document.body.dataset.ready === "1", null, { timeout: 15000 });
  const loadMs = Date.now() - t0;
  return { context, page, problems, loadMs };
}
