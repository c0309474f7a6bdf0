/* Exports: CSV of the response (the API's numbers as answered) and of the
 * design and comparison tables, PNG of any plot. */
import {ND} from './model.js';
import {unitsOf, view} from './units.js';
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
 * form model; REF, the server's reading of its system, or null). */
function csvPreamble(title, m, ref, version) {
    const lines = [`# ftmd ${version || ''} — ${title}`.replace('  ', ' ')];
    const sys = ref ? ref.system : m.request.system;
    if (sys) lines.push('# system (nondimensional): ' + ND.map((k) => `${k}=${sys[k]}`).join(', '));
    if (m.si) {
        const p = m.request.physical;
        lines.push(`# physical: m1=${p.m1} kg, k1=${p.k1} N/m, c1=${p.c1} N s/m, m2=${p.m2} kg, k2=${p.k2} N/m, ` +
                   `c2=${p.c2} N s/m, mu=${p.mu}, normal_force=${p.normal_force} N, force=${p.force} N`);
        if (ref) {
            const u = unitsOf(ref);
            lines.push(`# scales: x_s = N/k1 = ${u.len} m, omega1 = ${2 * Math.PI * u.freq} rad/s, f1 = ${u.freq} Hz`);
        }
    }
    return lines;
}
const csvLine = (cells) => cells.map((c) => (/[",\n]/.test(String(c)) ? `"${String(c).replace(/"/g, '""')}"` : String(c))).join(',');

/* The current curves, numbers as the API gave them (shortest round-trip
 * form of each double), empty where the API said null (unbounded).  In SI
 * every column is in SI units: the answer's SI members, and the
 * uncontrolled amplitude in the metres of its twins (units.js). */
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
    const lines = csvPreamble(`frequency response, ${a.method} method`, m, a, state.version);
    lines.push(csvLine(cols.map((c) => c[0])));
    for (let i = 0; i < a.omega.length; i++)
        lines.push(cols.map((c) => (c[1][i] == null ? '' : String(c[1][i]))).join(','));
    downloadLines('ftmd-response.csv', lines);
}
/* A table ({columns, rows: [{name, cells}]}) of CARD (store.js) as CSV,
 * each column named with the unit of its cells (taken from the first row). */
function tableCsv(name, title, table, card, state) {
    const rows = table.rows.filter((r) => r.cells);
    const first = rows[0];
    const columns = table.columns.map((c, j) => {
        const unit = j > 0 && first ? first.cells[j - 1][1] : '';
        return unit && unit !== 'text' && !c.endsWith(`(${unit})`) ? `${c} (${unit})` : c;
    });
    const lines = csvPreamble(title, card.model, card.reading, state.version);
    lines.push(csvLine(columns));
    for (const r of rows) lines.push(csvLine([r.name].concat(r.cells.map(([val, unit]) => (val == null ? '' : unit === 'text' ? val : String(val))))));
    downloadLines(name, lines);
}
export function designsCsv(state, si) {
    const ds = state.designs;
    const table = ds && designTable(ds, si);
    if (table) tableCsv('ftmd-designs.csv', ds.kind === 'design' ? 'designs' : 'inverse designs', table, ds, state);
}
export function compareCsv(state, si) {
    const c = state.compare;
    const table = c && state.pins.length && compareTable(state.pins, c.answers, si);
    if (table) tableCsv('ftmd-pinned-designs.csv', 'pinned designs', table, c, state);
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
