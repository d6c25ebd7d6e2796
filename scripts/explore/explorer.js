/* ccflutter study explorer: the page's code. scripts/explore.py inlines it with uPlot (npm,
 * pinned in package.json) and the study's data (the JSON in #study-data, written from the HDF5
 * result file; its layout is in docs/EXPLORER.md). Nothing is fetched: every panel is drawn from
 * that JSON.
 *
 * Panels: provenance; the outcome table (one row per case, sortable, filterable, rows select
 * cases); damping ratio and frequency against airspeed of the selected cases, one panel per mode,
 * with the real-root bands of scripts/plot_study.py; their root loci; the trend and map of an
 * outcome over the swept parameters (clicks select cases); and, only when the file holds them,
 * the flutter mode shape at a crossing and a tornado chart of sensitivities.
 *
 * window.ccflutterExplorer exposes the data, the state, the charts and select() for the browser
 * tests (tests/browser/). */
(function () {
  "use strict";

  const data = JSON.parse(document.getElementById("study-data").textContent);
  const cases = data.cases; // a case's position in this array is its handle everywhere
  // The file stores the airspeeds once per case, and Im p only where it is not the frequency.
  for (const c of cases)
    for (const cv of c.curves) {
      cv.decimated = Array.isArray(cv.index);
      cv.velocity = cv.decimated ? cv.index.map((i) => c.velocity[i]) : c.velocity;
      cv.mach = cv.decimated ? cv.index.map((i) => c.mach[i]) : c.mach;
      if (!cv.im) cv.im = cv.frequency;
    }
  const U = data.units;
  const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
    "#7f7f7f", "#bcbd22", "#17becf"];
  const DASHES = { solid: [], dash: [7, 3], dot: [2, 2], dashdot: [7, 3, 2, 3],
    longdash: [12, 4] };
  const DASH_CYCLE = Object.keys(DASHES);
  const MODE_SYMBOLS = ["circle", "square", "triangle-up", "diamond", "triangle-down", "x"];
  const FONT_FAMILY = "system-ui, 'DejaVu Sans', sans-serif";
  const ZETA = "\u03B6";
  // matplotlib's viridis at nine stops, interpolated linearly between them.
  const VIRIDIS = ["#440154", "#482878", "#3e4989", "#31688e", "#26828e", "#1f9e89", "#35b779",
    "#6ece58", "#fde725"];

  const state = {
    selected: new Set(), mode: null, sort: { col: null, dir: 1 }, filters: {}, global: "",
    focus: null, outcome: null, trendX: 0, trendGroup: "auto", mapX: 0, mapY: 1, shape: 0,
    limit: null, stable: null,
    sensCase: null,
    sensOutcome: "",  // tornado: one outcome (quantity and mode), "" all
  };

  // ------------------------------------------------------------------------------------------
  // Small helpers

  const $ = (id) => document.getElementById(id);

  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null || v === false) continue;
      if (k === "class") e.className = v;
      else if (k === "text") e.textContent = v;
      else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v === true ? "" : v);
    }
    for (const c of children) if (c !== null && c !== undefined) e.append(c);
    return e;
  }

  const isNum = (x) => typeof x === "number" && Number.isFinite(x);
  const missing = (x) => x === null || x === undefined || x === "";

  /** Text of a value for a column kind: speeds to 0.1, frequencies to 0.01 rad/s, Mach to
   * 0.001, damping ratios to 1e-4 (exponent notation when smaller). */
  function fmt(x, kind) {
    if (missing(x)) return "\u2014";
    if (!isNum(x)) return String(x);
    switch (kind) {
      case "speed": return x.toFixed(1);
      case "freq": return x.toFixed(2);
      case "mach": return x.toFixed(3);
      case "zeta": return x !== 0 && Math.abs(x) < 1e-4 ? x.toExponential(2) : x.toFixed(4);
      default: return String(Number(x.toPrecision(6)));
    }
  }

  /** A swept value as shown: JSON maps from the /study datasets without braces and quotes. */
  function prettyParam(t) {
    if (typeof t !== "string") return String(t);
    if (t.startsWith("{") || t.startsWith("[")) {
      return t.replace(/^[{[]|[}\]]$/g, "").replace(/"/g, "").replace(/,/g, ", ")
        .replace(/:/g, ": ") || t;
    }
    return t;
  }

  const short = (t, n = 26) => (t.length > n ? `${t.slice(0, n - 1)}\u2026` : t);
  const withUnit = (label, unit) => (unit && unit !== "" ? `${label} (${unit})` : label);
  const caseColor = (pos) => PALETTE[pos % PALETTE.length];
  // The dash changes with the colour, so that coinciding curves of two cases stay visible.
  const caseDash = (pos) => DASH_CYCLE[pos % DASH_CYCLE.length];
  const curveOf = (c, mode) => c.curves.find((cv) => cv.mode === mode) || null;
  const selectedPositions = () => [...state.selected].sort((a, b) => a - b);

  function allModes(positions) {
    const labels = [];
    for (const p of positions || cases.map((_, i) => i))
      for (const m of cases[p].labels) if (!labels.includes(m)) labels.push(m);
    return labels;
  }

  function viridis(t) {
    const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
    const i = Math.min(VIRIDIS.length - 2, Math.floor(x)), f = x - i;
    const rgb = (h) => [1, 3, 5].map((k) => parseInt(h.slice(k, k + 2), 16));
    const a = rgb(VIRIDIS[i]), b = rgb(VIRIDIS[i + 1]);
    return `rgb(${a.map((v, k) => Math.round(v + f * (b[k] - v))).join(",")})`;
  }

  /** [lo, hi] around the finite values and `include` with a margin; `empty` when there are
   * no values (a mode that is a real root at every airspeed has no oscillatory part). */
  function paddedLimits(values, include, empty, pad = 0.06) {
    const fin = values.filter(isNum);
    if (!fin.length) return empty;
    const v = fin.concat(include);
    let lo = Math.min(...v), hi = Math.max(...v);
    let span = hi - lo;
    if (span < 1e-9 * Math.max(1, Math.abs(hi))) span = Math.max(Math.abs(hi), 1e-2);
    return [lo - pad * span, hi + pad * span];
  }

  // ------------------------------------------------------------------------------------------
  // Charts: uPlot in its mode 2 (every series has its own x and y, so that cases with different
  // airspeed grids and root loci that turn back need no common x). What uPlot does not draw is
  // drawn on its canvas in its hooks: grey bands and map cells under the curves; marker symbols,
  // threshold lines and cell labels over them. Hover labels and clicks take the nearest point in
  // pixels. charts[containerId] keeps the charts of each container (the tests read them).

  const charts = {};

  function markerPath(ctx, symbol, x, y, r) {
    ctx.beginPath();
    switch (symbol) {
      case "square": ctx.rect(x - r, y - r, 2 * r, 2 * r); break;
      case "diamond":
        ctx.moveTo(x, y - 1.3 * r); ctx.lineTo(x + r, y); ctx.lineTo(x, y + 1.3 * r);
        ctx.lineTo(x - r, y); ctx.closePath(); break;
      case "triangle-up":
        ctx.moveTo(x, y - r); ctx.lineTo(x + r, y + 0.8 * r); ctx.lineTo(x - r, y + 0.8 * r);
        ctx.closePath(); break;
      case "triangle-down":
        ctx.moveTo(x, y + r); ctx.lineTo(x + r, y - 0.8 * r); ctx.lineTo(x - r, y - 0.8 * r);
        ctx.closePath(); break;
      case "vbar": ctx.moveTo(x, y - r); ctx.lineTo(x, y + r); break;
      case "x":
        ctx.moveTo(x - r, y - r); ctx.lineTo(x + r, y + r);
        ctx.moveTo(x + r, y - r); ctx.lineTo(x - r, y + r); break;
      default: ctx.arc(x, y, r, 0, 2 * Math.PI);
    }
  }

  const at = (v, j) => (Array.isArray(v) ? v[j] : v);

  /** Bands and cells: under the grid and the curves. */
  function drawUnder(u, spec) {
    const ctx = u.ctx, b = u.bbox, px = (v) => u.valToPos(v, "x", true);
    const py = (v) => u.valToPos(v, "y", true);
    ctx.save();
    ctx.beginPath();
    ctx.rect(b.left, b.top, b.width, b.height);
    ctx.clip();
    if (spec.background) {
      ctx.fillStyle = spec.background;
      ctx.fillRect(b.left, b.top, b.width, b.height);
    }
    for (const band of spec.bands || []) {
      ctx.fillStyle = band.color || "#ebebeb";
      const y0 = py(band.y0), y1 = py(band.y1);
      ctx.fillRect(b.left, Math.min(y0, y1), b.width, Math.abs(y1 - y0));
    }
    for (const c of spec.cells || []) {
      const x0 = px(c.x0), x1 = px(c.x1), y0 = py(c.y0), y1 = py(c.y1);
      ctx.fillStyle = c.color;
      ctx.fillRect(Math.min(x0, x1) + 1, Math.min(y0, y1) + 1, Math.abs(x1 - x0) - 2,
        Math.abs(y1 - y0) - 2);
      if (c.hatch) { // the stable side of a limit: white diagonal hatching
        ctx.save();
        ctx.beginPath();
        ctx.rect(Math.min(x0, x1) + 1, Math.min(y0, y1) + 1, Math.abs(x1 - x0) - 2,
          Math.abs(y1 - y0) - 2);
        ctx.clip();
        ctx.strokeStyle = "rgba(255,255,255,0.75)";
        ctx.lineWidth = 1.5 * uPlot.pxRatio;
        const step = 7 * uPlot.pxRatio, l = Math.min(x0, x1), t = Math.min(y0, y1);
        const w = Math.abs(x1 - x0), h = Math.abs(y1 - y0);
        ctx.beginPath();
        for (let d = -h; d < w; d += step) {
          ctx.moveTo(l + d, t + h);
          ctx.lineTo(l + d + h, t);
        }
        ctx.stroke();
        ctx.restore();
      }
    }
    const line = (x0, y0, x1, y1, l) => {
      ctx.beginPath();
      ctx.strokeStyle = l.color || "#000";
      ctx.lineWidth = (l.width || 1) * uPlot.pxRatio;
      ctx.setLineDash((DASHES[l.dash] || []).map((d) => d * uPlot.pxRatio));
      ctx.moveTo(x0, y0);
      ctx.lineTo(x1, y1);
      ctx.stroke();
      ctx.setLineDash([]);
    };
    for (const h of spec.hlines || []) line(b.left, py(h.y), b.left + b.width, py(h.y), h);
    for (const v of spec.vlines || []) line(px(v.x), b.top, px(v.x), b.top + b.height, v);
    ctx.restore();
  }

  /** Markers and cell labels: over the curves. */
  function drawOver(u, spec) {
    const ctx = u.ctx, b = u.bbox, r0 = uPlot.pxRatio;
    ctx.save();
    ctx.beginPath();
    ctx.rect(b.left - 6 * r0, b.top - 6 * r0, b.width + 12 * r0, b.height + 12 * r0);
    ctx.clip();
    for (const g of spec.segments || []) { // contour lines: [x0, y0, x1, y1] in data units
      ctx.beginPath();
      ctx.strokeStyle = g.color || "#000";
      ctx.lineWidth = (g.width || 2) * r0;
      for (const [x0, y0, x1, y1] of g.lines) {
        ctx.moveTo(u.valToPos(x0, "x", true), u.valToPos(y0, "y", true));
        ctx.lineTo(u.valToPos(x1, "x", true), u.valToPos(y1, "y", true));
      }
      ctx.stroke();
    }
    for (const m of spec.markers || []) {
      for (let j = 0; j < m.x.length; j++) {
        if (!isNum(m.x[j]) || !isNum(m.y[j])) continue;
        const x = u.valToPos(m.x[j], "x", true), y = u.valToPos(m.y[j], "y", true);
        const symbol = at(m.symbol, j) || "circle";
        markerPath(ctx, symbol, x, y, (at(m.size, j) || 3) * r0);
        const fill = at(m.fill, j);
        if (fill && symbol !== "vbar" && symbol !== "x") {
          ctx.fillStyle = fill;
          ctx.fill();
        }
        const stroke = at(m.stroke, j);
        if (stroke) {
          ctx.strokeStyle = stroke;
          ctx.lineWidth = (m.lineWidth || 1) * r0;
          ctx.stroke();
        }
      }
    }
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.font = `${11 * r0}px ${FONT_FAMILY}`;
    for (const c of spec.cells || []) {
      const w = Math.abs(u.valToPos(c.x1, "x", true) - u.valToPos(c.x0, "x", true));
      if (!c.text || ctx.measureText(c.text).width + 6 * r0 > w) continue; // no room
      ctx.fillStyle = c.textColor || "#000";
      ctx.fillText(c.text, u.valToPos((c.x0 + c.x1) / 2, "x", true),
        u.valToPos((c.y0 + c.y1) / 2, "y", true));
    }
    ctx.restore();
  }

  /** The nearest line point or marker with a hover text (or a pick, for clicks) within 12 px of
   * (left, top) in CSS pixels of the plot area; else the cell under it. */
  function nearest(u, spec, left, top, wantPick) {
    let best = null, bestD = 144;
    const consider = (x, y, hover, pick) => {
      if (!isNum(x) || !isNum(y) || (wantPick ? pick === undefined : !hover)) return;
      const dx = u.valToPos(x, "x") - left, dy = u.valToPos(y, "y") - top;
      const d = dx * dx + dy * dy;
      if (d < bestD) { bestD = d; best = { hover, pick }; }
    };
    for (const m of spec.markers || [])
      for (let j = 0; j < m.x.length; j++)
        consider(m.x[j], m.y[j], m.hover && m.hover(j), m.pick && m.pick(j));
    if (!wantPick)
      for (const l of spec.lines || [])
        for (let j = 0; j < l.x.length; j++) consider(l.x[j], l.y[j], l.hover && l.hover(j));
    if (best) return best;
    const x = u.posToVal(left, "x"), y = u.posToVal(top, "y");
    for (const c of spec.cells || [])
      if (x >= Math.min(c.x0, c.x1) && x <= Math.max(c.x0, c.x1) && y >= Math.min(c.y0, c.y1) &&
        y <= Math.max(c.y0, c.y1)) return { hover: c.hover, pick: c.pick };
    return null;
  }

  /** Tick labels with as many decimals as the tick step needs (uPlot's default keeps three,
   * which shows 0.289 at every tick of a range of 1e-4). */
  function tickText(u, splits, axisIdx, space, incr) {
    if (!isNum(incr) || incr <= 0) return splits.map((v) => String(v));
    const big = Math.max(...splits.map((v) => Math.abs(v)));
    if (big >= 1e6) return splits.map((v) => (v === 0 ? "0" : v.toExponential(2)));
    let d = Math.max(0, -Math.floor(Math.log10(incr)));
    if (Math.abs(incr * 10 ** d - Math.round(incr * 10 ** d)) > 1e-6) d += 1;
    return splits.map((v) => (Math.abs(v) < incr * 1e-6 ? 0 : v).toFixed(Math.min(d, 12)));
  }

  function axisOptions(scale, label, ax) {
    const a = { scale, label, stroke: "#333", font: `11px ${FONT_FAMILY}`,
      labelFont: `12px ${FONT_FAMILY}`, labelSize: 16, gap: 3,
      grid: { stroke: "#e6e6e6", width: 1 }, ticks: { stroke: "#bbb", width: 1, size: 4 } };
    if (ax && ax.categories) {
      a.splits = () => ax.categories.map((_, i) => i);
      a.values = (u, splits) => splits.map((i) => short(String(ax.categories[i] ?? ""),
        ax.maxLabel || 26));
      a.grid = { show: false };
    } else if (ax && ax.ticks) { // ticks at the swept values, labelled as the study wrote them
      a.splits = () => ax.ticks;
      a.values = () => ax.tickText;
    } else a.values = tickText;
    if (ax && ax.noGrid) a.grid = { show: false };
    if (scale === "y")
      a.size = (u, values) => 24 + 6.4 * Math.max(3, ...(values || []).map((v) => String(v).length));
    else a.size = 40;
    return a;
  }

  /** One chart in `host`. spec: {title, height, xLabel, yLabel, x: {range, categories},
   * y: {range, categories}, lines: [{x, y, color, dash, width, meta, hover(j)}],
   * markers: [{x, y, symbol, size, fill, stroke, lineWidth, meta, hover(j), pick(j)}],
   * bands: [{y0, y1, color}], hlines: [{y, color, dash, width}], vlines: [{x, ...}],
   * cells: [{x0, x1, y0, y1, color, text, textColor, hover, pick}], background, onPick}. */
  function makeChart(host, spec) {
    const div = el("div", { class: "chart" });
    host.append(div);
    const width = Math.max(220, Math.floor(spec.width || host.clientWidth || 600));
    const series = [{}], plotData = [null];
    const facets = [{ scale: "x", auto: false }, { scale: "y", auto: false }];
    for (const l of spec.lines || []) {
      series.push({ label: l.label || "", stroke: l.color, width: l.width || 1.6,
        dash: DASHES[l.dash] || [], points: { show: false }, paths: uPlot.paths.linear(),
        spanGaps: false, facets });
      plotData.push([l.x, l.y]);
    }
    if (series.length === 1) { // uPlot wants a series: an empty one
      series.push({ stroke: "transparent", points: { show: false }, facets });
      plotData.push([[], []]);
    }
    const init = { x: spec.x.range, y: spec.y.range };
    const range = (key) => (u, mn, mx) => (isNum(mn) && isNum(mx) && mx > mn ? [mn, mx]
      : init[key]);
    const tip = el("div", { class: "chart-tip", hidden: true });
    const opts = {
      mode: 2, width, height: spec.height || 260, title: spec.title,
      legend: { show: false },
      scales: { x: { time: false, auto: false, range: range("x") },
        y: { auto: false, range: range("y") } },
      axes: [axisOptions("x", spec.xLabel, spec.x), axisOptions("y", spec.yLabel, spec.y)],
      series,
      cursor: { drag: { x: true, y: true, uni: 30 }, points: { show: false },
        bind: { dblclick: (u) => () => { // double click: back to the whole range
          u.batch(() => {
            u.setScale("x", { min: init.x[0], max: init.x[1] });
            u.setScale("y", { min: init.y[0], max: init.y[1] });
          });
          return null;
        } } },
      hooks: {
        drawClear: [(u) => drawUnder(u, spec)],
        draw: [(u) => drawOver(u, spec)],
        setCursor: [(u) => {
          const { left, top } = u.cursor;
          const hit = isNum(left) && left >= 0 ? nearest(u, spec, left, top, false) : null;
          tip.hidden = !(hit && hit.hover);
          if (!tip.hidden) {
            tip.textContent = hit.hover;
            tip.style.left = `${Math.min(left + 12, u.bbox.width / uPlot.pxRatio - 150)}px`;
            tip.style.top = `${top + 12}px`;
          }
        }],
      },
    };
    const u = new uPlot(opts, plotData, div);
    u.batch(() => {
      u.setScale("x", { min: init.x[0], max: init.x[1] });
      u.setScale("y", { min: init.y[0], max: init.y[1] });
    });
    u.over.append(tip);
    u.over.addEventListener("click", (e) => {
      const hit = nearest(u, spec, e.offsetX, e.offsetY, true);
      if (hit && hit.pick !== undefined && spec.onPick) spec.onPick(hit.pick, e);
    });
    return { spec, u, div };
  }

  /** Replace the charts of a container (a div id) by those made by fill(host). */
  function renderInto(id, fill) {
    const host = $(id);
    for (const c of charts[id] || []) c.u.destroy();
    host.replaceChildren();
    host.hidden = false;
    charts[id] = [];
    fill(host, (h, spec) => {
      const c = makeChart(h, spec);
      charts[id].push(c);
      return c;
    });
  }

  function clearChart(id) {
    for (const c of charts[id] || []) c.u.destroy();
    charts[id] = [];
    $(id).replaceChildren();
    $(id).hidden = true;
  }

  /** A legend: [{label, color, dash, symbol}] as a row of swatches. */
  function legend(items, title) {
    const svgNS = "http://www.w3.org/2000/svg";
    const box = el("div", { class: "legend" });
    if (title) box.append(el("span", { class: "legend-title", text: title }));
    for (const it of items) {
      const svg = document.createElementNS(svgNS, "svg");
      svg.setAttribute("width", "26");
      svg.setAttribute("height", "10");
      if (it.symbol) {
        const shape = { circle: "M13 1a4 4 0 1 0 0.01 0Z", square: "M9 1h8v8h-8Z",
          "triangle-up": "M13 0l5 9h-10Z", diamond: "M13 0l4 5l-4 5l-4-5Z",
          "triangle-down": "M13 10l5-9h-10Z", x: "M9 1l8 8M17 1l-8 8" }[it.symbol];
        const p = document.createElementNS(svgNS, "path");
        p.setAttribute("d", shape || "M9 1h8v8h-8Z");
        p.setAttribute("fill", it.symbol === "x" ? "none" : it.color);
        p.setAttribute("stroke", it.color);
        svg.append(p);
      } else {
        const ln = document.createElementNS(svgNS, "line");
        for (const [k, v] of [["x1", 0], ["y1", 5], ["x2", 26], ["y2", 5]]) ln.setAttribute(k, v);
        ln.setAttribute("stroke", it.color);
        ln.setAttribute("stroke-width", "2");
        if ((DASHES[it.dash] || []).length)
          ln.setAttribute("stroke-dasharray", DASHES[it.dash].join(" "));
        svg.append(ln);
      }
      box.append(el("span", { class: "legend-item" }, svg, it.label));
    }
    return box;
  }

  /** A colour bar for a map: title, gradient, the two ends. */
  function colorBar(title, lo, hi, kind) {
    const bar = el("div", { class: "colorbar-gradient" });
    bar.style.background = `linear-gradient(to right, ${VIRIDIS.join(", ")})`;
    return el("div", { class: "colorbar" }, el("span", { text: title }), bar,
      el("div", { class: "colorbar-ends" }, el("span", { text: fmt(lo, kind) }),
        el("span", { text: fmt(hi, kind) })));
  }

  // ------------------------------------------------------------------------------------------
  // Outcome columns (derived per case by explore.py from crossings and min_damping)

  const FIRST_COLUMNS = [
    { id: "first_velocity", label: "speed", unit: U.velocity, kind: "speed",
      value: (c) => c.outcomes.first && c.outcomes.first.velocity,
      atStart: (c) => c.outcomes.first && c.outcomes.first.at_sweep_start },
    { id: "first_mode", label: "mode", type: "text",
      value: (c) => c.outcomes.first && c.outcomes.first.mode },
    { id: "first_kind", label: "kind", type: "text",
      value: (c) => c.outcomes.first && c.outcomes.first.kind },
    { id: "first_frequency", label: "frequency", unit: U.frequency, kind: "freq",
      value: (c) => c.outcomes.first && c.outcomes.first.frequency },
  ];

  // [key in outcomes.modes[m], label, unit, kind, at-sweep-start key]
  const MODE_FIELDS = [
    ["flutter_onset", "flutter onset", U.velocity, "speed", "flutter_onset_at_start"],
    ["flutter_onset_frequency", "onset frequency", U.frequency, "freq"],
    ["flutter_onset_mach", "onset Mach", "1", "mach"],
    ...(data.outcome_source.startsWith("/study/outcomes")
      ? [["flutter_onset_eas", "onset EAS", U.velocity, "speed", "flutter_onset_at_start"]] : []),
    ["flutter_recovery", "last flutter recovery", U.velocity, "speed"],
    ["divergence_onset", "divergence onset", U.velocity, "speed", "divergence_onset_at_start"],
    ["divergence_recovery", "last divergence recovery", U.velocity, "speed"],
    ["min_damping", `least damping ${ZETA}`, "1", "zeta"],
    ["min_damping_velocity", `speed of least ${ZETA}`, U.velocity, "speed"],
    ["required_damping", `required ${ZETA}s`, "1", "zeta"],
  ];

  function modeColumns(mode) {
    return MODE_FIELDS.map(([key, label, unit, kind, startKey]) => ({
      id: `mode:${key}`, label, unit, kind,
      value: (c) => (c.outcomes.modes[mode] ? c.outcomes.modes[mode][key] : null),
      atStart: startKey ? (c) => c.outcomes.modes[mode] && c.outcomes.modes[mode][startKey]
        : null,
    }));
  }

  function paramColumns() {
    return data.swept.map((s) => ({
      id: `param:${s.key}`, label: s.key, unit: s.unit, type: s.numeric ? "num" : "text",
      param: s,
      value: (c) => c.params[s.key],
      text: (c) => prettyParam(c.param_text[s.key]),
    }));
  }

  /** Every column of the table for the current mode, with its header group. */
  function tableColumns() {
    const groups = [];
    groups.push({ label: "", cols: [{ id: "select", label: "", type: "select" },
      { id: "case", label: "case id", type: "text", value: (c) => c.id },
      { id: "status", label: "status", type: "text", value: (c) => c.status }] });
    if (data.swept.length) groups.push({ label: "swept parameters", cols: paramColumns() });
    groups.push({ label: "first instability (any mode)", cols: FIRST_COLUMNS });
    if (state.mode) groups.push({ label: `mode ${state.mode}`, cols: modeColumns(state.mode) });
    for (const g of groups) for (const col of g.cols) if (!col.type) col.type = "num";
    return groups;
  }

  function cellText(col, c) {
    if (col.text) return col.text(c);
    const v = col.value(c);
    const t = col.type === "num" ? fmt(v, col.kind) : missing(v) ? "\u2014" : String(v);
    return col.atStart && col.atStart(c) && !missing(v) ? `\u2264 ${t}` : t;
  }

  /** The numeric outcomes a trend or map can show: [{id, label, unit, kind, value}]. */
  function outcomeChoices() {
    const first = { ...FIRST_COLUMNS[0], label: "first instability speed (any mode)" };
    const mode = state.mode ? modeColumns(state.mode).map((col) => ({ ...col,
      label: `${state.mode} ${col.label}` })) : [];
    return [first, ...mode];
  }

  // ------------------------------------------------------------------------------------------
  // Filters and sorting

  function numericTest(value, f) {
    let m = f.match(/^(<=|>=|<|>|=)\s*([-+0-9.eE]+)$/);
    if (m) {
      const x = parseFloat(m[2]);
      if (!isNum(value) || Number.isNaN(x)) return false;
      const tol = 1e-9 * Math.max(1, Math.abs(x));
      return { "<": value < x, ">": value > x, "<=": value <= x + tol, ">=": value >= x - tol,
        "=": Math.abs(value - x) <= tol }[m[1]];
    }
    m = f.match(/^([-+0-9.eE]+)\s*\.\.\s*([-+0-9.eE]+)$/);
    if (m) {
      const a = parseFloat(m[1]), b = parseFloat(m[2]);
      return isNum(value) && value >= Math.min(a, b) && value <= Math.max(a, b);
    }
    return null; // not a numeric condition: match the text
  }

  /** One column filter: `none`, `any`, numeric conditions, else the cell text contains it;
   * a leading `!` negates. */
  function passes(col, c, filter) {
    let f = filter.trim();
    if (!f) return true;
    const negate = f.startsWith("!");
    if (negate) f = f.slice(1).trim();
    const v = col.value(c);
    let ok;
    if (f === "none" || f === "\u2014") ok = missing(v);
    else if (f === "any") ok = !missing(v);
    else {
      ok = col.type === "num" ? numericTest(v, f) : null;
      if (ok === null) ok = cellText(col, c).toLowerCase().includes(f.toLowerCase());
    }
    return negate ? !ok : ok;
  }

  function visiblePositions(cols) {
    const flat = cols.flatMap((g) => g.cols).filter((col) => col.type !== "select");
    const g = state.global.trim().toLowerCase();
    return cases.map((_, i) => i).filter((p) => {
      const c = cases[p];
      for (const col of flat) {
        const f = state.filters[col.id];
        if (f && !passes(col, c, f)) return false;
      }
      return !g || flat.some((col) => cellText(col, c).toLowerCase().includes(g));
    });
  }

  function sortedPositions(cols) {
    const order = cases.map((_, i) => i);
    const col = cols.flatMap((g) => g.cols).find((x) => x.id === state.sort.col);
    if (!col || !col.value) return order;
    const dir = state.sort.dir;
    return order.sort((a, b) => {
      const va = col.value(cases[a]), vb = col.value(cases[b]);
      if (missing(va) || missing(vb)) return missing(va) - missing(vb) || a - b; // missing last
      const r = typeof va === "number" && typeof vb === "number" ? va - vb
        : String(va).localeCompare(String(vb), undefined, { numeric: true });
      return dir * r || a - b;
    });
  }

  // ------------------------------------------------------------------------------------------
  // The outcome table

  function renderTableHead(groups) {
    const thead = $("outcome-table").tHead;
    thead.replaceChildren();
    const gRow = el("tr", { class: "groups" });
    const nRow = el("tr", { class: "names" });
    const fRow = el("tr", { class: "filters" });
    for (const g of groups) {
      gRow.append(el("th", { colspan: g.cols.length, text: g.label }));
      for (const col of g.cols) {
        if (col.type === "select") {
          nRow.append(el("th", { title: "selected" }, "\u2713"));
          fRow.append(el("th"));
          continue;
        }
        const th = el("th", { "data-col": col.id, title: "click to sort",
          class: state.sort.col === col.id ? (state.sort.dir > 0 ? "sorted-asc" : "sorted-desc")
            : null,
          onclick: () => {
            state.sort = { col: col.id, dir: state.sort.col === col.id ? -state.sort.dir : 1 };
            renderTable();
          } }, col.label.replace(/\./g, ".\u200b")); // key paths may wrap after a dot
        if (col.unit !== undefined) th.append(el("span", { class: "unit", text: col.unit ?
          `[${col.unit}]` : "" }));
        nRow.append(th);
        const input = el("input", { type: "search", "data-filter": col.id, size: 4,
          value: state.filters[col.id] || "", "aria-label": `filter ${col.label}` });
        input.addEventListener("input", () => {
          state.filters[col.id] = input.value;
          renderTableBody(groups);
        });
        fRow.append(el("th", {}, input));
      }
    }
    thead.append(gRow, nRow, fRow);
  }

  function renderTableBody(groups) {
    const tbody = $("outcome-table").tBodies[0];
    tbody.replaceChildren();
    const visible = new Set(visiblePositions(groups));
    const flat = groups.flatMap((g) => g.cols);
    for (const p of sortedPositions(groups)) {
      const c = cases[p];
      const selected = state.selected.has(p);
      const tr = el("tr", { "data-case": c.id, "data-pos": p,
        class: [selected ? "selected" : "", c.status === "failed" ? "failed" : ""].join(" ").trim()
          || null, hidden: !visible.has(p),
        title: c.status === "failed" ? c.message : null });
      tr.addEventListener("click", (ev) => {
        if (ev.target.tagName !== "INPUT") toggleCase(p);
      });
      for (const col of flat) {
        if (col.type === "select") {
          const box = el("input", { type: "checkbox", "aria-label": `select ${c.id}` });
          box.checked = selected;
          box.addEventListener("change", () => toggleCase(p));
          const sw = el("span", { class: "swatch" });
          sw.style.background = selected ? caseColor(p) : "transparent";
          tr.append(el("td", {}, box, sw));
          continue;
        }
        const v = col.value(c);
        tr.append(el("td", { class: col.type === "num" || col.param && col.param.numeric
          ? (missing(v) ? "missing" : "num") : null, text: cellText(col, c) }));
      }
      tbody.append(tr);
    }
    $("row-count").textContent = `${visible.size} of ${cases.length} cases shown, ` +
      `${state.selected.size} selected`;
  }

  function renderTable() {
    const groups = tableColumns();
    renderTableHead(groups);
    renderTableBody(groups);
  }

  // ------------------------------------------------------------------------------------------
  // Selection

  function toggleCase(p) {
    if (state.selected.has(p)) state.selected.delete(p);
    else state.selected.add(p);
    state.focus = p;
    onSelectionChanged();
  }

  function selectOnly(positions, additive) {
    if (!additive) state.selected.clear();
    for (const p of positions) state.selected.add(p);
    if (positions.length) state.focus = positions[0];
    onSelectionChanged();
    // Bring the row into the table's own scroll area (not the page: the user stays at the plot).
    const row = document.querySelector(`#outcome-table tr[data-pos="${positions[0]}"]`);
    const wrap = row && row.closest(".table-wrap");
    if (wrap) {
      const head = row.closest("table").tHead.offsetHeight;
      if (row.offsetTop < wrap.scrollTop + head) wrap.scrollTop = row.offsetTop - head;
      else if (row.offsetTop + row.offsetHeight > wrap.scrollTop + wrap.clientHeight)
        wrap.scrollTop = row.offsetTop + row.offsetHeight - wrap.clientHeight;
    }
  }

  function onSelectionChanged() {
    renderTableBody(tableColumns());
    renderCurves();
    renderDesign();
    renderDetails();
    renderHooks();
  }

  // ------------------------------------------------------------------------------------------
  // Damping and frequency against airspeed

  /** The chart of one mode: oscillatory roots are lines; real roots (Im p = 0: damping +-1,
   * frequency 0) would squash the scale, so they go to grey bands outside the oscillatory
   * range, one row per case: damping above (stable) and below (unstable), frequency below.
   * As scripts/plot_study.py draws them. Crossings are the engine's refined ones. */
  function modePanel(quantity, mode, positions, width) {
    const series = positions.map((p) => ({ p, c: cases[p], cv: curveOf(cases[p], mode) }))
      .filter((s) => s.cv);
    const thresholds = [...new Set(series.map((s) => s.c.damping_threshold))];
    const ys = series.map((s) => (quantity === "damping" ? s.cv.damping : s.cv.frequency));
    const isReal = series.map((s) => [...s.cv.real].map((b) => b === "1"));
    const osc = ys.flatMap((y, i) => y.map((v, j) => (isReal[i][j] ? null : v)));
    let lo, hi;
    const top = [], bottom = [];
    if (quantity === "damping") {
      [lo, hi] = paddedLimits(osc, [0, ...thresholds], [Math.min(-0.1, ...thresholds), 0.1]);
      series.forEach((s, i) => {
        if (ys[i].some((v, j) => isReal[i][j] && v > 0)) top.push(i);
        if (ys[i].some((v, j) => isReal[i][j] && v <= 0)) bottom.push(i);
      });
    } else {
      const fin = osc.filter(isNum);
      series.forEach((s, i) => { if (isReal[i].some((b) => b)) bottom.push(i); });
      const nearZero = fin.length && Math.min(...fin) < 0.35 * Math.max(...fin);
      [lo, hi] = paddedLimits(osc, nearZero || bottom.length ? [0] : [], [0, 1]);
    }
    const span = hi - lo;
    const row = Math.min(0.035, 0.2 / Math.max(top.length, bottom.length, 1)) * span;
    const topBand = top.length ? (top.length + 0.5) * row : 0;
    const bottomBand = bottom.length ? (bottom.length + 0.5) * row : 0;
    const spec = { title: `mode ${mode}`, height: 235, width,
      xLabel: `airspeed V (${U.velocity})`,
      yLabel: quantity === "damping" ? `damping ratio ${ZETA} (1)`
        : `frequency Im p (${U.frequency})`,
      x: { range: paddedLimits(series.flatMap((s) => s.cv.velocity), [], [0, 1], 0.02) },
      y: { range: [lo - bottomBand, hi + topBand] },
      lines: [], markers: [], bands: [], hlines: [{ y: 0, color: "#000", width: 0.8 }] };
    if (top.length) spec.bands.push({ y0: hi, y1: hi + topBand });
    if (bottom.length) spec.bands.push({ y0: lo - bottomBand, y1: lo });
    if (quantity === "damping")
      for (const t of thresholds) spec.hlines.push({ y: t, color: "#c00", dash: "dash", width: 1.3 });
    const q = quantity === "damping" ? ZETA : "\u03C9";
    const qf = (v) => (quantity === "damping" ? fmt(v, "zeta") : `${fmt(v, "freq")} ${U.frequency}`);
    series.forEach((s, i) => {
      const { p, c, cv } = s;
      const color = caseColor(p), meta = { case: c.id, mode, quantity };
      const v = cv.velocity;
      const yLine = ys[i].map((y, j) => (isReal[i][j] ? null : y));
      const hoverAt = (j) => `${c.id} ${mode}: V = ${fmt(v[j], "speed")} ${U.velocity} ` +
        `(M ${fmt(cv.mach[j], "mach")}), ${q} = ${qf(yLine[j])}`;
      spec.lines.push({ x: v, y: yLine, color, dash: caseDash(p), meta: { ...meta, kind: "curve" },
        hover: hoverAt });
      // An oscillatory point between real roots would be invisible as a line.
      const iso = v.map((_, j) => j).filter((j) => isNum(yLine[j]) && !isNum(yLine[j - 1]) &&
        !isNum(yLine[j + 1]));
      if (iso.length)
        spec.markers.push({ x: iso.map((j) => v[j]), y: iso.map((j) => yLine[j]), size: 2.5,
          fill: color, meta: { ...meta, kind: "isolated" } });
      const rows = quantity === "damping"
        ? [[(y, j) => isReal[i][j] && y > 0, hi + (top.indexOf(i) + 0.75) * row, "triangle-up",
          "real root, stable"],
        [(y, j) => isReal[i][j] && y <= 0, lo - (bottom.indexOf(i) + 0.75) * row,
          "triangle-down", "real root, unstable"]]
        : [[(y, j) => isReal[i][j], lo - (bottom.indexOf(i) + 0.75) * row, "vbar", "real root"]];
      for (const [test, yRow, symbol, what] of rows) {
        const js = v.map((_, j) => j).filter((j) => test(ys[i][j], j));
        if (js.length)
          spec.markers.push({ x: js.map((j) => v[j]), y: js.map(() => yRow), symbol, size: 3,
            fill: color, stroke: color, meta: { ...meta, kind: "real" },
            hover: (k) => `${c.id} ${mode}: ${what} at V = ${fmt(v[js[k]], "speed")} ` +
              `${U.velocity} (p = ${fmt(cv.re[js[k]], "freq")} ${U.eigenvalue})` });
      }
      const fl = v.map((_, j) => j).filter((j) => cv.flagged[j] === "1" && isNum(yLine[j]));
      if (fl.length)
        spec.markers.push({ x: fl.map((j) => v[j]), y: fl.map((j) => yLine[j]), symbol: "x",
          size: 3.5, stroke: "#333", lineWidth: 1.4, meta: { ...meta, kind: "flagged" },
          hover: (k) => `${c.id} ${mode}: tracking flagged as ambiguous at V = ` +
            `${fmt(v[fl[k]], "speed")} ${U.velocity}` });
      const xc = c.crossings.filter((x) => x.mode === mode && !x.at_sweep_start);
      if (xc.length)
        spec.markers.push({ x: xc.map((x) => x.velocity),
          y: xc.map((x) => (quantity === "damping" ? x.damping_threshold
            : isNum(x.frequency) ? x.frequency : 0)),
          symbol: xc.map((x) => (x.kind.startsWith("divergence") ? "diamond" : "circle")),
          size: 4.5, fill: xc.map((x) => (x.kind.endsWith("onset") ? color : "#fff")),
          stroke: color, lineWidth: 1.8, meta: { ...meta, kind: "crossing" },
          hover: (k) => `${c.id} ${mode}: ${xc[k].kind.replace("_", " ")} at V = ` +
            `${xc[k].velocity.toFixed(2)} ${U.velocity}` });
    });
    return { spec, thresholds, anyReal: top.length + bottom.length > 0 };
  }

  function caseLegend(positions) {
    return legend(positions.map((p) => ({ label: cases[p].id, color: caseColor(p),
      dash: caseDash(p) })), "case");
  }

  function renderSpeedFigure(id, quantity, positions) {
    let anyReal = false;
    const thresholds = new Set();
    renderInto(id, (host, add) => {
      const modes = allModes(positions);
      const title = el("div", { class: "figure-title" });
      const grid = el("div", { class: modes.length > 1 ? "panel-grid two" : "panel-grid" });
      host.append(title, caseLegend(positions), grid);
      const width = (grid.clientWidth - (modes.length > 1 ? 8 : 0)) / (modes.length > 1 ? 2 : 1);
      for (const m of modes) {
        const cell = el("div", { class: "panel-cell" });
        grid.append(cell);
        const panel = modePanel(quantity, m, positions, width);
        anyReal = anyReal || panel.anyReal;
        panel.thresholds.forEach((t) => thresholds.add(t));
        add(cell, panel.spec);
      }
      title.textContent = quantity === "damping"
        ? `Damping ratio against airspeed (red dashed: damping threshold \u2212${ZETA}s = ` +
          `${[...thresholds].map((t) => fmt(t, "zeta")).join(", ")})`
        : "Frequency against airspeed";
    });
    return anyReal;
  }

  function renderLocus(positions) {
    renderInto("plot-locus", (host, add) => {
      const modes = allModes(positions);
      host.append(el("div", { class: "figure-title", text: "Root locus: the tracked roots from " +
        "the first to the last airspeed (marker: mode; hover for the airspeed)" }),
      legend([...positions.map((p) => ({ label: cases[p].id, color: caseColor(p),
        dash: caseDash(p) })), ...modes.map((m, k) => ({ label: `mode ${m}`, color: "#666",
        symbol: MODE_SYMBOLS[k % MODE_SYMBOLS.length] }))]));
      const spec = { height: 420, xLabel: `Re p (${U.eigenvalue})`, yLabel: `Im p (${U.eigenvalue})`,
        lines: [], markers: [], vlines: [{ x: 0, color: "#000", width: 1 }] };
      const re = [], im = [];
      for (const p of positions) {
        for (const cv of cases[p].curves) {
          const c = cases[p], k = modes.indexOf(cv.mode);
          const hover = (j) => `${c.id} ${cv.mode}: V = ${fmt(cv.velocity[j], "speed")} ` +
            `${U.velocity}, p = ${fmt(cv.re[j], "freq")} + ${fmt(cv.im[j], "freq")}i ${U.eigenvalue}`;
          spec.lines.push({ x: cv.re, y: cv.im, color: caseColor(p), dash: caseDash(p), width: 1.1,
            meta: { case: c.id, mode: cv.mode, kind: "locus" }, hover });
          spec.markers.push({ x: cv.re, y: cv.im, symbol: MODE_SYMBOLS[k % MODE_SYMBOLS.length],
            size: 2.2, fill: caseColor(p), stroke: caseColor(p), meta: { case: c.id,
              mode: cv.mode, kind: "locus-points" } });
          re.push(...cv.re);
          im.push(...cv.im);
        }
      }
      spec.x = { range: paddedLimits(re, [0], [-1, 1], 0.04) };
      spec.y = { range: paddedLimits(im, [0], [0, 1], 0.04) };
      add(host, spec);
    });
  }

  function renderCurves() {
    const positions = selectedPositions().filter((p) => cases[p].curves.length);
    $("curves-empty").hidden = positions.length > 0;
    if (!positions.length) {
      ["plot-damping", "plot-frequency", "plot-locus"].forEach(clearChart);
      $("marker-key").textContent = "";
      return;
    }
    const realD = renderSpeedFigure("plot-damping", "damping", positions);
    const realF = renderSpeedFigure("plot-frequency", "frequency", positions);
    renderLocus(positions);
    const key = ["Lines: oscillatory roots, one colour and dash per case.",
      "\u25CF flutter onset, \u25CB recovery, \u25C6 divergence onset, \u25C7 recovery, at the " +
      "crossing the engine refined (an onset at the first airspeed is not marked).",
      "\u00D7 tracking flagged as ambiguous. Drag to zoom, double-click to reset."];
    if (realD || realF)
      key.splice(1, 0, `Real roots (Im p = 0, ${ZETA} = \u00B11) sit in the grey bands, one row ` +
        "per case: \u25B2 above = stable, \u25BC below = unstable; | below the frequency axis.");
    $("marker-key").textContent = key.join(" ");
  }

  // ------------------------------------------------------------------------------------------
  // Design space: trend and map, linked to the table

  function outcomeOf(id) {
    return outcomeChoices().find((o) => o.id === id) || outcomeChoices()[0];
  }

  /** The distinct values of a swept parameter: numbers sorted, texts in case order. */
  function distinctValues(s) {
    const seen = new Map();
    for (const c of cases) {
      const v = s.numeric ? c.params[s.key] : prettyParam(c.param_text[s.key]);
      if (!seen.has(v)) seen.set(v, prettyParam(c.param_text[s.key]));
    }
    const values = [...seen.keys()];
    if (s.numeric) values.sort((a, b) => a - b);
    return values;
  }

  /** Where a case sits on a parameter's axis: its value, or its category's index. */
  function axisPos(s, c) {
    return s.numeric ? c.params[s.key] : distinctValues(s).indexOf(prettyParam(c.param_text[s.key]));
  }

  function axisFor(s) {
    if (!s.numeric) {
      const cats = distinctValues(s);
      return { categories: cats, range: [-0.5, cats.length - 0.5] };
    }
    const values = distinctValues(s);
    const spec = { range: paddedLimits(values, [], [0, 1], 0.06) };
    if (values.length <= 12) {
      const text = new Map(cases.map((c) => [c.params[s.key], c.param_text[s.key]]));
      spec.ticks = values;
      spec.tickText = values.map((v) => text.get(v));
    }
    return spec;
  }

  const pointText = (c, o) => `${c.id}: ${o.label} = ${missing(o.value(c)) ? "none"
    : fmt(o.value(c), o.kind)}${o.unit && o.unit !== "1" ? ` ${o.unit}` : ""}` +
    (o.atStart && o.atStart(c) ? " (at the first airspeed)" : "");

  const nDistinct = (s) => distinctValues(s).length;

  /** Cases grouped into the lines of a trend against parameter x: by the values of `by` (a list
   * of parameters). */
  function groupBy(by) {
    const groups = new Map();
    cases.forEach((c, p) => {
      const key = by.map((x) => `${x.key}=${prettyParam(c.param_text[x.key])}`).join(", ");
      if (!groups.has(key)) groups.set(key, []);
      groups.get(key).push(p);
    });
    return groups;
  }

  /** The parameters whose values make the lines of a trend against s. `auto`: all the others
   * when that puts two or more cases on some line; else (parameters swept together, as in a
   * zip) the other parameter with the fewest values that does; else one line. */
  function trendGrouping(s) {
    const others = data.swept.filter((x) => x !== s);
    const g = state.trendGroup;
    if (g === "none") return [];
    if (g === "all") return others;
    if (g !== "auto") return [data.swept[Number(g)]].filter((x) => x && x !== s);
    const shares = (by) => [...groupBy(by).values()].some((ps) => ps.length > 1);
    if (shares(others)) return others;
    const single = others.filter((x) => nDistinct(x) > 1 && shares([x]))
      .sort((a, b) => nDistinct(a) - nDistinct(b));
    return single.length ? [single[0]] : [];
  }

  /** Default trend parameter: the numeric one with the most values. */
  function defaultTrendX() {
    let best = 0;
    data.swept.forEach((s, i) => {
      const b = data.swept[best];
      if ((s.numeric && !b.numeric) || (s.numeric === b.numeric && nDistinct(s) > nDistinct(b)))
        best = i;
    });
    return best;
  }

  /** Default map axes: the pair whose cases fill the most of their grid (filled cells times
   * the fill ratio), the parameter with more values along x. */
  function defaultMapPair() {
    let best = [0, 1], score = -1;
    for (let i = 0; i < data.swept.length; i++)
      for (let j = i + 1; j < data.swept.length; j++) {
        const [a, b] = [data.swept[i], data.swept[j]];
        const cells = new Set(cases.map((c) => `${c.param_text[a.key]}|${c.param_text[b.key]}`));
        const sc = cells.size * cells.size / (nDistinct(a) * nDistinct(b));
        if (sc > score + 1e-9) {
          score = sc;
          best = nDistinct(a) >= nDistinct(b) ? [i, j] : [j, i];
        }
      }
    return best;
  }

  function renderTrend() {
    const s = data.swept[state.trendX];
    const o = outcomeOf(state.outcome);
    const others = trendGrouping(s);
    const groups = groupBy(others);
    let nMissing = 0;
    renderInto("plot-trend", (host, add) => {
      const spec = { title: `${o.label} against ${s.key}`, height: 300,
        xLabel: withUnit(s.key, s.unit), yLabel: withUnit(o.label, o.unit), x: axisFor(s),
        lines: [], markers: [], onPick: (p, e) => selectOnly([p], e.shiftKey || e.ctrlKey) };
      const items = [];
      const ys = [];
      [...groups.entries()].forEach(([key, positions], k) => {
        const color = PALETTE[k % PALETTE.length];
        positions.sort((a, b) => axisPos(s, cases[a]) - axisPos(s, cases[b]));
        const x = positions.map((p) => axisPos(s, cases[p]));
        const y = positions.map((p) => (missing(o.value(cases[p])) ? null : o.value(cases[p])));
        nMissing += y.filter((v) => v === null).length;
        ys.push(...y);
        if (positions.length > 1)
          spec.lines.push({ x, y, color, meta: { kind: "trend-line", group: key } });
        spec.markers.push({ x, y, size: 4, fill: color, stroke: color,
          symbol: positions.map((p) => (o.atStart && o.atStart(cases[p]) ? "triangle-down"
            : "circle")),
          meta: { kind: "trend", group: key, cases: positions.map((p) => cases[p].id) },
          hover: (j) => pointText(cases[positions[j]], o), pick: (j) => positions[j] });
        items.push({ label: key || "all cases", color });
      });
      const sel = selectedPositions().filter((p) => !missing(o.value(cases[p])));
      spec.markers.push({ x: sel.map((p) => axisPos(s, cases[p])), y: sel.map((p) => o.value(cases[p])),
        size: 8, stroke: "#000", lineWidth: 2, meta: { kind: "selected" } });
      spec.y = { range: paddedLimits(ys, [], [0, 1], 0.08) };
      if (groups.size > 1) host.append(legend(items, others.map((x) => x.key).join(", ")));
      add(host, spec);
    });
    $("trend-note").textContent = (nMissing ? `${nMissing} case(s) have no value (for example ` +
      "no such crossing in the sweep) and are not drawn. " : "") +
      (o.atStart ? "\u25BC: the onset is at the first airspeed (the sweep starts unstable). " : "") +
      "Black rings: selected cases.";
  }

  /** Cell edges of sorted numeric values: midway between neighbours, half a step outside. */
  function edges(values) {
    if (values.length === 1) return [values[0] - 0.5, values[0] + 0.5];
    const e = [values[0] - (values[1] - values[0]) / 2];
    for (let i = 1; i < values.length; i++) e.push((values[i - 1] + values[i]) / 2);
    e.push(values[values.length - 1] + (values[values.length - 1] - values[values.length - 2]) / 2);
    return e;
  }

  /** Marching squares: the segments where the values v[i][j] at grid points (xs[i], ys[j])
   * meet `limit`, linear along each grid edge; squares with a missing corner are skipped. A
   * saddle (four crossings) joins them in edge order. */
  function contourSegments(xs, ys, v, limit) {
    const segs = [];
    const f = (i, j) => (isNum(v[i][j]) ? v[i][j] - limit : null);
    const cut = (xa, ya, fa, xb, yb, fb) => {
      const t = fa / (fa - fb);
      return [xa + t * (xb - xa), ya + t * (yb - ya)];
    };
    for (let i = 0; i + 1 < xs.length; i++)
      for (let j = 0; j + 1 < ys.length; j++) {
        const c = [[i, j], [i + 1, j], [i + 1, j + 1], [i, j + 1]];
        const fs = c.map(([a, b]) => f(a, b));
        if (fs.some((x) => x === null)) continue;
        const pts = [];
        for (let k = 0; k < 4; k++) {
          const [a, b] = c[k], [a2, b2] = c[(k + 1) % 4];
          const fa = fs[k], fb = fs[(k + 1) % 4];
          if ((fa < 0) !== (fb < 0))
            pts.push(cut(xs[a], ys[b], fa, xs[a2], ys[b2], fb));
        }
        for (let k = 0; k + 1 < pts.length; k += 2) segs.push([...pts[k], ...pts[k + 1]]);
      }
    return segs;
  }

  /** The stable side by default: below for a required damping, above for speeds and damping. */
  function defaultStableSide(o) {
    return /required/.test(o.id) ? "below" : "above";
  }

  function renderMap() {
    const sx = data.swept[state.mapX], sy = data.swept[state.mapY];
    const o = outcomeOf(state.outcome);
    if (!sx || !sy || sx === sy) {
      clearChart("plot-map");
      $("map-note").textContent = "Choose two different swept parameters.";
      return;
    }
    const cells = new Map();
    cases.forEach((c, p) => {
      const key = `${axisPos(sx, c)}|${axisPos(sy, c)}`;
      if (!cells.has(key)) cells.set(key, []);
      cells.get(key).push(p);
    });
    const shared = [...cells.values()].filter((ps) => ps.length > 1).length;
    // Filled cells when each point holds one case and they fill half the grid or more; else
    // squares at the points (a sparse grid of cells would be mostly empty slivers).
    const filled = !shared && cells.size >= 0.5 * nDistinct(sx) * nDistinct(sy);
    const vals = cases.map((c) => o.value(c)).filter(isNum);
    const lo = vals.length ? Math.min(...vals) : 0, hi = vals.length ? Math.max(...vals) : 1;
    const tint = (v) => viridis(hi > lo ? (v - lo) / (hi - lo) : 0.5);
    renderInto("plot-map", (host, add) => {
      const spec = { title: `${o.label} over ${sx.key} and ${sy.key}`, height: 330,
        xLabel: withUnit(sx.key, sx.unit), yLabel: withUnit(sy.key, sy.unit),
        x: { ...axisFor(sx), noGrid: true }, y: { ...axisFor(sy), noGrid: true }, cells: [],
        markers: [], background: "#f3f3f3",
        onPick: (ps, e) => selectOnly(ps, e.shiftKey || e.ctrlKey) };
      const ex = sx.numeric ? edges(distinctValues(sx)) : null;
      const ey = sy.numeric ? edges(distinctValues(sy)) : null;
      const span = (s, e, c) => {
        const i = s.numeric ? distinctValues(s).indexOf(c.params[s.key]) : axisPos(s, c);
        return s.numeric ? [e[i], e[i + 1]] : [i - 0.5, i + 0.5];
      };
      if (ex) spec.x.range = [ex[0], ex[ex.length - 1]];
      if (ey) spec.y.range = [ey[0], ey[ey.length - 1]];
      if (filled) {
        // One case per (x, y): a filled map, each cell labelled with its value.
        cases.forEach((c, p) => {
          const [x0, x1] = span(sx, ex, c), [y0, y1] = span(sy, ey, c);
          const v = o.value(c);
          const atStart = o.atStart && o.atStart(c) && !missing(v);
          const dark = isNum(v) && (hi > lo ? (v - lo) / (hi - lo) : 0.5) < 0.6;
          spec.cells.push({ x0, x1, y0, y1, color: isNum(v) ? tint(v) : "#d9d9d9",
            text: isNum(v) ? (atStart ? "\u2264" : "") + fmt(v, o.kind) : "none",
            textColor: dark ? "#fff" : "#000", hover: pointText(c, o), pick: [p],
            meta: { case: c.id } });
        });
      } else {
        // Coloured squares at the points; where several cases share one (the other swept
        // parameters differ) it holds them all.
        const pts = [...cells.values()];
        spec.markers.push({ x: pts.map((ps) => axisPos(sx, cases[ps[0]])),
          y: pts.map((ps) => axisPos(sy, cases[ps[0]])), symbol: "square", size: 8,
          fill: pts.map((ps) => { const v = o.value(cases[ps[ps.length - 1]]);
            return isNum(v) ? tint(v) : "#fff"; }), stroke: "#555",
          meta: { kind: "map", cases: pts.map((ps) => ps.map((p) => cases[p].id)) },
          hover: (j) => pts[j].map((p) => pointText(cases[p], o)).join("; "),
          pick: (j) => pts[j] });
      }
      if (filled && isNum(state.limit)) {
        // The contour where the outcome meets the limit over the grid of swept values (cell
        // centres; a text parameter by its position), and the stable side hatched.
        const xs = distinctValues(sx).map((_, i) => (sx.numeric ? distinctValues(sx)[i] : i));
        const ys = distinctValues(sy).map((_, j) => (sy.numeric ? distinctValues(sy)[j] : j));
        const grid = xs.map(() => ys.map(() => null));
        cases.forEach((c) => {
          const v = o.value(c);
          grid[xs.indexOf(axisPos(sx, c))][ys.indexOf(axisPos(sy, c))] = isNum(v) ? v : null;
        });
        const side = state.stable || defaultStableSide(o);
        $("map-stable").value = side;
        for (const cell of spec.cells) {
          const v = o.value(cases[cell.pick[0]]);
          cell.hatch = isNum(v) && (side === "above" ? v >= state.limit : v <= state.limit);
        }
        spec.segments = [{ color: "#d00", width: 2.5, lines: contourSegments(xs, ys, grid, state.limit),
          meta: { kind: "contour", limit: state.limit, stable: side } }];
      }
      const sel = selectedPositions();
      spec.markers.push({ x: sel.map((p) => axisPos(sx, cases[p])),
        y: sel.map((p) => axisPos(sy, cases[p])), size: filled ? 14 : 11, stroke: "#d00",
        lineWidth: 2.2, meta: { kind: "selected" } });
      const row = el("div", { class: "map-row" });
      host.append(row);
      add(row, Object.assign(spec, { width: row.clientWidth - 150 }));
      row.append(colorBar(withUnit(o.label, o.unit), lo, hi, o.kind));
    });
    $("map-note").textContent = (shared ? `${shared} point(s) hold more than one case (the ` +
      "other swept parameters differ; the colour is the last one's): a click there selects " +
      "all of them. " : "") + "Grey: no value (for example no such crossing in the sweep). " +
      "Red rings: selected cases." + (isNum(state.limit) ? (filled ? ` Red line: where the ` +
      `outcome equals the limit ${fmt(state.limit, o.kind)} (linear between the swept values; ` +
      `cells without a value are left out); hatched: the stable side ` +
      `(${state.stable || defaultStableSide(o)} the limit).` : " The limit contour needs a " +
      "filled map (one case per point).") : "");
  }

  function renderDesign() {
    if (!data.swept.length) return;
    renderTrend();
    if (data.swept.length >= 2) renderMap();
  }

  // ------------------------------------------------------------------------------------------
  // Hooks: mode shapes and sensitivities (drawn only when the file holds them)

  function renderHooks() {
    renderModeShape();
    renderTornado();
  }

  function renderModeShape() {
    const panel = $("mode-shape-panel");
    panel.hidden = !cases.some((c) => (c.mode_shapes || []).length);
    if (panel.hidden) return;
    const focus = state.focus !== null ? cases[state.focus] : null;
    const shapes = focus ? focus.mode_shapes || [] : [];
    const select = $("shape-select");
    select.replaceChildren(...shapes.map((s, i) => el("option", { value: i,
      text: `${s.mode} ${s.kind} at ${fmt(s.velocity, "speed")} ${U.velocity}` })));
    if (!shapes.length) {
      clearChart("plot-shape");
      $("shape-participation").replaceChildren();
      $("shape-note").textContent = focus ? `${focus.id} has no crossing.` : "";
      return;
    }
    const s = shapes[Math.min(state.shape, shapes.length - 1)];
    select.value = String(shapes.indexOf(s));
    const unit = (k) => s[`${k}_units`] || "";
    const p = s.eigenvalue || [];
    $("shape-note").textContent = (s.fixture ? `TEST FIXTURE (${s.fixture}). ` : "") +
      (isNum(p[0]) ? `Root p = ${fmt(p[0])} ${p[1] < 0 ? "−" : "+"} ${fmt(Math.abs(p[1]))}i ` +
        `${U.frequency} at ${(focus.crossings[s.crossing] || {}).at_sweep_start
          ? "the first airspeed (the sweep starts unstable)" : "the refined crossing airspeed"}. `
        : "") +
      "Motion Re(x(s) e^{pt}): bending w/b (semichords) and twist φ (rad), scaled so the " +
      "larger of the two is 1 at phase 0. " +
      (isNum(s.fuselage_plunge_amplitude) ? `Fuselage: plunge w0/b ${fmt(s.fuselage_plunge_amplitude)} ` +
        `at ${fmt(s.fuselage_plunge_phase)}°, pitch ${fmt(s.fuselage_pitch_amplitude)} rad at ` +
        `${fmt(s.fuselage_pitch_phase)}°. ` : "") +
      (s.rigid_body_known === false ? s.rigid_body_note : "");
    renderInto("plot-shape", (host, add) => {
      host.append(el("div", { class: "figure-title", text: `${focus.id}: ${s.mode} ${s.kind} at ` +
        `${fmt(s.velocity, "speed")} ${U.velocity}` }), legend([{ label: "bending w/b", color: "#1f77b4" },
        { label: "twist φ", color: "#d62728", dash: "dash" }]));
      for (const [b, t, yl] of [["bending_amplitude", "twist_amplitude",
        "amplitude (w/b; rad)"],
      ["bending_phase", "twist_phase", "phase (deg)"]]) {
        const lines = [[b, "#1f77b4", "solid"], [t, "#d62728", "dash"]].filter(([k]) => s[k])
          .map(([k, color, dash]) => ({ x: s.station, y: s[k], color, dash,
            meta: { kind: "shape", what: k, case: focus.id } }));
        const markers = s.station.length === 1 ? lines.map((l) => ({ x: l.x, y: l.y, size: 5,
          fill: l.color, stroke: l.color, meta: { kind: "shape-point", what: l.meta.what } })) : [];
        add(host, { height: 200, xLabel: withUnit("span station", unit("station")), yLabel: yl,
          x: { range: paddedLimits(s.station, [], [0, 1], 0.02) },
          y: { range: paddedLimits(lines.flatMap((l) => l.y), [0], [0, 1], 0.06) }, lines,
          markers });
      }
    });
    const rows = (s.participation || []).filter((r) => isNum(r.participation));
    $("shape-participation").replaceChildren(...(rows.length ? [el("h4",
      { text: "Modal participation (share of the structural kinetic energy)" }),
    smallTable(["retained mode", "participation", "amplitude", "phase (deg)"],
      rows.map((r) => [r.mode, `${(100 * r.participation).toFixed(1)} %`, fmt(r.amplitude),
        fmt(r.phase)]))] : []));
  }

  function renderTornado() {
    const panel = $("sensitivity-panel");
    const withSens = cases.map((c, p) => p).filter((p) => (cases[p].sensitivities || []).length);
    panel.hidden = !withSens.length;
    if (panel.hidden) return;
    if (state.focus !== null && withSens.includes(state.focus)) state.sensCase = state.focus;
    if (state.sensCase === null || !withSens.includes(state.sensCase)) state.sensCase = withSens[0];
    const select = $("sens-case");
    select.replaceChildren(...withSens.map((p) => el("option", { value: p, text: cases[p].id })));
    select.value = String(state.sensCase);
    const c = cases[state.sensCase];
    // Only derivatives the engine could form (status ok, where the file has a status column):
    // a row fixed at a sweep end, on a table grid line or at a repeated root is no bar.
    const usable = c.sensitivities.filter((r) => isNum(r.normalised) &&
      (r.status === undefined || r.status === "ok"));
    const outcome = (r) => `${r.quantity}${r.mode ? ` (${r.mode})` : ""}`;
    const outcomes = [...new Set(usable.map(outcome))];
    const pick = $("sens-outcome");
    pick.replaceChildren(el("option", { value: "", text: "all outcomes" }),
      ...outcomes.map((o) => el("option", { value: o, text: o })));
    if (!outcomes.includes(state.sensOutcome)) state.sensOutcome = "";
    pick.value = state.sensOutcome;
    const rows = usable.filter((r) => !state.sensOutcome || outcome(r) === state.sensOutcome)
      .sort((a, b) => Math.abs(a.normalised) - Math.abs(b.normalised));
    const label = (r) => `${r.parameter} \u2192 ${outcome(r)}`;
    const xs = rows.map((r) => r.normalised);
    renderInto("plot-tornado", (host, add) => {
      add(host, { title: `Normalised sensitivities of ${c.id}`, height: 90 + 24 * rows.length,
        xLabel: "\u03B8/y \u2202y/\u2202\u03B8 (1)", yLabel: "",
        x: { range: paddedLimits(xs, [0], [-1, 1], 0.08) },
        y: { categories: rows.map(label), range: [-0.5, rows.length - 0.5], maxLabel: 48 },
        vlines: [{ x: 0, color: "#000" }], lines: [], markers: [],
        cells: rows.map((r, i) => ({ x0: Math.min(0, r.normalised), x1: Math.max(0, r.normalised),
          y0: i - 0.35, y1: i + 0.35, color: r.normalised < 0 ? "#d62728" : "#1f77b4",
          hover: `${label(r)}: ${r.normalised.toPrecision(4)}`, meta: { kind: "tornado" } })) });
    });
  }

  // ------------------------------------------------------------------------------------------
  // Provenance, case details, controls

  function renderProvenance() {
    const s = data.study, a = s.attrs;
    $("study-name").textContent = s.name;
    $("study-description").textContent = s.description;
    $("provenance-line").textContent = `Provenance: ccflutter ${a.software_version || "?"}, ` +
      `commit ${String(a.git_commit || "?").slice(0, 12)}, created ${a.created_utc || "?"}; ` +
      `${s.file}: ${a.n_cases} cases, ${a.n_failed} failed` +
      (a.complete === 0 ? ", INCOMPLETE (interrupted run)" : "");
    const t = $("provenance-table");
    for (const [k, v] of Object.entries(a))
      t.append(el("tr", {}, el("td", { text: k }), el("td", { text: Array.isArray(v)
        ? v.join(", ") : String(v) })));
    $("study-yaml").textContent = s.study_yaml || "(no study YAML in the file)";
    $("outcome-source").textContent = `(${data.outcome_source})`;
    $("footer").textContent = `ccflutter explorer page, data format ${data.schema} ` +
      `${data.version}; charts: uPlot. Velocities are true airspeeds [${U.velocity}], ` +
      `frequencies Im p [${U.frequency}], damping ratio ${ZETA} = \u2212Re p / |p|.`;
  }

  function smallTable(head, rows) {
    return el("table", { class: "small" }, el("thead", {}, el("tr", {},
      ...head.map((h) => el("th", { text: h })))), el("tbody", {}, ...rows.map((r) =>
      el("tr", {}, ...r.map((v) => el("td", { class: isNum(v) ? "num" : null,
        text: typeof v === "string" ? v : String(v) }))))));
  }

  function renderDetails() {
    const body = $("case-detail-body");
    if (state.focus === null) return;
    const c = cases[state.focus];
    const parts = [el("h3", { text: c.id })];
    const kv = el("table", { class: "kv" });
    const add = (k, v) => kv.append(el("tr", {}, el("td", { text: k }), el("td", { text: v })));
    add("status", c.status + (c.message ? `: ${c.message}` : ""));
    add("case key", c.key);
    for (const s of data.swept) add(s.key, withUnit(prettyParam(c.param_text[s.key]), s.unit));
    add("airspeeds", c.n_velocity ? `${c.n_velocity}` + (c.curves.some((cv) => cv.decimated)
      ? " (decimated for drawing)" : "") : "none");
    add("damping threshold", `\u2212${ZETA}s = ${fmt(c.damping_threshold, "zeta")}`);
    parts.push(kv);
    parts.push(el("h3", { text: "Modes" }));
    parts.push(smallTable(["mode", `natural frequency [${U.frequency}]`, `least ${ZETA}`,
      `at V [${U.velocity}]`, `required ${ZETA}s`], c.labels.map((m, j) => {
      const o = c.outcomes.modes[m] || {};
      return [m, fmt(c.natural_frequency[j], "freq"), fmt(o.min_damping, "zeta"),
        fmt(o.min_damping_velocity, "speed"), fmt(o.required_damping, "zeta")];
    })));
    parts.push(el("h3", { text: "Crossings" }));
    parts.push(c.crossings.length ? smallTable(["mode", "kind", `V [${U.velocity}]`,
      `frequency [${U.frequency}]`, "Mach", "threshold", "at sweep start"],
    c.crossings.map((x) => [x.mode, x.kind, fmt(x.velocity, "speed"), fmt(x.frequency, "freq"),
      fmt(x.mach, "mach"), fmt(x.damping_threshold, "zeta"), x.at_sweep_start ? "yes" : ""]))
      : el("p", { class: "hint", text: "No crossing in the sweep." }));
    if (c.notes.length) {
      parts.push(el("h3", { text: "Notes" }));
      parts.push(el("ul", {}, ...c.notes.map((n) => el("li", { text: n }))));
    }
    parts.push(el("details", {}, el("summary", { text: "resolved config YAML" }),
      el("pre", { text: c.config_yaml })));
    body.replaceChildren(...parts);
  }

  function optionList(select, items, value) {
    select.replaceChildren(...items.map(([v, t]) => el("option", { value: v, text: t })));
    select.value = String(value);
  }

  function renderStudyOutcomes() {
    // The study-level table of the design-space issue, when the file holds it: shown raw.
    const rows = data.study_outcomes;
    if (!rows || !rows.length) return;
    const head = Object.keys(rows[0]);
    $("study-outcomes").replaceChildren(el("details", {}, el("summary",
      { text: `/study/outcomes as stored (${rows.length} rows)` }),
    smallTable(head, rows.map((r) => head.map((h) => (isNum(r[h]) ? fmt(r[h]) : String(r[h])))))));
  }

  function defaultMode() {
    const modes = allModes();
    if (modes.includes("1B")) return "1B";
    return modes[0] || null;
  }

  function defaultOutcome() {
    const some = cases.some((c) => {
      const o = state.mode && c.outcomes.modes[state.mode];
      return o && isNum(o.required_damping) && o.required_damping > 0;
    });
    return some ? "mode:required_damping" : "first_velocity";
  }

  function refreshOutcomeSelect() {
    const choices = outcomeChoices();
    if (!choices.some((o) => o.id === state.outcome)) state.outcome = defaultOutcome();
    optionList($("outcome-select"), choices.map((o) => [o.id, withUnit(o.label, o.unit)]),
      state.outcome);
  }

  function setupControls() {
    optionList($("mode-select"), allModes().map((m) => [m, m]), state.mode);
    $("mode-select").addEventListener("change", (e) => {
      state.mode = e.target.value;
      refreshOutcomeSelect();
      renderTable();
      renderDesign();
    });
    $("global-filter").addEventListener("input", (e) => {
      state.global = e.target.value;
      renderTableBody(tableColumns());
    });
    $("select-visible").addEventListener("click", () => {
      selectOnly(visiblePositions(tableColumns()), true);
    });
    $("select-none").addEventListener("click", () => {
      state.selected.clear();
      onSelectionChanged();
    });
    if (data.swept.length) {
      $("design-section").hidden = false;
      const keys = data.swept.map((s, i) => [i, s.key]);
      state.trendX = defaultTrendX();
      optionList($("trend-x"), keys, state.trendX);
      $("trend-x").addEventListener("change", (e) => {
        state.trendX = Number(e.target.value);
        renderTrend();
      });
      optionList($("trend-group"), [["auto", "auto"], ["all", "all other parameters"],
        ...keys, ["none", "none (one line)"]], state.trendGroup);
      $("trend-group").addEventListener("change", (e) => {
        state.trendGroup = e.target.value;
        renderTrend();
      });
      [state.mapX, state.mapY] = defaultMapPair();
      if (data.swept.length >= 2) {
        $("map-panel").hidden = false;
        optionList($("map-x"), keys, state.mapX);
        optionList($("map-y"), keys, state.mapY);
        for (const [id, key] of [["map-x", "mapX"], ["map-y", "mapY"]])
          $(id).addEventListener("change", (e) => {
            state[key] = Number(e.target.value);
            renderMap();
          });
        $("map-limit").addEventListener("change", (e) => {
          const x = parseFloat(e.target.value);
          state.limit = Number.isFinite(x) ? x : null;
          renderMap();
        });
        $("map-stable").addEventListener("change", (e) => {
          state.stable = e.target.value;
          renderMap();
        });
      }
      refreshOutcomeSelect();
      $("outcome-select").addEventListener("change", (e) => {
        state.outcome = e.target.value;
        renderDesign();
      });
    }
    $("shape-select").addEventListener("change", (e) => {
      state.shape = Number(e.target.value);
      renderModeShape();
    });
    $("sens-case").addEventListener("change", (e) => {
      state.sensCase = Number(e.target.value);
      renderTornado();
    });
    $("sens-outcome").addEventListener("change", (e) => {
      state.sensOutcome = e.target.value;
      renderTornado();
    });
    let resize = null; // charts take their width when drawn: redraw after a resize
    window.addEventListener("resize", () => {
      clearTimeout(resize);
      resize = setTimeout(() => { renderCurves(); renderDesign(); renderHooks(); }, 200);
    });
  }

  // ------------------------------------------------------------------------------------------
  // Start

  function start() {
    state.mode = defaultMode();
    // Start with every case drawn when few, else the first one.
    const ok = cases.map((c, p) => p).filter((p) => cases[p].curves.length);
    (ok.length <= 6 ? ok : ok.slice(0, 1)).forEach((p) => state.selected.add(p));
    state.focus = ok.length ? ok[0] : null;
    renderProvenance();
    setupControls();
    renderTable();
    renderStudyOutcomes();
    renderCurves();
    renderDesign();
    renderDetails();
    renderHooks();
    document.body.dataset.ready = "1";
  }

  window.ccflutterExplorer = {
    data, state, charts,
    /** Select the cases with these ids (replacing the selection unless additive). */
    select(ids, additive) {
      selectOnly(ids.map((id) => cases.findIndex((c) => c.id === id)).filter((p) => p >= 0),
        additive);
    },
    selectedIds: () => selectedPositions().map((p) => cases[p].id),
  };
  start();
})();
