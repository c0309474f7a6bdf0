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
  if (!op) continue;
  const body = op.requestBody.content["application/json"];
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
process.exit(failed ? 1 : 0);
