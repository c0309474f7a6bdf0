/* The model: the forms' inputs, as a snapshot of texts (view-form.js,
 * readValues), turned into the API's requests.  The nondimensional form
 * sends `system` and `omega`, the SI form `physical` and `frequency_hz`:
 * the server converts, and the views show the SI members of its answers.
 * Validation is the API's; the page checks only what it must translate
 * itself.  No DOM. */
import {parseNumber, readNumber} from './format.js';
import {unitsOf} from './units.js';

export const ND = ['r', 'omega_a', 'xi1', 'xi2', 'mu', 'fe'];
export const CRITERIA = {
    'equal-resonance': {name: 'equal resonance', body: () => ({criterion: 'equal-resonance'})},
    'minmax': {name: 'min-max', body: (xi2) => ({criterion: 'minmax', xi2})},
    'exact-minmax': {name: 'exact min-max', body: (xi2) => ({criterion: 'exact-minmax', xi2})},
    'hybrid': {name: 'hybrid (damping optimised)', body: () => ({criterion: 'exact-minmax', xi2: 'optimize'})},
};
const BOXES = {design: ['des-c-er', 'des-c-mm', 'des-c-ex', 'des-c-hy'], inverse: ['inv-c-er', 'inv-c-mm', 'inv-c-ex']};

export const r9 = (v) => (typeof v === 'number' && Number.isFinite(v) ? Number(v.toPrecision(9)) : v);
/* A number as the page writes it into an input. */
export const shown = (v) => String(r9(v));

/* An input as sent: a number (decimal comma accepted); text that is no
 * number is sent as typed so that the API names what is wrong with it; an
 * empty input is left out. */
function sent(text) {
    const n = parseNumber(text == null ? '' : text);
    if (n === null) return undefined;
    return Number.isNaN(n) ? String(text).trim() : n;
}
function pick(v, prefix, names) {
    const o = {};
    for (const n of names) {
        const x = sent(v[prefix + n]);
        if (x !== undefined) o[n] = x;
    }
    return o;
}

/* The SI inputs the page translates (natural frequency and damping ratio
 * to k and c) must be numbers: [id, message] refusals for those that are
 * not. */
function siNumbers(v, errors) {
    const need = (id, optional) => {
        if (errors.some(([e]) => e === id)) return NaN;
        const n = parseNumber(v[id]);
        if (n === null && optional) return null;
        if (n === null || Number.isNaN(n)) {
            errors.push([id, n === null ? 'required' : `"${String(v[id]).trim()}" is not a number`]);
            return NaN;
        }
        return n;
    };
    const n = {
        m1: need('si-m1'), f1: need('si-f1'), zeta1: need('si-zeta1'), force: need('si-force'),
        m2: need('si-m2'), f2: need('si-f2'), zeta2: need('si-zeta2'), slip: need('si-slip'),
        normal: need('si-normal', true),
    };
    if (n.f1 <= 0) errors.push(['si-f1', 'the natural frequency must be > 0 Hz']);
    if (n.f2 <= 0) errors.push(['si-f2', 'the natural frequency must be > 0 Hz']);
    if (n.normal !== null && n.normal <= 0) errors.push(['si-normal', 'the normal force must be > 0 N (or left empty)']);
    return n;
}

/* The numeric inputs the model of V reads (those shown in its units). */
function numericIds(v) {
    const si = !!v['units-si'];
    return Object.keys(v).filter((id) => !/^(units|des-c|inv-c|method|des-robust|logy|accel|rep-)/.test(id) &&
        !id.startsWith(si ? 'nd-' : 'si-') && id !== (si ? 'inv-ya' : 'inv-max') &&
        (!id.startsWith('des-range') || v['des-robust']));
}
/* An input that reads two ways ("45,000") is refused with the question,
 * never guessed. */
function questions(v, errors) {
    for (const id of numericIds(v)) {
        const r = readNumber(v[id] == null ? '' : v[id]);
        if (r.question) errors.push([id, r.question]);
    }
}

/* Notes, not refusals, on values far outside engineering practice, as
 * [id, note]: M is a model without errors. */
export function plausibility(m) {
    const notes = [];
    const note = (cond, id, text) => { if (cond) notes.push([id, text]); };
    if (m.si) {
        const n = m.inputs;
        note(m.ratios.r > 0.5, 'si-ratio', `a mass ratio of ${shown(m.ratios.r * 100)} % is far above practice (1–10 %, rarely over 50 %): check m2 and m1`);
        note(n.m1 > 1e7, 'si-m1', `${shown(n.m1)} kg is over 10 000 t: check the unit (kg) and the digits`);
        note(n.m1 < 1, 'si-m1', `${shown(n.m1)} kg is under 1 kg: check the unit (kg)`);
        note(n.zeta1 > 20, 'si-zeta1', `ζ1 = ${shown(n.zeta1)} % is far above a structure's damping (0.5–5 %): the field is in %`);
        note(n.zeta2 > 50, 'si-zeta2', `ζ2 = ${shown(n.zeta2)} % is far above an absorber's damping: the field is in %`);
        note(n.f1 > 200 || n.f1 < 0.05, 'si-f1', `f1 = ${shown(n.f1)} Hz is outside 0.05–200 Hz, where absorbers are used`);
        note(n.force > 1e7, 'si-force', `F0 = ${shown(n.force)} N is over 10 MN: check the unit (N)`);
    } else {
        const s = m.request.system;
        note(s.r > 0.5, 'nd-r', `r = ${shown(s.r)} is far above practice (0.01–0.1, rarely over 0.5)`);
        note(s.xi1 > 0.2, 'nd-xi1', `ξ1 = ${shown(s.xi1)} is far above a structure's damping (0.005–0.05)`);
    }
    return notes;
}

/* The SI form as the API's `physical`, which takes stiffness, damping and
 * μ where a designer gives natural frequency, damping ratio and slip force:
 * k = m (2π f)², c = 2 ζ m (2π f), μ = μN / N with N = F0 unless given. */
const stiffness = (m, f) => { const w = 2 * Math.PI * f; return m * w * w; };
function physicalOf(n) {
    const w1 = 2 * Math.PI * n.f1, w2 = 2 * Math.PI * n.f2;
    const N = n.normal === null ? n.force : n.normal;
    return {
        m1: n.m1, k1: stiffness(n.m1, n.f1), c1: 2 * (n.zeta1 / 100) * n.m1 * w1,
        m2: n.m2, k2: stiffness(n.m2, n.f2), c2: 2 * (n.zeta2 / 100) * n.m2 * w2,
        mu: n.slip / N, normal_force: N, force: n.force,
    };
}

/* The inputs V as requests: the system part (`request`), the frequency
 * range and the time-history frequency in the form's units, the design
 * panels' requests; `errors` lists what the page refuses itself. */
export function model(v) {
    const errors = [];
    questions(v, errors);
    const points = sent(v.points);
    const base = {errors, method: v.method, values: v};
    let m;
    if (!v['units-si']) {
        const range = {from: sent(v['nd-from']), to: sent(v['nd-to']), points};
        const at = sent(v['sim-at']);
        m = Object.assign(base, {si: false, request: {system: pick(v, 'nd-', ND)}, range,
                                 rangeRequest: {omega: range}, atRequest: {omega: at}});
    } else {
        const n = siNumbers(v, errors);
        const physical = physicalOf(n);
        const range = {from: sent(v['si-from']), to: sent(v['si-to']), points};
        const at = sent(v['sim-at']);
        m = Object.assign(base, {si: true, request: {physical}, range, rangeRequest: {frequency_hz: range},
                                 atRequest: {frequency_hz: at}, f1: n.f1, inputs: n,
                                 ratios: {r: n.m2 / n.m1, omega_a: n.f2 / n.f1}});
    }
    m.designs = {design: designRuns('design', v, m), inverse: designRuns('inverse', v, m)};
    m.forceRange = forceRange(v);
    return m;
}

/* The force range of a robust design, as fractions of the design force;
 * null unless asked for and both ends are numbers. */
export function forceRange(v) {
    const from = parseNumber(v['des-range-from']) / 100, to = parseNumber(v['des-range-to']) / 100;
    return v['des-robust'] && from > 0 && to >= from ? {from, to} : null;
}

/* A design panel's criteria and the request of each. */
function designRuns(kind, v, m) {
    const criteria = BOXES[kind].map((id) => v[id]).filter(Boolean);
    return {criteria, bodies: Object.fromEntries(criteria.map((key) => [key, designBody(kind, key, v, m)]))};
}
function designBody(kind, key, v, m) {
    let xi2 = sent(v[kind === 'design' ? 'des-xi2' : 'inv-xi2']);
    if (m.si && typeof xi2 === 'number') xi2 /= 100;
    const body = CRITERIA[key].body(xi2 === undefined ? 0 : xi2);
    if (m.si) {
        const {m1, k1, c1, normal_force, force, m2} = m.request.physical;
        body.physical = {m1, k1, c1, normal_force, force};
        if (kind === 'design') body.physical.m2 = m2;
        else {
            const mm = sent(v['inv-max']);
            body.physical.max_displacement = typeof mm === 'number' ? mm / 1000 : mm;
        }
    } else {
        Object.assign(body, pick(v, 'nd-', kind === 'design' ? ['r', 'fe', 'xi1'] : ['fe', 'xi1']));
        if (kind === 'inverse') body.ya = sent(v['inv-ya']);
    }
    /* The range is in % of the design force, the same in both units. */
    if (kind === 'design' && v['des-robust'] && key !== 'equal-resonance') {
        const force = m.si ? m.request.physical.force : m.request.system.fe;
        const at = (id) => { const p = sent(v[id]); return typeof p === 'number' ? force * p / 100 : p; };
        body[m.si ? 'force_range' : 'fe_range'] = {from: at('des-range-from'), to: at('des-range-to')};
    }
    return body;
}

/* The nondimensional system of design row D of a run whose first answer
 * FIRST echoes the structure. */
export function designSystem(d, first) {
    return {r: d.r === undefined ? first.r : d.r, omega_a: d.omega_a, xi1: first.xi1, xi2: d.xi2,
            mu: d.mu == null ? 0 : d.mu, fe: first.fe};
}
/* The design APPLIED ({system, robustness, range}, actions.js) when SYS,
 * a nondimensional system, is still that design (to the six digits Apply
 * writes); else null. */
export function stillApplied(sys, applied) {
    if (!applied) return null;
    const ap = applied.system;
    return ND.every((k) => Math.abs(sys[k] - ap[k]) <= 1e-5 * Math.max(Math.abs(ap[k]), 1e-12)) ? applied : null;
}
/* The system of design row D as applied to the structure of its run DS
 * (store.js): in SI the run's `physical` with the answer's absorber. */
export function appliedRequest(d, ds) {
    if (!ds.model.si) return {system: designSystem(d, ds.first)};
    const ph = ds.model.request.physical;
    return {physical: Object.assign({}, ph, {m2: d.m2 === undefined ? ph.m2 : d.m2, k2: d.k2, c2: d.c2,
                                             mu: d.mu == null ? 0 : d.mu})};
}

/* A cheap request whose answer is the server's reading of the model's
 * system (`system`) and of the form's frequencies named in `ids`. */
export function conversion(m) {
    const given = {'si-from': m.range.from, 'si-to': m.range.to, 'sim-at': m.atRequest.frequency_hz};
    const ids = m.si ? Object.keys(given).filter((id) => typeof given[id] === 'number') : [];
    const freqs = m.si ? {frequency_hz: ids.length ? ids.map((id) => given[id]) : [m.f1]} : {omega: [1]};
    return {ids, request: Object.assign({}, m.request, freqs, {method: 'equivalent'})};
}

/* A unit switch rewrites the inputs V in the other units: toND and toSI
 * give the inputs they change (id -> text); an input that is no number is
 * left as it is. */
const num = (v, id) => parseNumber(v[id] == null ? '' : v[id]) ?? NaN;
function setter(out) {
    return (id, x) => { if (Number.isFinite(x)) out[id] = shown(x); };
}
/* To nondimensional, from the server's ANSWER to conversion(model(V)):
 * its `system`, its `omega` of the frequencies IDS, and its own length
 * unit for the target. */
export function toND(v, answer, ids) {
    const out = {}, set = setter(out);
    for (const k of ND) set('nd-' + k, answer.system[k]);
    const to = {'si-from': 'nd-from', 'si-to': 'nd-to', 'sim-at': 'sim-at'};
    ids.forEach((id, i) => set(to[id], answer.omega[i]));
    set('des-xi2', num(v, 'des-xi2') / 100); set('inv-xi2', num(v, 'inv-xi2') / 100);
    set('inv-ya', num(v, 'inv-max') / 1000 / unitsOf(answer).len);
    return out;
}
/* To SI, in the SI structure the form holds (m1, f1, F0): the definitions
 * of the nondimensional groups (docs/physics.md §1) read backwards, the one
 * conversion the server offers no request for; null without that structure
 * or a whole nondimensional system. */
export function toSI(v) {
    const m1 = num(v, 'si-m1'), f1 = num(v, 'si-f1'), F0 = num(v, 'si-force');
    const s = Object.fromEntries(ND.map((k) => [k, num(v, 'nd-' + k)]));
    if (![m1, f1, F0].every((x) => Number.isFinite(x) && x > 0) || !ND.every((k) => Number.isFinite(s[k]))) return null;
    const N = F0 / s.fe;
    const xs = N / stiffness(m1, f1);
    const out = {}, set = setter(out);
    set('si-zeta1', s.xi1 * 100); set('si-ratio', s.r * 100); set('si-m2', s.r * m1);
    set('si-f2', s.omega_a * f1); set('si-zeta2', s.xi2 * 100); set('si-slip', s.mu * N);
    out['si-normal'] = s.fe === 1 ? '' : shown(N);
    set('si-from', num(v, 'nd-from') * f1); set('si-to', num(v, 'nd-to') * f1);
    set('sim-at', num(v, 'sim-at') * f1);
    set('des-xi2', num(v, 'des-xi2') * 100); set('inv-xi2', num(v, 'inv-xi2') * 100);
    set('inv-max', num(v, 'inv-ya') * xs * 1000);
    return out;
}
/* V in the other units, whole: the rewritten inputs and the unit chosen. */
export function inUnits(v, patch, si) {
    return Object.assign({}, v, patch, {'units-si': si ? 'si' : null, 'units-nd': si ? null : 'nd'});
}
