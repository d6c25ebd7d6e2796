// Page size and opening time of explorer pages in headless Chromium (not a test: timings on a
// shared machine are noisy, so this reports medians over repeated loads, each in a fresh browser
// context with nothing cached).
//   node tests/browser/measure.mjs [--runs N] PAGE.html ...
// Per page: size, the median wall time from navigation to the explorer's ready flag (every plot
// drawn), and the median main-thread CPU time of the renderer over that load (CDP Performance
// metrics in thread ticks: less sensitive to other processes on the machine than wall time).
import fs from "node:fs";
import path from "node:path";
import { launch } from "./browser.mjs";

const args = process.argv.slice(2);
let runs = 5;
if (args[0] === "--runs") { runs = Number(args[1]); args.splice(0, 2); }
const median = (v) => { const s = [...v].sort((a, b) => a - b); const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; };

const browser = await launch();
console.log("page\tMB\twall_ms_median\tcpu_ms_median\twall_ms_all");
for (const file of args) {
  const url = new URL(`file://${path.resolve(file)}`).href;
  const wall = [], cpu = [];
  for (let i = 0; i < runs; i++) {
    const context = await browser.newContext({ viewport: { width: 1600, height: 1000 } });
    const page = await context.newPage();
    const cdp = await context.newCDPSession(page);
    await cdp.send("Performance.enable", { timeDomain: "threadTicks" });
    const t0 = Date.now();
    await page.goto(url, { waitUntil: "load" });
    await page.waitForFunction(() => document.body.dataset.ready === "1", null, { timeout: 60000 });
    wall.push(Date.now() - t0);
    const { metrics } = await cdp.send("Performance.getMetrics");
    const m = Object.fromEntries(metrics.map((x) => [x.name, x.value]));
    cpu.push(1000 * m.TaskDuration);
    await context.close();
  }
  console.log(`${path.basename(file)}\t${(fs.statSync(file).size / 1e6).toFixed(2)}\t` +
    `${median(wall).toFixed(0)}\t${median(cpu).toFixed(0)}\t${wall.join(",")}`);
}
await browser.close();
