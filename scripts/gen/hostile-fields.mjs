// Writes tests/hostile/fields.txt on stdout: for every request member of
// every endpoint form, the request with that member given the wrong type,
// null, left out (when required) and just outside its range, each with the
// problem it must get.  The members, their kinds, required-ness and ranges
// come from api/openapi.json, which is generated from the api's member table
// (api/members.c) and the core's range table: a member added there gets its
// cases here without an edit.  tests/hostile/run.sh checks that fields.txt is
// what this writes; `make generated` rewrites it.
// Usage: node scripts/gen/hostile-fields.mjs > tests/hostile/fields.txt
import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { resolver } from "./openapi-doc.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const doc = JSON.parse(readFileSync(join(root, "api/openapi.json"), "utf8"));

// Valid requests, one per endpoint form; each case changes one member.
// Physical systems use m1 = k1 = 1 (ω1 = 1 rad/s, x_s = N/k1 = 1 m), so 1
// nondimensional frequency is 1/(2π) = 0.159 Hz.
const SYSTEM = { r: 0.1, omega_a: 0.95, xi1: 0.01, xi2: 0.01, mu: 0.3, fe: 1 };
const PHYSICAL = { m1: 1, k1: 1, c1: 0.02, m2: 0.1, k2: 0.09, c2: 0.002, mu: 0.3, normal_force: 1, force: 1 };
const bases = {
  response: { system: SYSTEM, omega: [0.9, 1.0] },
  "response-si": { physical: PHYSICAL, frequency_hz: [0.15, 0.16] },
  "limit-friction": { system: { ...SYSTEM, omega_a: 1 }, omega: { from: 0.5, to: 1.5, points: 11 } },
  design: { r: 0.1, fe: 1, xi1: 0.01 },
  "design-minmax": { r: 0.1, fe: 1, xi1: 0.01, criterion: "minmax", xi2: 0.01 },
  "design-si": { physical: { m1: 1, k1: 1, c1: 0.02, m2: 0.1, normal_force: 1, force: 1 } },
  "inverse-design": { fe: 1, ya: 5, xi1: 0.01 },
  "inverse-design-minmax": { fe: 1, ya: 5, xi1: 0.01, criterion: "minmax", xi2: 0.01 },
  "inverse-design-si": { physical: { m1: 1, k1: 1, c1: 0.02, normal_force: 1, force: 1, max_displacement: 5 } },
  simulate: { system: SYSTEM, omega: 0.9, periods: 10, record_periods: 1, samples_per_period: 8 },
  "simulate-si": { physical: PHYSICAL, frequency_hz: 0.15, periods: 10 },
  robustness: { system: SYSTEM, levels: 3 },
  "robustness-si": { physical: PHYSICAL, levels: 3 },
};

// Bad values beyond the generic ones, by form and pointer.  Each is refused
// with invalid-field at the pointer, unless written V=TYPE (that problem type)
// or V>PTR (invalid-field at PTR: an SI member out of range is blamed on the
// one that sets the derived parameter, docs/api.md "physical").  "none": the
// member is not allowed in this form, any value is refused; "missing": left
// out it is refused too (one of two members the request must give).
const extras = `
response /system/r 0 -1 1e-10 1.5e6 1e308 -1e308
response /system/omega_a 0 -0.5 1.5e6 1e308
response /system/xi1 -0.01 1 1.5 1e308
response /system/xi2 -0.01 1 1e308
response /system/mu -0.1 1.5e6 1e308
response /system/fe 0 -1 2e6 1e308
response /omega/1 0 1e-4 1001 -1 1e308
response-si /physical/m1 0 -1 1e12>/physical/m2
response-si /physical/k1 0 -1
response-si /physical/c1 -0.01 2>/physical/c1
response-si /physical/m2 0 -1 2e6>/physical/m2
response-si /physical/k2 0 -1 1e13>/physical/k2
response-si /physical/c2 -0.001 1>/physical/c2
response-si /physical/mu -0.1 1.5e6
response-si /physical/normal_force 0 -1 1e-7>/physical/force
response-si /physical/force 0 -1 1e7>/physical/force
response-si /frequency_hz/1 0 1e-5 200 -1
limit-friction /system/r 0 1.5e6
limit-friction /system/mu -0.1 1.5e6
limit-friction /omega/from 0 1e-4 1001
limit-friction /omega/to 1e-4 1001 0.4>/omega/to
limit-friction /omega/points 1 0 2.5 -3 100001=too-large 1e308=too-large
design /r 0 -1 1e-10 1.5e6 1e308
design /fe 0 -1 2e6 1e308
design /xi1 -0.01 1 1e308
design /xi2 none
design /fe_range none
design-minmax /xi2 -0.01 1 1e308
design-si /physical/m1 0 -1
design-si /physical/k1 0 -1
design-si /physical/c1 -0.01
design-si /physical/m2 0 -1 1e7>/physical/m2
design-si /physical/normal_force 0 -1
design-si /physical/force 0 -1 1e7>/physical/force
design-si /force_range none
inverse-design /fe 0 -1 2e6 1e308
inverse-design /ya 0 -1 2e6 1e308
inverse-design /xi1 -0.01 1 1e308
inverse-design /xi2 none
inverse-design /fe_range none
inverse-design /margin -0.1 1 1.5 1e308
inverse-design-si /margin -0.1 1
inverse-design-si /force_range none
inverse-design-minmax /xi2 -0.01 1
inverse-design-si /physical/m1 0 -1
inverse-design-si /physical/k1 0 -1
inverse-design-si /physical/c1 -0.01
inverse-design-si /physical/normal_force 0 -1
inverse-design-si /physical/force 0 -1
inverse-design-si /physical/max_displacement 0 -1
simulate /system/r 0 1.5e6
simulate /system/mu -0.1
simulate /system/fe 0
simulate /omega missing 0 1e-4 1001 -1 1e308
simulate /periods 0 -1 1.5 100001 1e308
simulate /record_periods 0 1.5 100001 1e308
simulate /samples_per_period 0 3 1.5 1e308
simulate-si /frequency_hz 0 1e-5 200 -1
simulate-si /physical/force 0 -1
robustness /force_spread 0 0.5
robustness /detuning -0.1 1
robustness /levels 0 1.5 4 102
robustness-si /physical/force 0 -1
`.trim().split("\n").map((l) => l.split(/\s+/));
const extra = (variant, ptr) => extras.find(([v, p]) => v === variant && p === ptr)?.slice(2) ?? [];

// Not of the member's type, and null.
const WRONG = {
  number: ['"0.5"', "true", "[0.5]", "{}", "null"],
  string: ["1", "true", '["minmax"]', "{}", "null", '""', '"nope"'],
  object: ["1", '"x"', "[]", "true", "null"],
  // {} would be a range missing from: refused at /from, not at the member
  frequencies: ["1", '"x"', "true", "null", "[]"],
};

const { byRef, resolve } = resolver(doc);
// The alternative of a request schema that holds every member of body.
const form = (schema, body) => {
  const s = resolve(schema);
  if (s.properties) return s;
  return s.oneOf.map(resolve).find((alt) => Object.keys(body).every((k) => k in alt.properties));
};

// The values just outside a numeric schema's range: a bound refused as such
// (exclusive), half a positive minimum or the minimum less one, twice the
// maximum; none where the excess is another problem (a V=TYPE extra).
const outside = (s, bad) => {
  if (bad.some((v) => v.includes("="))) return [];
  const n = s.oneOf?.find((alt) => alt.type === "number") ?? s, out = [];
  if (n.exclusiveMinimum !== undefined) out.push(n.exclusiveMinimum);
  else if (n.minimum !== undefined) out.push(n.minimum > 0 ? n.minimum / 2 : n.minimum - 1);
  if (n.exclusiveMaximum !== undefined) out.push(n.exclusiveMaximum);
  else if (n.maximum !== undefined) out.push(n.maximum * 2);
  return out.map((x) => JSON.stringify(x)).filter((v) => !bad.some((b) => b === v || b.startsWith(`${v}>`)));
};

const kindOf = (s) => {
  if (s.$ref?.endsWith("/Frequencies")) return "frequencies";
  const r = resolve(s);
  if (r.type === "string") return "string";
  // an object of one of several schemas (AnyLoad: Load or PhysicalLoad)
  if (r.type === "object" || r.properties || r.oneOf?.every((alt) => resolve(alt).type === "object"))
    return "object";
  return "number";
};

const cases = [];
// A -minmax form exists for the members the min-max criteria change (xi2):
// only those with a line of their own there.
const mutate = (variant, ptr, kind, required, schema) => {
  if (variant.endsWith("-minmax") && !extras.some(([v, p]) => v === variant && p === ptr)) return;
  const given = extra(variant, ptr), slug = ptr.slice(1).replaceAll("/", ".");
  const none = given[0] === "none", bad = given.filter((v) => v !== "missing");
  if (required || given.includes("missing")) cases.push({ variant, name: `${variant}:${slug}:missing`, ptr, del: true });
  const values = none ? WRONG.string
    : [...WRONG[kind], ...bad, ...(kind === "number" ? outside(schema, bad) : [])];
  values.forEach((raw, i) => {
    let v = raw, type = "invalid-field", field = ptr;
    if (v.includes("=")) [v, type] = v.split("=");
    else if (v.includes(">")) [v, field] = v.split(">");
    cases.push({ variant, name: `${variant}:${slug}:${i + 1}`, ptr, v: JSON.parse(v), type, field });
  });
};

// Every member of the form of body, depth first; a member absent from the
// base is mutated by adding it.  Lists of frequencies: their last element.
// Members of which a request gives exactly one (system or physical, omega or
// frequency_hz): adding the one absent is another case ("not both").
const rivals = (schema) => [schema.oneOf, ...(schema.allOf ?? []).map((a) => a.oneOf)]
  .filter((group) => group?.every((alt) => alt.required?.length === 1))
  .map((group) => group.map((alt) => alt.required[0]));
const walk = (variant, schema, body, at) => {
  const groups = rivals(schema);
  for (const [name, raw] of Object.entries(schema.properties)) {
    if (body?.[name] === undefined &&
        groups.some((g) => g.includes(name) && g.some((other) => body?.[other] !== undefined)))
      continue;
    const ptr = `${at}/${name}`, kind = kindOf(raw), required = (schema.required ?? []).includes(name);
    const value = body?.[name], s = resolve(raw);
    if (kind === "frequencies" && Array.isArray(value)) {
      mutate(variant, `${ptr}/${value.length - 1}`, "number", false, resolve(s.oneOf.find((a) => a.type === "array").items));
    } else if (kind === "frequencies" && value) {
      mutate(variant, ptr, kind, false, s);
      walk(variant, resolve(s.oneOf.find((a) => a.$ref)), value, ptr);
    } else if (kind === "object" && value) {
      mutate(variant, ptr, kind, false, s);
      walk(variant, s, value, ptr);
    } else if (kind !== "object" || value !== undefined || extra(variant, ptr)[0] === "none") {
      mutate(variant, ptr, kind, required, s);
    }
  }
};

for (const [variant, body] of Object.entries(bases)) {
  const endpoint = variant.replace(/-si$/, "").replace(/-minmax$/, "");
  walk(variant, form(doc.paths[`/${endpoint}`].post.requestBody.content["application/json"].schema, body), body, "");
}

const setPath = (obj, path, v, del) => {
  const out = structuredClone(obj);
  let o = out;
  for (const k of path.slice(0, -1)) o = o[k];
  if (del) delete o[path.at(-1)]; else o[path.at(-1)] = v;
  return out;
};
console.log("# Generated by scripts/gen/hostile-fields.mjs: do not edit, edit the generator.");
console.log("# NAME ENDPOINT STATUS TYPE FIELD BODY (see run.sh)");
for (const c of cases) {
  const path = c.ptr.slice(1).split("/").map((k) => (/^\d+$/.test(k) ? +k : k));
  const body = setPath(bases[c.variant], path, c.v, c.del);
  const endpoint = c.variant.replace(/-si$/, "").replace(/-minmax$/, "");
  console.log(`${c.name} ${endpoint} 422 ${c.del ? "invalid-field" : c.type} ${c.del ? c.ptr : c.field} ${JSON.stringify(body)}`);
}
