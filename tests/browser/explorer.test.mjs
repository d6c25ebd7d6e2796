// Browser tests of the study explorer pages (scripts/explore.py) in headless Debian Chromium.
//
// Environment (set by run_browser_tests.sh):
//   PAGES     folder of the pages <stem>.html to test (every one is tested)
//   EXPECTED  JSON written by expected.py from the same HDF5 files (the truth, read with h5py)
//   SHOTS     folder for a full-page screenshot of every page
//
// Per page: it loads with no console error, no page error and no network request; its table has
// the file's cases; clicking a table row selects the case and draws its damping and frequency
// curves (the numbers plotted equal the file's point by point, and the canvas has the line's
// colour where the numbers say) with its crossings, real roots, threshold and root locus, and
// units on every axis; the filters hide rows; sorting orders them; a click on a trend or map
// point selects that point's case(s) and draws them.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { launch, openPage } from "./browser.mjs";

const PAGES = process.env.PAGES;
const EXPECTED = JSON.parse(fs.readFileSync(process.env.EXPECTED, "utf8"));
const SHOTS = process.env.SHOTS;
const pages = fs.readdirSync(PAGES).filter((f) => f.endsWith(".html")).sort();
assert.ok(pages.length > 0, `no pages in ${PAGES}`);

let browser;
before(async () => { browser = await launch(); });
after(async () => { if (browser) await browser.close(); });

const close = (a, b) => (a === null || b === null ? a === b
  : Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(b)));

/** Each plotted point (x, y) of a curve is a point of the file: x an airspeed of the file, y
 * the file's value there, and null exactly where the root is real (the bands draw those). */
function assertCurve(line, velocity, values, real, what) {
  assert.ok(line.x.length > 1, `${what}: no points plotted`);
  if (line.x.length === velocity.length)
    line.x.forEach((x, j) => assert.ok(close(x, velocity[j]),
      `${what}: airspeed ${j} is ${x}, the file has ${velocity[j]}`));
  let j = 0;
  line.x.forEach((x, i) => {
    while (j < velocity.length && !close(x, velocity[j])) j += 1;
    assert.ok(j < velocity.length, `${what}: plotted airspeed ${x} is not in the file`);
    const want = real[j] ? null : values[j];
    assert.ok(close(line.y[i], want), `${what} at V = ${x}: plotted ${line.y[i]}, file ${want}`);
  });
}

/** What a chart container holds: per chart its title, axis labels, lines and markers (the
 * numbers it was given) and, per line, the share of sampled points whose canvas pixel has the
 * line's colour (a line not drawn, or drawn in the wrong place, shows as a low share). */
async function plotData(page, id) {
  return page.evaluate((divId) => {
    const div = document.getElementById(divId);
    const list = window.ccflutterExplorer.charts[divId];
    if (!div || div.hidden || !list || !list.length) return null;
    const rgb = (hex) => [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
    function drawn(u, l) {
      const want = rgb(l.color);
      const idx = l.x.map((_, j) => j).filter((j) => Number.isFinite(l.x[j]) &&
        Number.isFinite(l.y[j]));
      const step = Math.max(1, Math.floor(idx.length / 12));
      let hits = 0, n = 0;
      for (let k = 0; k < idx.length; k += step) {
        const j = idx[k];
        const px = Math.round(u.valToPos(l.x[j], "x", true));
        const py = Math.round(u.valToPos(l.y[j], "y", true));
        const img = u.ctx.getImageData(px - 2, py - 2, 5, 5).data;
        let hit = false;
        for (let q = 0; q < img.length; q += 4) {
          const d = Math.abs(img[q] - want[0]) + Math.abs(img[q + 1] - want[1]) +
            Math.abs(img[q + 2] - want[2]);
          if (img[q + 3] > 100 && d < 90) hit = true;
        }
        hits += hit ? 1 : 0;
        n += 1;
      }
      return n ? hits / n : 0;
    }
    return list.map(({ spec, u }) => ({
      title: spec.title || "", xLabel: spec.xLabel, yLabel: spec.yLabel,
      lines: (spec.lines || []).map((l) => ({ x: l.x, y: l.y, meta: l.meta || {},
        drawn: drawn(u, l) })),
      markers: (spec.markers || []).map((m) => ({ x: m.x, y: m.y, meta: m.meta || {} })),
      cells: (spec.cells || []).map((c) => ({ meta: c.meta || {}, x: (c.x0 + c.x1) / 2,
        y: (c.y0 + c.y1) / 2 })),
      hlines: spec.hlines || [],
    }));
  }, id);
}

async function visibleRows(page) {
  return page.$$eval("#outcome-table tbody tr", (rows) =>
    rows.filter((r) => !r.hidden && getComputedStyle(r).display !== "none")
      .map((r) => r.dataset.case));
}

/** The viewport position of a point (x, y) of chart k of a container, scrolled into view (the
 * mouse clicks only inside the viewport). */
async function pixelOf(page, divId, k, x, y) {
  return page.evaluate(([divId, k, x, y]) => {
    const { u } = window.ccflutterExplorer.charts[divId][k];
    u.root.scrollIntoView({ block: "center" });
    const box = u.over.getBoundingClientRect();
    return { x: box.left + u.valToPos(x, "x"), y: box.top + u.valToPos(y, "y") };
  }, [divId, k, x, y]);
}

const selectedIds = (page) => page.evaluate(() => window.ccflutterExplorer.selectedIds());

for (const file of pages) {
  const stem = file.replace(/\.html$/, "");
  const truth = EXPECTED[stem];
  test(`${stem}: explorer page`, async (t) => {
    assert.ok(truth, `no expected data for ${stem}`);
    const size = fs.statSync(path.join(PAGES, file)).size;
    const { context, page, problems, loadMs } = await openPage(browser,
      path.resolve(PAGES, file));
    t.diagnostic(`${file}: ${(size / 1e6).toFixed(2)} MB, ready after ${loadMs} ms`);
    try {
      await t.test("loads offline without errors", () => {
        assert.deepEqual(problems.console, [], "console errors");
        assert.deepEqual(problems.page, [], "page errors");
        assert.deepEqual(problems.requests, [], "network requests");
        assert.ok(size <= 5e6, `page is ${size} bytes (> 5 MB)`);
      });

      await t.test("the table has one row per case and the provenance", async () => {
        const ids = await page.$$eval("#outcome-table tbody tr",
          (r) => r.map((x) => x.dataset.case));
        assert.deepEqual([...ids].sort(), truth.cases.map((c) => c.id).sort());
        assert.equal(await page.textContent("#study-name"), truth.study);
        const yaml = await page.textContent("#study-yaml");
        assert.ok(yaml.includes(`study: ${truth.study}`), "provenance shows the study YAML");
      });

      const okCases = truth.cases.filter((c) => c.status !== "failed" && c.velocity);
      const target = okCases[okCases.length - 1];
      await t.test("selecting a case draws its curves", async () => {
        await page.click("#select-none");
        assert.equal(await plotData(page, "plot-damping"), null, "nothing drawn when none selected");
        await page.click(`#outcome-table tr[data-case="${target.id}"] td:nth-child(2)`);
        assert.deepEqual(await selectedIds(page), [target.id]);
        assert.ok(await page.$eval(`#outcome-table tr[data-case="${target.id}"]`,
          (r) => r.classList.contains("selected") && r.querySelector("input").checked));
        const v = truth.units === "SI" ? "m/s" : "ft/s";
        for (const [div, quantity, unit] of [["plot-damping", "damping", "(1)"],
          ["plot-frequency", "frequency", "(rad/s)"]]) {
          const panels = await plotData(page, div);
          assert.ok(panels, `${div} is drawn`);
          assert.deepEqual(panels.map((p) => p.title), target.labels.map((m) => `mode ${m}`),
            `${div}: one panel per mode`);
          for (const [k, p] of panels.entries()) {
            const mode = target.labels[k];
            const curves = p.lines.filter((l) => l.meta.kind === "curve");
            assert.deepEqual(curves.map((c) => [c.meta.case, c.meta.mode]), [[target.id, mode]]);
            assertCurve(curves[0], target.velocity, target[quantity][mode], target.real[mode],
              `${div} ${target.id} ${mode}`);
            // The line is on the canvas where the numbers say (a mode that is a real root at
            // every airspeed has no line: its roots are the band markers).
            if (target.real[mode].some((r) => !r))
              assert.ok(curves[0].drawn >= 0.75, `${div} ${mode}: only ${curves[0].drawn} of ` +
                "the sampled points are drawn");
            if (target.real[mode].some((r) => r))
              assert.ok(p.markers.some((m) => m.meta.kind === "real" && m.x.length),
                `${div} ${mode}: real roots drawn in the band`);
            assert.ok(p.xLabel.includes(`(${v})`), `${div} x label '${p.xLabel}'`);
            assert.ok(p.yLabel.includes(unit), `${div} y label '${p.yLabel}' has ${unit}`);
            // Crossings marked where the file has them (an onset at the first airspeed is not).
            const marks = p.markers.filter((m) => m.meta.kind === "crossing").flatMap((m) => m.x);
            const want = target.crossings.filter((x) => x.mode === mode && !x.at_sweep_start)
              .map((x) => x.velocity);
            assert.deepEqual([...marks].sort((a, b) => a - b), [...want].sort((a, b) => a - b),
              `${div} ${mode} crossing markers`);
            if (quantity === "damping")
              assert.ok(p.hlines.some((h) => h.dash === "dash"), "damping threshold drawn");
          }
        }
        const [locus] = await plotData(page, "plot-locus");
        const loci = locus.lines.filter((l) => l.meta.kind === "locus");
        assert.deepEqual(loci.map((l) => l.meta.mode), target.labels, "one locus per mode");
        assert.ok(loci.some((l) => l.drawn >= 0.75), "a locus is drawn");
        assert.ok(locus.xLabel.includes("(rad/s)") && locus.yLabel.includes("(rad/s)"),
          "locus axes in rad/s");
      });

      await t.test("the filters hide rows", async () => {
        assert.equal((await visibleRows(page)).length, truth.cases.length);
        const filter = `#outcome-table input[data-filter="case"]`;
        await page.fill(filter, target.id);
        const shown = await visibleRows(page);
        assert.deepEqual(shown.sort(), truth.cases.filter((c) => c.id.toLowerCase()
          .includes(target.id.toLowerCase())).map((c) => c.id).sort());
        if (truth.cases.length > 1) assert.ok(shown.length < truth.cases.length, "rows hidden");
        await page.fill(filter, "!" + target.id);
        assert.ok(!(await visibleRows(page)).includes(target.id), "negated filter");
        await page.fill(filter, "");
        await page.fill("#global-filter", "no-such-case-xyz");
        assert.deepEqual(await visibleRows(page), [], "global filter hides every row");
        await page.fill("#global-filter", "");
        assert.equal((await visibleRows(page)).length, truth.cases.length);
      });

      await t.test("a header click sorts the rows", async () => {
        await page.click(`#outcome-table th[data-col="case"]`);
        const asc = await visibleRows(page);
        await page.click(`#outcome-table th[data-col="case"]`);
        const desc = await visibleRows(page);
        const byName = truth.cases.map((c) => c.id)
          .sort((a, b) => a.localeCompare(b, undefined, { numeric: true }));
        assert.deepEqual(asc, byName);
        assert.deepEqual(desc, [...byName].reverse());
      });

      if (truth.swept_keys.length >= 1) {
        await t.test("a trend click selects the point's case", async () => {
          const [trend] = await plotData(page, "plot-trend");
          assert.ok(trend, "trend drawn");
          assert.ok(trend.xLabel && trend.yLabel, "trend axes labelled");
          const points = trend.markers.filter((m) => m.meta.kind === "trend").flatMap((m) =>
            m.x.map((x, i) => ({ x, y: m.y[i], id: m.meta.cases[i] }))).filter((p) => p.y !== null);
          if (!points.length) return; // no case has the outcome: nothing to click
          const pick = points[points.length - 1];
          const same = points.filter((p) => p.x === pick.x && p.y === pick.y).map((p) => p.id);
          await page.click("#select-none");
          const at = await pixelOf(page, "plot-trend", 0, pick.x, pick.y);
          await page.mouse.click(at.x, at.y);
          const sel = await selectedIds(page);
          assert.equal(sel.length, 1, `one case selected, got ${sel}`);
          assert.ok(same.includes(sel[0]), `clicked a point of ${same}, selected ${sel}`);
          const dm = await plotData(page, "plot-damping");
          assert.ok(dm && dm.some((p) => p.lines.some((l) => l.meta.case === sel[0])),
            "the clicked case's curves are drawn");
        });
      }

      if (truth.swept_keys.length >= 2) {
        await t.test("the map's contour at a limit lies where the outcome meets it", async () => {
          const [map0] = await plotData(page, "plot-map");
          if (!map0 || !map0.cells.length) return; // points, not a filled map: no contour
          await page.selectOption("#outcome-select", "mode:required_damping");
          const info = await page.evaluate(() => {
            const x = window.ccflutterExplorer, s = x.state, d = x.data;
            return { mode: s.mode, sx: d.swept[s.mapX], sy: d.swept[s.mapY],
              params: Object.fromEntries(d.cases.map((c) => [c.id, c.params])) };
          });
          const [map] = await plotData(page, "plot-map");
          // Positions: a numeric parameter's value; a text one's category index (cell centre).
          const pos = map.cells.map((c) => ({ id: c.meta.case,
            x: info.sx.numeric ? info.params[c.meta.case][info.sx.key] : c.x,
            y: info.sy.numeric ? info.params[c.meta.case][info.sy.key] : c.y,
            v: truth.cases.find((k) => k.id === c.meta.case).required[info.mode] }));
          const distinct = [...new Set(pos.map((p) => p.v).filter(Number.isFinite))].sort((a, b) => a - b);
          if (distinct.length < 2) return;
          const k = Math.floor((distinct.length - 1) / 2);
          const limit = (distinct[k] + distinct[k + 1]) / 2;
          await page.$eval("#map-limit", (e, v) => {
            e.value = String(v);
            e.dispatchEvent(new Event("change"));
          }, limit);
          const spec = await page.evaluate(() => {
            const sp = window.ccflutterExplorer.charts["plot-map"][0].spec;
            return { segments: sp.segments, hatch: sp.cells.map((c) => [c.meta.case, !!c.hatch]) };
          });
          // Expected: a point on every grid edge between neighbouring cases whose values
          // straddle the limit, at the linear interpolation.
          const xs = [...new Set(pos.map((p) => p.x))].sort((a, b) => a - b);
          const ys = [...new Set(pos.map((p) => p.y))].sort((a, b) => a - b);
          const at = (x, y) => pos.find((p) => p.x === x && p.y === y);
          const want = [];
          // The page contours only grid squares whose four corners hold a case: an edge gets a
          // point when a square beside it is complete.
          const full = (i, j) => i >= 0 && j >= 0 && i + 1 < xs.length && j + 1 < ys.length &&
            [[i, j], [i + 1, j], [i, j + 1], [i + 1, j + 1]].every(([a, b]) =>
              Number.isFinite((at(xs[a], ys[b]) || {}).v));
          const edge = (a, b, squares) => {
            if (a && b && squares.some(([i, j]) => full(i, j)) && (a.v < limit) !== (b.v < limit)) {
              const t = (limit - a.v) / (b.v - a.v);
              want.push([a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)]);
            }
          };
          xs.forEach((x, i) => ys.forEach((y, j) => {
            if (i + 1 < xs.length) edge(at(x, y), at(xs[i + 1], y), [[i, j - 1], [i, j]]);
            if (j + 1 < ys.length) edge(at(x, y), at(x, ys[j + 1]), [[i - 1, j], [i, j]]);
          }));
          if (pos.length === xs.length * ys.length) // a complete grid: the limit splits it
            assert.ok(want.length >= 2, "the limit splits the grid");
          if (!want.length) return; // no complete square straddles the limit
          const got = spec.segments[0].lines.flatMap((l) => [[l[0], l[1]], [l[2], l[3]]]);
          const same = (p, q) => Math.abs(p[0] - q[0]) <= 1e-9 * (1 + Math.abs(q[0])) &&
            Math.abs(p[1] - q[1]) <= 1e-9 * (1 + Math.abs(q[1]));
          for (const w of want) assert.ok(got.some((g) => same(g, w)), `contour through ${w}`);
          for (const g of got) assert.ok(want.some((w) => same(g, w)), `no stray point ${g}`);
          // Required damping: the stable side is at or below the limit.
          for (const [id, hatched] of spec.hatch)
            assert.equal(hatched, pos.find((p) => p.id === id).v <= limit, `stable side of ${id}`);
          await page.$eval("#map-limit", (e) => {
            e.value = "";
            e.dispatchEvent(new Event("change"));
          });
        });

        await t.test("a map click selects the matching case", async () => {
          const [map] = await plotData(page, "plot-map");
          assert.ok(map, "map drawn");
          assert.ok(map.xLabel && map.yLabel, "map axes labelled");
          // The last case's cell (one case per cell), or its point (cases sharing a point).
          const last = truth.cases[truth.cases.length - 1].id;
          let spot = map.cells.find((c) => c.meta.case === last);
          let ids = [last];
          if (spot) assert.ok(map.cells.length >= 2, "map cells drawn");
          else {
            const m = map.markers.find((x) => x.meta.kind === "map");
            assert.ok(m, "map points drawn");
            const i = m.meta.cases.findIndex((cs) => cs.includes(last));
            spot = { x: m.x[i], y: m.y[i] };
            ids = m.meta.cases[i];
          }
          // Cases whose cells lie within a pixel of the clicked one (a search study's root-finder
          // evaluations cluster at the critical value) are the same spot on the screen.
          for (const c of map.cells) {
            if (ids.includes(c.meta.case)) continue;
            const a = await pixelOf(page, "plot-map", 0, c.x, c.y);
            const b = await pixelOf(page, "plot-map", 0, spot.x, spot.y);
            if (Math.hypot(a.x - b.x, a.y - b.y) < 1.5) ids.push(c.meta.case);
          }
          await page.click("#select-none");
          const at = await pixelOf(page, "plot-map", 0, spot.x, spot.y);
          await page.mouse.click(at.x, at.y);
          const chosen = await selectedIds(page);
          assert.equal(chosen.length >= 1 && chosen.every((id) => ids.includes(id)), true,
            `map click selection: ${chosen} of ${ids}`);
          const dm = await plotData(page, "plot-damping");
          for (const id of chosen)
            assert.ok(dm && dm.some((p) => p.lines.some((l) => l.meta.case === id)),
              `curves of ${id} drawn after the map click`);
        });
      }

      await t.test("mode shapes (real and fixture) and sensitivities only where the file holds them", async () => {
        const withSens = truth.cases.filter((c) => c.sensitivities);
        const withShape = truth.cases.filter((c) => c.mode_shapes);
        assert.equal(await page.isVisible("#sensitivity-panel"), withSens.length > 0);
        assert.equal(await page.isVisible("#mode-shape-panel"), withShape.length > 0);
        // Files this build wrote (not an older make paper's): every crossing has its mode.
        if (process.env.FRESH === "1" && truth.cases.some((c) => c.crossings.length))
          assert.ok(withShape.length > 0, "the engine's crossing modes reach the page");
        if (withSens.length) {
          await page.selectOption("#sens-case", { label: withSens[0].id });
          const [tornado] = await plotData(page, "plot-tornado");
          const want = withSens[0].sensitivities.map((r) => r.normalised)
            .sort((a, b) => Math.abs(a) - Math.abs(b));
          const bars = tornado.cells.length;
          assert.equal(bars, want.length, "one bar per sensitivity");
          const got = await page.evaluate(() => window.ccflutterExplorer.charts["plot-tornado"][0]
            .spec.cells.map((c) => (c.x0 < 0 ? c.x0 : c.x1)));
          assert.deepEqual(got, want, "bar lengths are the normalised sensitivities");
          assert.ok(tornado.xLabel.includes("(1)"), "tornado axis unit");
          // One outcome: only its bars.
          const one = withSens[0].sensitivities[0].outcome;
          await page.selectOption("#sens-outcome", { value: one });
          const [only] = await plotData(page, "plot-tornado");
          assert.equal(only.cells.length, withSens[0].sensitivities.filter((r) => r.outcome === one).length,
            "the outcome selector keeps that outcome's bars");
          await page.selectOption("#sens-outcome", { value: "" });
        }
        if (withShape.length) {
          await page.click(`#outcome-table tr[data-case="${withShape[0].id}"] td:nth-child(2)`);
          const charts = await plotData(page, "plot-shape");
          assert.ok(charts && charts.length === 2, "amplitude and phase charts");
          const bending = charts[0].lines.find((l) => l.meta.what === "bending_amplitude");
          const file = withShape[0].mode_shapes[0];
          assert.equal(bending.x.length, file.station.length);
          bending.x.forEach((x, j) => assert.ok(close(x, file.station[j]) &&
            close(bending.y[j], file.bending_amplitude[j]), `mode shape point ${j}`));
          assert.ok(bending.drawn >= 0.75 || file.station.length === 1, "bending amplitude drawn");
          const twist = charts[0].lines.find((l) => l.meta.what === "twist_amplitude");
          twist.y.forEach((y, j) => assert.ok(close(y, file.twist_amplitude[j]), `twist point ${j}`));
          const shown = await page.$$eval("#shape-participation tbody tr", (trs) =>
            trs.map((tr) => [...tr.children].map((td) => td.textContent)));
          const want = Object.entries(file.participation);
          assert.equal(shown.length, want.length, "one participation row per retained mode");
          shown.forEach(([m, pct], j) => {
            assert.equal(m, want[j][0]);
            assert.ok(Math.abs(parseFloat(pct) - 100 * want[j][1]) <= 0.051, `participation of ${m}`);
          });
          assert.ok(charts.every((c) => c.xLabel.includes("(ft)") || c.xLabel.includes("(m)")),
            "span station with its unit");
        }
      });

      // The screenshot: the first (up to) six cases selected, the top of the table in view.
      await page.evaluate(() => window.ccflutterExplorer.select(
        window.ccflutterExplorer.data.cases.filter((c) => c.curves.length).slice(0, 6)
          .map((c) => c.id)));
      await page.mouse.move(0, 0); // no hover label in the picture
      await page.evaluate(() => window.scrollTo(0, 0));
      fs.mkdirSync(SHOTS, { recursive: true });
      await page.screenshot({ path: path.join(SHOTS, `${stem}.png`), fullPage: true });
    } finally {
      await context.close();
    }
  });
}
