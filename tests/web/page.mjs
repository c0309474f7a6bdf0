// Browser tests of the design page (web/), in Debian's Chromium driven by
// playwright-core, against a running ftmd-server.  Every expected number
// comes from the server's API itself, asked directly over HTTP by this
// script (the page must plot and export what the API computes), or from the
// contract (docs/api.md: refusal pointers, SI conversions).
// Usage: node page.mjs BASE_URL SCREENSHOT_DIR.  Prints "ok - " / "not ok - "
// per check and "N passed, N failed"; exits 1 if any failed.
import { chromium } from "playwright-core";
import { readFileSync, writeFileSync } from "node:fs";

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

async function api(endpoint, body) {
  const res = await fetch(`${base}/${endpoint}`, {
    method: "POST", body: JSON.stringify(body), signal: AbortSignal.timeout(20000) });
  return res.json();
}

// The Fig. 2 example of the paper, the page's default view (web/index.html).
const FIG2 = { r: 0.1, omega_a: 1, xi1: 0.01, xi2: 0.01, mu: 0.2, fe: 1 };
const RANGE = { from: 0.5, to: 1.5, points: 401 };

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
  timeout: 30000,
});
const context = await browser.newContext({ viewport: { width: 1440, height: 900 }, acceptDownloads: true });
context.setDefaultTimeout(20000);
const requests = [], errors = [];
context.on("request", (r) => requests.push(r.url()));
const page = await context.newPage();
page.on("pageerror", (e) => errors.push(String(e)));
// A refusal (4xx) is logged by Chromium itself; the tests cause some on purpose.
page.on("console", (m) => { if (m.type() === "error" && !/status of 422/.test(m.text())) errors.push(m.text()); });

const ready = (p) => p.waitForSelector("body[data-ready=true]");
const version = (p, plot) => p.$eval(`#plot-${plot}`, (el) => Number(el.dataset.version || 0));
// Runs ACTION and waits until PLOT has been drawn again.
async function redraw(p, plot, action) {
  const before = await version(p, plot);
  await action();
  await p.waitForFunction(([id, v]) => Number(document.getElementById(id).dataset.version || 0) > v,
                          [`plot-${plot}`, before]);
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
async function downloadText(p, click) {
  const [dl] = await Promise.all([p.waitForEvent("download"), click()]);
  return { name: dl.suggestedFilename(), body: readFileSync(await dl.path()) };
}
function parseCsv(s) {
  const [head, ...rows] = s.trim().split("\n").map((l) => l.split(","));
  const cols = {};
  head.forEach((h, j) => { cols[h] = rows.map((r) => r[j]); });
  return cols;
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

await check("the vendored uPlot in web/ is the npm package pinned in package-lock.json", async () => {
  const lock = JSON.parse(readFileSync("package-lock.json", "utf8")).packages["node_modules/uplot"].version;
  const installed = JSON.parse(readFileSync("node_modules/uplot/package.json", "utf8")).version;
  expect(lock === installed, `lockfile ${lock}, node_modules ${installed}: run npm ci`);
  for (const f of ["uPlot.iife.min.js", "uPlot.min.css"])
    expect(readFileSync(`web/${f}`).equals(readFileSync(`node_modules/uplot/dist/${f}`)),
           `web/${f} differs from uplot ${lock}: run scripts/vendor-web`);
});

await page.goto(base + "/");
await check("the page loads and finishes its first computation", () => ready(page));
await page.screenshot({ path: `${shots}/default-1440.png` });

await check("the default view is the Fig. 2 system (ωa = 1, r = 0.1, ξ1 = ξ2 = 0.01, μ = 0.2)", async () => {
  for (const [k, v] of Object.entries(FIG2))
    expect(Number(await page.inputValue(`#nd-${k}`)) === v, `nd-${k} is ${await page.inputValue(`#nd-${k}`)}`);
});

await check("the default response plot is drawn, stick and slip in their own colours", async () => {
  const stick = await pixels(page, "response", STICK), slip = await pixels(page, "response", SLIP);
  expect(stick > 200 && slip > 50, `stick pixels ${stick}, slip pixels ${slip}`);
});

const fig2 = await api("response", { system: FIG2, omega: RANGE });
await check("the peak read-out is the API's peak", async () => {
  const t = await text(page, "#peak");
  expect(t.includes(String(Number(fig2.peak.y1.toPrecision(5)))), `"${t}" vs API peak ${fig2.peak.y1}`);
});

await check("μlim, time history plots are drawn", async () => {
  expect(await pixels(page, "mulim", STICK) > 200, "no μlim curve");
  expect(await pixels(page, "sim", STICK) + await pixels(page, "sim", SLIP) > 200, "no time history");
});

await check("hovering the response plot shows values in the legend", async () => {
  const box = await (await page.$("#plot-response .u-over")).boundingBox();
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2);
  const x = await page.$eval("#plot-response .u-legend .u-series:first-child .u-value", (e) => e.textContent);
  expect(Number.isFinite(Number(x)) && Number(x) > 0.5 && Number(x) < 1.5, `read-out "${x}"`);
});

await check("the CSV download holds the API's numbers of the plotted curves", async () => {
  const { name, body } = await downloadText(page, () => page.click("#csv"));
  expect(name.endsWith(".csv"), name);
  sameAsApi(parseCsv(body.toString()), fig2);
});

await check("a PNG of the response plot downloads", async () => {
  const { name, body } = await downloadText(page, () => page.click("button.png[data-plot=response]"));
  expect(name.endsWith(".png") && body.subarray(1, 4).toString() === "PNG" && body.length > 5000,
         `${name}, ${body.length} bytes`);
});

await check("changing μ and recomputing (Enter in the field) changes the curve to the API's", async () => {
  const before = await canvasData(page, "response");
  await page.fill("#nd-mu", "0.05");
  await redraw(page, "response", () => page.press("#nd-mu", "Enter"));
  expect(await canvasData(page, "response") !== before, "the plot did not change");
  const answer = await api("response", { system: { ...FIG2, mu: 0.05 }, omega: RANGE });
  const { body } = await downloadText(page, () => page.click("#csv"));
  sameAsApi(parseCsv(body.toString()), answer);
  expect(answer.peak.y1 !== fig2.peak.y1, "μ did not change the API's answer");
});

await check("the URL holds the parameters and reproduces the view", async () => {
  expect(page.url().includes("nd-mu=0.05"), page.url());
  const again = await context.newPage();
  await again.goto(page.url());
  await ready(again);
  expect(await again.inputValue("#nd-mu") === "0.05", "μ not restored");
  expect(await text(again, "#peak") === await text(page, "#peak"), "a different peak");
  await again.close();
});

await check("the logarithmic axis box redraws the amplitude plot and is kept in the URL", async () => {
  const before = await canvasData(page, "response");
  await redraw(page, "response", () => page.check("#logy"));
  expect(await canvasData(page, "response") !== before, "the plot did not change");
  expect(page.url().includes("log=1"), page.url());
  await redraw(page, "response", () => page.uncheck("#logy"));
});

await check("an invalid μ shows the API's refusal next to the μ field", async () => {
  await page.fill("#nd-mu", "-1");
  await page.click("#compute");
  const msg = await page.waitForSelector("#nd-mu-error");
  const refusal = await api("response", { system: { ...FIG2, mu: -1 }, omega: RANGE });
  expect(refusal.field === "/system/mu", `API field ${refusal.field}`);
  expect(await msg.textContent() === refusal.detail, `"${await msg.textContent()}" vs "${refusal.detail}"`);
  const sameField = await page.$eval("#nd-mu-error", (e) => e.closest(".field").contains(document.getElementById("nd-mu")));
  expect(sameField, "the message is not in μ's field");
  expect(await page.getAttribute("#nd-mu", "aria-invalid") === "true", "μ not marked invalid");
  await page.screenshot({ path: `${shots}/error-mu.png`, clip: { x: 0, y: 0, width: 420, height: 700 } });
  await page.fill("#nd-mu", "0.2");
  await redraw(page, "response", () => page.click("#compute"));
  expect(await page.$("#nd-mu-error") === null, "the message stays after a good value");
});

await check("an unreachable inverse-design target is shown next to its field", async () => {
  await page.fill("#inv-ya", "0.5");
  await page.click("#run-inverse");
  const msg = await page.waitForSelector("#inv-ya-error");
  const refusal = await api("inverse-design", { fe: 1, xi1: 0.01, ya: 0.5 });
  expect(refusal.field === "/ya", `API field ${refusal.field}`);
  expect((await msg.textContent()).includes(refusal.detail), await msg.textContent());
  await page.fill("#inv-ya", "5");
});

let er;
await check("a design runs: both criteria in the table, as the API computes them", async () => {
  await redraw(page, "designs", () => page.click("#run-design"));
  er = await api("design", { r: 0.1, fe: 1, xi1: 0.01, criterion: "equal-resonance" });
  const mm = await api("design", { r: 0.1, fe: 1, xi1: 0.01, criterion: "minmax", xi2: 0 });
  const rows = await page.$$eval("#design-table tbody tr", (trs) => trs.map((tr) =>
    [...tr.cells].map((c) => c.textContent)));
  expect(rows.length === 2, `${rows.length} rows`);
  const p5 = (v) => String(Number(v.toPrecision(5)));
  // columns: criterion, r, ωa, μ, ξ2, peak ω, peak |Y1|, without FTMD
  for (const [row, d] of [[rows[0], er], [rows[1], mm]]) {
    expect(row[2] === p5(d.omega_a) && row[3] === p5(d.mu) && row[6] === p5(d.peak.y1),
           `row ${row.join("|")} vs API ωa ${d.omega_a} μ ${d.mu} peak ${d.peak.y1}`);
  }
  const colours = (await pixels(page, "designs", STICK)) * (await pixels(page, "designs", SLIP));
  expect(colours > 0, "the overlay does not show both designs");
  await page.screenshot({ path: `${shots}/design-1440.png`, fullPage: true });
});

await check("applying the equal-resonance design loads it into the response plot", async () => {
  await redraw(page, "response", () => page.click("#design-table tbody tr:first-child button.apply"));
  expect(Number(await page.inputValue("#nd-omega_a")) === er.omega_a, "ωa not applied");
  expect(Number(await page.inputValue("#nd-mu")) === er.mu, "μ not applied");
  // The design's peak is the equivalent-damping peak over all ω; the
  // response refines its own peak: the same maximum when it lies in range.
  const t = await text(page, "#peak");
  const y = Number(/\|Y1\| = ([0-9.e+-]+)/.exec(t)[1]);
  expect(Math.abs(y / er.peak.y1 - 1) < 1e-3, `peak ${y} vs design's ${er.peak.y1}`);
});

await check("the URL of a design view reproduces its table", async () => {
  expect(page.url().includes("table=design"), page.url());
  const again = await context.newPage();
  await again.goto(page.url());
  await ready(again);
  const rows = await again.$$eval("#design-table tbody tr", (trs) => trs.length);
  await again.close();
  expect(rows === 2, `${rows} rows`);
});

await check("every plot downloads as a PNG", async () => {
  for (const plot of ["response", "mulim", "sim", "designs"]) {
    const { name, body } = await downloadText(page, () => page.click(`button.png[data-plot=${plot}]`));
    expect(name === `ftmd-${plot}.png` && body.subarray(1, 4).toString() === "PNG", `${plot}: ${name}`);
    writeFileSync(`${shots}/export-${plot}.png`, body);
  }
});

await check("an inverse design shows the achieved peak next to the target, as the API computes it", async () => {
  await page.fill("#inv-ya", "5");
  await redraw(page, "designs", () => page.click("#run-inverse"));
  const inv = await api("inverse-design", { fe: 1, xi1: 0.01, ya: 5, criterion: "equal-resonance" });
  const row = await page.$eval("#design-table tbody tr:first-child", (tr) => [...tr.cells].map((c) => c.textContent));
  const p5 = (v) => String(Number(v.toPrecision(5)));
  // columns: criterion, r, ωa, μ, ξ2, peak ω, achieved peak, target
  // A peak above the target is flagged (the paper's criterion aims at the stuck amplitude).
  const achieved = p5(inv.peak.y1) + (inv.peak.y1 > 5 ? " ▲" : "");
  expect(row[1] === p5(inv.r) && row[6] === achieved && row[7] === "5",
         `row ${row.join("|")} vs API r ${inv.r} peak ${inv.peak.y1}`);
  expect(await pixels(page, "designs", [0xc9, 0x2a, 0x2a]) > 100, "no target line");
  await page.$eval("#h-designs", (e) => e.scrollIntoView());
  await page.screenshot({ path: `${shots}/inverse-1440.png` });
});

// The system the page holds now (the applied design, as its inputs show it).
const shown = async () => Object.fromEntries(await Promise.all(
  Object.keys(FIG2).map(async (k) => [k, Number(await page.inputValue(`#nd-${k}`))])));

await check("clicking the response plot shows the time history at that frequency", async () => {
  const over = await page.$("#plot-response .u-over");
  await over.scrollIntoViewIfNeeded();
  const box = await over.boundingBox();
  await redraw(page, "sim", () => page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2));
  const at = Number(await page.inputValue("#sim-at"));
  // 3/4 across the axis 0.5..1.5, to a pixel.
  expect(Math.abs(at - 1.25) < 0.01, `simulated at ω = ${at}`);
  const sim = await api("simulate", { system: await shown(), omega: at });
  const t = await text(page, "#sim-readout");
  expect(t.includes(String(Number(sim.steady.y1.toPrecision(5)))), `"${t}" vs API ${sim.steady.y1}`);
});

await check("the time-domain method plots the API's exact response", async () => {
  await page.fill("#points", "61");
  await page.selectOption("#method", "time-domain");
  await redraw(page, "response", () => page.click("#compute"));
  const answer = await api("response", { system: await shown(),
                                         omega: { ...RANGE, points: 61 }, method: "time-domain" });
  const { body } = await downloadText(page, () => page.click("#csv"));
  sameAsApi(parseCsv(body.toString()), answer);
  expect((await text(page, "#status")).includes("time-domain"), await text(page, "#status"));
});

await check("keyboard only: a frequency typed in the time-history field and Enter simulates there", async () => {
  await page.focus("#sim-at");
  await page.keyboard.press("Control+A");
  await page.keyboard.type("0.7");
  await redraw(page, "sim", () => page.keyboard.press("Enter"));
  const sim = await api("simulate", { system: await shown(), omega: 0.7 });
  const t = await text(page, "#sim-readout");
  expect(t.includes(String(Number(sim.steady.y1.toPrecision(5)))), `"${t}" vs API ${sim.steady.y1}`);
});

await check("SI units: the same Fig. 2 system in Hz and metres", async () => {
  await page.goto(base + "/");
  await ready(page);
  await redraw(page, "response", () => page.check("#units-si"));
  const t = await text(page, "#peak");
  // SI defaults m1 = 2 kg, k1 = 800 N/m: ω1 = 20 rad/s, x_s = N/k1 = 10/800 m,
  // and k2, c1, c2, F0/N make the Fig. 2 system, so the peak is Fig. 2's.
  const f = fig2.peak.omega * 20 / (2 * Math.PI), x1 = fig2.peak.y1 * 10 / 800;
  const nums = [...t.matchAll(/= ([0-9.e+-]+)/g)].map((m) => Number(m[1]));
  expect(Math.abs(nums[0] / x1 - 1) < 1e-4 && Math.abs(nums[1] / f - 1) < 1e-4,
         `"${t}" vs x1 ${x1} m at ${f} Hz`);
  expect((await page.$eval("#plot-response", (e) => e.textContent)).includes("Hz"), "no Hz axis");
  expect(page.url().includes("units=si"), page.url());
  await page.screenshot({ path: `${shots}/si-1440.png` });
});

await check("SI units: the CSV holds the API's metres and hertz", async () => {
  const phys = { m1: 2, k1: 800, c1: 0.8, m2: 0.2, k2: 80, c2: 0.08, mu: 0.2, normal_force: 10, force: 10 };
  const answer = await api("response", { physical: phys, frequency_hz: { from: 1.6, to: 4.8, points: 401 } });
  const cols = parseCsv((await downloadText(page, () => page.click("#csv"))).body.toString());
  sameAsApi(cols, answer);
  for (const k of ["frequency_hz", "x1", "x2"])
    answer[k].forEach((v, i) => expect(Number(cols[k][i]) === v, `${k}[${i}] = ${cols[k][i]}, API ${v}`));
});

await check("SI units: a design applied sets k2, c2 and μ from the API's SI design", async () => {
  await redraw(page, "designs", () => page.click("#run-design"));
  const d = await api("design", { physical: { m1: 2, k1: 800, c1: 0.8, m2: 0.2, normal_force: 10, force: 10 },
                                  criterion: "equal-resonance" });
  await redraw(page, "response", () => page.click("#design-table tbody tr:first-child button.apply"));
  for (const [id, v] of [["#si-k2", d.k2], ["#si-c2", d.c2], ["#si-mu", d.mu]])
    expect(Number(await page.inputValue(id)) === v, `${id} = ${await page.inputValue(id)}, API ${v}`);
});

await check("SI units: an invalid mass shows its refusal next to m1", async () => {
  await page.fill("#si-m1", "0");
  await page.click("#compute");
  const msg = await page.waitForSelector("#si-m1-error");
  expect((await msg.textContent()).length > 0, "empty message");
  await page.fill("#si-m1", "2");
});

await check("readable at 375 px: nothing wider than the screen", async () => {
  const phone = await browser.newContext({ viewport: { width: 375, height: 812 }, deviceScaleFactor: 2 });
  phone.on("request", (r) => requests.push(r.url()));
  const p = await phone.newPage();
  await p.goto(base + "/");
  await ready(p);
  const w = await p.evaluate(() => document.documentElement.scrollWidth);
  await p.screenshot({ path: `${shots}/default-375.png`, fullPage: true });
  await p.screenshot({ path: `${shots}/default-375-top.png` });
  await p.$eval("#h-response", (e) => e.scrollIntoView());
  await p.screenshot({ path: `${shots}/default-375-response.png` });
  await phone.close();
  expect(w <= 375, `page is ${w} px wide`);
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
