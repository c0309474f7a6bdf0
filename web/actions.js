/* What the page's buttons do: each action takes the inputs (the form's, or
 * those a card was computed from), asks the store, keeps the answer in the
 * store's state and has a view draw it.  A card's key says when the form
 * no longer matches it (store.js). */
import {parseNumber} from './format.js';
import {appliedRequest, designSystem, forceRange, model, shown, stillApplied} from './model.js';
import * as store from './store.js';
import {view} from './units.js';
import {$, busy, say, sayStale, showStale} from './view-cards.js';
import {clearErrors, markField, showError, showLocalErrors} from './view-errors.js';
import {readValues, saveUrl, showDerived, si} from './view-form.js';
import {remove} from './view-plots.js';
import {renderCompare} from './view-compare.js';
import {renderDesigns} from './view-designs.js';
import {renderResponse} from './view-response.js';
import {renderRobust} from './view-robust.js';
import {renderSim} from './view-sim.js';

const {state} = store;
export const current = () => model(readValues());

export function markStale() {
    const m = current();
    const stale = store.CARDS.filter((name) => store.isStale(name, m));
    for (const name of store.CARDS) showStale(name, stale.includes(name));
    sayStale(stale);
}
function fresh(name, m) { store.setFresh(name, m); markStale(); }
export const keepUrl = () => saveUrl(state.atUser, state.designs && state.designs.kind, state.pins);
const setStatus = (text) => say('response', text);
const REFUSED = 'Response refused: see the marked field. The cards still show the last computation, marked out of date.';

/* The response and the time history again (the acceleration box). */
export function renderMotion() {
    renderResponse(state.response, state.exact, si(), pickFrequency);
    renderSim(state.sim, si());
}
/* Every card again, in the units the page is in. */
export function renderAll() {
    const on = si();
    renderMotion();
    renderDesigns(state.designs, on, designActions);
    renderCompare(state.pins, state.compare, on, unpin);
    renderRobust(state.robust, state.appliedDesign, on);
}

/* A click on the response plot: the time history there. */
function pickFrequency(at) {
    $('sim-at').value = shown(Number(at.toPrecision(6)));
    state.atUser = true;
    simulate();
}

let computeRun = 0;
/* Compute: the response of the inputs V, then (FOLLOW) everything that
 * follows the system, the time history and the robustness, so that no
 * card is left behind.  The answer, or null. */
export async function compute(values = readValues(), follow = true) {
    clearErrors($('system-form'));
    const m = model(values);
    if (m.errors.length) {
        showLocalErrors(m.errors);
        setStatus(REFUSED);
        return null;
    }
    const run = ++computeRun;
    $('compute').disabled = true;
    busy(['response', 'mulim'], true);
    setStatus('Response computing…');
    try {
        const a = await store.response(m);
        if (run !== computeRun) return null;
        state.response = {answer: a, model: m, values};
        state.exact = null;
        say('exact', null);
        renderResponse(state.response, null, si(), pickFrequency);
        store.setFresh('response', m);
        store.setFresh('mulim', m);
        const notes = [];
        if (a.ambiguous) notes.push(`${a.ambiguous.length} frequencies with two slip roots (check with time domain)`);
        if (a.converged && a.converged.includes(false)) notes.push('some frequencies did not converge');
        setStatus(`Response: ${a.omega.length} points, ${a.method} method (${m.si ? 'SI' : 'nondimensional'}).` +
                  (notes.length ? ' ' + notes.join('; ') + '.' : ''));
        keepUrl();
        if (follow) {
            if (!state.atUser) $('sim-at').value = shown(Number(view(m.si, a).of(a.peak, 'omega').toPrecision(6)));
            await Promise.all([simulate(), robustness(m, values, a)]);
        }
        return a;
    } catch (e) {
        setStatus(REFUSED);
        showError(e, [$('system-form')], $('system-error'), m);
        return null;
    } finally {
        if (run === computeRun) {
            busy(['response', 'mulim'], false);
            $('compute').disabled = false;
            markStale();
        }
    }
}

/* The exact check: a time-domain response on a subset of the response
 * frequencies (at most this many: the server's step budget), drawn as
 * points over the equivalent curve. */
const EXACT_POINTS = 81;
export async function exactCheck() {
    if (!state.response) return;
    const {answer: a, model: m} = state.response;
    const step = Math.max(1, Math.ceil(a.omega.length / EXACT_POINTS));
    const indices = a.omega.map((_, i) => i).filter((i) => i % step === 0 || i === a.omega.length - 1);
    $('exact-check').disabled = true;
    busy(['response'], true);
    $('exact-readout').textContent = 'Exact check running…';
    try {
        const ex = await store.exact(m, a, indices);
        if (state.response.answer !== a) return;
        state.exact = {answer: ex, indices};
        renderResponse(state.response, state.exact, si(), pickFrequency);
        say('exact', `Exact check: ${indices.length} points, time domain.`);
    } catch (e) {
        $('exact-readout').textContent = 'Exact check refused: ' + (e.message || e);
        say('exact', 'Exact check refused.');
    } finally {
        busy(['response'], false);
        $('exact-check').disabled = false;
    }
}

let simRun = 0;
export async function simulate(values = readValues()) {
    clearErrors($('sim-form'));
    const m = model(values);
    if (m.errors.length) return;
    const run = ++simRun;
    $('simulate').disabled = true;
    busy(['sim'], true);
    try {
        const a = await store.simulate(m);
        if (run !== simRun) return;
        state.sim = {answer: a, model: m, values};
        renderSim(state.sim, si());
        fresh('sim', m);
        keepUrl();
    } catch (e) {
        /* The page asks for the default periods: a budget refusal
         * there is a matter of the frequency. */
        if (e.problem && e.problem.field === '/periods')
            markField($('sim-at'), 'too many integration steps for the server at this frequency: choose a higher one');
        else showError(e, [$('sim-form'), $('system-form')], $('sim-error'), m);
    } finally {
        if (run === simRun) { busy(['sim'], false); $('simulate').disabled = false; }
    }
}

let robustRun = 0;
/* The robustness of the inputs V (model M), studied on the system as the
 * server read it in SOURCE, an answer to M (asked for when not given). */
export async function robustness(m, values, source) {
    if (m.errors.length) return;
    const run = ++robustRun;
    busy(['robust'], true);
    try {
        const src = source || (await store.convert(m)).answer;
        /* over the force range of the robust design applied, else of the form */
        const range = (stillApplied(src.system, state.appliedDesign) || {}).range || m.forceRange;
        const study = await store.robustnessStudy(src, range);
        if (run !== robustRun) return;
        state.robust = {study, source: src, model: m, values};
        renderRobust(state.robust, state.appliedDesign, si());
        fresh('robust', m);
    } catch (e) {
        if (run === robustRun) $('robust-readout').textContent = 'Robustness not computed: ' + (e.message || e);
    } finally {
        if (run === robustRun) busy(['robust'], false);
    }
}

/* ---- designs applied and pinned ---------------------------------------- */

export const designActions = {
    apply: applyDesign,
    pin: (name, d) => pin(name, appliedRequest(d, state.designs), d.peak_exact || (d.linear ? d.peak : null),
                          d.robustness && d.robustness.worst),
};

function applyDesign(d, name) {
    const ds = state.designs, v = view(si(), ds.first);
    if (!v) return null;
    state.applied = name;
    /* the force range (fractions of the design force) it was designed for */
    const range = d.robustness && forceRange(ds.values);
    state.appliedDesign = {system: designSystem(d, ds.first), robustness: d.robustness, range};
    /* six digits: a relative change of 1e-6 moves no peak visibly */
    const set = (id, val) => { $(id).value = String(Number(val.toPrecision(6))); };
    if (v.si) {
        set('si-f2', v.freq(d.omega_a));
        set('si-zeta2', d.xi2 * 100);
        set('si-slip', v.force(d.mu || 0));
        if (d.r !== undefined) set('si-ratio', d.r * 100);
        if (d.m2 !== undefined) set('si-m2', d.m2);
    } else {
        $('nd-omega_a').value = String(d.omega_a);
        $('nd-mu').value = String(d.mu || 0);
        $('nd-xi2').value = String(d.xi2);
        if (d.r !== undefined) $('nd-r').value = String(d.r);
    }
    showDerived(current());
    markStale();
    return compute().then((a) => {
        /* focus follows the keyboard user to what changed, and is told */
        $('h-response').focus();
        const what = a ? `Applied the ${name} design.` : `The ${name} design was refused: see the marked field.`;
        $('announce').textContent = a ? `${what} ${$('peak').textContent}` : what;
        say('apply', what);
    });
}

/* Pins the system REQUEST under LABEL, with the exact peak of its design
 * and its worst case over its force range (WORST, or none). */
export function pin(label, request, exact, worst) {
    const n = state.pins.filter((p) => p.label.startsWith(label)).length;
    /* plain data, short enough for the link: the peak without its humps */
    const peak = exact && {omega: exact.omega, y1: exact.y1, frequency_hz: exact.frequency_hz, x1: exact.x1};
    state.pins.push({label: n ? `${label} (${n + 1})` : label, request, exact: peak, worst: worst || null});
    return drawCompare().then(keepUrl);
}
function unpin(i) {
    state.pins.splice(i, 1);
    return drawCompare().then(keepUrl);
}
/* The pinned systems over the range of the inputs V. */
export async function drawCompare(values = readValues()) {
    const m = model(values);
    const table = $('compare-table');
    table.tBodies[0].innerHTML = '';
    table.tHead.innerHTML = '';
    if (!state.pins.length) {
        remove('compare');
        state.fresh.compare = null;
        markStale();
        return;
    }
    if (m.errors.length) return;
    busy(['compare'], true);
    try {
        const requests = state.pins.map((p) => p.request);
        const [answers, exact] = await Promise.all([store.curves(requests, m), store.exactCurves(requests, m)]);
        state.compare = {answers, exact, model: m, values, reading: store.readingOf(m)};
        renderCompare(state.pins, state.compare, si(), unpin);
        fresh('compare', m);
    } catch (e) {
        $('compare-hint').textContent = 'Refused: ' + (e.message || e);
    } finally {
        busy(['compare'], false);
    }
}

/* The range guard's button: half the range again on the edge the peak
 * was found on. */
export function widen() {
    const lo = si() ? 'si-from' : 'nd-from', hi = si() ? 'si-to' : 'nd-to';
    const from = parseNumber($(lo).value), to = parseNumber($(hi).value);
    const w = to - from;
    if ($('widen').dataset.edge === 'lower') $(lo).value = shown(Math.max(from / 2, from - w / 2));
    else $(hi).value = shown(to + w / 2);
    return compute();
}
