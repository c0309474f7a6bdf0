/* A design or inverse design run: one request a criterion, with the
 * server's progress events on a bar and Cancel, each refusal in the
 * designer's terms next to its field, then the designs' curves. */
import {eng, parseNumber} from './format.js';
import {CRITERIA, appliedRequest, model} from './model.js';
import * as store from './store.js';
import {unitsOf} from './units.js';
import {designActions, keepUrl, markStale} from './actions.js';
import {$, busy} from './view-cards.js';
import {clearErrors, inputFor, markField, showError, showLocalErrors} from './view-errors.js';
import {readValues, si} from './view-form.js';
import {showValue} from './view-plots.js';
import {drawCurves, entriesOf, renderDesigns} from './view-designs.js';

const {state} = store;
const running = {design: null, inverse: null};   /* AbortController of each */
export const cancelDesign = (kind) => { if (running[kind]) running[kind].abort(); };

/* A refusal in the designer's terms: a missing server feature says so; an
 * unreachable SI target says it in millimetres and kilonewtons, with the
 * length unit XS() of the API's ya (the server's, asked once a run). */
const NOT_OFFERED = 'not offered by this server (its API does not know this criterion yet)';
async function refusal(e, key, kind, m, values, xs) {
    const p = e.problem || {};
    if ((p.field === '/criterion' || (p.field === '/xi2' && key === 'hybrid')) && p.type === '/problems/invalid-field')
        return NOT_OFFERED;
    if (m.si && kind === 'inverse' && p.type === '/problems/no-solution') {
        return `no absorber of this kind keeps x1 under ${values['inv-max']} mm with F0 = ` +
               `${showValue(m.request.physical.force, 'N')} on this structure (f1 = ${eng(m.f1, 'Hz')}, ` +
               `ζ1 = ${eng(parseNumber(values['si-zeta1']), '%')}); allow a larger amplitude or add damping. ` +
               `(API: ${p.detail}; there ya = x1/x_s with x_s = N/k1 = ${showValue(await xs(), 'm')}.)`;
    }
    return p.detail || e.message;
}

/* The progress bar of KIND over N criteria: REPORT(key, event); PEAK(y)
 * writes a nondimensional peak with its unit.  Each criterion's best
 * peak so far is the lowest it has reported. */
function progressOf(kind, n, peak) {
    const fractions = {}, best = {};
    const bar = $(kind + '-progress-bar');
    const show = () => {
        const known = Object.values(fractions);
        if (known.length) bar.value = known.reduce((s, f) => s + f, 0) / n;
        else bar.removeAttribute('value'); /* indeterminate: no event stream */
    };
    $(kind + '-progress').hidden = false;
    $(kind + '-progress-text').textContent = 'computing…';
    show();
    let last = null;
    const say = () => {
        if (last) $(kind + '-progress-text').textContent =
            `${CRITERIA[last.key].name}: ${Math.round(last.fraction * 100)} %, best peak so far ${peak(best[last.key])}`;
    };
    const report = (key, ev) => {
        fractions[key] = ev.fraction;
        show();
        if (ev.best_peak == null) return;
        best[key] = Math.min(best[key] == null ? Infinity : best[key], ev.best_peak);
        last = {key, fraction: ev.fraction};
        say();
    };
    report.again = say;   /* once PEAK knows its unit */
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
    $('status').textContent = `${what} running: ${criteria.map((k) => CRITERIA[k].name).join(', ')}…`;
    busy(['designs'], true);
    try {
        const rows = await Promise.all(criteria.map(async (key) => {
            const name = CRITERIA[key].name;
            try {
                const answer = await store.design(kind, bodies[key], {signal: controller.signal, onProgress: (ev) => report(key, ev)});
                return {key, name, answer};
            } catch (e) {
                if (e.name === 'AbortError') throw e;
                const text = await refusal(e, key, kind, m, values, xs);
                const p = e.problem || {};
                const own = p.field && inputFor(p.field, [form, $('system-form')]);
                if (own && text !== NOT_OFFERED) markField(own, `${name}: ${text}`);
                return {key, name, error: text};
            }
        }));
        state.designs = Object.assign({kind, rows, model: m, values, curves: null, reading: store.readingOf(m)},
                                      entriesOf(kind, rows));
        renderDesigns(state.designs, si(), designActions);
        store.setFresh('designs', m);
        markStale();
        await drawDesigns(state.designs);
        keepUrl();
        const done = rows.filter((r) => r.answer).map((r) => r.name), refused = rows.filter((r) => r.error).map((r) => r.name);
        $('status').textContent = `${what} done (${m.si ? 'SI' : 'nondimensional'}): ${done.join(', ') || 'no criterion'}` +
            (refused.length ? `; refused: ${refused.join(', ')}` : '') + '.';
    } catch (e) {
        if (e.name !== 'AbortError') showError(e, [form, $('system-form')], $(kind + '-error'));
        else {
            $(kind + '-error').textContent = 'Cancelled: the table shows the last finished design.';
            $('status').textContent = `${what} cancelled at ${Math.round(($(kind + '-progress-bar').value || 0) * 100)} %: ` +
                'the table shows the last finished run.';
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

/* Overlay of the designs' primary amplitude on the range of their run:
 * for an inverse design the exact curves, whose peaks the target is
 * judged on (the equivalent ones if the server refuses that many). */
async function drawDesigns(ds) {
    const entries = ds.entries.filter((e) => e.d);
    if (!entries.length) return;
    const requests = entries.map((e) => appliedRequest(e.d, ds));
    try {
        ds.curvesMethod = ds.kind === 'inverse' ? 'time-domain' : 'equivalent';
        ds.curves = await store.curves(requests, ds.model, ds.curvesMethod).catch((e) => {
            if (ds.curvesMethod === 'equivalent' || !e.problem) throw e;
            ds.curvesMethod = 'equivalent';
            return store.curves(requests, ds.model);
        });
        renderDesigns(ds, si(), designActions);
    } catch (e) {
        showError(e, [$('system-form')], $(ds.kind + '-error'));
    }
}
