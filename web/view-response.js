/* The frequency response card (with its exact check and range guard) and
 * the limit friction card, drawn from one /response answer. */
import {eng} from './format.js';
import {view} from './units.js';
import {$} from './view-cards.js';
import {accelUnit} from './view-form.js';
import {COLORS, clickPicks, draw, showValue, splitByRegime} from './view-plots.js';

/* RESPONSE {answer, model} and the EXACT check {answer, indices} (or
 * null), in SI or not; a click on the plot calls ONPICK with the
 * frequency under the cursor. */
export function renderResponse(response, exact, si, onPick) {
    if (!response) return;
    const a = response.answer, v = view(si, a);
    if (!v) return;
    const x = v.of(a, 'omega'), y1 = v.of(a, 'y1');
    const split = splitByRegime(y1, a.regime);
    const L = v.lenName;
    const series = [
        {label: `${L(2)} absorber`, stroke: COLORS.y2, width: 1, unit: v.u.len},
        {label: `${L(1)} without FTMD`, stroke: COLORS.none, dash: [2, 4], unit: v.u.len},
        {label: `${L(1)} with FTMD, stick (solid)`, stroke: COLORS.stick, unit: v.u.len},
        {label: `${L(1)} with FTMD, slip (dashed)`, stroke: COLORS.slip, dash: [8, 4], unit: v.u.len},
        {label: 'stroke |x2 − x1|', stroke: COLORS.stroke, dash: [4, 2], width: 1.5, unit: v.u.len},
        {label: 'friction force', stroke: COLORS.force, dash: [12, 3, 2, 3], width: 1.5, scale: 'F', unit: v.u.force},
    ];
    const data = [x, v.of(a, 'y2'), v.of(a, 'y1_uncontrolled'), split.stick, split.slip,
                  v.of(a, 'stroke'), v.of(a, 'friction_force')];
    const scales = [{key: 'F', label: 'friction force', unit: v.u.force}];
    const au = accelUnit(v);
    const acc = $('accel').checked && a.acceleration ? v.of(a, 'acceleration').map((y) => y / au.size) : null;
    if (acc) {
        series.push({label: 'primary acceleration', stroke: COLORS.acc, dash: [1, 3], width: 2, scale: 'A', unit: au.unit});
        data.push(acc);
        scales.push({key: 'A', label: 'acceleration', unit: au.unit});
    }
    if (exact) {
        /* the exact x1 and stroke at the points checked */
        const at = (name) => {
            const pts = x.map(() => null), ex = v.of(exact.answer, name);
            exact.indices.forEach((idx, j) => { pts[idx] = ex[j]; });
            return pts;
        };
        series.push({label: `${L(1)} exact (time domain)`, stroke: COLORS.exact, width: 0, unit: v.u.len,
                     paths: () => null, points: {show: true, size: 7, fill: COLORS.exact}},
                    {label: 'stroke exact (time domain)', stroke: COLORS.stroke, width: 0, unit: v.u.len,
                     paths: () => null, points: {show: true, size: 6, fill: '#fff'}});
        data.push(at('y1'), at('stroke'));
    }
    /* The uncontrolled resonance is ~1/(2 ξ1) times higher: clip it
     * above the curves with the absorber so that those stay readable. */
    const top = Math.max(...[1, 3, 4, 5].flatMap((j) => data[j].filter((y) => y != null)));
    draw('response', {label: v.xLabel, unit: v.u.freq}, series, data,
         {amplitude: true, yLabel: 'amplitude', yUnit: v.u.len, scales, hooks: {ready: [clickPicks(onPick)]}, yMax: 1.15 * top});
    const pk = a.peak;
    $('peak').textContent = `Peak ${L(1)} = ${showValue(v.of(pk, 'y1'), v.u.len)} at ${v.freqName} = ` +
        `${showValue(v.of(pk, 'omega'), v.u.freq)} (${a.method} method)` +
        (v.si ? `; |Y1| = ${eng(pk.y1, '')}, ω = ${eng(pk.omega, '')}.` : '.') +
        largestStroke(Math.max(...v.of(a, 'stroke')), v) +
        (v.si ? `; slip force μN = ${showValue(v.force(a.system.mu), 'N')}.` : `; slip force μ = ${eng(a.system.mu, '')}.`) +
        (acc ? ` Peak acceleration ${showValue(Math.max(...acc), au.unit)} (${a.method}, the server's).` : '');
    renderExactReadout(response, exact, si);
    rangeGuard(a, v);
    renderMulim(a, v);
}

/* " Largest stroke S", or that there is none: stuck at every frequency. */
const largestStroke = (s, v) => (s > 0 ? ` Largest stroke ${showValue(s, v.u.len)} (${v.si ? 'equivalent' : 'equivalent, in x_s'})`
                                        : ' No stroke: the absorber sticks at every frequency of the range');

function renderExactReadout(response, exact, si) {
    if (!exact || !response) { $('exact-readout').textContent = ''; return; }
    const a = response.answer, ex = exact.answer, v = view(si, ex);
    if (!v) return;
    const signed = (x, y) => { const d = (x / y - 1) * 100; return `${d >= 0 ? '+' : ''}${d.toFixed(1)} %`; };
    const bad = ex.converged.filter((c) => !c).length;
    /* the stroke compared at the same points (the equivalent one at them) */
    const strokeEx = Math.max(...v.of(ex, 'stroke')), strokeEq = Math.max(...exact.indices.map((i) => v.of(a, 'stroke')[i]));
    $('exact-readout').textContent = `Exact check (time domain, ${exact.indices.length} points): largest sampled ` +
        `${v.lenName(1)} = ${showValue(v.of(ex.peak, 'y1'), v.u.len)} at ${v.freqName} = ` +
        `${showValue(v.of(ex.peak, 'omega'), v.u.freq)}, ${signed(ex.peak.y1, a.peak.y1)} against the ${a.method} peak; ` +
        `largest stroke ${showValue(strokeEx, v.u.len)} exact against ${showValue(strokeEq, v.u.len)} ${a.method} at the same points` +
        (strokeEq > 0 ? ` (${signed(strokeEx, strokeEq)})` : '') + (bad ? `; ${bad} points did not converge.` : '.');
}

/* Range guard: a sampled maximum on the first or last point means the
 * true peak may lie outside the range. */
function rangeGuard(a, v) {
    let top = 0;
    a.y1.forEach((y, i) => { if (y > a.y1[top]) top = i; });
    const edge = top === 0 ? 'lower' : top === a.y1.length - 1 ? 'upper' : null;
    $('range-guard').hidden = !edge;
    if (!edge) return;
    $('range-guard-text').textContent = `The highest point lies on the ${edge} edge of the range ` +
        `(${v.freqName} = ${showValue(v.of(a, 'omega')[top], v.u.freq)}): the true peak may lie outside it, ` +
        'so the peak shown is only a lower bound.';
    $('widen').dataset.edge = edge;
}

/* In SI as forces: the slip force needed to stick (μlim N) against the
 * one chosen (μN), the normal force being the answer's. */
function renderMulim(a, v) {
    const lim = splitByRegime(v.force(a.mu_limit), a.regime);
    const [chosen, needed, unit] = v.si ? ['slip force μN (chosen)', 'slip force to stick μlim N', 'N'] : ['μ (chosen)', 'μlim', ''];
    draw('mulim', {label: v.xLabel, unit: v.u.freq}, [
        {label: chosen, stroke: COLORS.mu, dash: [6, 4], unit},
        {label: `${needed}, stick (solid)`, stroke: COLORS.stick, unit},
        {label: `${needed}, slip (dashed)`, stroke: COLORS.slip, dash: [8, 4], unit},
    ], [v.of(a, 'omega'), a.omega.map(() => v.force(a.system.mu)), lim.stick, lim.slip],
    {yLabel: v.si ? 'slip force' : 'μ', yUnit: unit});
}
