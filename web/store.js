/* The page's state, in this one place, and its link to the server: every
 * request the page sends is made here (through api.js).  Each card keeps
 * the answer it shows with the inputs it was computed from (`values`, and
 * their `model`), and the key of those inputs, so that it can say when the
 * form no longer matches it.  No DOM. */
import {post} from './api.js';
import {conversion, r9} from './model.js';

export const state = {
    response: null,        /* {answer, model, values} of the last /response */
    exact: null,           /* {answer, indices} of the last exact check */
    sim: null,             /* {answer, model, values} */
    atUser: false,         /* the time-history frequency was chosen by the user */
    designs: null,         /* {kind, rows, entries, first, curves, model, values, reading} */
    pins: [],              /* [{label, request, exact}]: plain data */
    compare: null,         /* {answers, model, values, reading} */
    robust: null,          /* {study, source, model, values} */
    applied: null,         /* the name of the design applied last */
    appliedDesign: null,   /* {system, robustness} of that design */
    version: null,
    fresh: {},             /* card name -> key of the inputs it shows */
};

/* ---- keys: what each card was computed from ---------------------------- */

export const CARDS = ['response', 'mulim', 'sim', 'designs', 'compare', 'robust'];
const roundAll = (o) => JSON.stringify(o, (k, v) => r9(v));
const keys = {
    response: (m) => roundAll({request: m.request, range: m.rangeRequest, method: m.method}),
    sim: (m) => roundAll({request: m.request, at: m.atRequest}),
    designs: (m) => (state.designs ? designKey(state.designs.kind, m) : null),
    compare: (m) => roundAll({range: m.rangeRequest, pins: state.pins.map((p) => p.request)}),
    robust: (m) => roundAll({request: m.request, range: m.forceRange}),
};
keys.mulim = keys.response;
const designKey = (kind, m) => roundAll({kind, runs: m.designs[kind].bodies});
export const keyOf = (name, m) => keys[name](m);
export function setFresh(name, m) { state.fresh[name] = keys[name](m); }
export const isStale = (name, m) => state.fresh[name] != null && state.fresh[name] !== keys[name](m);

/* The response card's answer when it was computed from the system of
 * model M: the server's reading of that system, or null. */
export function readingOf(m) {
    const r = state.response;
    return r && JSON.stringify(r.model.request) === JSON.stringify(m.request) ? r.answer : null;
}

/* ---- requests ---------------------------------------------------------- */

/* With an explicit load the server answers the primary's acceleration too. */
const FORCE = {load: {kind: 'force'}};
export const response = (m) => post('response', Object.assign({}, m.request, m.rangeRequest, {method: m.method}, FORCE));
export const simulate = (m) => post('simulate', Object.assign({}, m.request, m.atRequest));
/* The time-domain response at the chosen frequencies of an answer A. */
export function exact(m, a, indices) {
    const freqs = m.si ? {frequency_hz: indices.map((i) => a.frequency_hz[i])} : {omega: indices.map((i) => a.omega[i])};
    return post('response', Object.assign({}, m.request, freqs, {method: 'time-domain'}, FORCE));
}
export const design = (kind, body, opts) => post(kind === 'design' ? 'design' : 'inverse-design', body, opts);
/* The responses of the systems REQUESTS over the model's range, by METHOD
 * (equivalent unless given). */
export const curves = (requests, m, method) => Promise.all(requests.map((r) => post('response',
    Object.assign({}, r, m.rangeRequest, {method: method || 'equivalent'}))));
/* The same by the time-domain method, or null when the server refuses
 * that much computation (a budget): the exact curves are a bonus. */
export const exactCurves = (requests, m) => curves(requests, m, 'time-domain').catch((e) => {
    if (!e.problem) throw e;
    return null;
});
/* The server's reading of the model's system: {answer, ids} (model.js, conversion). */
export async function convert(m) {
    const c = conversion(m);
    return {answer: await post('response', c.request), ids: c.ids};
}
export const version = () => fetch('/openapi.json').then((r) => r.json()).then((o) => o.info.version);

/* The server's robustness study (POST /robustness) of the system of
 * SOURCE, an answer: SI when it was (its physical echo), else its system.
 * The amplification peak x1 / (F0/k1) at force levels fe/4 .. 4 fe, or
 * over RANGE ({from, to}, fractions of fe) when given: one study a side
 * whose spread reaches that end exactly (so that an asymmetric range has
 * both its ends), the levels outside it left out; and at 9 detunings of
 * ωa within ±10 %.  Unbounded (null) is Infinity. */
export async function robustnessStudy(source, range) {
    const sys = source.physical ? {physical: source.physical} : {system: source.system};
    const spreads = range ? [...new Set([1 / range.from, range.to].filter((x) => x > 1))] : [];
    const answers = await Promise.all((spreads.length ? spreads : [null]).map((spread) =>
        post('robustness', Object.assign({}, sys, spread ? {force_spread: spread, levels: 17} : {}))));
    const unbounded = (x) => (x === null ? Infinity : x);
    const fe = source.system.fe, inside = (l) => !range || (l >= fe * range.from * (1 - 1e-9) && l <= fe * range.to * (1 + 1e-9));
    const byLevel = new Map();
    for (const a of answers) a.force.fe.forEach((l, i) => { if (inside(l)) byLevel.set(l, unbounded(a.force.amplification[i])); });
    const levels = [...byLevel.keys()].sort((x, y) => x - y);
    const d = answers[0].detuning;
    return {levels, force: levels.map((l) => byLevel.get(l)), detunings: d.change, detune: d.amplification.map(unbounded),
            design: levels.indexOf(answers[0].force.fe[(answers[0].force.fe.length - 1) / 2]), /* the middle level is the system sent */
            detuneDesign: (d.change.length - 1) / 2, range};
}
