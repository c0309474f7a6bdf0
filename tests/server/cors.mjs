// CORS in a real browser (Debian's Chromium through playwright-core): a page
// served from an origin the server lists (--cors-origin) can POST /design
// with a JSON body (a preflighted request) and read its answer, ETag and
// X-Request-Id; the same page served from an unlisted origin cannot (fetch
// rejects).  The two page origins are two loopback ports of this script's
// own HTTP servers; the expected answer is the CLI's.
// Usage: node tests/server/cors.mjs BUILD.  Prints "ok - " / "not ok - "
// lines; exits 1 on a failure.
import { spawn, execFileSync } from "node:child_process";
import { createServer } from "node:http";
import { once } from "node:events";
import { chromium } from "playwright-core";

const build = process.argv[2];
let failed = 0;
const check = (good, what, detail = "") => {
  if (!good) failed++;
  console.log(`${good ? "ok" : "not ok"} - ${what}${good || !detail ? "" : `: ${detail}`}`);
};

// A page server: every path answers an empty HTML page.
async function pageServer() {
  const s = createServer((req, res) => {
    res.writeHead(200, { "Content-Type": "text/html; charset=utf-8" });
    res.end("<!doctype html><title>page</title>");
  });
  s.listen(0, "127.0.0.1");
  await once(s, "listening");
  return { server: s, origin: `http://127.0.0.1:${s.address().port}` };
}

const listed = await pageServer(), unlisted = await pageServer();
const server = spawn(`${build}/ftmd-server`,
                     ["--port", "0", "--quiet", "--cors-origin", listed.origin],
                     { stdio: ["ignore", "pipe", "ignore"] });
let api = "";
for await (const chunk of server.stdout) {
  const m = /listening on (http:\/\/[0-9.]+:\d+)\//.exec(String(chunk));
  if (m) { api = m[1]; break; }
}
check(api !== "", "the server starts with --cors-origin " + listed.origin);

const request = '{"r":0.05,"fe":0.5,"xi1":0.01}';
const expected = execFileSync(`${build}/ftmd`, ["design"], { input: request }).toString();

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
  timeout: 30000,
});
// POST /design from a page at origin: what the page could read, or the error.
async function callFrom(origin) {
  const page = await browser.newPage();
  page.setDefaultTimeout(30000);
  await page.goto(origin + "/");
  const out = await page.evaluate(async ([url, body]) => {
    try {
      const r = await fetch(url + "/design", {
        method: "POST", body, headers: { "Content-Type": "application/json", "X-Request-Id": "page-1" },
      });
      return { status: r.status, text: await r.text(), etag: r.headers.get("ETag"),
               id: r.headers.get("X-Request-Id") };
    } catch (e) {
      return { error: String(e) };
    }
  }, [api, request]);
  await page.close();
  return out;
}
try {
  const a = await callFrom(listed.origin);
  check(a.status === 200 && a.text === expected,
        "a page from the listed origin POSTs /design and reads the CLI's answer",
        JSON.stringify(a).slice(0, 300));
  check(/^"[0-9a-f]+"$/.test(a.etag ?? ""), "  and reads its ETag (exposed)", String(a.etag));
  check(a.id === "page-1", "  and its X-Request-Id, the one it sent", String(a.id));
  const b = await callFrom(unlisted.origin);
  check(b.error !== undefined && /TypeError/.test(b.error),
        "a page from an unlisted origin cannot: fetch rejects", JSON.stringify(b).slice(0, 300));
} finally {
  await browser.close();
  server.kill("SIGTERM");
  listed.server.close();
  unlisted.server.close();
}
process.exit(failed ? 1 : 0);
