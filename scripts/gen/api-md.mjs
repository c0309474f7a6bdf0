// docs/api.md against api/openapi.json: the two descriptions of the same
// requests must agree.  For every endpoint: each request member of the
// OpenAPI schema has its row in api.md (the endpoint's table, or the shared
// `system` / `physical` tables), with the same default, the same required-ness
// and the same range; the SI member lists written in prose name the same
// members; every answer member is named in the endpoint's section.  Also the
// problem types, the limits, the body size and the version.
// Usage: node scripts/gen/api-md.mjs [--fix] (from anywhere).  Prints one
// "ok - " / "not ok - " line a check and "N passed, N failed"; exits 1 on a
// failure.  --fix first rewrites every member range of api.md's tables (and
// the limits table's rows derived from a range) that
// differs from the OpenAPI document's, and every member default (`make
// generated`), so that a range or a default changed in the code's one table
// reaches api.md too.
import { readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { resolver } from "./openapi-doc.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const FIX = process.argv.includes("--fix");
let md = readFileSync(join(root, "docs/api.md"), "utf8");
const doc = JSON.parse(readFileSync(join(root, "api/openapi.json"), "utf8"));
const header = readFileSync(join(root, "core/include/ftmd.h"), "utf8");

let passed = 0, failed = 0;
const check = (good, what, detail = "") => {
  if (good) passed++; else failed++;
  console.log(`${good ? "ok" : "not ok"} - ${what}${good || !detail ? "" : `: ${detail}`}`);
};

// ------------------------------------------------------------ api.md
// Sections by heading text ("response", "`system` — nondimensional", ...).
const sections = {};
{
  let name = "";
  for (const line of md.split("\n")) {
    const h = /^#{2,3} (.*)$/.exec(line);
    if (h) { name = h[1]; sections[name] = ""; continue; }
    if (name) sections[name] += line + "\n";
  }
}
const section = (prefix) => {
  const key = Object.keys(sections).find((k) => k === prefix || k.startsWith(prefix + " "));
  return key === undefined ? null : sections[key];
};
const cells = (line) => line.trim().replace(/^\||\|$/g, "").split(/(?<!\\)\|/).map((c) => c.trim());
// The first table of text whose header starts with firstColumn: one object a
// row, keyed by the header, plus names: the backticked names of the first cell.
const table = (text, firstColumn) => {
  const lines = (text ?? "").split("\n");
  const start = lines.findIndex((l) => l.startsWith(`| ${firstColumn} |`));
  if (start < 0) return [];
  const head = cells(lines[start]);
  const rows = [];
  for (const l of lines.slice(start + 2)) {
    if (!l.startsWith("|")) break;
    const c = cells(l), row = { line: l, names: [...c[0].matchAll(/`([^`]+)`/g)].map((m) => m[1]) };
    head.forEach((h, i) => { row[h] = c[i] ?? ""; });
    rows.push(row);
  }
  return rows;
};
// Every identifier written inside a code span of text.
const codeWords = (text) => new Set([...(text ?? "").matchAll(/`([^`]+)`/g)]
  .flatMap((m) => m[1].match(/[A-Za-z_][A-Za-z0-9_]*/g) ?? []));

// A documented range: "[a, b]", "(a, b]", "> 0", ">= 0" anywhere in a cell,
// as {lo, loOpen, hi, hiOpen, text} (null: unbounded; text: as written);
// undefined if none is given.
const docRange = (cell) => {
  const iv = /([[(])\s*(-?[0-9.]+(?:e[+-]?[0-9]+)?)\s*,\s*(-?[0-9.]+(?:e[+-]?[0-9]+)?)\s*([\])])/.exec(cell);
  if (iv) return { lo: +iv[2], loOpen: iv[1] === "(", hi: +iv[3], hiOpen: iv[4] === ")", text: iv[0] };
  const cmp = /(>=?)\s*(-?[0-9.]+(?:e[+-]?[0-9]+)?)/.exec(cell);
  if (cmp) return { lo: +cmp[2], loOpen: cmp[1] === ">", hi: null, hiOpen: false, text: cmp[0] };
  return undefined;
};
// A number as api.md writes it: 1e6, 1e-9, 2.5e20, 0.5, 1000.
const docNumber = (x) => {
  const a = Math.abs(x);
  if (x === 0 || (a >= 1e-3 && a < 1e4)) return String(x);
  return x.toExponential().replace("e+", "e").replace(/\.?0+e/, "e");
};
// A range as api.md writes it, in the written form when it still fits.
const docRangeText = (r) => r.hi === null && r.lo !== null
  ? `${r.loOpen ? ">" : ">="} ${docNumber(r.lo)}`
  : `${r.loOpen ? "(" : "["}${docNumber(r.lo)}, ${docNumber(r.hi)}${r.hiOpen ? ")" : "]"}`;
// --fix: api.md lines to rewrite, old line -> new line.
const fixes = new Map();
// The same from a JSON schema.  A maximum of 1e300 or more only spells
// "finite" (JSON numbers beyond a double are refused as not JSON anyway).
const schemaRange = (s) => {
  const r = { lo: null, loOpen: false, hi: null, hiOpen: false };
  if (s.minimum !== undefined) r.lo = s.minimum;
  if (s.exclusiveMinimum !== undefined) { r.lo = s.exclusiveMinimum; r.loOpen = true; }
  if (s.maximum !== undefined && s.maximum < 1e300) r.hi = s.maximum;
  if (s.exclusiveMaximum !== undefined) { r.hi = s.exclusiveMaximum; r.hiOpen = true; }
  return r;
};
// A default as api.md writes it: 0, `"equal-resonance"`.
const docDefault = (v) => typeof v === "string" ? `\`${JSON.stringify(v)}\`` : String(v);
const showRange = (r) => r.lo === null && r.hi === null ? "unbounded"
  : `${r.lo === null ? "(-inf" : (r.loOpen ? "(" : "[") + r.lo}, ${r.hi === null ? "inf)" : r.hi + (r.hiOpen ? ")" : "]")}`;
const sameRange = (a, b) => a.lo === b.lo && a.hi === b.hi &&
  (a.lo === null || a.loOpen === b.loOpen) && (a.hi === null || a.hiOpen === b.hiOpen);

// ---------------------------------------------------------- openapi
const { byRef, resolve } = resolver(doc);
const refName = (s) => (s.$ref ?? "").split("/").pop();

// --------------------------------------------------- request members
const sharedSystem = table(section("`system`"), "field");
const sharedPhysical = table(section("`physical`"), "field");
const frequencies = section("Frequencies") ?? "";

// Compares one member's schema with its api.md row.
const checkRow = (where, name, s, required, rows, endpoint) => {
  const row = rows.find((r) => r.names.includes(name));
  check(row !== undefined, `${where}: ${name} has a row in api.md`);
  if (!row) return;
  const def = row.default ?? "";
  if (s.default !== undefined) {
    let written;
    try { written = JSON.parse(def.replace(/`/g, "")); } catch { written = def; }
    if (FIX && written !== s.default)
      fixes.set(row.line, (fixes.get(row.line) ?? row.line).replace(`| ${def} |`, `| ${docDefault(s.default)} |`));
    check(FIX || written === s.default, `${where}: ${name} defaults to ${JSON.stringify(s.default)} in both`,
          `api.md says ${def}`);
  } else if (row.names.length === 1 && def) {
    // "required (optional in `limit-friction`)": required but where named.
    const optionalHere = new RegExp(`optional in \`${endpoint}\``).test(def);
    const says = /^required/.test(def) && !optionalHere;
    check(says === required, `${where}: ${name} is ${required ? "required" : "optional"} in both`,
          `api.md says ${def}`);
  }
  const written = docRange(row.range ?? row["range / notes"] ?? row.notes ?? "");
  // a number or a choice (xi2): the range is the number's
  const number = s.oneOf?.find((alt) => alt.type === "number") ?? s;
  if (written !== undefined && row.names[0] === name && number.type !== "string") {
    const schema = schemaRange(number);
    if (FIX && !sameRange(written, schema) && schema.lo !== null)
      fixes.set(row.line, (fixes.get(row.line) ?? row.line).replace(written.text, docRangeText(schema)));
    check(FIX || sameRange(written, schema), `${where}: ${name} has the same range`,
          `api.md ${showRange(written)}, openapi ${showRange(schema)}`);
  }
};

// The members of an SI object that api.md lists in prose, e.g.
// `{"physical": {m1, k1, c1 (default 0), m2, normal_force, force}, ...`.
const proseMembers = (text) => {
  const m = /\{"physical": \{([^}]*)\}/.exec(text.replace(/\n/g, " "));
  if (!m) return null;
  return Object.fromEntries(m[1].split(",").map((part) => {
    const [, name, def] = /\s*([a-z_0-9]+)(?:\s*\(default ([^)]*)\))?/.exec(part);
    return [name, def];
  }));
};

for (const [path, item] of Object.entries(doc.paths)) {
  if (!item.post?.requestBody.content["application/json"]) continue; // /batch: "Batches"
  const endpoint = path.slice(1);
  const text = section(endpoint);
  check(text !== null, `${endpoint}: api.md has a section "## ${endpoint}"`);
  if (text === null) continue;
  const rows = table(text, "field");
  const requestRef = item.post.requestBody.content["application/json"].schema;
  // Either one object (whose oneOf only says which members are required) or
  // alternatives with members of their own (nondimensional or SI designs).
  const request = resolve(requestRef);
  const alts = request.properties ? [request] : request.oneOf.map(resolve);
  for (const alt of alts) {
    for (const [name, raw] of Object.entries(alt.properties ?? {})) {
      const s = resolve(raw), req = (alt.required ?? []).includes(name);
      const ref = refName(raw);
      // System, SystemParameters, Physical, PhysicalParameters: the shared
      // tables; a design's own SI object (DesignPhysical): a list in prose.
      const sharedRef = /^(System|Physical)(Parameters)?$/.test(ref);
      if (name === "system" || name === "physical") {
        // A system: a row "`system` / `physical`" and the shared tables;
        // the SI object of a design: a list in prose.
        if (sharedRef)
          check(rows.some((r) => r.names.includes(name)), `${endpoint}: ${name} has a row in api.md`);
        const shared = name === "system" ? sharedSystem : sharedPhysical;
        if (sharedRef) {
          for (const [m, ms] of Object.entries(s.properties))
            checkRow(`${endpoint} ${name}`, m, resolve(ms), (s.required ?? []).includes(m), shared, endpoint);
        } else {
          const prose = proseMembers(text);
          check(prose !== null, `${endpoint}: api.md lists the members of ${name}`);
          if (!prose) continue;
          const want = Object.keys(s.properties).sort().join(", ");
          check(Object.keys(prose).sort().join(", ") === want,
                `${endpoint}: api.md names the members of ${name} (${want})`,
                `api.md: ${Object.keys(prose).sort().join(", ")}`);
          for (const [m, ms] of Object.entries(s.properties)) {
            if (ms.default === undefined || !(m in prose)) continue;
            check(prose[m] !== undefined && JSON.parse(prose[m]) === ms.default,
                  `${endpoint} ${name}: ${m} defaults to ${ms.default} in both`, `api.md: ${prose[m]}`);
          }
        }
      } else if (ref === "Frequencies") {
        check(rows.some((r) => r.names.includes(name)), `${endpoint}: ${name} has a row in api.md`);
      } else {
        checkRow(endpoint, name, s, req, rows, endpoint);
      }
    }
  }

  // Every member an answer may have is named in the endpoint's section.
  const words = codeWords(text);
  const answer = item.post.responses["200"].content["application/json"].schema;
  const seen = new Set();
  const walk = (raw, at) => {
    const ref = refName(raw);
    if (ref === "SystemParameters" || ref === "PhysicalParameters" || seen.has(raw)) return;
    seen.add(raw);
    const s = resolve(raw);
    if (s.items) walk(s.items, at);
    for (const [m, ms] of Object.entries(s.properties ?? {})) {
      check(words.has(m), `${endpoint} answer: ${at}${m} is named in api.md`);
      walk(ms, `${at}${m}.`);
    }
  };
  walk(answer, "");
}

// ----------------------------------------------------------- frequencies
{
  const freq = resolve(byRef("#/components/schemas/Frequencies"));
  const list = freq.oneOf.find((s) => s.type === "array");
  const points = byRef("#/components/schemas/FrequencyRange").properties.points;
  const words = codeWords(frequencies);
  for (const m of Object.keys(byRef("#/components/schemas/FrequencyRange").properties))
    check(words.has(m), `frequency range: ${m} is named in api.md`);
  check(new RegExp(`array of ${list.minItems} to ${list.maxItems} numbers`).test(frequencies),
        `frequency list: ${list.minItems} to ${list.maxItems} numbers in both`);
  check(new RegExp(`integer in \\[${points.minimum}, ${points.maximum}\\]`).test(frequencies),
        `frequency range: points in [${points.minimum}, ${points.maximum}] in both`);
  const band = /\[([0-9.e+-]+), ([0-9.e+-]+)\] nondimensional/.exec(frequencies);
  const omega = resolve(byRef("#/components/schemas/SimulateRequest")).properties.omega;
  check(band && +band[1] === omega.minimum && +band[2] === omega.maximum,
        `frequency band [${omega.minimum}, ${omega.maximum}] in both`, band ? band[0] : "none in api.md");
  check(freq.description.includes(`at most ${list.maxItems}`) &&
        freq.description.includes(`[${omega.minimum}, ${omega.maximum}]`),
        "openapi's Frequencies description says the same limits");
}

// ---------------------------------------------------------------- limits
{
  const rows = table(section("Limits"), "what");
  const limits = Object.fromEntries(rows.map((r) => [r.what, r.limit]));
  const sim = resolve(byRef("#/components/schemas/SimulateRequest")).properties;
  const method = resolve(byRef("#/components/schemas/ResponseRequest")).properties.method;
  const list = byRef("#/components/schemas/Frequencies").oneOf.find((s) => s.type === "array");
  const expect = [
    ["frequencies per request", String(list.maxItems)],
    ["`simulate` settling periods", String(sim.periods.maximum)],
    ["`samples_per_period`", `[${sim.samples_per_period.minimum}, ${sim.samples_per_period.maximum}]`],
  ];
  for (const [what, want] of expect) {
    // --fix: the limit cell follows the code's table, as the member rows do.
    const row = rows.find((r) => r.what === what);
    if (FIX && row && limits[what] !== want)
      fixes.set(row.line, row.line.replace(`| ${limits[what]} |`, `| ${want} |`));
    check((FIX && row) || limits[what] === want, `limit "${what}" is ${want} in both`,
          `api.md: ${limits[what]}`);
  }
  const td = /at most (\d+) frequencies/.exec(method.description);
  check(td && limits["time-domain frequencies (`response`)"] === td[1],
        "time-domain frequency limit is the same in both", `openapi: ${td && td[1]}`);
  const samples = /record_periods \* samples_per_period <= (\d+)/.exec(sim.record_periods.description);
  check(samples && limits["`simulate` samples (`record_periods · samples_per_period`)"] === samples[1],
        "simulate sample limit is the same in both");
  const bodies = Object.values(doc.paths).filter((p) => p.post).map((p) => p.post.requestBody.description);
  check(bodies.every((d) => /At most 1 MiB/.test(d)) && /HTTP 1 MiB/.test(limits["request size"] ?? ""),
        "HTTP body limit 1 MiB in both");
}

// -------------------------------------------------------------- problems
// Each row is the api's table (api/problem.c, as x-problem-types): --fix
// rewrites a row that differs.
{
  const rows = table(section("Problems"), "type");
  const documented = rows.map((r) => r.names[0]).sort();
  const kinds = byRef("#/components/schemas/Problem").properties.type["x-problem-types"];
  const listed = kinds.map((k) => k.type).sort();
  check(documented.join() === listed.join(), "the same problem types in both",
        `api.md ${documented.join(" ")}; openapi ${listed.join(" ")}`);
  for (const k of kinds) {
    const row = rows.find((r) => r.names[0] === k.type);
    const line = `| \`${k.type}\` | ${k.status} | ${k.title} | ${k.when} |`;
    if (row && row.line !== line) fixes.set(row.line, line);
    check(!row || row.line === line || FIX, `problem ${k.type}: status, title and when as in the code`,
          `api.md: ${row?.line}`);
  }
}

// --------------------------------------------------------------- version
{
  const v = /#define FTMD_VERSION_STRING "([^"]*)"/.exec(header)?.[1];
  check(v !== undefined && doc.info.version === v, `openapi info.version is ${v} (core/include/ftmd.h)`,
        `openapi: ${doc.info.version}`);
}

if (FIX) {
  for (const [old, now] of fixes) md = md.split(old).join(now);
  writeFileSync(join(root, "docs/api.md"), md);
  console.log(`--fix: ${fixes.size} line(s) of docs/api.md rewritten`);
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
