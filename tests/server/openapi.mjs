// Checks the OpenAPI document a running server serves: valid OpenAPI (by
// @seriousme/openapi-schema-validator), and every request example of every
// operation valid against its own request schema and answered as documented
// (status 200, application/json, a body valid against the 200 schema, by
// ajv's JSON Schema 2020-12 validator, the dialect of OpenAPI 3.1).
// Usage: node openapi.mjs BASE_URL.  Prints one "ok - " / "not ok - " line a
// check; exits 1 if any failed.
import { Validator } from "@seriousme/openapi-schema-validator";
import Ajv2020 from "ajv/dist/2020.js";

const base = process.argv[2];
let failed = 0;
const report = (good, what) => {
  console.log(`${good ? "ok" : "not ok"} - ${what}`);
  if (!good) failed++;
};

const served = await fetch(`${base}/openapi.json`, { signal: AbortSignal.timeout(10000) });
const doc = await served.json();
const result = await new Validator().validate(doc);
report(result.valid, "openapi.json is a valid OpenAPI document");
if (!result.valid) console.log(JSON.stringify(result.errors, null, 1));

// The document's components as one schema, so that "#/components/..."
// references resolve inside it.
const ajv = new Ajv2020({ strict: false, allErrors: true });
ajv.addSchema({ $id: "openapi", components: doc.components });
const check = (schema) => ajv.compile({ $ref: `openapi${schema.$ref}` });

for (const [path, item] of Object.entries(doc.paths)) {
  const op = item.post;
  const body = op?.requestBody.content["application/json"];
  if (!body) continue; // /batch: NDJSON, tests/batch
  const answer = op.responses["200"].content["application/json"].schema;
  const requestValid = check(body.schema), answerValid = check(answer);
  for (const [name, example] of Object.entries(body.examples ?? {})) {
    const what = `${path} example "${name}"`;
    report(requestValid(example.value), `${what} fits its request schema`);
    const res = await fetch(`${base}${path}`, {
      method: "POST",
      body: JSON.stringify(example.value),
      signal: AbortSignal.timeout(60000),
    });
    const text = await res.text();
    report(res.status === 200 && res.headers.get("content-type") === "application/json",
           `${what} answered 200 application/json (${res.status})`);
    let json = null;
    try { json = JSON.parse(text); } catch { /* reported below */ }
    const fits = json !== null && answerValid(json);
    report(fits, `${what} answer fits the documented 200 schema`);
    if (!fits) console.log(JSON.stringify(answerValid.errors ?? text).slice(0, 2000));
  }
}
// The GET paths answer as documented: a status the operation lists, and
// X-Request-Id, which every response of the document declares; each path
// parameter's every value (the problem types) resolves.
const declared = (r) => (r.$ref ? doc.components.responses[r.$ref.split("/").pop()] : r)
  .headers?.["X-Request-Id"] !== undefined;
for (const [path, item] of Object.entries(doc.paths)) {
  for (const [method, op] of Object.entries(item)) {
    report(Object.values(op.responses).every(declared), `${method.toUpperCase()} ${path}: every response declares X-Request-Id`);
  }
  if (!item.get) continue;
  const param = (item.get.parameters ?? []).find((p) => p.in === "path");
  const urls = param ? param.schema.enum.map((v) => path.replace(`{${param.name}}`, v)) : [path];
  const bad = [];
  for (const url of urls) {
    const res = await fetch(`${base}${url}`, { signal: AbortSignal.timeout(10000) });
    await res.arrayBuffer();
    if (!(String(res.status) in item.get.responses) || !res.headers.get("x-request-id")) bad.push(`${url} ${res.status}`);
  }
  report(bad.length === 0, `GET ${path} (${urls.length} URL(s)): a documented status, with X-Request-Id ${bad.join(", ")}`);
}
process.exit(failed ? 1 : 0);
