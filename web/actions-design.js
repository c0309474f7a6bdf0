/* A design or inverse design run: one request a criterion, with the
 * server's progress events on a bar and Cancel, each refusal in the
 * designer's terms next to its field, then the designs' curves. */
import {eng, parseNumber} from './format.js';
import {CRITERIA, appliedRequest, model} from './model.js';
import * as store from './store.js';
import {unitsOf} from './units.js';
import {designActions, keepUrl, markStale} from './actions.js';
import {$, busy, say} from './view-cards.js';
import {clearErrors, markField, placeProblem, showError, showLocalErrors} from './view-errors.js';
import {readValues, si} from './view-form.js';
import {showValue} from './view-plots.js';
import {entriesOf, renderDesigns} from './view-designs.js';

const {state} = store;
const running = {design: null, inverse: null};   /* AbortController of each */
export const cancelDesign = (kind) => { if (running[kind]) running[kind].abort(); };

/* A refusal in the designer's terms, {input, text}: a missing server
 * feature says so; an inverse target the server finds needless or out of
 * reach says why in millimetres, with the length unit XS() of the API's ya
 * (the server's, asked once a run); any other goes to the input the user
 * typed (refusals.js). */
const NOT_OFFERED = 'not offered by this server (its API does not know this criterion yet)';
async function refusal(e, key, kind, m, xs) {
    const p = e.problem || {};
    if ((p.field === '/criterion' || (p.field === '/xi2' && key === 'hybrid')) && p.type === '/problems/invalid-field')
        return {text: NOT_OFFERED, input: null};
    const scopes = [$(kind + '-form'), $('system-form')];
    const placed = placeProblem(p, scopes, m, kind === 'design' ? 'des-xi2' : 'inv-xi2');
    if (kind === 'inverse' && p.type === '/problems/no-solution' && p.field !== '/margin')
        placed.text = await unreachable(p, m, xs);
    return placed;
}
/* The server's number after WORDS in its DETAIL, or NaN. */
const after = (detail, words) => Number((new RegExp(words + ' \\(?([-+0-9.e]+)').exec(detail) || [])[1]);
/* An inverse target refused in SI: needless (above the structure's own
 * peak), under the static deflection, or out of reach; in metres, the
 * server's nondimensional numbers times its x_s. */
async function unreachable(p, m, xs) {
    if (!m.si) return p.detail;   /* ya and fe: the user's own terms */
    const v = m.values, len = await xs();
    const target = `${v['inv-max']} mm`;
    const amount = (y) => (len ? eng(y * len, 'm') : `${eng(y, '')} x_s`);
    if (/^no absorber is needed/.test(p.detail))
        return `no absorber is needed: the structure alone peaks at x1 = ` +
               `${amount(after(p.detail, 'peak of the primary alone'))}, under the allowed ${target}.`;
    if (/static deflection/.test(p.detail))
        return `${target} is under the static deflection F0/k1 = ${amount(after(p.detail, 'exceed fe ='))}, which no absorber reduces.`;
    return `no absorber of this kind keeps x1 under ${target} with F0 = ` +
           `${showValue(m.request.physical.force, 'N')} on this structure (f1 = ${eng(m.f1, 'Hz')}, ` +
           `ζ1 = ${eng(parseNumber(v['si-zeta1']), '%')}); allow a larger amplitude or add damping. ` +
           `(API: ${p.detail}; there ya = x1/x_s with x_s = N/k1 = ${showValue(len, 'm')}.)`;
}
/* The refusals of ROWS ({name, error, input}) each said once at its
 * input, with every criterion it came from. */
function markRefusals(rows) {
    const groups = new Map();
    for (const r of rows.filter((row) => row.input && row.error !== NOT_OFFERED)) {
        const k = r.input.id + '\n' + r.error;
        if (!groups.has(k)) groups.set(k, {input: r.input, text: r.error, names: []});
        groups.get(k).names.push(r.name);
    }
    for (const g of groups.values()) markField(g.input, `${g.names.join(', ')}: ${g.text}`);
}

/* The progress bar of KIND over N criteria: REPORT(key, event); PEAK(y)
 * writes a nondimensional peak with its unit.  The best peak so far is
 * the lowest any criterion has reported: it never rises. */
function progressOf(kind, n, peak) {
    const fractions = {};
    const bar = $(kind + '-progress-bar'), text = $(kind + '-progress-text');
    const show = () => {
        const known = Object.values(fractions);
        if (known.length) bar.value = known.reduce((s, f) => s + f, 0) / n;
        else bar.removeAttribute('value'); /* indeterminate: no event stream */
    };
    $(kind + '-progress').hidden = false;
    text.textContent = 'computing…';
    show();
    let last = null, best = null;
    const tell = () => {
        if (!last) return;
        text.textContent = `${CRITERIA[last].name}: ${Math.round(fractions[last] * 100)} %` +
            (best ? `; best peak so far (${CRITERIA[best.key].name}) ${peak(best.y)}` : '');
    };
    const report = (key, ev) => {
        fractions[key] = ev.fraction;
        last = key;
        if (ev.best_peak != null && (!best || ev.best_peak < best.y)) best = {key, y: ev.best_peak};
        show();
        tell();
    };
    report.again = tell;   /* once PEAK knows its unit */
    return report;
}

/* Runs the KIND panel ('design' or 'inverse') for the inputs V. */
export async function runDesign(kind, values = readValues()) {
    const form = $(kind + '-form');
    clearErrors(form);
    clearErrors($('system-form'));
    const m = model(values);
    if (m.errors.length) { showLocalErrors(m.errors); return; }
    const {criteria, bodies} = m.designs[kind];
    if (!criteria.length) { $(kind + '-error').textContent = 'choose at least one criterion'; return; }
    cancelDesign(kind);
    const controller = new AbortController();
    running[kind] = controller;
    const run = $('run-' + kind), cancel = $('cancel-' + kind);
    run.disabled = true;
    cancel.hidden = false;
    let units = null, len = null;
    const xs = () => (units = units || store.convert(m).then((c) => unitsOf(c.answer).len, () => null));
    /* in SI in metres once the server's x_s is known, else in x_s = N/k1 */
    const peak = (y) => (m.si && len ? eng(y * len, 'm') : `${eng(y, '')} (|Y1|, in x_s = N/k1)`);
    const report = progressOf(kind, criteria.length, peak);
    if (m.si) xs().then((l) => { len = l; report.again(); });
    const what = kind === 'design' ? 'Design' : 'Inverse design';
    say(kind, `${what} running: ${criteria.map((k) => CRITERIA[k].name).join(', ')}…`);
    busy(['designs'], true);
    try {
        const rows = await Promise.all(criteria.map(async (key) => {
            const name = CRITERIA[key].name;
            try {
                const answer = await store.design(kind, bodies[key], {signal: controller.signal, onProgress: (ev) => report(key, ev)});
                return {key, name, answer};
            } catch (e) {
                if (e.name === 'AbortError') throw e;
                const {text, input} = await refusal(e, key, kind, m, xs);
                return {key, name, error: text, input};
            }
        }));
        markRefusals(rows);
        state.designs = Object.assign({kind, rows, model: m, values, curves: null, reading: store.readingOf(m)},
                                      entriesOf(kind, rows));
        renderDesigns(state.designs, si(), designActions);
        store.setFresh('designs', m);
        markStale();
        await drawDesigns(state.designs);
        keepUrl();
        const done = rows.filter((r) => r.answer).map((r) => r.name), refused = rows.filter((r) => r.error).map((r) => r.name);
        say(kind, `${what} done (${m.si ? 'SI' : 'nondimensional'}): ${done.join(', ') || 'no criterion'}` +
            (refused.length ? `; refused: ${refused.join(', ')}` : '') + '.');
    } catch (e) {
        if (e.name !== 'AbortError') showError(e, [form, $('system-form')], $(kind + '-error'), m);
        else {
            $(kind + '-error').textContent = 'Cancelled: the table shows the last finished design.';
            say(kind, `${what} cancelled at ${Math.round(($(kind + '-progress-bar').value || 0) * 100)} %: ` +
                'the table shows the last finished run.');
        }
    } finally {
        if (running[kind] === controller) {
            running[kind] = null;
            run.disabled = false;
            cancel.hidden = true;
            $(kind + '-progress').hidden = true;
            busy(['designs'], false);
            markStale();
        }
    }
}

/* The designs' curves on the range of their run, by both methods: the
 * exact ones (time domain) give the exact stroke and an inverse design's
 * plot, whose peaks the target is judged on; a server that refuses that
 * many leaves them out. */
async function drawDesigns(ds) {
    const entries = ds.entries.filter((e) => e.d);
    if (!entries.length) return;
    const requests = entries.map((e) => appliedRequest(e.d, ds));
    try {
        const [equivalent, exact] = await Promise.all([store.curves(requests, ds.model), store.exactCurves(requests, ds.model)]);
        ds.curves = {equivalent, exact};
        ds.curvesMethod = ds.kind === 'inverse' && exact ? 'time-domain' : 'equivalent';
        renderDesigns(ds, si(), designActions);
    } catch (e) {
        showError(e, [$('system-form')], $(ds.kind + '-error'), ds.model);
    }
}
