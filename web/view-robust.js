/* The robustness card: the study of store.js (robustnessStudy) against
 * the force level and the absorber's detuning, with the exact points a
 * design answer carries when that design is the system shown. */
import {eng} from './format.js';
import {stillApplied} from './model.js';
import {view} from './units.js';
import {$} from './view-cards.js';
import {COLORS, draw, showValue} from './view-plots.js';

/* The server's exact robustness of the APPLIED design, while SYS is it. */
function serverRobustness(sys, applied) {
    const a = stillApplied(sys, applied);
    return a && a.robustness;
}

/* The point of the design itself. */
const marker = (label) => ({label, stroke: COLORS.target, width: 0, paths: () => null,
                            points: {show: true, size: 12, fill: COLORS.target}, unit: ''});

/* ROBUST: {study, source} (source: the answer whose system was studied). */
export function renderRobust(robust, applied, si) {
    if (!robust) return;
    const {study: s, source} = robust;
    const v = view(si, source);
    if (!v) return;
    const levels = s.levels.map(v.force);
    let data = [levels, s.force, s.levels.map((fe, i) => (i === s.design ? s.force[i] : null))];
    const series = [
        {label: 'amplification (equivalent)', stroke: COLORS.stick, unit: ''},
        marker('design force'),
    ];
    const exact = serverRobustness(source.system, applied);
    if (exact) {
        data = uPlot.join([data, [exact.fe.map(v.force), exact.amplification]]);
        series.push({label: 'exact (server, design answer)', stroke: COLORS.exact, width: 0, paths: () => null,
                     points: {show: true, size: 8}, unit: ''});
    }
    draw('robust', {label: v.si ? 'force amplitude F0' : 'force ratio fe', unit: v.u.force}, series, data,
         /* in log over a decade or more (F0/4 to 4 F0); a narrower range fills the axis linearly */
         {logX: levels[levels.length - 1] / levels[0] >= 10, yLabel: 'peak x1 / (F0/k1)', yUnit: ''});
    draw('detune', {label: 'absorber detuning', unit: '%'}, [
        {label: 'amplification (equivalent)', stroke: COLORS.slip, dash: [8, 4], unit: ''},
        marker('as designed'),
    ], [s.detunings.map((d) => d * 100), s.detune, s.detunings.map((d, i) => (i === s.detuneDesign ? s.detune[i] : null))],
    {yLabel: 'peak x1 / (F0/k1)', yUnit: ''});
    const worstD = Math.max(...s.detune);
    const span = (a, b) => `${showValue(a, v.u.force)}–${showValue(b, v.u.force)}`;
    const parts = [`At the design force the amplification is ${eng(s.force[s.design], '')}`];
    /* the study spans the user's range (its levels only) */
    const worst = s.force.reduce((w, f, i) => (f > s.force[w] ? i : w), 0);
    const over = s.range ? `the force range ${span(levels[0], levels[levels.length - 1])} ` +
        `(${eng(s.range.from * 100, '%')}–${eng(s.range.to * 100, '%')} of F0)` : span(levels[0], levels[levels.length - 1]);
    parts.push(`over ${over} the worst (equivalent) is ${eng(s.force[worst], '')} at ${showValue(levels[worst], v.u.force)}`);
    if (exact && exact.worst) parts.push(`exact (the design answer): ${eng(exact.worst.amplification, '')} at ${showValue(v.force(exact.worst.fe), v.u.force)}`);
    $('robust-readout').textContent = parts.join('; ') + `, and over ±10 % detuning ${eng(worstD, '')}.`;
}
