/* The time history card: the motion at one frequency (/simulate). */
import {relative, second} from './derive.js';
import {view} from './units.js';
import {$} from './view-cards.js';
import {accelUnit} from './view-form.js';
import {COLORS, draw, showValue, splitByRegime} from './view-plots.js';

export function renderSim(sim, si) {
    if (!sim) return;
    const a = sim.answer, v = view(si, a);
    if (!v) return;
    const t = v.of(a, 't'), y1 = v.of(a, 'y1'), y2 = v.of(a, 'y2');
    const split = splitByRegime(y1, a.regime);
    const stroke = relative(y1, y2);
    const name = (n) => (v.si ? `x${n}` : `y${n}`);
    draw('sim', {label: v.timeLabel, unit: v.u.time}, [
        {label: `${name(2)} absorber`, stroke: COLORS.y2, width: 1, unit: v.u.len},
        {label: `${name(1)} stick (solid)`, stroke: COLORS.stick, unit: v.u.len},
        {label: `${name(1)} slip (dashed)`, stroke: COLORS.slip, dash: [8, 4], unit: v.u.len},
        {label: `stroke ${name(2)} − ${name(1)}`, stroke: COLORS.stroke, dash: [4, 2], width: 1.5, unit: v.u.len},
    ], [t, y2, split.stick, split.slip, stroke], {yLabel: 'displacement', yUnit: v.u.len});
    const series = [{label: 'friction force on the absorber', stroke: COLORS.force, unit: v.u.force}];
    const data = [t, v.of(a, 'friction_force')];
    const scales = [];
    if ($('accel').checked) {
        const au = accelUnit(v);
        series.push({label: 'primary acceleration', stroke: COLORS.acc, dash: [1, 3], scale: 'A', unit: au.unit});
        data.push(second(t, y1).map((x) => (x == null ? null : x / au.size)));
        scales.push({key: 'A', label: 'acceleration', unit: au.unit});
    }
    draw('simforce', {label: v.timeLabel, unit: v.u.time}, series, data, {yLabel: 'force', yUnit: v.u.force, scales});
    const st = a.steady;
    const maxStroke = Math.max(...stroke.map(Math.abs));
    $('sim-readout').textContent =
        `At ${v.freqName} = ${showValue(v.of(a, 'omega'), v.u.freq)}: steady amplitudes ${showValue(v.of(st, 'y1'), v.u.len)} ` +
        `(primary), ${showValue(v.of(st, 'y2'), v.u.len)} (absorber); largest stroke ${showValue(maxStroke, v.u.len)}; ` +
        `${st.regime} in the last period; ${a.events.stick} stick and ${a.events.slip} slip ` +
        `events; ${st.converged ? 'converged' : 'NOT converged'} after ${st.periods} periods.`;
}
