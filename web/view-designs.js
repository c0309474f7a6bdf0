/* The designs card: the table of a design or inverse design run (one row a
 * criterion, then the viscous baseline), and its designs' curves. */
import {eng} from './format.js';
import {tidy, view} from './units.js';
import {$, button, headedRow, setHead} from './view-cards.js';
import {COLORS, curveStyle, draw} from './view-plots.js';

/* The rows of a run (ROWS: {key, name, answer | error} per criterion),
 * then the viscous baseline the server answered with them (the best μ = 0
 * absorber); FIRST, the first answer, echoes the structure, the target and
 * the uncontrolled peak. */
export function entriesOf(kind, rows) {
    const first = rows.find((r) => r.answer);
    const entries = rows.map((row) => ({name: row.name, key: row.key, d: row.answer, error: row.error}));
    const given = rows.find((r) => r.answer && r.answer.viscous_baseline);
    if (given) {
        const b = given.answer.viscous_baseline;
        entries.push({name: 'viscous baseline (best μ = 0)', key: 'baseline', d: Object.assign({}, b, {
            mu: 0, linear: true, meets_target: kind === 'inverse' ? b.peak.y1 <= first.answer.ya : undefined})});
    }
    return {entries, first: first ? first.answer : null, baseline: !!given};
}

const exactOf = (d) => d.peak_exact || (d.linear ? d.peak : null);
const pct = (x) => `${Math.abs(x * 100).toFixed(2)} %`;

/* The verdict on design D of run DS in words: against the target (the
 * API's meets_target and target_margin) or against the viscous absorber,
 * and what it is when μ = 0. */
function verdict(ds, d, v, baseline) {
    const collapses = d.mu === 0 && !d.linear ? '; collapses to the viscous absorber (μN = 0)' : '';
    const exact = exactOf(d);
    if (ds.kind === 'inverse') {
        const target = eng(v.si ? ds.first.physical.max_displacement : ds.first.ya, v.u.len);
        if (d.meets_target === null) return 'not certified: ' + d.meets_target_reason;
        const meets = d.meets_target !== undefined ? d.meets_target : exact && exact.y1 <= ds.first.ya;
        if (meets == null) return 'not checked (no exact peak)';
        const margin = d.target_margin != null ? d.target_margin : exact ? 1 - exact.y1 / ds.first.ya : null;
        const where = d.robustness ? 'over the force range' : 'in the exact motion';
        const by = margin == null ? '' : meets ? ` with ${pct(margin)} margin` : ` by ${pct(margin)}`;
        return (meets ? `yes: meets ${target} ${where}` : `NO: exceeds ${target} ${where}`) + by + collapses;
    }
    if (d === baseline) return 'the best purely viscous absorber of this mass';
    if (!exact) return 'no exact peak: Apply, then Exact check';
    const b = baseline && baseline.peak.y1, ratio = b ? exact.y1 / b - 1 : null;
    const vs = ratio == null ? '' : `, ${pct(ratio)} ${ratio <= 0 ? 'below' : 'above'} the viscous absorber`;
    return `exact peak ${eng(v.of(exact, 'y1'), v.u.len)}${vs}` + collapses;
}

/* The table's columns, deciding ones first: [name, cell(d, entry)], each
 * cell a raw value with its unit, for the screen, the CSV and the report
 * alike.  STROKE(entry, method): the largest stroke of its curve by that
 * method, or null. */
function columns(ds, v, stroke) {
    const first = ds.first, len = v.u.len;
    const baseline = (ds.entries.find((e) => e.key === 'baseline') || {}).d;
    const cols = [[ds.kind === 'inverse' ? 'meets target (exact)' : 'verdict', (d) => [verdict(ds, d, v, baseline), 'text']]];
    if (ds.kind === 'inverse') cols.push([v.si ? 'target x1' : 'target ya', () => [v.si ? first.physical.max_displacement : first.ya, len]]);
    cols.push([v.si ? 'peak x1, exact' : 'peak |Y1|, exact', (d) => [exactOf(d) ? v.of(exactOf(d), 'y1') : null, len]]);
    if (ds.entries.some((e) => e.d && e.d.robustness)) {
        const worst = (d) => d.robustness && d.robustness.worst;
        cols.push([v.si ? 'worst x1 over the force range (exact)' : 'worst |Y1| over the force range (exact)',
                   (d) => [worst(d) ? v.len(worst(d).amplification * worst(d).fe) : null, len]],
                  [v.si ? 'worst at force F0' : 'worst at fe', (d) => [worst(d) ? v.force(worst(d).fe) : null, v.u.force]]);
    }
    cols.push(['largest stroke (equivalent)', (d, e) => [stroke(e, 'equivalent'), len]],
              ['largest stroke (exact)', (d, e) => [stroke(e, 'exact'), len]]);
    if (ds.kind === 'inverse') cols.push([v.si ? 'm2 (kg)' : 'r', (d) => (v.si ? [d.m2, 'kg'] : [d.r, ''])]);
    cols.push([v.si ? 'f2 (Hz)' : 'ωa', (d) => (v.si ? [v.freq(d.omega_a), 'Hz'] : [d.omega_a, ''])],
              [v.si ? 'ζ2 (%)' : 'ξ2', (d) => (v.si ? [tidy(d.xi2 * 100), '%'] : [d.xi2, ''])],
              [v.si ? 'slip force μN' : 'μ', (d) => [v.force(d.mu || 0), v.si ? 'N' : '']]);
    if (v.si) cols.push(['k2', (d) => [d.k2, 'N/m']], ['c2', (d) => [d.c2, 'N s/m']]);
    cols.push([v.si ? 'peak x1, equivalent' : 'peak |Y1|, equivalent', (d) => [v.of(d.peak, 'y1'), len]],
              ['exact − equivalent', (d) => {
                  const x = exactOf(d);
                  return [x ? Number(((x.y1 / d.peak.y1 - 1) * 100).toFixed(2)) : null, '%'];
              }]);
    if (ds.kind === 'design') cols.push([v.si ? 'without FTMD' : 'without FTMD |Y1|', () => [v.of(first, 'y1_uncontrolled_peak'), len]]);
    return cols;
}
export const cellText = ([val, unit]) => (unit === 'text' ? val : eng(val, unit));

/* The run DS as a table, in SI or not: column names and named rows of
 * cells (the CSV's and the report's too); null while DS has no SI members
 * to show. */
export function designTable(ds, si) {
    const v = view(si, ds.first);
    if (!v) return null;
    const drawn = ds.entries.filter((e) => e.d);
    const stroke = (e, method) => {
        const a = ds.curves && ds.curves[method] && ds.curves[method][drawn.indexOf(e)];
        const s = a && v.of(a, 'stroke').filter(Number.isFinite);
        return s && s.length ? Math.max(...s) : null;
    };
    const cols = columns(ds, v, stroke);
    return {v, columns: ['design'].concat(cols.map((c) => c[0])),
            rows: ds.entries.map((e) => Object.assign({cells: e.d ? cols.map((c) => c[1](e.d, e)) : null}, e))};
}

/* ACTIONS.apply(d, name) and ACTIONS.pin(name, d) act on a row. */
export function renderDesigns(ds, si, actions) {
    const t = ds && designTable(ds, si);
    if (!t) return;
    const table = $('design-table');
    const cols = [t.columns[0], 'actions'].concat(t.columns.slice(1));
    setHead(table, cols);
    table.tHead.rows[0].cells[1].className = 'actions';
    const m = ds.model, r = m.si ? m.ratios.r : m.request.system.r;
    table.caption.textContent = ds.kind === 'design'
        ? `Optimum designs for the structure and mass ratio (${t.v.si ? eng(r * 100, '%') : 'r = ' + eng(r, '')})`
        : 'Smallest absorbers that meet the target';
    table.tBodies[0].innerHTML = '';
    const notes = [];
    for (const row of t.rows) {
        const tr = headedRow(table, row.name);
        if (!row.d) {
            const td = tr.insertCell();
            td.colSpan = cols.length - 1;
            td.className = 'error';
            td.textContent = row.error;
            continue;
        }
        if (row.key === 'baseline') tr.className = 'baseline';
        const cell = tr.insertCell();
        cell.className = 'actions';
        for (const c of row.cells) {
            const td = tr.insertCell();
            td.textContent = cellText(c);
            if (c[1] === 'text') td.className = /^NO/.test(c[0]) ? 'verdict over' : 'verdict';
        }
        if (!row.d.peak_exact && !row.d.linear) notes.push(row.name);
        cell.append(button('Apply', `Apply the ${row.name} design to the response`, () => actions.apply(row.d, row.name), 'apply'),
                    button('Pin', `Pin the ${row.name} design for the side-by-side comparison`,
                           () => actions.pin(row.name, row.d), 'pin'));
    }
    const parts = [];
    if (notes.length) parts.push(`No exact peak from this server for ${notes.join(', ')}: Apply a design, then use ` +
                                 '"Exact check" on the response to compare with the exact time-domain solution.');
    if (ds.baseline) parts.push('Viscous baseline: server (optimal viscous absorber); μ = 0, so its peak is exact.');
    parts.push('Equal resonance designs for the stuck amplitude; its slipping peak can be higher (docs/physics.md §5).');
    $('design-notes').textContent = parts.join(' ');
    drawCurves(ds, si);
}

/* The designs' primary amplitude over the range, from DS.curves (one
 * answer an entry with a design: exact curves when the run asked for
 * them), each design's certified exact peak marked in its colour. */
export function drawCurves(ds, si) {
    if (!ds.curves) return;
    const entries = ds.entries.filter((e) => e.d);
    const answers = ds.curves[ds.curvesMethod === 'time-domain' ? 'exact' : 'equivalent'];
    const v = view(si, answers[0]);
    if (!v) return;
    const x = v.of(answers[0], 'omega');
    const how = ds.curvesMethod === 'time-domain' ? 'exact' : 'equivalent';
    const series = entries.map((e, i) => Object.assign({label: `${e.name} (${how})`, unit: v.u.len}, curveStyle(i)));
    const data = [x].concat(answers.map((a) => v.of(a, 'y1')));
    /* the marker sits on the nearest plotted frequency */
    const nearest = (at) => x.reduce((best, xi, i) => (Math.abs(xi - at) < Math.abs(x[best] - at) ? i : best), 0);
    entries.forEach((e, i) => {
        const p = exactOf(e.d);
        const at = p && v.of(p, 'omega');
        if (!p || at < x[0] || at > x[x.length - 1]) return;  /* off the plotted range */
        const k = nearest(at);
        const stroke = curveStyle(i).stroke;
        series.push({label: `${e.name}: exact peak`, unit: v.u.len, stroke, width: 0, paths: () => null,
                     points: {show: true, size: 9, fill: stroke}});
        data.push(x.map((_, j) => (j === k ? v.of(p, 'y1') : null)));
    });
    if (ds.kind === 'design') {
        series.push({label: 'without FTMD', stroke: COLORS.none, dash: [2, 4], width: 1, unit: v.u.len});
        data.push(v.of(answers[0], 'y1_uncontrolled'));
    } else {
        const target = v.si ? ds.first.physical.max_displacement : ds.first.ya;
        series.push({label: 'target', stroke: COLORS.target, dash: [2, 3], unit: v.u.len});
        data.push(x.map(() => target));
    }
    /* Without the absorber the peak is ~1/(2 ξ1) times higher: cut the
     * axis above the designs' peaks so that they can be told apart. */
    const peaks = entries.map((e) => v.of(e.d.peak, 'y1'));
    draw('designs', {label: v.xLabel, unit: v.u.freq}, series, data,
         {amplitude: true, yLabel: v.lenName(1), yUnit: v.u.len, yMax: 2 * Math.max(...peaks)});
}
