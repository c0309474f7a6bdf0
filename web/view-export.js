/* Exports: CSV of the response (the API's numbers as answered) and of the
 * design and comparison tables, PNG of any plot. */
import {relative, second} from './derive.js';
import {ND} from './model.js';
import {tidy, unitsOf, view} from './units.js';
import {$} from './view-cards.js';
import {compareTable} from './view-compare.js';
import {designTable} from './view-designs.js';
import {plotTitle, plots} from './view-plots.js';

function download(name, blob) {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = name;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}
const downloadLines = (name, lines) => download(name, new Blob([lines.join('\n') + '\n'], {type: 'text/csv'}));

/* Leading comment lines: what was computed, from which inputs (M, the
 * form model; REF, the server's reading of its system, or null).  A table
 * of designs (DESIGNS) lists only the structure here: each row carries
 * its own absorber. */
function csvPreamble(title, m, ref, version, designs) {
    const lines = [`# ftmd ${version || ''} — ${title}`.replace('  ', ' ')];
    const sys = ref ? ref.system : m.request.system;
    const nd = designs ? ['xi1', 'fe'].concat(designs === 'design' ? ['r'] : []) : ND;
    if (sys && designs !== 'pins') lines.push(`# ${designs ? 'structure' : 'system'} (nondimensional): ` + nd.map((k) => `${k}=${sys[k]}`).join(', '));
    if (m.si && designs !== 'pins') {
        const p = m.request.physical;
        const absorber = designs ? '' : `, m2=${p.m2} kg, k2=${p.k2} N/m, c2=${p.c2} N s/m, mu=${p.mu}`;
        lines.push(`# ${designs ? 'structure' : 'physical'}: m1=${p.m1} kg, k1=${p.k1} N/m, c1=${p.c1} N s/m${absorber}, ` +
                   `normal_force=${p.normal_force} N, force=${p.force} N`);
        if (ref) {
            const u = unitsOf(ref);
            lines.push(`# scales: x_s = N/k1 = ${u.len} m, omega1 = ${2 * Math.PI * u.freq} rad/s, f1 = ${u.freq} Hz`);
        }
    }
    if (designs && designs !== 'pins') lines.push('# each row: that design\'s absorber (its columns), on this structure');
    return lines;
}
const csvLine = (cells) => cells.map((c) => (/[",\n]/.test(String(c)) ? `"${String(c).replace(/"/g, '""')}"` : String(c))).join(',');
/* Named columns [[header, values]] as CSV lines, null as empty. */
const columnLines = (cols, n) => [csvLine(cols.map((c) => c[0]))].concat(
    Array.from({length: n}, (_, i) => cols.map((c) => (c[1][i] == null ? '' : String(c[1][i]))).join(',')));

/* The current curves, numbers as the API gave them (shortest round-trip
 * form of each double), empty where the API said null (unbounded).  In SI
 * every column is in SI units: the answer's SI members, and the
 * uncontrolled amplitude in the metres of its twins (units.js).  With the
 * exact check, its points (empty elsewhere); with the acceleration shown,
 * its column. */
export function responseCsv(state, si) {
    if (!state.response) return;
    const {answer: a, model: m} = state.response;
    const v = view(si, a);
    const cols = v && v.si
        ? [['frequency_hz (Hz)', a.frequency_hz], ['x1 (m)', a.x1], ['x2 (m)', a.x2],
           ['x1_uncontrolled (m)', v.of(a, 'y1_uncontrolled')], ['mu_limit (-)', a.mu_limit], ['regime', a.regime],
           ['stroke_m (m)', a.stroke_m], ['friction_force_n (N)', a.friction_force_n]]
        : [['omega (-)', a.omega], ['y1 (x_s)', a.y1], ['y2 (x_s)', a.y2], ['y1_uncontrolled (x_s)', a.y1_uncontrolled],
           ['mu_limit (-)', a.mu_limit], ['regime', a.regime], ['stroke (x_s)', a.stroke],
           ['friction_force (units of the normal force)', a.friction_force]];
    const len = v.si ? 'm' : 'x_s';
    if (state.exact) {
        const at = (name) => {
            const out = a.omega.map(() => null), ex = v.of(state.exact.answer, name);
            state.exact.indices.forEach((idx, j) => { out[idx] = ex[j]; });
            return out;
        };
        cols.push([`${v.si ? 'x1' : 'y1'}_exact (${len})`, at('y1')], [`stroke_exact (${len})`, at('stroke')]);
    }
    if ($('accel').checked && a.acceleration)
        cols.push([`acceleration_1 (${v.si ? 'm/s²' : 'x_s ω1²'})`, v.of(a, 'acceleration').map(tidy)]);
    const lines = csvPreamble(`frequency response, ${a.method} method` + (state.exact ? ', with the exact check' : ''), m, a, state.version);
    downloadLines('ftmd-response.csv', lines.concat(columnLines(cols, a.omega.length)));
}
/* The time history (/simulate) as answered: time, displacements, the
 * friction force and regime, the stroke x2 − x1 and, when shown, the
 * primary's acceleration (second differences, derive.js). */
export function simCsv(state, si) {
    if (!state.sim) return;
    const {answer: a, model: m} = state.sim;
    const v = view(si, a);
    if (!v) return;
    const [len, n] = v.si ? ['m', 'x'] : ['x_s', 'y'];
    const t = v.of(a, 't'), y1 = v.of(a, 'y1'), y2 = v.of(a, 'y2');
    const cols = [[v.si ? 'time_s (s)' : 't (1/ω1)', t], [`${n}1 (${len})`, y1], [`${n}2 (${len})`, y2],
                  [`stroke ${n}2 − ${n}1 (${len})`, relative(y1, y2).map(tidy)],
                  [v.si ? 'friction_force_n (N)' : 'friction_force (units of the normal force)', v.of(a, 'friction_force')],
                  ['regime', a.regime]];
    if ($('accel').checked) cols.push([`acceleration_1 (${v.si ? 'm/s²' : 'x_s ω1²'})`, second(t, y1).map((x) => (x == null ? null : tidy(x)))]);
    const at = `${v.freqName} = ${v.of(a, 'omega')} ${v.u.freq}`.trim();
    const lines = csvPreamble(`time history at ${at}`, m, null, state.version);
    downloadLines('ftmd-time-history.csv', lines.concat(columnLines(cols, t.length)));
}
/* A table ({columns, rows: [{name, cells}]}) as CSV after the comment
 * LINES, each column named with the unit of its cells (taken from the
 * first row; "-" for a ratio). */
function tableCsv(name, table, lines) {
    const rows = table.rows.filter((r) => r.cells);
    const first = rows[0];
    const columns = table.columns.map((c, j) => {
        const unit = j > 0 && first ? first.cells[j - 1][1] || '-' : '';
        return unit && unit !== 'text' && !c.endsWith(`(${unit})`) ? `${c} (${unit})` : c;
    });
    lines.push(csvLine(columns));
    for (const r of rows) lines.push(csvLine([r.name].concat(r.cells.map(([val, unit]) => (val == null ? '' : unit === 'text' ? val : String(val))))));
    downloadLines(name, lines);
}
export function designsCsv(state, si) {
    const ds = state.designs;
    const table = ds && designTable(ds, si);
    if (table) tableCsv('ftmd-designs.csv', table, csvPreamble(ds.kind === 'design' ? 'designs' : 'inverse designs',
                                                               ds.model, ds.reading, state.version, ds.kind));
}
export function compareCsv(state, si) {
    const c = state.compare;
    const table = c && state.pins.length && compareTable(state.pins, c.answers, si, c.exact);
    /* each pin is a whole system of its own: its parameters as sent */
    const own = state.pins.map((p) => `# ${p.label}: ` + Object.entries(p.request.physical || p.request.system)
        .map(([k, x]) => `${k}=${x}`).join(', ') + (p.request.physical ? ' (SI: kg, N/m, N s/m, N)' : ' (nondimensional)'));
    if (table) tableCsv('ftmd-pinned-designs.csv', table, csvPreamble('pinned designs', c.model, null, state.version, 'pins').concat(own));
}

export function png(name) {
    const u = plots[name];
    if (!u) return;
    const src = u.ctx.canvas;
    const title = plotTitle(name);
    const legend = u.series.slice(1).map((s) => s.label);
    const pad = 30 * devicePixelRatio;
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height + 2 * pad;
    const g = c.getContext('2d');
    g.fillStyle = '#fff';
    g.fillRect(0, 0, c.width, c.height);
    g.fillStyle = '#000';
    g.font = `${14 * devicePixelRatio}px sans-serif`;
    g.fillText(title, 10, pad * 0.7);
    g.drawImage(src, 0, pad);
    let x = 10;
    g.font = `${11 * devicePixelRatio}px sans-serif`;
    u.series.slice(1).forEach((s, i) => {
        g.fillStyle = s._stroke || '#000';
        g.fillText('— ' + legend[i], x, c.height - pad * 0.3);
        x += g.measureText('— ' + legend[i]).width + 14;
    });
    c.toBlob((b) => download(`ftmd-${name}.png`, b), 'image/png');
}
