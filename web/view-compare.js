/* The pinned designs side by side: a table and the overlay of their
 * primary responses, each read from its own /response answer. */
import {tidy, view} from './units.js';
import {$, button, headedRow, setHead} from './view-cards.js';
import {curveStyle, draw} from './view-plots.js';
import {cellText} from './view-designs.js';

/* The columns, deciding ones first: [name, cell(answer, view, pin, its
 * exact answer or null)]. */
const COLUMNS = [
    ['exact peak (its design)', (a, v, p) => [p.exact ? v.of(p.exact, 'y1') : null, v.u.len]],
    ['worst over its force range (exact)', (a, v, p) => [p.worst ? v.len(p.worst.amplification * p.worst.fe) : null, v.u.len]],
    ['worst at force', (a, v, p) => [p.worst ? v.force(p.worst.fe) : null, v.u.force]],
    ['peak in range (equiv.)', (a, v) => [v.of(a.peak, 'y1'), v.u.len]],
    ['largest stroke (equiv.)', (a, v) => [Math.max(...v.of(a, 'stroke')), v.u.len]],
    ['largest stroke (exact)', (a, v, p, x) => [x ? Math.max(...v.of(x, 'stroke')) : null, v.u.len]],
    ['mass m2', (a, v) => (v.si ? [a.physical.m2, 'kg'] : [a.system.r, ''])],
    ['f2', (a, v) => (v.si ? [v.freq(a.system.omega_a), 'Hz'] : [a.system.omega_a, ''])],
    ['ζ2', (a, v) => (v.si ? [tidy(a.system.xi2 * 100), '%'] : [a.system.xi2, ''])],
    ['slip force μN', (a, v) => [v.force(a.system.mu), v.u.force]],
    ['k2', (a, v) => [v.si ? a.physical.k2 : null, 'N/m'], true],
    ['c2', (a, v) => [v.si ? a.physical.c2 : null, 'N s/m'], true],
];
const ND_NAMES = {'mass m2': 'r', f2: 'ωa', 'ζ2': 'ξ2', 'slip force μN': 'slip force μ'};

/* The comparison of PINS ([{label, exact, worst}]) from their ANSWERS
 * (and their EXACT answers, or null), in SI or not: column names and named
 * rows of cells; null while an answer has no SI members to show. */
export function compareTable(pins, answers, si, exact) {
    const views = answers.map((a) => view(si, a));
    if (views.some((v) => !v)) return null;
    /* the worst case over a force range only when a pin has one */
    const robust = pins.some((p) => p.worst);
    const cols = COLUMNS.filter((c) => (si || !c[2]) && (robust || !c[0].startsWith('worst')));
    return {columns: ['design'].concat(cols.map(([name]) => (si ? name : ND_NAMES[name] || name))),
            rows: pins.map((p, i) => ({name: p.label, cells: cols.map((c) => c[1](answers[i], views[i], p, exact && exact[i]))}))};
}

/* ONUNPIN(i) unpins the I-th. */
export function renderCompare(pins, compare, si, onUnpin) {
    if (!compare || compare.answers.length !== pins.length) return;
    const t = compareTable(pins, compare.answers, si, compare.exact);
    if (!t) return;
    const table = $('compare-table');
    setHead(table, t.columns.concat(['actions']));
    table.tHead.rows[0].lastChild.className = 'actions';
    table.tBodies[0].innerHTML = '';
    t.rows.forEach((row, i) => {
        const tr = headedRow(table, row.name);
        for (const c of row.cells) tr.insertCell().textContent = cellText(c);
        const cell = tr.insertCell();
        cell.className = 'actions';
        cell.appendChild(button('Unpin', `Unpin ${row.name}`, () => onUnpin(i)));
    });
    const answers = compare.answers, v = view(si, answers[0]);
    draw('compare', {label: v.xLabel, unit: v.u.freq}, pins.map((p, i) => Object.assign({label: p.label, unit: v.u.len}, curveStyle(i))),
         [v.of(answers[0], 'omega')].concat(answers.map((a) => v.of(a, 'y1'))),
         {amplitude: true, yLabel: v.lenName(1), yUnit: v.u.len});
}
