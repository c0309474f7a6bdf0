// Browser tests of the design page (web/), in Debian's Chromium driven by
// playwright-core, against a running ftmd-server.  Every expected number
// comes from the server's API itself, asked directly over HTTP by this
// script (the page must plot and export what the API computes), from the
// contract (docs/api.md: refusal pointers, SI conversions), from a closed
// form (k = m (2πf)²), or from an independent method (the
// time-domain simulation against the equivalent-damping stroke).  No check
// waits on a clock: each waits for a DOM state or an event.
// Usage: node page.mjs BASE_URL SCREENSHOT_DIR.  Prints "ok - " / "not ok - "
// per check and "N passed, N failed"; exits 1 if any failed.
import { chromium } from "playwright-core";
import { readFileSync, writeFileSync, existsSync } from "node:fs";
import { execFileSync } from "node:child_process";

const [base, shots] = process.argv.slice(2);
let passed = 0, failed = 0;
const report = (good, what, detail) => {
  console.log(`${good ? "ok" : "not ok"} - ${what}${good || detail === undefined ? "" : ": " + detail}`);
  if (good) passed++; else failed++;
};
// check(NAME, async fn): passes when fn returns without throwing.
async function check(name, fn) {
  try { await fn(); report(true, name); }
  catch (e) { report(false, name, e.message.split("\n")[0]); }
}
const expect = (cond, msg) => { if (!cond) throw new Error(msg); };
const close = (a, b, rel) => Math.abs(a / b - 1) <= rel;

// A hang guard, not a speed bound: an exact design on a loaded two-core
// machine can take a minute, and no check may fail for being slow.
const HANG_MS = 300000;
async function api(endpoint, body) {
  const res = await fetch(`${base}/${endpoint}`, {
    method: "POST", body: JSON.stringify(body), signal: AbortSignal.timeout(HANG_MS) });
  return res.json();
}

// The Fig. 2 example of the paper, the page's default view (web/index.html).
const FIG2 = { r: 0.1, omega_a: 1, xi1: 0.01, xi2: 0.01, mu: 0.2, fe: 1 };
const RANGE = { from: 0.5, to: 1.5, points: 401 };
// The designer's case of issue 13, as SI inputs of the page.
const DESIGNER = { m1: 10000, f1: 2, zeta1: 1, force: 5000, ratio: 5, f2: 1.95, zeta2: 1, slip: 1000 };
// ... and as the API's `physical`, by k = m (2π f)², c = 2 ζ m (2π f), N = F0.
function physicalOf(d) {
  const w1 = 2 * Math.PI * d.f1, w2 = 2 * Math.PI * d.f2, m2 = d.m1 * d.ratio / 100, N = d.normal || d.force;
  return { m1: d.m1, k1: d.m1 * w1 * w1, c1: 2 * d.zeta1 / 100 * d.m1 * w1, m2, k2: m2 * w2 * w2,
           c2: 2 * d.zeta2 / 100 * m2 * w2, mu: d.slip / N, normal_force: N, force: d.force };
}

const AXE = "node_modules/axe-core/axe.min.js";
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
  timeout: 30000,
});
const requests = [], errors = [];
async function newPage(width, height) {
  const context = await browser.newContext({ viewport: { width, height: height || 900 }, acceptDownloads: true });
  context.setDefaultTimeout(HANG_MS);
  context.on("request", (r) => requests.push(r.url()));
  const page = await context.newPage();
  page.on("pageerror", (e) => errors.push(String(e)));
  // A refusal (4xx) is logged by Chromium itself; the tests cause some on purpose.
  page.on("console", (m) => { if (m.type() === "error" && !/status of 422/.test(m.text())) errors.push(m.text()); });
  return page;
}
const ready = (p) => p.waitForSelector("body[data-ready=true]");
async function open(p, query) {
  await p.goto(base + "/" + (query || ""));
  await ready(p);
  await idle(p);
}
// Nothing computing: no busy card, every run button enabled again.
const idle = (p) => p.waitForFunction(() => !document.querySelector(".card.busy") &&
  ["compute", "run-design", "run-inverse", "simulate"].every((id) => !document.getElementById(id).disabled));
const version = (p, plot) => p.$eval(`#plot-${plot}`, (el) => Number(el.dataset.version || 0));
// Runs ACTION and waits until PLOT has been drawn again and the page is idle.
async function redraw(p, plot, action) {
  const before = await version(p, plot);
  await action();
  await p.waitForFunction(([id, v]) => Number(document.getElementById(id).dataset.version || 0) > v,
                          [`plot-${plot}`, before]);
  await idle(p);
}
// Pixels of the plot's canvas near an RGB colour: proves a series is drawn.
const pixels = (p, plot, rgb) => p.$eval(`#plot-${plot} canvas`, (c, rgb) => {
  const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4)
    if (d[i + 3] > 200 && Math.abs(d[i] - rgb[0]) + Math.abs(d[i + 1] - rgb[1]) + Math.abs(d[i + 2] - rgb[2]) < 40) n++;
  return n;
}, rgb);
const STICK = [0x1f, 0x5f, 0xbf], SLIP = [0xd9, 0x48, 0x0f];
const canvasData = (p, plot) => p.$eval(`#plot-${plot} canvas`, (c) => c.toDataURL());
const text = (p, sel) => p.$eval(sel, (el) => el.textContent);
const p5 = (v) => String(Number(v.toPrecision(5)));
async function downloadText(p, click) {
  const [dl] = await Promise.all([p.waitForEvent("download"), click()]);
  return { name: dl.suggestedFilename(), body: readFileSync(await dl.path()) };
}
// One CSV line's cells, a quoted cell (with a comma or a doubled quote) as one.
const csvCells = (line) => [...line.matchAll(/(?:^|,)("(?:[^"]|"")*"|[^,]*)/g)]
  .map((m) => (m[1].startsWith('"') ? m[1].slice(1, -1).replace(/""/g, '"') : m[1]));
// CSV: leading "# " comment lines, then a header "name (unit)", then rows.
function parseCsv(s) {
  const lines = s.trim().split("\n");
  const comments = lines.filter((l) => l.startsWith("#"));
  const [head, ...rows] = lines.filter((l) => !l.startsWith("#")).map(csvCells);
  const cols = {};
  head.forEach((h, j) => { cols[h.replace(/ \(.*\)$/, "")] = rows.map((r) => r[j]); });
  return { cols, comments, head };
}
// The CSV holds exactly the API's numbers (null -> empty) and regimes.
function sameAsApi(cols, answer) {
  for (const k of ["omega", "y1", "y2", "y1_uncontrolled", "mu_limit"]) {
    expect(cols[k] && cols[k].length === answer[k].length, `column ${k} has ${cols[k]?.length} rows, API ${answer[k].length}`);
    answer[k].forEach((v, i) => {
      const got = cols[k][i] === "" ? null : Number(cols[k][i]);
      expect(got === v, `${k}[${i}] = ${cols[k][i]}, API ${v}`);
    });
  }
  expect(cols.regime.join() === answer.regime.join(), "regime column differs from the API's");
}
// The page never grows sideways.
async function noOverflow(p, what) {
  const [w, inner] = await p.evaluate(() => [document.documentElement.scrollWidth, innerWidth]);
  expect(w <= inner, `${what}: the page is ${w} px wide in a ${inner} px window`);
}
// axe-core on the page as it is now: no violation of any rule.
async function axeClean(p, what) {
  if (!(await p.evaluate(() => typeof window.axe !== "undefined"))) await p.addScriptTag({ path: AXE });
  const v = await p.evaluate(async () => (await window.axe.run(document)).violations.map((x) =>
    `${x.id} (${x.nodes.length}: ${x.nodes[0].target.join(" ")})`));
  expect(v.length === 0, `${what}: axe-core violations ${v.join("; ")}`);
}
const staleCards = (p) => p.$$eval(".card .stale:not([hidden])", (els) => els.map((e) => e.closest(".card").id));
const rows = (p, sel) => p.$$eval(`${sel} tbody tr`, (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
// A table's rows as {column name: text}; a row of one message cell as {design, error}.
const named = (p, sel) => p.$eval(sel, (t) => {
  const head = [...t.tHead.rows[0].cells].map((c) => c.textContent);
  return [...t.tBodies[0].rows].map((tr) => (tr.cells.length === 2 && tr.cells[1].colSpan > 1
    ? { design: tr.cells[0].textContent, error: tr.cells[1].textContent }
    : Object.fromEntries([...tr.cells].map((c, j) => [head[j], c.textContent]))));
});
async function fillSI(p, d) {
  const ids = { m1: "si-m1", f1: "si-f1", zeta1: "si-zeta1", force: "si-force", ratio: "si-ratio",
                f2: "si-f2", zeta2: "si-zeta2", slip: "si-slip" };
  for (const [k, id] of Object.entries(ids)) await p.fill(`#${id}`, String(d[k]));
  await p.fill("#si-normal", d.normal ? String(d.normal) : "");
}
// The value shown by the page for a prefixed quantity: "22.802 mm" -> 0.022802.
const PREFIX = { p: 1e-12, n: 1e-9, "µ": 1e-6, m: 1e-3, "": 1, k: 1e3, M: 1e6, G: 1e9 };
function siValue(s, unit) {
  const m = new RegExp(`(-?[0-9.e+-]+) ([pnµmkMG]?)${unit.replace(/[/]/g, "\\/")}`).exec(s);
  expect(m, `no value in ${unit} in "${s}"`);
  return Number(m[1]) * PREFIX[m[2]];
}

const page = await newPage(1440, 900);

await check("the vendored uPlot in web/ is the npm package pinned in package-lock.json", async () => {
  const lock = JSON.parse(readFileSync("package-lock.json", "utf8")).packages["node_modules/uplot"].version;
  const installed = JSON.parse(readFileSync("node_modules/uplot/package.json", "utf8")).version;
  expect(lock === installed, `lockfile ${lock}, node_modules ${installed}: run npm ci`);
  for (const f of ["uPlot.iife.min.js", "uPlot.min.css"])
    expect(readFileSync(`web/${f}`).equals(readFileSync(`node_modules/uplot/dist/${f}`)),
           `web/${f} differs from uplot ${lock}: run scripts/vendor-web`);
});

await check("axe-core is installed (npm ci)", async () => {
  expect(existsSync(AXE), `${AXE} is absent: package.json needs the axe-core devDependency, then npm ci`);
});

await check("the page loads and finishes its first computation", () => open(page));
await page.screenshot({ path: `${shots}/default-1440.png` });

await check("the default view is the Fig. 2 system, without any accessibility violation", async () => {
  for (const [k, v] of Object.entries(FIG2))
    expect(Number(await page.inputValue(`#nd-${k}`)) === v, `nd-${k} is ${await page.inputValue(`#nd-${k}`)}`);
  await axeClean(page, "default view");
  await noOverflow(page, "default view");
});

await check("the default response plot is drawn, stick and slip in their own colours", async () => {
  const stick = await pixels(page, "response", STICK), slip = await pixels(page, "response", SLIP);
  expect(stick > 200 && slip > 50, `stick pixels ${stick}, slip pixels ${slip}`);
});

const fig2 = await api("response", { system: FIG2, omega: RANGE });
await check("the peak read-out is the API's peak", async () => {
  const t = await text(page, "#peak");
  expect(t.includes(p5(fig2.peak.y1)), `"${t}" vs API peak ${fig2.peak.y1}`);
});

await check("μlim, time history and friction-force plots are drawn", async () => {
  expect(await pixels(page, "mulim", STICK) > 200, "no μlim curve");
  expect(await pixels(page, "sim", STICK) + await pixels(page, "sim", SLIP) > 200, "no time history");
  expect(await pixels(page, "simforce", [0x8a, 0x5a, 0x00]) > 100, "no friction force");
});

await check("item 10: stick and slip differ by line style too (solid / dashed), and the legend says so", async () => {
  const s = await page.evaluate(() => window.ftmdPlots.response.series.map((x) => [x.label, (x.dash || []).length]));
  const stick = s.find(([l]) => /stick/.test(l)), slip = s.find(([l]) => /slip/.test(l));
  expect(stick[1] === 0 && slip[1] > 0, `stick dash ${stick[1]}, slip dash ${slip[1]}`);
  expect(/solid/.test(stick[0]) && /dashed/.test(slip[0]), `${stick[0]} / ${slip[0]}`);
});

await check("hovering the response plot shows values in the legend", async () => {
  const box = await (await page.$("#plot-response .u-over")).boundingBox();
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2);
  const x = await page.$eval("#plot-response .u-legend .u-series:first-child .u-value", (e) => e.textContent);
  expect(Number.isFinite(Number(x)) && Number(x) > 0.5 && Number(x) < 1.5, `read-out "${x}"`);
});

await check("item 8: the CSV holds the API's numbers, units in the header, the parameters in comment lines", async () => {
  const { name, body } = await downloadText(page, () => page.click("#csv"));
  expect(name.endsWith(".csv"), name);
  const { cols, comments, head } = parseCsv(body.toString());
  sameAsApi(cols, fig2);
  expect(head.includes("omega (-)") && head.includes("y1 (x_s)"), `header ${head.join(",")}`);
  const params = comments.join("\n");
  for (const [k, v] of Object.entries(FIG2)) expect(params.includes(`${k}=${v}`), `no ${k}=${v} in ${params}`);
});

await check("a PNG of the response plot downloads", async () => {
  const { name, body } = await downloadText(page, () => page.click("button.png[data-plot=response]"));
  expect(name.endsWith(".png") && body.subarray(1, 4).toString() === "PNG" && body.length > 5000,
         `${name}, ${body.length} bytes`);
});

await check("item 10: every export button's accessible name says what it exports", async () => {
  const names = await page.$$eval("button.png, button.as-table, #csv, #designs-csv, #compare-csv",
    (bs) => bs.map((b) => [b.getAttribute("aria-label") || "", b.dataset.plot || b.id]));
  for (const [label, what] of names) {
    expect(/^(Export|Show) the .+ (as PNG|as CSV|as a table)$/.test(label), `button for ${what}: "${label}"`);
  }
  const labels = names.map((n) => n[0]);
  expect(new Set(labels).size === labels.length, "two export buttons have the same name");
});

await check("item 10: every plot has a table view with the plotted values", async () => {
  await page.click("button.as-table[data-plot=response]");
  const n = await page.$$eval("#table-response tbody tr", (trs) => trs.length);
  expect(n === RANGE.points, `${n} rows, ${RANGE.points} points plotted`);
  expect(await page.getAttribute("button.as-table[data-plot=response]", "aria-expanded") === "true", "not expanded");
  for (const plot of ["mulim", "sim", "robust", "detune"]) {
    await page.click(`button.as-table[data-plot=${plot}]`);
    const m = await page.$$eval(`#table-${plot} tbody tr`, (trs) => trs.length);
    expect(m > 5, `${plot}: ${m} rows`);
  }
  await axeClean(page, "table views open");
  await noOverflow(page, "table views open");
  for (const plot of ["response", "mulim", "sim", "robust", "detune"]) await page.click(`button.as-table[data-plot=${plot}]`);
});

await check("item 7: the stroke |x2 − x1| agrees with the exact time-domain stroke (within 10 %)", async () => {
  // ω = 1.0 is point 200 of 0.5..1.5 (401 points), slipping; the page shows
  // the equivalent solution's stroke as the API computes it, the simulation
  // gives the exact one directly from its samples.
  await page.click("button.as-table[data-plot=response]");
  const head = await page.$$eval("#table-response thead th", (ths) => ths.map((t) => t.textContent));
  const col = head.findIndex((h) => h.startsWith("stroke"));
  const row = (await rows(page, "#table-response"))[200];
  expect(Number(row[0]) === 1, `row 200 is at ω = ${row[0]}`);
  const sim = await api("simulate", { system: FIG2, omega: 1.0 });
  const exact = Math.max(...sim.y1.map((y, i) => Math.abs(sim.y2[i] - y)));
  expect(close(Number(row[col]), exact, 0.1), `page stroke ${row[col]}, time domain ${exact}`);
  await page.click("button.as-table[data-plot=response]");
});

await check("item 7: the time history's friction force is the API's, the slip force μ while slipping", async () => {
  // Coulomb's law: |F| = μN during slip; the page plots the force the API
  // answers for each sample.
  const force = await page.evaluate(() => Array.from(window.ftmdPlots.simforce.data[1]));
  const sim = await api("simulate", { system: FIG2, omega: Number(await page.inputValue("#sim-at")) });
  expect(force.length === sim.friction_force.length && force.every((f, i) => f === sim.friction_force[i]),
         "the plotted force is not the API's friction_force");
  const slipping = sim.regime.map((r, i) => (r === "slip" ? Math.abs(force[i]) : null)).filter((f) => f !== null);
  expect(slipping.length > 20 && slipping.every((f) => f === FIG2.mu), `${slipping.length} slip samples, |F| ≠ μ ${FIG2.mu}`);
});

await check("changing μ and recomputing (Enter in the field) changes the curve to the API's", async () => {
  const before = await canvasData(page, "response");
  await page.fill("#nd-mu", "0.05");
  await redraw(page, "response", () => page.press("#nd-mu", "Enter"));
  expect(await canvasData(page, "response") !== before, "the plot did not change");
  const answer = await api("response", { system: { ...FIG2, mu: 0.05 }, omega: RANGE });
  const { body } = await downloadText(page, () => page.click("#csv"));
  sameAsApi(parseCsv(body.toString()).cols, answer);
  expect(answer.peak.y1 !== fig2.peak.y1, "μ did not change the API's answer");
});

await check("a decimal comma is read as a decimal point (0,2 = 0.2)", async () => {
  await page.fill("#nd-mu", "0,2");
  await redraw(page, "response", () => page.click("#compute"));
  const t = await text(page, "#peak");
  expect(t.includes(p5(fig2.peak.y1)), `"${t}" vs API peak at μ = 0.2: ${fig2.peak.y1}`);
  await page.fill("#nd-mu", "0.05");
  await redraw(page, "response", () => page.click("#compute"));
});

await check("the URL holds the parameters and reproduces the view", async () => {
  expect(page.url().includes("nd-mu=0.05"), page.url());
  const again = await newPage(1440);
  await open(again, new URL(page.url()).search);
  expect(await again.inputValue("#nd-mu") === "0.05", "μ not restored");
  expect(await text(again, "#peak") === await text(page, "#peak"), "a different peak");
  await again.context().close();
});

await check("the logarithmic axis box redraws the amplitude plot and is kept in the URL", async () => {
  const before = await canvasData(page, "response");
  await redraw(page, "response", () => page.check("#logy"));
  expect(await canvasData(page, "response") !== before, "the plot did not change");
  expect(page.url().includes("logy=1"), page.url());
  await redraw(page, "response", () => page.uncheck("#logy"));
});

await check("item 3: an edited input marks every card it feeds out of date; Refresh brings them back", async () => {
  await page.fill("#nd-mu", "0.2");
  const stale = await staleCards(page);
  for (const id of ["card-response", "card-mulim", "card-sim", "card-robust"])
    expect(stale.includes(id), `${id} not marked out of date (marked: ${stale.join(", ")})`);
  await axeClean(page, "cards out of date");
  await redraw(page, "response", () => page.click("#card-response .refresh"));
  const after = await staleCards(page);
  expect(after.length === 0, `still out of date: ${after.join(", ")}`);
  expect((await text(page, "#peak")).includes(p5(fig2.peak.y1)), "the refresh did not compute the inputs shown");
});

await check("item 3: while a request runs its cards are busy and its button disabled", async () => {
  // The response request is held by the test until the busy state has been seen.
  let release;
  const gate = new Promise((r) => { release = r; });
  await page.route("**/response", async (route) => { await gate; await route.continue(); });
  try {
    await page.click("#compute");
    await page.waitForSelector("#card-response[aria-busy=true]");
    expect(await page.$eval("#compute", (b) => b.disabled), "Compute is not disabled while computing");
    await axeClean(page, "busy");
  } finally {
    release();
    await idle(page);
    await page.unroute("**/response");
  }
  expect(await page.getAttribute("#card-response", "aria-busy") === "false", "still busy");
});

await check("an invalid μ shows the API's refusal next to the μ field", async () => {
  await page.fill("#nd-mu", "-1");
  await page.click("#compute");
  const msg = await page.waitForSelector("#nd-mu-error");
  const refusal = await api("response", { system: { ...FIG2, mu: -1 }, omega: RANGE });
  expect(refusal.field === "/system/mu", `API field ${refusal.field}`);
  // The API's words, its member named as the field's label names it (issue 23 item 5).
  const said = refusal.detail.replace(/^mu\b/, "μ");
  expect(said !== refusal.detail && await msg.textContent() === said, `"${await msg.textContent()}" vs "${said}"`);
  const sameField = await page.$eval("#nd-mu-error", (e) => e.closest(".field").contains(document.getElementById("nd-mu")));
  expect(sameField, "the message is not in μ's field");
  expect(await page.getAttribute("#nd-mu", "aria-invalid") === "true", "μ not marked invalid");
  expect((await staleCards(page)).includes("card-response"), "the refused inputs' card is not marked out of date");
  await axeClean(page, "refusal shown");
  await page.screenshot({ path: `${shots}/error-mu.png`, clip: { x: 0, y: 0, width: 420, height: 700 } });
  await page.fill("#nd-mu", "0.2");
  await redraw(page, "response", () => page.click("#compute"));
  expect(await page.$("#nd-mu-error") === null, "the message stays after a good value");
});

await check("item 9: a peak on the edge of the range is said so, and Widen fixes it", async () => {
  // 0.5..0.8 misses the peak at ω ≈ 0.857 (the API's, above): the sampled
  // maximum then sits on the upper edge.
  await page.fill("#nd-to", "0.8");
  await redraw(page, "response", () => page.click("#compute"));
  expect(await page.isVisible("#range-guard"), "no warning");
  expect(/upper edge/.test(await text(page, "#range-guard-text")), await text(page, "#range-guard-text"));
  await axeClean(page, "range warning");
  await redraw(page, "response", () => page.click("#widen"));
  expect(Number(await page.inputValue("#nd-to")) === 0.95, `to = ${await page.inputValue("#nd-to")}`);
  expect(!(await page.isVisible("#range-guard")), "the warning stays after widening");
  const answer = await api("response", { system: FIG2, omega: { from: 0.5, to: 0.95, points: 401 } });
  expect((await text(page, "#peak")).includes(p5(answer.peak.y1)), "peak not the API's");
  await page.fill("#nd-to", "1.5");
  await redraw(page, "response", () => page.click("#compute"));
});

await check("an unreachable inverse-design target is shown next to its field", async () => {
  await page.fill("#inv-ya", "0.5");
  await page.click("#run-inverse");
  const msg = await page.waitForSelector("#inv-ya-error");
  await idle(page);
  const refusal = await api("inverse-design", { fe: 1, xi1: 0.01, ya: 0.5 });
  expect(refusal.field === "/ya", `API field ${refusal.field}`);
  expect((await msg.textContent()).includes(refusal.detail), await msg.textContent());
  await page.fill("#inv-ya", "5");
});

// What the API says for each criterion of the panel (its answer or its refusal).
const CRIT = { "equal resonance": { criterion: "equal-resonance" }, "min-max": { criterion: "minmax", xi2: 0 },
               "exact min-max": { criterion: "exact-minmax", xi2: 0 },
               "hybrid (damping optimised)": { criterion: "exact-minmax", xi2: "optimize" } };
const designs = {};
for (const [name, c] of Object.entries(CRIT)) designs[name] = await api("design", { r: 0.1, fe: 1, xi1: 0.01, ...c });
const er = designs["equal resonance"];
// Fig. 2's structure with the equal-resonance absorber, as Apply sets it.
const applied = { ...FIG2, omega_a: er.omega_a, mu: er.mu, xi2: er.xi2 };

await check("item 4: a design runs every criterion; each row is the API's answer or says the server lacks it", async () => {
  await redraw(page, "designs", () => page.click("#run-design"));
  const table = await named(page, "#design-table");
  for (const [name, d] of Object.entries(designs)) {
    const row = table.find((r) => r.design === name);
    expect(row, `no row ${name}`);
    if (d.status) {
      expect(d.field === "/criterion" || d.field === "/xi2", `${name}: the API refused at ${d.field}: ${d.detail}`);
      expect(/not offered by this server/.test(row.error), `${name}: "${row.error}"`);
      continue;
    }
    expect(row["ωa"] === p5(d.omega_a) && row["μ"] === p5(d.mu) && row["peak |Y1|, equivalent"] === p5(d.peak.y1),
           `row ${JSON.stringify(row)} vs API ωa ${d.omega_a} μ ${d.mu} peak ${d.peak.y1}`);
    const exact = row["peak |Y1|, exact"];
    if (d.peak_exact) expect(exact === p5(d.peak_exact.y1), `${name}: exact ${exact}, API ${d.peak_exact.y1}`);
    else expect(exact === "–", `${name}: an exact peak "${exact}" the API did not give`);
  }
  const colours = (await pixels(page, "designs", STICK)) * (await pixels(page, "designs", SLIP));
  expect(colours > 0, "the overlay does not show both designs");
  await axeClean(page, "design table");
  await noOverflow(page, "design table");
  await page.screenshot({ path: `${shots}/design-1440.png`, fullPage: true });
});

await check("item 4: the viscous baseline row is the API's", async () => {
  const row = (await named(page, "#design-table")).find((r) => r.design.startsWith("viscous baseline"));
  expect(row, "no baseline row");
  const b = er.viscous_baseline;
  expect(b, "the API's answer has no viscous_baseline");
  const omega_a = b.omega_a, xi2 = b.xi2, peak = b.peak.y1;
  expect(row["ωa"] === p5(omega_a) && row["ξ2"] === p5(xi2) && row["μ"] === "0" && row["peak |Y1|, equivalent"] === p5(peak),
         `row ${JSON.stringify(row)} vs ωa ${omega_a}, ξ2 ${xi2}, peak ${peak}`);
  expect(row["peak |Y1|, exact"] === row["peak |Y1|, equivalent"] && row["exact − equivalent"] === "0 %",
         `a linear system's exact peak is its equivalent one: ${JSON.stringify(row)}`);
});

await check("item 4: a long design shows a progress bar and can be cancelled", async () => {
  // The design request is held by the test: the page must show its busy
  // state and cancel it (AbortController) without a result.
  await page.route("**/design", () => {}); // never answered
  try {
    await page.click("#run-design");
    await page.waitForSelector("#design-progress:not([hidden])");
    await page.waitForSelector("#cancel-design:not([hidden])");
    expect(await page.$eval("#run-design", (b) => b.disabled), "Run design not disabled");
    await axeClean(page, "design running");
  } finally {
    await page.click("#cancel-design");
    await page.unroute("**/design");
  }
  await page.waitForFunction(() => /Cancelled/.test(document.getElementById("design-error").textContent));
  await idle(page);
  expect(await page.isHidden("#design-progress"), "progress bar still shown");
  expect((await rows(page, "#design-table")).length >= 3, "the last design's table is gone");
});

await check("item 4: the server's event stream (progress, then result) drives the bar and fills the table", async () => {
  // The stream is the contract's answer wrapped in text/event-stream events
  // (server issue): the page must read progress and take the result.
  const mm = designs["min-max"];
  await page.route("**/design", async (route) => {
    const req = JSON.parse(route.request().postData());
    const answer = await api("design", req);
    const ev = (name, data) => `event: ${name}\ndata: ${JSON.stringify(data)}\n\n`;
    await route.fulfill({ status: 200, contentType: "text/event-stream",
                          body: ev("progress", { fraction: 0.5, best_peak: 7 }) + ev("result", answer) });
  });
  await redraw(page, "designs", () => page.click("#run-design"));
  await page.unroute("**/design");
  expect(/: 50 %; best peak so far \([^)]+\) 7 \(\|Y1\|, in x_s = N\/k1\)$/.test(await text(page, "#design-progress-text")),
         await text(page, "#design-progress-text"));
  const row = (await named(page, "#design-table")).find((r) => r.design === "min-max");
  expect(row["ωa"] === p5(mm.omega_a), `row ${JSON.stringify(row)} vs API ${mm.omega_a}`);
});

await check("item 3: applying the equal-resonance design refreshes every card: no stale time history", async () => {
  await redraw(page, "sim", () => page.click("#design-table tbody tr:first-child button.apply"));
  await idle(page);
  expect(Number(await page.inputValue("#nd-omega_a")) === er.omega_a, "ωa not applied");
  expect(Number(await page.inputValue("#nd-mu")) === er.mu, "μ not applied");
  // The design's peak is the equivalent-damping peak over all ω; the
  // response refines its own peak: the same maximum when it lies in range.
  const t = await text(page, "#peak");
  const y = Number(/\|Y1\| = ([0-9.e+-]+)/.exec(t)[1]);
  expect(Math.abs(y / er.peak.y1 - 1) < 1e-3, `peak ${y} vs design's ${er.peak.y1}`);
  const at = Number(await page.inputValue("#sim-at"));
  const sim = await api("simulate", { system: applied, omega: at });
  expect((await text(page, "#sim-readout")).includes(p5(sim.steady.y1)), "the time history is not the applied system's");
  expect((await staleCards(page)).length === 0, `out of date: ${(await staleCards(page)).join(", ")}`);
});

await check("item 4: the exact check overlays the API's time-domain answer and states the difference", async () => {
  await page.click("#exact-check");
  await page.waitForFunction(() => /^Exact check \(/.test(document.getElementById("exact-readout").textContent));
  await idle(page);
  // The page checks every 5th of the 401 frequencies (81 points) and the last.
  const omega = fig2.omega.filter((_, i) => i % 5 === 0 || i === 400);
  const exact = await api("response", { system: applied, omega, method: "time-domain" });
  const t = await text(page, "#exact-readout");
  expect(t.includes(p5(exact.peak.y1)), `"${t}" vs API ${exact.peak.y1}`);
  // physics.md §2: the equivalent solution is within about 10 % of the exact one.
  expect(close(exact.peak.y1, er.peak.y1, 0.1), `exact ${exact.peak.y1} vs equivalent ${er.peak.y1}`);
  await axeClean(page, "exact check");
});

await check("item 5: pinned designs overlay with a legend and a comparison table", async () => {
  await page.click("#pin-current");
  await page.waitForFunction(() => document.querySelectorAll("#compare-table tbody tr").length === 1);
  await redraw(page, "compare", () => page.click("#design-table tbody tr:nth-child(2) button.pin"));
  await redraw(page, "compare", () => page.click("#design-table tbody tr:last-child button.pin"));
  const table = await named(page, "#compare-table");
  expect(table.length === 3, `${table.length} pinned`);
  const legend = await page.$$eval("#plot-compare .u-legend .u-series .u-label", (ls) => ls.map((l) => l.textContent));
  expect(legend.includes("current system") && legend.includes("min-max"), legend.join("|"));
  const mm = designs["min-max"];
  const answer = await api("response", { system: { ...FIG2, omega_a: mm.omega_a, mu: mm.mu, xi2: mm.xi2 }, omega: RANGE });
  const row = table.find((r) => r.design === "min-max");
  expect(row["ωa"] === p5(mm.omega_a) && row["peak in range (equiv.)"] === p5(answer.peak.y1),
         `${JSON.stringify(row)} vs API peak ${answer.peak.y1}`);
  expect(row["exact peak (its design)"] === p5(mm.peak_exact.y1), `${JSON.stringify(row)} vs API exact ${mm.peak_exact.y1}`);
  const { body } = await downloadText(page, () => page.click("#compare-csv"));
  const csv = parseCsv(body.toString());
  expect(csv.cols.design.length === 3 && csv.comments.length >= 2, body.toString().slice(0, 200));
  await axeClean(page, "pinned designs");
  await noOverflow(page, "pinned designs");
  const card = await page.$("#card-compare");
  await card.screenshot({ path: `${shots}/compare-1440.png` });
});

await check("item 8: the design table exports as CSV, units in the header", async () => {
  const { name, body } = await downloadText(page, () => page.click("#designs-csv"));
  const { cols, comments } = parseCsv(body.toString());
  expect(name === "ftmd-designs.csv" && comments.length >= 2, name);
  expect(Number(cols["ωa"][0]) === er.omega_a, `ωa ${cols["ωa"][0]} vs API ${er.omega_a}`);
});

await check("the URL of a design view reproduces its table", async () => {
  expect(page.url().includes("table=design"), page.url());
  const again = await newPage(1440);
  await open(again, new URL(page.url()).search);
  const n = (await rows(again, "#design-table")).length;
  await again.context().close();
  expect(n >= 3, `${n} rows`);
});

await check("every plot downloads as a PNG", async () => {
  for (const plot of ["response", "mulim", "sim", "designs", "compare", "robust", "detune"]) {
    const { name, body } = await downloadText(page, () => page.click(`button.png[data-plot=${plot}]`));
    expect(name === `ftmd-${plot}.png` && body.subarray(1, 4).toString() === "PNG", `${plot}: ${name}`);
    writeFileSync(`${shots}/export-${plot}.png`, body);
  }
});

await check("item 6: robustness against force level and detuning is the server's study, the design force marked", async () => {
  // The page draws POST /robustness as it answers (its numbers are tested
  // against /response sweeps in tests/unit/test_api_robustness.c).
  const [x, amp, mark] = await page.evaluate(() => window.ftmdPlots.robust.data.slice(0, 3).map((a) => Array.from(a)));
  const r = await api("robustness", { system: applied });
  for (const i of [0, 4, 8])
    expect(x[i] === r.force.fe[i] && amp[i] === r.force.amplification[i],
           `level ${i}: page ${x[i]} ${amp[i]}, API ${r.force.fe[i]} ${r.force.amplification[i]}`);
  expect(x[0] === 0.25 && x[8] === 4, `levels ${x[0]} .. ${x[8]}`);
  expect(mark.filter((m) => m != null).length === 1 && mark[4] === amp[4] && x[4] === 1, `design mark ${mark}`);
  const [dx, damp] = await page.evaluate(() => window.ftmdPlots.detune.data.slice(0, 2).map((a) => Array.from(a)));
  expect(dx[8] === 10 && damp[8] === r.detuning.amplification[8], `+10 %: page ${damp[8]}, API ${r.detuning.amplification[8]}`);
  expect(/equivalent-damping peak/.test(await text(page, "#card-robust .hint")), "the method is not stated");
});

await check("item 6: the robust request sends fe_range from the form", async () => {
  await page.check("#des-robust");
  // 50 % .. 200 % of the design force fe = 1.
  await page.fill("#des-range-from", "50");
  await page.fill("#des-range-to", "200");
  const sent = [];
  await page.route("**/design", async (route) => { sent.push(JSON.parse(route.request().postData())); await route.continue(); });
  await redraw(page, "designs", () => page.click("#run-design"));
  await page.unroute("**/design");
  const mm = sent.find((b) => b.criterion === "minmax");
  expect(mm && mm.fe_range && mm.fe_range.from === 0.5 && mm.fe_range.to === 2, JSON.stringify(sent));
  expect(!sent.find((b) => b.criterion === "equal-resonance").fe_range, "equal resonance got a range");
  // Applied, a design that carries the server's exact robustness shows it as points.
  const answer = await api("design", mm);
  if (answer.robustness) {
    await redraw(page, "robust", () => page.click("#design-table tbody tr:nth-child(2) button.apply"));
    const pts = await page.evaluate(() => {
      const u = window.ftmdPlots.robust;
      const j = u.series.findIndex((x) => /exact \(server/.test(x.label));
      return j < 0 ? null : [Array.from(u.data[0]), Array.from(u.data[j])];
    });
    expect(pts, "no exact robustness points");
    answer.robustness.fe.forEach((fe, i) => {
      const k = pts[0].indexOf(fe);
      expect(k >= 0 && pts[1][k] === answer.robustness.amplification[i], `fe ${fe}: page ${pts[1][k]}, API ${answer.robustness.amplification[i]}`);
    });
  }
  await page.uncheck("#des-robust");
  await redraw(page, "designs", () => page.click("#run-design"));
  await redraw(page, "sim", () => page.click("#design-table tbody tr:first-child button.apply"));
});

await check("an inverse design shows the achieved peak next to the target, as the API computes it", async () => {
  await page.fill("#inv-ya", "5");
  await redraw(page, "designs", () => page.click("#run-inverse"));
  const inv = await api("inverse-design", { fe: 1, xi1: 0.01, ya: 5, criterion: "equal-resonance" });
  const row = (await named(page, "#design-table"))[0];
  expect(row.r === p5(inv.r) && row["peak |Y1|, equivalent"] === p5(inv.peak.y1) && row["target ya"] === "5",
         `row ${JSON.stringify(row)} vs API r ${inv.r} peak ${inv.peak.y1}`);
  // The API's verdict and its margin (1 − peak/ya) in per cent, in words.
  const tm = inv.target_margin, pct = `${Math.abs(tm * 100).toFixed(2)} %`;
  const meets = inv.meets_target ? `yes: meets 5 in the exact motion with ${pct} margin` : `NO: exceeds 5 in the exact motion by ${pct}`;
  expect(row["meets target (exact)"] === meets, `meets target "${row["meets target (exact)"]}", API ${inv.meets_target}, target_margin ${tm}`);
  expect(await pixels(page, "designs", [0xc9, 0x2a, 0x2a]) > 100, "no target line");
  await axeClean(page, "inverse design");
});

await check("clicking the response plot shows the time history at that frequency", async () => {
  const over = await page.$("#plot-response .u-over");
  await over.scrollIntoViewIfNeeded();
  const box = await over.boundingBox();
  await redraw(page, "sim", () => page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2));
  const at = Number(await page.inputValue("#sim-at"));
  // 3/4 across the axis 0.5..1.5, to a pixel.
  expect(Math.abs(at - 1.25) < 0.01, `simulated at ω = ${at}`);
  const sim = await api("simulate", { system: applied, omega: at });
  expect((await text(page, "#sim-readout")).includes(p5(sim.steady.y1)), `vs API ${sim.steady.y1}`);
});

await check("the time-domain method plots the API's exact response", async () => {
  await page.fill("#points", "61");
  await page.selectOption("#method", "time-domain");
  await redraw(page, "response", () => page.click("#compute"));
  const answer = await api("response", { system: applied, omega: { ...RANGE, points: 61 }, method: "time-domain" });
  const { body } = await downloadText(page, () => page.click("#csv"));
  sameAsApi(parseCsv(body.toString()).cols, answer);
  expect((await text(page, "#status")).includes("time-domain"), await text(page, "#status"));
});

await check("keyboard only: a frequency typed in the time-history field and Enter simulates there", async () => {
  await page.focus("#sim-at");
  await page.keyboard.press("Control+A");
  await page.keyboard.type("0.7");
  await redraw(page, "sim", () => page.keyboard.press("Enter"));
  const sim = await api("simulate", { system: applied, omega: 0.7 });
  expect((await text(page, "#sim-readout")).includes(p5(sim.steady.y1)), `vs API ${sim.steady.y1}`);
});

await check("item 2: switching units converts the system and every card both ways", async () => {
  await open(page);
  await redraw(page, "designs", () => page.click("#run-design"));
  await redraw(page, "response", () => page.check("#units-si"));
  // Fig. 2 in the SI structure of the form (m1 10 t, f1 2 Hz, F0 5 kN):
  // ζ = 100 ξ, m2/m1 = 100 r %, f2 = ωa f1, N = F0/fe = F0 (left empty).
  for (const [id, v] of [["si-zeta1", "1"], ["si-ratio", "10"], ["si-m2", "1000"], ["si-f2", "2"],
                         ["si-zeta2", "1"], ["si-slip", "1000"], ["si-normal", ""], ["si-from", "1"], ["si-to", "3"]])
    expect(await page.inputValue(`#${id}`) === v, `${id} = "${await page.inputValue(`#${id}`)}", expected "${v}"`);
  // x_s = N/k1 = 5000 / (10000 (4π)²) m; the peak is Fig. 2's, scaled.
  const xs = 5000 / (10000 * (4 * Math.PI) ** 2);
  const t = await text(page, "#peak");
  expect(close(siValue(t, "m"), fig2.peak.y1 * xs, 1e-4), `"${t}" vs ${fig2.peak.y1 * xs} m`);
  const head = await page.$$eval("#design-table thead th", (ths) => ths.map((h) => h.textContent));
  expect(head.includes("f2 (Hz)"), `design table not converted: ${head.join("|")}`);
  const row = (await named(page, "#design-table"))[0];
  expect(close(siValue(row["f2 (Hz)"], "Hz"), er.omega_a * 2, 1e-4), `f2 ${row["f2 (Hz)"]} vs ${er.omega_a * 2} Hz`);
  expect((await staleCards(page)).length === 0, `out of date after the switch: ${(await staleCards(page)).join(", ")}`);
  expect(/Hz/.test(await text(page, "#sim-readout")), `time history not converted: ${await text(page, "#sim-readout")}`);
  await axeClean(page, "SI after the switch");
  await redraw(page, "response", () => page.check("#units-nd"));
  for (const [k, v] of Object.entries(FIG2))
    expect(Number(await page.inputValue(`#nd-${k}`)) === v, `back: nd-${k} = ${await page.inputValue(`#nd-${k}`)}`);
  expect((await named(page, "#design-table"))[0]["ωa"] === p5(er.omega_a), "design table not converted back");
  expect((await staleCards(page)).length === 0, "out of date after switching back");
});

// ---- the designer's workflow, in SI ------------------------------------

const phys = physicalOf(DESIGNER);
const designerRange = { from: 1.4, to: 2.6, points: 401 };
await check("SI workflow: the structure in Hz and %, k and c derived as k = m (2π f)², c = 2 ζ m (2π f)", async () => {
  await page.evaluate(() => localStorage.clear()); // a designer's first visit: no pins kept
  await open(page, "?units=si");
  await fillSI(page, DESIGNER);
  const d = await text(page, "#si-derived");
  // The issue's hand computation: k1 = 1 579 137 N/m, c1 = 2513.3 N s/m.
  expect(d.includes("k1 = 1.5791 MN/m") && d.includes("c1 = 2.5133 kN s/m"), d);
  expect(close(siValue(d.split("k2 =")[1], "N/m"), phys.k2, 1e-4), `${d} vs k2 ${phys.k2}`);
  await redraw(page, "response", () => page.click("#compute"));
  const answer = await api("response", { physical: phys, frequency_hz: designerRange });
  const t = await text(page, "#peak");
  expect(close(siValue(t, "m"), answer.peak.x1, 1e-4) && t.includes("mm"), `"${t}" vs API ${answer.peak.x1} m`);
  expect(t.includes("slip force μN = 1 kN"), t);
  await axeClean(page, "SI response");
});

await check("SI: the response CSV holds the API's metres and hertz, with the SI parameters", async () => {
  const answer = await api("response", { physical: phys, frequency_hz: designerRange });
  const { cols, comments, head } = parseCsv((await downloadText(page, () => page.click("#csv"))).body.toString());
  // Every column in SI units (issue 23): the API's SI members as answered.
  for (const k of ["frequency_hz", "x1", "x2", "stroke_m", "friction_force_n", "mu_limit"])
    answer[k].forEach((v, i) => expect((cols[k][i] === "" ? null : Number(cols[k][i])) === v, `${k}[${i}] = ${cols[k][i]}, API ${v}`));
  expect(cols.regime.join() === answer.regime.join(), "regime column differs from the API's");
  const unitless = head.filter((h) => h !== "regime" && !/ \((Hz|m|N|-)\)$/.test(h));
  expect(unitless.length === 0 && !head.some((h) => /x_s|normal force|omega/.test(h)), `not SI: ${head.join(",")}`);
  expect(comments.some((c) => c.includes("m1=10000 kg") && c.includes("force=5000 N")), comments.join(" / "));
});

let siEr;
await check("SI workflow: design, apply, exact check", async () => {
  await redraw(page, "designs", () => page.click("#run-design"));
  siEr = await api("design", { physical: { m1: phys.m1, k1: phys.k1, c1: phys.c1, m2: phys.m2, normal_force: 5000, force: 5000 },
                               criterion: "equal-resonance" });
  const row = (await named(page, "#design-table"))[0];
  expect(close(siValue(row["f2 (Hz)"], "Hz"), siEr.omega_a * 2, 1e-4) && close(siValue(row["slip force μN"], "N"), siEr.mu * 5000, 1e-4) &&
         close(siValue(row.k2, "N/m"), siEr.k2, 1e-4) && close(siValue(row["peak x1, equivalent"], "m"), siEr.peak.x1, 1e-4),
         `row ${JSON.stringify(row)} vs API f2 ${siEr.omega_a * 2} Hz, μN ${siEr.mu * 5000} N, peak ${siEr.peak.x1} m`);
  await redraw(page, "sim", () => page.click("#design-table tbody tr:first-child button.apply"));
  await idle(page);
  expect(close(Number(await page.inputValue("#si-f2")), siEr.omega_a * 2, 1e-5), "f2 not applied");
  expect(close(Number(await page.inputValue("#si-slip")), siEr.mu * 5000, 1e-5), "slip force not applied");
  expect(close(siValue(await text(page, "#peak"), "m"), siEr.peak.x1, 1e-3), "the applied peak is not the design's");
  expect((await staleCards(page)).length === 0, `out of date after Apply: ${(await staleCards(page)).join(", ")}`);
  await page.click("#exact-check");
  await page.waitForFunction(() => /^Exact check \(/.test(document.getElementById("exact-readout").textContent));
  await idle(page);
  const ex = siValue(await text(page, "#exact-readout"), "m");
  expect(close(ex, siEr.peak.x1, 0.1), `exact ${ex} m vs equivalent ${siEr.peak.x1} m`);
  await page.click("#design-table tbody tr:nth-child(2) button.pin");
  await page.click("#design-table tbody tr:last-child button.pin");
  await page.click("#pin-current");
  await page.waitForFunction(() => document.querySelectorAll("#compare-table tbody tr").length === 3);
  await idle(page);
  await axeClean(page, "SI designs");
  await noOverflow(page, "SI designs");
  await page.$$eval(".table-wrap", (els) => els.forEach((e) => { e.scrollLeft = 0; }));
  await page.screenshot({ path: `${shots}/si-1440.png`, fullPage: true });
  await (await page.$("#card-compare")).screenshot({ path: `${shots}/compare-si-1440.png` });
});

await check("item 7: the primary's acceleration on request, the API's acceleration_m_s2 ((2π f)² x1 of a harmonic answer)", async () => {
  await redraw(page, "response", () => page.check("#accel"));
  const s = await page.evaluate(() => {
    const u = window.ftmdPlots.response;
    const j = u.series.findIndex((x) => x.label === "primary acceleration");
    return [j, Array.from(u.data[0]), Array.from(u.data[j] || [])];
  });
  expect(s[0] > 0, "no acceleration series");
  const appliedSI = { ...phys, k2: phys.m2 * (2 * Math.PI * Number(await page.inputValue("#si-f2"))) ** 2,
                    mu: Number(await page.inputValue("#si-slip")) / 5000 };
  appliedSI.c2 = 2 * Number(await page.inputValue("#si-zeta2")) / 100 * phys.m2 * 2 * Math.PI * Number(await page.inputValue("#si-f2"));
  const a = await api("response", { physical: appliedSI, frequency_hz: designerRange });
  // The server's acceleration_m_s2 is, for the equivalent (harmonic) answer, (2π f)² x1.
  for (const i of [0, 150, 400]) {
    const want = (2 * Math.PI * a.frequency_hz[i]) ** 2 * a.x1[i];
    expect(close(s[2][i], want, 1e-6), `point ${i}: page ${s[2][i]}, (2πf)² x1 = ${want}`);
  }
  await redraw(page, "response", () => page.uncheck("#accel"));
});

await check("the page converts no unit itself: in SI every request is `physical`, in nondimensional units none is", async () => {
  const p = await newPage(1440);
  const sent = [];
  p.on("request", (r) => { if (r.method() === "POST") sent.push(JSON.parse(r.postData())); });
  const workflow = async (query) => {
    sent.length = 0;
    await open(p, query);
    await redraw(p, "designs", () => p.click("#run-design"));
    await redraw(p, "sim", () => p.click("#design-table tbody tr:first-child button.apply"));
    await redraw(p, "compare", () => p.click("#design-table tbody tr:nth-child(2) button.pin"));
    await redraw(p, "compare", () => p.click("#pin-current"));
    await p.click("#exact-check");
    await p.waitForFunction(() => /^Exact check \(/.test(document.getElementById("exact-readout").textContent));
    await idle(p);
    return sent;
  };
  const si = await workflow("?units=si");
  const notPhysical = si.filter((b) => !b.physical || b.system || b.omega);
  expect(si.length > 10 && notPhysical.length === 0, `${si.length} requests, not physical: ${JSON.stringify(notPhysical[0])}`);
  const nd = await workflow("");
  const physical = nd.filter((b) => b.physical || b.frequency_hz);
  expect(nd.length > 10 && physical.length === 0, `${nd.length} requests, SI: ${JSON.stringify(physical[0])}`);
  await p.context().close();
});

await check("item 8: Print report: inputs, chosen design, alternatives, method, version; A4 without clipping", async () => {
  await page.evaluate(() => { window.print = () => { document.body.dataset.printed = "yes"; }; });
  await page.click("#print");
  await page.waitForSelector("body[data-printed=yes]");
  const body = await text(page, "#report-body");
  const version = (await (await fetch(`${base}/openapi.json`)).json()).info.version;
  for (const s of [`ftmd ${version}`, "m1 mass (kg)", "10000", "Chosen design: equal resonance", "min-max",
                   "Method and caveats", "Exact check (time domain"])
    expect(body.includes(s), `no "${s}" in the report`);
  // A4 portrait with 12 mm margins: 186 mm = 703 CSS px of content.
  await page.emulateMedia({ media: "print" });
  await page.setViewportSize({ width: 703, height: 1000 });
  try { await printedA4(); } finally {
    await page.emulateMedia({ media: "screen" });
    await page.setViewportSize({ width: 1440, height: 900 });
  }
});
async function printedA4() {
  await page.waitForFunction(() => document.documentElement.scrollWidth <= innerWidth);
  const hidden = await page.$$eval("aside, .tools, #print", (els) => els.every((e) => getComputedStyle(e).display === "none"));
  expect(hidden, "controls are printed");
  const wide = await page.$$eval("main *", (els) => els.filter((e) => e.getBoundingClientRect().right > innerWidth + 0.5)
    .map((e) => e.tagName + "." + e.className).slice(0, 5));
  expect(wide.length === 0, `clipped on A4: ${wide.join(", ")}`);
  await page.screenshot({ path: `${shots}/report-print.png`, fullPage: true });
  await page.screenshot({ path: `${shots}/report-page1.png`, clip: { x: 0, y: 0, width: 703, height: 1030 } });
  const pdf = await page.pdf({ format: "A4", printBackground: true });
  writeFileSync(`${shots}/report.pdf`, pdf);
  expect(pdf.subarray(0, 4).toString() === "%PDF" && pdf.length > 20000, `${pdf.length} bytes`);
}

await check("item 2: distinct ticks with prefixes at µm amplitudes and over 3–10 Hz", async () => {
  // F0 = 5 N on the 10 t structure: amplitudes of tens of µm.
  await fillSI(page, { ...DESIGNER, force: 5, slip: 1 });
  await page.fill("#si-from", "3");
  await page.fill("#si-to", "10");
  await page.fill("#si-f1", "5");
  await page.fill("#si-f2", "4.9");
  await redraw(page, "response", () => page.click("#compute"));
  const axes = await page.evaluate(() => window.ftmdPlots.response.axes.slice(0, 2).map((a) => a._values));
  for (const [i, unit] of [[0, "Hz"], [1, "m"]]) {
    const ticks = axes[i].filter((v) => v);
    expect(ticks.length >= 3 && new Set(ticks).size === ticks.length, `axis ${i}: ${ticks.join(" | ")}`);
    expect(ticks.every((v) => v.endsWith(unit)), `axis ${i} lacks the unit: ${ticks.join(" | ")}`);
  }
  expect(axes[1].some((v) => v && v.endsWith("µm")), `amplitude ticks ${axes[1].join(" | ")}`);
  expect(/µm/.test(await text(page, "#peak")), await text(page, "#peak"));
});

await check("SI refusals in the designer's terms: time-domain budget at points, an unreachable x1 in mm and kN", async () => {
  await open(page, "?units=si");
  await page.fill("#points", "2001");
  await page.selectOption("#method", "time-domain");
  await page.click("#compute");
  const msg = await page.waitForSelector("#points-error");
  expect(/at most \d+ points/.test(await msg.textContent()), await msg.textContent());
  await axeClean(page, "points refused");
  await page.fill("#points", "401");
  await page.selectOption("#method", "equivalent");
  await redraw(page, "response", () => page.click("#compute"));
  await page.fill("#inv-max", "1");
  await page.click("#run-inverse");
  const inv = await page.waitForSelector("#inv-max-error");
  await idle(page);
  // Under the static deflection F0/k1 (the server's verdict), said in mm.
  const t = await inv.textContent();
  expect(/^equal resonance, min-max, exact min-max: 1 mm is under the static deflection F0\/k1 = /.test(t) &&
         close(siValue(t.split("F0/k1 = ")[1], "m"), phys.force / phys.k1, 1e-4), t);
  // Above it but out of reach (the server: even r = 10 is not enough): in mm and kN, each
  // criterion's own reason once, min-max and exact min-max sharing theirs.
  await page.fill("#inv-max", "4");
  const body = await sentBody(page, "inverse-design", () => page.click("#run-inverse"));
  await page.waitForSelector("#inv-max-error");
  await idle(page);
  const refusal = await api("inverse-design", body);
  expect(refusal.type === "/problems/no-solution", JSON.stringify(refusal));
  const far = await text(page, "#inv-max-error");
  expect(/^equal resonance: no absorber of this kind keeps x1 under 4 mm with F0 = 5 kN/.test(far) && /allow a larger amplitude/.test(far) &&
         far.split("no absorber of this kind").length === 3 && far.includes("; min-max, exact min-max: no absorber of this kind"), far);
  await page.fill("#inv-max", "5");
});

await check("SI: a non-number is refused next to its field, and an invalid mass next to m1", async () => {
  await page.fill("#si-f1", "two");
  await page.click("#compute");
  expect(/not a number/.test(await text(page, "#si-f1-error")), await text(page, "#si-f1-error"));
  await page.fill("#si-f1", "2");
  await page.fill("#si-m1", "0");
  await page.click("#compute");
  const msg = await page.waitForSelector("#si-m1-error");
  expect((await msg.textContent()).length > 0, "empty message");
  await page.fill("#si-m1", "10000");
  await redraw(page, "response", () => page.click("#compute"));
});

// ---- issue 23: a page a designer can decide and report from ------------

// The machine foundation of issue 23: 12 t at 8 Hz, 1 % damping, 5 kN, x1 <= 0.5 mm.
const FOUNDATION = { m1: 12000, f1: 8, zeta1: 1, force: 5000, ratio: 5, f2: 7.8, zeta2: 1, slip: 1000 };
const FOUNDATION_URL = "?units=si&si-m1=12000&si-f1=8&si-ratio=5&si-m2=600&si-f2=7.8&si-from=5&si-to=11&inv-max=0.5";
const foundation = (() => { const { m1, k1, c1, normal_force, force } = physicalOf(FOUNDATION);
                            return { m1, k1, c1, normal_force, force, max_displacement: 0.0005 }; })();
// The body of the page's next POST to ENDPOINT while ACTION runs.
async function sentBody(p, endpoint, action) {
  const [req] = await Promise.all([p.waitForRequest((r) => r.method() === "POST" && r.url().endsWith("/" + endpoint)), action()]);
  return JSON.parse(req.postData());
}

await check("issue 23 item 1: a number is read only one way: \"45,000\" is a question, \"45 000\" and \"45000\" are 45 t", async () => {
  const read = await page.evaluate(async () => {
    const { readNumber } = await import("/format.js");
    return Object.fromEntries(["45 000", "45000", "45,000.5", "45.000,5", "1,9", "0,250", "1,000,000", "45,000", "1,5e3"]
      .map((t) => [t, readNumber(t)]));
  });
  const want = { "45 000": 45000, "45000": 45000, "45,000.5": 45000.5, "45.000,5": 45000.5, "1,9": 1.9, "0,250": 0.25,
                 "1,000,000": 1e6, "1,5e3": 1500 };
  for (const [t, v] of Object.entries(want)) expect(read[t].value === v, `"${t}" read as ${JSON.stringify(read[t])}, not ${v}`);
  expect(read["45,000"].question && /45000/.test(read["45,000"].question) && /45\.000/.test(read["45,000"].question),
         `"45,000": ${JSON.stringify(read["45,000"])}`);
  // In the form: refused with the question, and nothing sent.
  const posts = [];
  const onRequest = (r) => { if (r.method() === "POST") posts.push(JSON.parse(r.postData())); };
  page.on("request", onRequest);
  await page.fill("#si-m1", "45,000");
  await page.click("#compute");
  const msg = await page.waitForSelector("#si-m1-error");
  page.off("request", onRequest);
  expect(/45000/.test(await msg.textContent()) && /45\.000/.test(await msg.textContent()), await msg.textContent());
  expect(!posts.some((b) => b.physical && b.physical.m1 === 45), "45 kg was sent");
  await axeClean(page, "an ambiguous mass");
  for (const typed of ["45 000", "45000"]) {
    await page.fill("#si-m1", typed);
    const body = await sentBody(page, "response", () => page.click("#compute"));
    expect(body.physical.m1 === 45000, `"${typed}" sent as m1 = ${body.physical.m1}`);
    await idle(page);
  }
  // Far outside practice: a note beside the field, and the computation still runs.
  expect(await page.$("#si-ratio-note") === null, "a note on a 5 % mass ratio");
  await page.fill("#si-ratio", "60");
  const note = await page.waitForSelector("#si-ratio-note");
  expect(/50 %/.test(await note.textContent()), await note.textContent());
  const body = await sentBody(page, "response", () => page.click("#compute"));
  expect(close(body.physical.m2, 0.6 * 45000, 1e-9), `m2 sent ${body.physical.m2}`);
  await idle(page);
  await page.fill("#si-m1", "10000");
  await page.fill("#si-ratio", "5");
  await redraw(page, "response", () => page.click("#compute"));
});

await check("issue 23 item 6: a run's progress and Cancel stay in view wherever the page is scrolled; the status says what ran and what was cancelled", async () => {
  await page.route("**/design", () => {}); // never answered
  try {
    await page.click("#run-design");
    await page.waitForSelector("#cancel-design:not([hidden])");
    expect(/^Design running: /.test(await text(page, "#status")), await text(page, "#status"));
    for (const y of [0, 100000]) {
      await page.evaluate((top) => { window.scrollTo(0, top); document.querySelector("aside").scrollTop = top; }, y);
      for (const id of ["design-progress-bar", "cancel-design"]) {
        const inView = await page.$eval(`#${id}`, (el) => { const b = el.getBoundingClientRect();
          return b.top >= 0 && b.bottom <= innerHeight && b.left >= 0 && b.right <= innerWidth; });
        expect(inView, `#${id} out of view at scroll ${y}`);
      }
    }
  } finally {
    await page.click("#cancel-design");
    await page.unroute("**/design");
  }
  await page.waitForFunction(() => /^Design cancelled/.test(document.getElementById("status").textContent));
  await idle(page);
  // SI: the best peak so far in metres, x_s = N/k1 of the contract times the stream's best peak.
  await page.route("**/design", async (route) => {
    const answer = await api("design", JSON.parse(route.request().postData()));
    const ev = (name, data) => `event: ${name}\ndata: ${JSON.stringify(data)}\n\n`;
    await route.fulfill({ status: 200, contentType: "text/event-stream",
                          body: ev("progress", { fraction: 0.5, best_peak: 7 }) + ev("result", answer) });
  });
  await redraw(page, "designs", () => page.click("#run-design"));
  await page.unroute("**/design");
  // (in x_s until the server's reading of the system, asked beside the run, has come)
  await page.waitForFunction(() => / [µm]?m$/.test(document.getElementById("design-progress-text").textContent));
  const progress = await text(page, "#design-progress-text");
  expect(close(siValue(progress, "m"), 7 * phys.normal_force / phys.k1, 1e-4), `"${progress}" vs ${7 * phys.normal_force / phys.k1} m`);
  expect(/^Design done \(SI\): equal resonance/.test(await text(page, "#status")), await text(page, "#status"));
});

await check("issue 23 items 2, 3: the machine foundation's inverse table shows its deciding columns unscrolled at 1440, 768 and 375 px, and no \"yes\" design is drawn above its target", async () => {
  const api3 = {};
  for (const [name, criterion] of [["equal resonance", "equal-resonance"], ["min-max", "minmax"], ["exact min-max", "exact-minmax"]])
    api3[name] = await api("inverse-design", { physical: foundation, criterion, ...(criterion === "equal-resonance" ? {} : { xi2: 0 }) });
  for (const width of [1440, 768, 375]) {
    const p = await newPage(width, 900);
    await open(p, FOUNDATION_URL);
    await redraw(p, "designs", () => p.click("#run-inverse"));
    const outside = await p.$eval("#card-designs .table-wrap", (wrap) => {
      wrap.scrollLeft = 0;
      const right = wrap.getBoundingClientRect().right;
      return [...wrap.querySelectorAll("thead th")].slice(0, 4).filter((th) => th.getBoundingClientRect().right > right + 0.5)
        .map((th) => th.textContent);
    });
    expect(outside.length === 0, `${width} px: off the right edge: ${outside.join(", ")}`);
    const heads = await p.$$eval("#design-table thead th", (ths) => ths.slice(0, 4).map((t) => t.textContent));
    expect(heads.join("|") === "design|actions|meets target (exact)|target x1", `${width} px: ${heads.join("|")}`);
    const table = await named(p, "#design-table");
    for (const [name, d] of Object.entries(api3)) {
      const row = table.find((r) => r.design === name);
      const pct = `${Math.abs(d.target_margin * 100).toFixed(2)} %`;
      const verdict = d.meets_target ? `yes: meets 500 µm in the exact motion with ${pct} margin`
                                     : `NO: exceeds 500 µm in the exact motion by ${pct}`;
      expect(row["meets target (exact)"].startsWith(verdict), `${name}: "${row["meets target (exact)"]}", API ${d.meets_target} ${d.target_margin}`);
      expect(close(siValue(row["peak x1, exact"], "m"), d.peak_exact.x1, 1e-4) && close(siValue(row.k2, "N/m"), d.k2, 1e-4) &&
             close(siValue(row["slip force μN"], "N"), d.mu * foundation.normal_force, 1e-4),
             `${name}: ${JSON.stringify(row)} vs API x1 ${d.peak_exact.x1}, k2 ${d.k2}, μN ${d.mu * foundation.normal_force}`);
      expect(/^largest stroke/.test(Object.keys(row).find((k) => k.startsWith("largest stroke"))), "no stroke column");
    }
    if (width === 1440) {
      const plotted = await p.evaluate(() => {
        const u = window.ftmdPlots.designs;
        return u.series.map((s, j) => [s.label, j ? Array.from(u.data[j]) : null]);
      });
      const target = plotted.find(([l]) => l === "target")[1][0];
      expect(target === foundation.max_displacement, `target line at ${target}`);
      for (const row of table.filter((r) => /^yes/.test(r["meets target (exact)"]))) {
        const curve = plotted.find(([l]) => l === `${row.design} (exact)`);
        expect(curve, `${row.design}: no exact curve (${plotted.map(([l]) => l).join(", ")})`);
        const top = Math.max(...curve[1].filter((y) => y != null));
        expect(top <= target * (1 + 1e-4), `${row.design}, a "yes" design, drawn up to ${top} m above its ${target} m target`);
        const mark = plotted.find(([l]) => l === `${row.design}: exact peak`);
        const d = api3[row.design];
        if (d) expect(mark && mark[1].some((y) => y === d.peak_exact.x1), `${row.design}: the exact peak ${d.peak_exact.x1} m is not marked`);
      }
    }
    await axeClean(p, `machine foundation at ${width} px`);
    await noOverflow(p, `machine foundation at ${width} px`);
    await (await p.$("#card-designs")).screenshot({ path: `${shots}/inverse-foundation-${width}.png` });
    await p.context().close();
  }
});

await check("issue 23 items 3, 4: a robust design states its worst case over the user's range (table, pins, Robustness card); pins come back from the link and from local storage", async () => {
  const p = await newPage(1440, 900);
  await open(p, "?units=si");
  await p.check("#des-robust");
  await p.fill("#des-range-from", "50");
  await p.fill("#des-range-to", "150");
  for (const id of ["des-c-er", "des-c-ex", "des-c-hy"]) await p.uncheck(`#${id}`);
  const body = await sentBody(p, "design", () => p.click("#run-design"));
  await p.waitForFunction(() => /^Optimum/.test(document.querySelector("#design-table caption").textContent));
  await idle(p);
  const d = await api("design", body);
  const xs = phys.normal_force / phys.k1;   // x_s = N/k1 (docs/api.md)
  const worstX1 = d.robustness.worst.amplification * d.robustness.worst.fe * xs, worstF = d.robustness.worst.fe * phys.normal_force;
  const row = (await named(p, "#design-table")).find((r) => r.design === "min-max");
  expect(close(siValue(row["worst x1 over the force range (exact)"], "m"), worstX1, 1e-4) &&
         close(siValue(row["worst at force F0"], "N"), worstF, 1e-4), `${JSON.stringify(row)} vs worst ${worstX1} m at ${worstF} N`);
  const collapses = /collapses to the viscous absorber/.test(row.verdict);
  expect(collapses === (d.mu === 0) && /viscous absorber/.test(row.verdict), `verdict "${row.verdict}" for μ = ${d.mu}`);
  // Applied: the Robustness card studies the user's 50–150 % (a spread of 1/0.5 = 2 each way).
  const study = await sentBody(p, "robustness", () => p.click("#design-table tbody tr:first-child button.apply"));
  await idle(p);
  expect(study.force_spread === 2, `force_spread ${study.force_spread}`);
  await p.waitForFunction(() => /force range/.test(document.getElementById("robust-readout").textContent));
  const readout = await text(p, "#robust-readout");
  expect(readout.includes("2.5 kN–7.5 kN"), readout);
  await redraw(p, "compare", () => p.click("#design-table tbody tr:first-child button.pin"));
  await redraw(p, "compare", () => p.click("#design-table tbody tr:last-child button.pin"));
  const pinned = await named(p, "#compare-table");
  const mmPin = pinned.find((r) => r.design === "min-max");
  expect(close(siValue(mmPin["worst over its force range (exact)"], "m"), worstX1, 1e-4) && mmPin.k2 === row.k2 && mmPin.c2 === row.c2,
         `${JSON.stringify(mmPin)} vs worst ${worstX1} m, k2 ${row.k2}, c2 ${row.c2}`);
  // The link, then local storage, restore the pins.
  const link = new URL(p.url()).search;
  expect(/pins=/.test(link), link);
  const again = await newPage(1440, 900);
  await open(again, link);
  await again.waitForFunction(() => document.querySelectorAll("#compare-table tbody tr").length === 2);
  await idle(again);
  const restored = await named(again, "#compare-table");
  await again.context().close();
  expect(JSON.stringify(restored) === JSON.stringify(pinned), `from the link: ${JSON.stringify(restored)} vs ${JSON.stringify(pinned)}`);
  await open(p, "?units=si");
  await p.waitForFunction(() => document.querySelectorAll("#compare-table tbody tr").length === 2);
  await idle(p);
  expect(JSON.stringify(await named(p, "#compare-table")) === JSON.stringify(pinned), "not restored from local storage");
  await axeClean(p, "pins restored");
  await p.context().close();
});

await check("issue 23 item 5: the printed report: project fields from the link, the recommendation, the peak acceleration, every plot's legend, the report on page 1", async () => {
  const p = await newPage(1440, 900);
  const who = { "rep-project": "Press hall B foundation", "rep-client": "Acme Presses", "rep-engineer": "J. Doe", "rep-date": "2026-12-19" };
  await open(p, FOUNDATION_URL + "&" + new URLSearchParams(who));
  await redraw(p, "designs", () => p.click("#run-inverse"));
  const chosen = (await named(p, "#design-table")).find((r) => r.design === "exact min-max");
  const applied = await sentBody(p, "response",
    () => redraw(p, "sim", () => p.click("#design-table tbody tr:nth-child(3) button.apply")));
  await idle(p);
  await redraw(p, "compare", () => p.click("#design-table tbody tr:nth-child(3) button.pin"));
  await redraw(p, "compare", () => p.click("#design-table tbody tr:last-child button.pin"));
  await p.evaluate(() => { window.print = () => { document.body.dataset.printed = "yes"; }; });
  await p.click("#print-report");
  await p.waitForSelector("body[data-printed=yes]");
  const body = await text(p, "#report-body");
  for (const v of Object.values(who)) expect(body.includes(v), `no "${v}" in the report`);
  expect(body.includes(`Recommended: the exact min-max design. meets target (exact): ${chosen["meets target (exact)"]}`), body.slice(0, 400));
  expect(body.includes("Against the viscous baseline"), "no comparison with the viscous baseline");
  // The peak acceleration: the server's, on the response the page shows (its own request).
  const shown = await api("response", applied);
  const peakAcc = Math.max(...shown.acceleration_m_s2);
  const said = /Peak acceleration of the primary on the response shown: (\S+ \S+)/.exec(body);
  expect(said && close(siValue(said[1], "m/s²"), peakAcc, 5e-3), `${said && said[1]} vs ${peakAcc} m/s²`);
  expect(await p.$eval("#report-body tr.chosen th", (th) => th.textContent) === "exact min-max (recommended)", "the chosen row is not marked");
  await p.emulateMedia({ media: "print" });
  await p.waitForFunction(() => Object.values(window.ftmdPlots).every((u) => u.width === 680));
  const legends = await p.$$eval(".plot .u-legend", (ls) => ls.filter((l) => getComputedStyle(l).display === "none").length);
  expect(legends === 0, `${legends} legends hidden in print`);
  // The report starts the first page: nothing printed above it.
  const top = await p.$eval("#report", (el) => el.getBoundingClientRect().top + scrollY);
  expect(top < 20, `the report starts ${top} px down the first page`);
  const pdf = await p.pdf({ format: "A4", printBackground: true });
  writeFileSync(`${shots}/report-foundation.pdf`, pdf);
  expect(pdf.subarray(0, 4).toString() === "%PDF", "not a PDF");
  // Its pages as printed (poppler's pdftotext and pdftoppm): none blank, the report on page 1.
  const pdfPath = `${shots}/report-foundation.pdf`;
  const pages = Number(/Pages:\s+(\d+)/.exec(execFileSync("pdfinfo", [pdfPath]).toString())[1]);
  const texts = Array.from({ length: pages }, (_, i) =>
    execFileSync("pdftotext", ["-f", String(i + 1), "-l", String(i + 1), "-layout", pdfPath, "-"]).toString());
  const blank = texts.map((t, i) => (t.trim().length < 40 ? i + 1 : 0)).filter(Boolean);
  expect(pages >= 2 && blank.length === 0, `${pages} pages, blank: ${blank.join(", ")}`);
  expect(/FTMD design report/.test(texts[0]) && /Recommended: the exact min-max design/.test(texts[0]), texts[0].slice(0, 300));
  execFileSync("pdftoppm", ["-png", "-r", "80", pdfPath, `${shots}/report-foundation-page`]);
  await p.emulateMedia({ media: "screen" });
  await p.context().close();
});

// ---- issue 23, the remaining items: the footbridge of the issue --------

// A 45 t footbridge deck at 1.9 Hz, 1 % damping, 1 kN, with a 2 % absorber.
const FOOTBRIDGE = { m1: 45000, f1: 1.9, zeta1: 1, force: 1000, ratio: 2, f2: 1.85, zeta2: 1, slip: 200 };
const FOOTBRIDGE_URL = "?units=si&si-m1=45000&si-f1=1.9&si-force=1000&si-ratio=2&si-m2=900&si-f2=1.85&si-slip=200&si-from=1.4&si-to=2.4";
const fieldErrors = (p) => p.$$eval(".field-error", (els) => els.map((e) => [e.id, e.textContent]));
// Every POST body to ENDPOINT the page sends while it is recorded.
function recordPosts(p, endpoint) {
  const bodies = [];
  const on = (r) => { if (r.method() === "POST" && r.url().endsWith("/" + endpoint)) bodies.push(JSON.parse(r.postData())); };
  p.on("request", on);
  return { bodies, stop: () => p.off("request", on) };
}

await check("issue 23 item 5: each refusal once, at the input typed, in its unit; a target above the deck's own peak says no absorber is needed", async () => {
  const p = await newPage(1440, 900);
  await open(p, FOOTBRIDGE_URL);
  // [input, typed, the input the API's pointer names, what the message must say]: the
  // ranges are the contract's (docs/api.md: ξ1 in [0, 1), μ in [0, 1e6], ω in [1e-3, 1e3])
  // read through the page's own translation (ζ1 = 100 ξ1 %, μN = μ N with N = F0 = 1 kN, f = ω f1).
  const cases = [
    ["si-force", "0", "/physical/mu", /^F0 must be a force above 0 N .*not 0 N$/],
    ["si-force", "-5", "/physical/mu", /^F0 must be a force above 0 N .*not -5 N$/],
    ["si-zeta1", "150", "/physical/c1", /^ζ1 must be in \[0 %, 100 %\), not 150 %$/],
    ["si-slip", "-100", "/physical/mu", /^the slip force μN must be in \[0 N, 1 GN\], not -100 N$/],
    ["si-f1", "1e6", "/frequency_hz/from", /^f from must be in \[1 kHz, 1 GHz\] for this structure \(its natural frequency f1 = 1 MHz sets the range: check f1\), not 1.4 Hz$/],
  ];
  const marked = { "si-f1": "si-from" };
  for (const [id, typed, pointer, want] of cases) {
    const old = await p.inputValue(`#${id}`);
    await p.fill(`#${id}`, typed);
    const body = await sentBody(p, "response", () => p.click("#compute"));
    await idle(p);
    const refusal = await api("response", body);
    expect(refusal.field === pointer, `${id} = ${typed}: the API blames ${refusal.field}, not ${pointer}`);
    const errs = await fieldErrors(p);
    const at = marked[id] || id;
    expect(errs.length === 1 && errs[0][0] === `${at}-error` && want.test(errs[0][1]),
           `${id} = ${typed}: ${JSON.stringify(errs)}`);
    expect(!/\b(mu|c1|k1|normal_force|N s\/m|N\/m)\b/.test(errs[0][1]), `API terms in "${errs[0][1]}"`);
    if (id === "si-zeta1") {
      await axeClean(p, "a damping ratio refused");
      await p.locator("#si").screenshot({ path: `${shots}/refusal-zeta1.png` });
    }
    await p.fill(`#${id}`, old);
    // Edited, the input loses the refusal of its old value at once.
    if (at === id) expect(await p.$(`#${id}-error`) === null && await p.getAttribute(`#${id}`, "aria-invalid") === null,
                          `${id}: the refusal of ${typed} stays after the edit`);
  }
  await redraw(p, "response", () => p.click("#compute"));
  // A 100 mm target on a deck that peaks at a few mm: no absorber is needed, said once.
  await p.fill("#inv-max", "100");
  const body = await sentBody(p, "inverse-design", () => p.click("#run-inverse"));
  await p.waitForSelector("#inv-max-error");
  await idle(p);
  const refusal = await api("inverse-design", body);
  expect(refusal.type === "/problems/no-solution" && /^no absorber is needed/.test(refusal.detail), refusal.detail);
  const errs = await fieldErrors(p);
  const t = errs.length === 1 && errs[0][0] === "inv-max-error" ? errs[0][1] : JSON.stringify(errs);
  expect(/^equal resonance, min-max, exact min-max: no absorber is needed: /.test(t) && t.split("no absorber").length === 2 &&
         !/allow a larger amplitude/.test(t), t);
  // The deck's own peak: the server's y1_uncontrolled_peak times x_s = N/k1 (docs/api.md).
  const { m1, k1, c1, normal_force, force } = body.physical;
  const d = await api("design", { physical: { m1, k1, c1, normal_force, force, m2: 900 } });
  expect(close(siValue(t, "m"), d.y1_uncontrolled_peak * normal_force / k1, 1e-4), `"${t}" vs ${d.y1_uncontrolled_peak * normal_force / k1} m`);
  await axeClean(p, "no absorber is needed");
  await p.context().close();
});

await check("issue 23 items 6, 8, 2: the footbridge's CSVs (exact check, acceleration, each design's absorber, the time history), keyboard Apply with focus and announcement, stroke both ways", async () => {
  const p = await newPage(1440, 900);
  await open(p, FOOTBRIDGE_URL + "&accel=1&des-c-ex=0&des-c-hy=0");
  const body = await sentBody(p, "response", () => p.click("#compute"));
  await idle(p);
  await p.click("#exact-check");
  await p.waitForFunction(() => /^Exact check \(/.test(document.getElementById("exact-readout").textContent));
  const eq = await api("response", body);
  const csv = parseCsv((await downloadText(p, () => p.click("#csv"))).body.toString());
  const idx = csv.cols.x1_exact.map((c, i) => (c === "" ? -1 : i)).filter((i) => i >= 0);
  expect(idx.length > 40 && idx.includes(0) && idx.includes(eq.x1.length - 1), `${idx.length} exact points`);
  const ex = await api("response", { physical: body.physical, frequency_hz: idx.map((i) => eq.frequency_hz[i]), method: "time-domain" });
  idx.forEach((i, j) => expect(Number(csv.cols.x1_exact[i]) === ex.x1[j] && Number(csv.cols.stroke_exact[i]) === ex.stroke_m[j],
                               `point ${i}: ${csv.cols.x1_exact[i]} ${csv.cols.stroke_exact[i]} vs API ${ex.x1[j]} ${ex.stroke_m[j]}`));
  // The acceleration is the server's (the page asks with an explicit load).
  expect(Array.isArray(eq.acceleration_m_s2), "no acceleration_m_s2 in the answer to the page's request");
  eq.acceleration_m_s2.forEach((x, i) =>
    expect(close(Number(csv.cols.acceleration_1[i]), x, 1e-12), `acceleration[${i}] ${csv.cols.acceleration_1[i]} vs ${x}`));
  expect(csv.head.every((h) => h === "regime" || / \((Hz|m|N|-|m\/s²)\)$/.test(h)), csv.head.join(","));
  // The exact check compares the stroke too, at the points it checked.
  const readout = await text(p, "#exact-readout");
  const strokes = /largest stroke (\S+ \S*m) exact against (\S+ \S*m) equivalent/.exec(readout);
  expect(strokes && close(siValue(strokes[1], "m"), Math.max(...ex.stroke_m), 1e-4) &&
         close(siValue(strokes[2], "m"), Math.max(...idx.map((i) => eq.stroke_m[i])), 1e-4), readout);

  // The designs: stroke equivalent and exact, as the API's responses of each design.
  const runs = recordPosts(p, "design");
  await redraw(p, "designs", () => p.click("#run-design"));
  runs.stop();
  const table = await named(p, "#design-table");
  const answers = {}, exactStroke = {};
  for (const b of runs.bodies) answers[b.criterion === "minmax" ? "min-max" : "equal resonance"] = await api("design", b);
  for (const [name, d] of Object.entries(answers)) {
    const row = table.find((r) => r.design === name);
    const system = { ...body.physical, k2: d.k2, c2: d.c2, mu: d.mu };
    const [e, x] = await Promise.all(["equivalent", "time-domain"].map((method) =>
      api("response", { physical: system, frequency_hz: body.frequency_hz, method })));
    expect(close(siValue(row["largest stroke (equivalent)"], "m"), Math.max(...e.stroke_m), 1e-4) &&
           close(siValue(row["largest stroke (exact)"], "m"), Math.max(...x.stroke_m), 1e-4),
           `${name}: ${row["largest stroke (equivalent)"]} / ${row["largest stroke (exact)"]} vs API ${Math.max(...e.stroke_m)} / ${Math.max(...x.stroke_m)}`);
    exactStroke[name] = Math.max(...x.stroke_m);
  }
  // Its CSV: the structure alone in the comments, each design's absorber in its row,
  // every column with its unit, numbers in their shortest round-trip form without float noise.
  const dcsv = parseCsv((await downloadText(p, () => p.click("#designs-csv"))).body.toString());
  expect(dcsv.comments.some((c) => /^# structure: m1=45000 kg/.test(c)) && !dcsv.comments.some((c) => /k2=|mu=/.test(c)),
         dcsv.comments.join(" / "));
  expect(dcsv.head.every((h) => /^(design|verdict)$/.test(h) || / \(.+\)$/.test(h)), dcsv.head.join(","));
  const mm = dcsv.cols.design.indexOf("min-max");
  expect(Number(dcsv.cols.k2[mm]) === answers["min-max"].k2 && Number(dcsv.cols.c2[mm]) === answers["min-max"].c2,
         `k2 ${dcsv.cols.k2[mm]}, c2 ${dcsv.cols.c2[mm]} vs API ${answers["min-max"].k2}, ${answers["min-max"].c2}`);
  for (const [h, cells] of Object.entries(dcsv.cols))
    for (const c of cells.filter((c) => /^-?[0-9]/.test(c)))
      expect(String(Number(c)) === c && Number(Number(c).toPrecision(15)) === Number(c), `${h}: "${c}"`);

  // Keyboard Apply: focus moves to the response, which is announced; the status says so.
  await p.focus("#design-table tbody tr:nth-child(2) button.apply");
  await p.keyboard.press("Enter");
  await p.waitForFunction(() => /^Applied the min-max design\./.test(document.getElementById("announce").textContent));
  await idle(p);
  expect(await p.evaluate(() => document.activeElement.id) === "h-response", "focus is not on the response");
  expect((await text(p, "#announce")).endsWith(await text(p, "#peak")), await text(p, "#announce"));
  expect(/^Applied the min-max design\. Response: 401 points/.test(await text(p, "#status")), await text(p, "#status"));
  await axeClean(p, "applied by keyboard");
  // Pinned: its exact stroke in the table, the pin's own parameters in the pinned CSV.
  await redraw(p, "compare", () => p.click("#design-table tbody tr:nth-child(2) button.pin"));
  const pinRow = (await named(p, "#compare-table")).find((r) => r.design === "min-max");
  expect(close(siValue(pinRow["largest stroke (exact)"], "m"), exactStroke["min-max"], 1e-4),
         `pinned exact stroke ${pinRow["largest stroke (exact)"]} vs API ${exactStroke["min-max"]} m`);
  const pcsv = parseCsv((await downloadText(p, () => p.click("#compare-csv"))).body.toString());
  const line = pcsv.comments.find((c) => c.startsWith("# min-max: "));
  expect(line && line.includes(`k2=${answers["min-max"].k2}`) && line.includes(`m1=${body.physical.m1}`), pcsv.comments.join(" / "));
  // The time history: the API's /simulate answer, column by column.
  const simBody = await sentBody(p, "simulate", () => p.click("#simulate"));
  await idle(p);
  const sim = await api("simulate", simBody);
  const scsv = parseCsv((await downloadText(p, () => p.click("#sim-csv"))).body.toString());
  for (const k of ["time_s", "x1", "x2", "friction_force_n"])
    sim[k].forEach((v, i) => expect(Number(scsv.cols[k][i]) === v, `${k}[${i}] = ${scsv.cols[k][i]}, API ${v}`));
  expect(scsv.cols.regime.join() === sim.regime.join() && scsv.cols.acceleration_1.length === sim.x1.length, "regime or acceleration");
  expect(close(Number(scsv.cols["stroke x2 − x1"][7]), sim.x2[7] - sim.x1[7], 1e-12), "stroke column");
  // An edit: the status names every card out of date, and only those.
  await p.fill("#si-m1", "46000");
  const stale = await p.$$eval(".card .stale:not([hidden])", (els) => els.map((e) => e.closest(".card").querySelector("h2").textContent));
  const said = /Out of date \(the inputs changed\): (.*)\.$/.exec(await text(p, "#status"));
  expect(stale.length >= 3 && said && said[1] === stale.join(", "), `${await text(p, "#status")} vs ${stale}`);
  await p.context().close();
});

await check("issue 23 item 8: the best peak so far never rises across the criteria, in metres", async () => {
  const p = await newPage(1440, 900);
  await open(p, "?units=si&des-c-ex=0&des-c-hy=0");
  // Two streams: equal resonance reports 7, min-max 9 then 8 (x_s units).
  const bests = { "equal-resonance": [7], minmax: [9, 8] };
  await p.route("**/design", async (route) => {
    const req = JSON.parse(route.request().postData());
    const answer = await api("design", req);
    const ev = (name, data) => `event: ${name}\ndata: ${JSON.stringify(data)}\n\n`;
    await route.fulfill({ status: 200, contentType: "text/event-stream",
      body: bests[req.criterion].map((b, i) => ev("progress", { fraction: (i + 1) / 3, best_peak: b })).join("") + ev("result", answer) });
  });
  await p.evaluate(() => {
    window.progressTexts = [];
    const el = document.getElementById("design-progress-text");
    new MutationObserver(() => window.progressTexts.push(el.textContent)).observe(el, { childList: true, characterData: true, subtree: true });
  });
  await redraw(p, "designs", () => p.click("#run-design"));
  await p.unroute("**/design");
  await p.waitForFunction(() => / [µm]?m$/.test(document.getElementById("design-progress-text").textContent));
  const xs = phys.normal_force / phys.k1;
  const seen = (await p.evaluate(() => window.progressTexts)).filter((t) => / [µm]?m$/.test(t)).map((t) => siValue(t.split("so far")[1], "m"));
  expect(seen.length && seen.every((y, i) => i === 0 || y <= seen[i - 1] * (1 + 1e-9)), `best peaks ${seen}`);
  const last = await text(p, "#design-progress-text");
  expect(/best peak so far \(equal resonance\) /.test(last) && close(siValue(last.split("so far")[1], "m"), 7 * xs, 1e-4), last);
  await p.context().close();
});

await check("issue 23 item 2: the Robustness card studies the user's asymmetric 50–150 % range, both its ends", async () => {
  const p = await newPage(1440, 900);
  await open(p, FOOTBRIDGE_URL);
  await p.check("#des-robust");
  await p.fill("#des-range-from", "50");
  await p.fill("#des-range-to", "150");
  expect((await staleCards(p)).includes("card-robust"), "the Robustness card is not out of date");
  const studies = recordPosts(p, "robustness");
  await redraw(p, "robust", () => p.click("#card-robust .refresh"));
  studies.stop();
  const spreads = studies.bodies.map((b) => b.force_spread).sort();
  expect(spreads.join() === "1.5,2", `force_spread ${spreads}`);
  const answers = await Promise.all(studies.bodies.map((b) => api("robustness", b)));
  const inside = answers.flatMap((a) => a.force.force_n.map((f, i) => [f, a.force.amplification[i]]))
    .filter(([f]) => f >= 500 * (1 - 1e-9) && f <= 1500 * (1 + 1e-9));
  const [x, amp] = await p.evaluate(() => window.ftmdPlots.robust.data.slice(0, 2).map((a) => Array.from(a)));
  expect(close(x[0], 500, 1e-9) && close(x[x.length - 1], 1500, 1e-9), `levels ${x[0]} .. ${x[x.length - 1]} N`);
  const worst = Math.max(...inside.map(([, a]) => a));
  expect(Math.max(...amp) === worst, `plotted worst ${Math.max(...amp)} vs API ${worst}`);
  const readout = await text(p, "#robust-readout");
  expect(readout.includes("500 N–1.5 kN (50 %–150 % of F0)") && readout.includes(`worst (equivalent) is ${Number(worst.toPrecision(5))} at`), readout);
  await p.context().close();
});

await check("issue 23 item 9: no simulation on a double-click; the normalisation, ξ/ζ, a stuck absorber's stroke, single units in tables, forces in the limit friction plot", async () => {
  const p = await newPage(1440, 900);
  await open(p);
  expect(/x_s = N\/k1/.test(await text(p, "#nd")), "the normalisation is not stated");
  expect((await text(p, "label[for=des-c-hy]")).includes("ξ2"), "ξ2 in the nondimensional hybrid label");
  const box = await p.$eval("#plot-response .u-over", (el) => { const b = el.getBoundingClientRect(); return { x: b.x + b.width / 2, y: b.y + b.height / 2 }; });
  const sims = recordPosts(p, "simulate");
  await p.mouse.dblclick(box.x, box.y);
  await p.waitForSelector("#plot-response[data-pick=dropped]");
  expect(sims.bodies.length === 0, `a double-click simulated ${sims.bodies.length} times`);
  await redraw(p, "sim", () => p.mouse.click(box.x, box.y));
  sims.stop();
  expect(sims.bodies.length === 1, `${sims.bodies.length} simulations for one click`);
  // A friction so high that the absorber sticks at every frequency: no stroke, not "0 m".
  const stuck = await api("response", { system: { ...FIG2, mu: 1000 }, omega: RANGE });
  expect(Math.max(...stuck.stroke) === 0, `the API's stroke reaches ${Math.max(...stuck.stroke)}`);
  await p.fill("#nd-mu", "1000");
  await redraw(p, "response", () => p.click("#compute"));
  expect(/No stroke: the absorber sticks at every frequency/.test(await text(p, "#peak")), await text(p, "#peak"));
  await p.context().close();
  // SI: ζ, one unit per table cell, and forces in N in the limit friction plot.
  const q = await newPage(1440, 900);
  await open(q, "?units=si");
  expect((await text(q, "label[for=des-c-hy]")).includes("ζ2"), "ζ2 in the SI hybrid label");
  await q.click("button.as-table[data-plot=response]");
  const heads = await q.$$eval("#table-response thead th", (ths) => ths.map((t) => t.textContent));
  const cell = await q.$eval("#table-response tbody tr td:nth-child(2)", (td) => td.textContent);
  expect(/ [µm]?m$/.test(cell) && !heads.some((h) => /\((m|N|Hz)\)$/.test(h)), `${heads.join("|")} over "${cell}"`);
  const a = await api("response", { physical: phys, frequency_hz: designerRange });
  const [chosen, stick] = await q.evaluate(() => window.ftmdPlots.mulim.data.slice(1, 3).map((d) => Array.from(d)));
  const N = a.physical.normal_force;
  expect(close(chosen[0], a.system.mu * N, 1e-12) && close(chosen[0], DESIGNER.slip, 1e-9), `chosen ${chosen[0]} N`);
  a.mu_limit.forEach((m, i) => { if (stick[i] != null) expect(close(stick[i], m * N, 1e-12), `μlim N[${i}] ${stick[i]} vs ${m * N}`); });
  expect((await q.evaluate(() => window.ftmdPlots.mulim.series.map((s) => s.label).join("|"))).includes("slip force to stick"), "not in forces");
  // The acceleration in g: the API's acceleration_m_s2 over standard gravity, kept in the link.
  await redraw(q, "response", () => q.check("#accel"));
  await redraw(q, "response", () => q.selectOption("#accel-unit", "g"));
  const accel = await q.evaluate(() => { const u = window.ftmdPlots.response;
    const j = u.series.findIndex((s) => s.label === "primary acceleration"); return [u.series[j].unit, Array.from(u.data[j])]; });
  const G = 9.80665;
  expect(accel[0] === "g", `unit ${accel[0]}`);
  const la = await api("response", { physical: phys, frequency_hz: designerRange, load: { kind: "force" } });
  la.acceleration_m_s2.forEach((x, i) =>
    expect(close(accel[1][i], x / G, 1e-12), `acceleration[${i}] ${accel[1][i]} g vs ${x / G}`));
  const peakG = Math.max(...la.acceleration_m_s2) / G;
  expect(close(siValue(/Peak acceleration (.*)/.exec(await text(q, "#peak"))[1], "g"), peakG, 1e-4) && /accel-unit=g/.test(q.url()),
         `${await text(q, "#peak")} vs ${peakG} g; ${q.url()}`);
  await q.context().close();
});

await check("issue 23 item 9: on a phone the plots come right after the system's inputs, and no axis title overlaps its ticks", async () => {
  const p = await newPage(375, 800);
  await open(p, "?units=si&accel=1");
  const [plotTop, systemBottom, designTop] = await p.evaluate(() => [
    document.getElementById("plot-response").getBoundingClientRect().top,
    document.getElementById("system-form").getBoundingClientRect().bottom,
    document.getElementById("design-form").getBoundingClientRect().top]);
  expect(plotTop > systemBottom && plotTop < designTop, `plot at ${plotTop}, system form ends ${systemBottom}, design form at ${designTop}`);
  // Each vertical axis is wider than its widest tick label with its tick and gap.
  const tight = await p.evaluate(() => {
    const c = document.createElement("canvas").getContext("2d"), out = [];
    for (const [name, u] of Object.entries(window.ftmdPlots))
      u.axes.forEach((ax, i) => {
        if (i === 0 || !ax._values) return;
        c.font = ax.font[0];
        const widest = Math.max(...ax._values.map((v) => c.measureText(String(v || "")).width)) / devicePixelRatio;
        if (ax._size < ax.ticks.size + ax.gap + widest) out.push(`${name} axis ${i}: ${ax._size} < ${ax.ticks.size + ax.gap + widest}`);
      });
    return out;
  });
  expect(tight.length === 0, tight.join("; "));
  await p.locator("#card-response").screenshot({ path: `${shots}/phone-response-375.png` });
  await p.context().close();
});

// ---- item 1: no horizontal overflow, at three widths, after every action

for (const width of [375, 768, 1440]) {
  await check(`item 1: at ${width} px nothing widens the page after any action, and axe-core finds nothing`, async () => {
    const p = await newPage(width, 800);
    const step = async (what, action) => { await action(); await idle(p); await noOverflow(p, `${width} px, ${what}`); };
    await step("load", () => open(p, "?units=si"));
    await axeClean(p, `${width} px default`);
    await p.screenshot({ path: `${shots}/si-default-${width}.png` });
    await step("compute", () => redraw(p, "response", () => p.click("#compute")));
    await step("design", () => redraw(p, "designs", () => p.click("#run-design")));
    await step("apply", () => redraw(p, "sim", () => p.click("#design-table tbody tr:first-child button.apply")));
    await step("pin", () => redraw(p, "compare", () => p.click("#design-table tbody tr:nth-child(2) button.pin")));
    await step("pin current", () => redraw(p, "compare", () => p.click("#pin-current")));
    await step("exact check", async () => {
      await p.click("#exact-check");
      await p.waitForFunction(() => /^Exact check \(/.test(document.getElementById("exact-readout").textContent));
    });
    await step("table views", async () => { for (const b of await p.$$("button.as-table")) await b.click(); });
    await step("inverse design", async () => {
      await p.click("#run-inverse");
      await p.waitForFunction(() => /^Smallest/.test(document.querySelector("#design-table caption").textContent));
    });
    await step("edit (stale)", () => p.fill("#si-m1", "12000"));
    await step("units switch", () => redraw(p, "response", () => p.check("#units-nd")));
    await step("log axis", () => redraw(p, "response", () => p.check("#logy")));
    await axeClean(p, `${width} px after every action`);
    await p.screenshot({ path: `${shots}/after-actions-${width}.png`, fullPage: true });
    await p.context().close();
  });
}

await check("item 1: plots resize with their card", async () => {
  const p = await newPage(1440, 900);
  await open(p);
  const w1 = await p.evaluate(() => window.ftmdPlots.response.width);
  await p.setViewportSize({ width: 800, height: 900 });
  await p.waitForFunction(() => Math.abs(window.ftmdPlots.response.width -
    document.getElementById("plot-response").clientWidth) <= 1 && window.ftmdPlots.response.width < 800);
  const w2 = await p.evaluate(() => window.ftmdPlots.response.width);
  await p.context().close();
  expect(w2 < w1, `width ${w1} -> ${w2}`);
});

await check("every input has a label", async () => {
  const unlabelled = await page.$$eval("input, select", (els) =>
    els.filter((e) => !e.labels || e.labels.length === 0).map((e) => e.id || e.name));
  expect(unlabelled.length === 0, unlabelled.join(", "));
});

await check("no request leaves 127.0.0.1", async () => {
  const origin = new URL(base).origin;
  const away = requests.filter((u) => !u.startsWith(origin + "/") && !u.startsWith("blob:" + origin + "/") && !u.startsWith("data:"));
  expect(requests.length > 5, `only ${requests.length} requests recorded`);
  expect(away.length === 0, away.join(" "));
});

await check("no error in the page's console", async () => {
  expect(errors.length === 0, errors.join(" | "));
});

await browser.close();
console.log(`\n${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
