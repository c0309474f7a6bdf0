/* ftmd design page: forms -> POST to this server's JSON API -> uPlot charts.
 * Plain ES modules, no framework and no build step: every file the page
 * loads is embedded in ftmd-server.  uPlot was chosen because it is one
 * 50 kB file with no dependencies, draws thousands of points on a canvas
 * quickly, and has hover read-outs (its legend), zoom and click hooks built
 * in.
 *
 * The page holds no physics: in SI it sends `physical` requests and shows
 * the SI members of the answers, in nondimensional units `system` ones.
 * model.js turns the forms into requests, store.js holds the state and
 * sends them, the view-*.js files draw, actions*.js say what each button
 * does; this file wires them up and switches units. */
import {ND, inUnits, model, toND, toSI} from './model.js';
import * as store from './store.js';
import {compute, current, drawCompare, exactCheck, keepUrl, markStale, pin, renderAll, renderMotion, robustness,
        simulate, widen} from './actions.js';
import {cancelDesign, runDesign} from './actions-design.js';
import {$} from './view-cards.js';
import {clearErrors, clearField} from './view-errors.js';
import {loadPins, loadUrl, readValues, setRobust, setUnits, showDerived, si, syncMass, writeValues} from './view-form.js';
import {followWidth, plots, redrawAmplitudes, renderDataTable} from './view-plots.js';
import {buildReport} from './view-report.js';
import {compareCsv, designsCsv, png, responseCsv, simCsv} from './view-export.js';

const {state} = store;

/* ---- units: switching converts ------------------------------------------ */

/* The radio has already flipped: the inputs are rewritten in the new units
 * (to nondimensional by the server's reading of the SI inputs), and every
 * card is shown in them; one computed in nondimensional units is computed
 * again in SI (recomputeInSI).  What was out of date stays so. */
async function switchUnits() {
    const nowSI = si();
    const before = inUnits(readValues(), {}, !nowSI);
    const old = model(before);
    const wasFresh = store.CARDS.filter((n) => state.fresh[n] != null && !store.isStale(n, old));
    let patch = null;
    if (nowSI) patch = toSI(before);
    else if (!old.errors.length) {
        try {
            const c = await store.convert(old);
            patch = toND(before, c.answer, c.ids);
        } catch (e) { /* refused: the nondimensional inputs stay as they were */ }
    }
    if (patch) writeValues(patch);
    setUnits();
    clearErrors(document);
    const m = current();
    showDerived(m);
    if (nowSI) recomputeInSI(before);
    for (const n of wasFresh) state.fresh[n] = store.keyOf(n, m);
    renderAll();
    markStale();
    keepUrl();
}

/* Each card computed in nondimensional units, computed again from its own
 * inputs rewritten in SI, so that it shows the server's SI members; the
 * pins likewise.  BASE: the nondimensional inputs the switch converted. */
function recomputeInSI(base) {
    const again = (st) => {
        const patch = st && !st.model.si && toSI(st.values);
        return patch ? inUnits(st.values, patch, true) : null;
    };
    const r = again(state.response), hadExact = !!state.exact;
    if (r) compute(r, false).then((a) => { if (a && hadExact) exactCheck(); });
    const s = again(state.sim);
    if (s) simulate(s);
    const b = again(state.robust);
    if (b) robustness(model(b), b);
    const d = again(state.designs);
    if (d) runDesign(state.designs.kind, d);
    state.pins = state.pins.map((p) => {
        const v = p.request.system && Object.assign({}, base, Object.fromEntries(ND.map((k) => ['nd-' + k, String(p.request.system[k])])));
        const patch = v && toSI(v);
        return patch ? Object.assign({}, p, {request: model(inUnits(v, patch, true)).request}) : p;
    });
    const c = again(state.compare);
    if (c) drawCompare(c);
}

/* ---- wiring --------------------------------------------------------------- */

const refreshers = {
    response: () => compute(), mulim: () => compute(), sim: () => simulate(),
    designs: () => runDesign(state.designs.kind), compare: () => drawCompare(),
    robust: () => { const v = readValues(); return robustness(model(v), v); },
};
const on = (id, event, handler) => $(id).addEventListener(event, handler);
const submit = (id, handler) => on(id, 'submit', (e) => { e.preventDefault(); handler(); });

async function start() {
    const q = loadUrl();
    state.atUser = q.has('at');
    state.pins = loadPins(q);
    showDerived(current());
    store.version().then((v) => { state.version = v; }).catch(() => {});
    submit('system-form', () => compute());
    submit('sim-form', () => { state.atUser = true; simulate(); });
    submit('design-form', () => runDesign('design'));
    submit('inverse-form', () => runDesign('inverse'));
    for (const kind of ['design', 'inverse']) on('cancel-' + kind, 'click', () => cancelDesign(kind));
    for (const r of document.querySelectorAll('[name=units]')) r.addEventListener('change', switchUnits);
    on('des-robust', 'change', () => { setRobust(); markStale(); });
    for (const id of ['si-m1', 'si-m2', 'si-ratio']) on(id, 'input', () => syncMass(id));
    /* (a unit switch converts first, then marks: switchUnits) */
    const edited = (handler) => (e) => { if (e.target.name !== 'units') handler(); };
    const aside = document.querySelector('aside');
    aside.addEventListener('input', (e) => { if (e.target.id) clearField(e.target); });
    aside.addEventListener('input', edited(() => { showDerived(current()); markStale(); }));
    aside.addEventListener('change', edited(markStale));
    on('sim-at', 'input', markStale);
    on('logy', 'change', () => { redrawAmplitudes(); keepUrl(); });
    on('accel', 'change', () => { renderMotion(); keepUrl(); });
    on('accel-unit', 'change', () => { renderMotion(); keepUrl(); });
    on('csv', 'click', () => responseCsv(state, si()));
    on('designs-csv', 'click', () => designsCsv(state, si()));
    on('sim-csv', 'click', () => simCsv(state, si()));
    on('compare-csv', 'click', () => compareCsv(state, si()));
    on('exact-check', 'click', exactCheck);
    on('widen', 'click', widen);
    on('pin-current', 'click', () => {
        const m = current();
        if (!m.errors.length && (m.si || ND.every((k) => typeof m.request.system[k] === 'number')))
            pin('current system', m.request, null);
    });
    on('compare-clear', 'click', () => { state.pins = []; drawCompare().then(keepUrl); });
    const report = () => buildReport(state, si());
    on('print', 'click', () => { report(); window.print(); });
    submit('report-form', () => { report(); window.print(); });
    on('report-form', 'input', () => keepUrl());
    window.addEventListener('beforeprint', report);
    for (const b of document.querySelectorAll('button.png')) b.addEventListener('click', () => png(b.dataset.plot));
    for (const b of document.querySelectorAll('button.as-table')) {
        b.setAttribute('aria-controls', 'table-' + b.dataset.plot);
        b.addEventListener('click', () => {
            const box = $('table-' + b.dataset.plot);
            box.hidden = !box.hidden;
            b.setAttribute('aria-expanded', String(!box.hidden));
            renderDataTable(b.dataset.plot);
        });
    }
    for (const name of store.CARDS)
        $('card-' + name).querySelector('.refresh').addEventListener('click', () => refreshers[name]());
    followWidth(document.querySelector('main'));
    await compute();
    const table = q.get('table');
    if (table === 'design' || table === 'inverse') await runDesign(table);
    if (state.pins.length) await drawCompare();
    document.body.dataset.ready = 'true';
}

window.ftmdPlots = plots; /* for the browser tests: tick labels, sizes */
start();
