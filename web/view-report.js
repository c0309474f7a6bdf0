/* The printable report: who it is for, the recommendation (the design
 * applied, with its verdict, against the viscous baseline and its worst
 * case), the inputs, the designs with the chosen one marked, the methods
 * and their caveats (the plots print from their cards, with legends). */
import {view} from './units.js';
import {$, element} from './view-cards.js';
import {cellText, designTable} from './view-designs.js';
import {showValue} from './view-plots.js';

const today = () => new Date().toISOString().slice(0, 10);

/* The report form's fields as a table, with the version and the units. */
function masthead(state, si) {
    const t = element('table', null, 'masthead');
    t.createCaption().textContent = 'Project';
    const tb = t.createTBody();
    const rows = [['project', $('rep-project').value || '–'], ['client', $('rep-client').value || '–'],
                  ['engineer', $('rep-engineer').value || '–'], ['date', $('rep-date').value || today()],
                  ['computed by', `ftmd ${state.version || '(version unknown)'}, ${si ? 'SI' : 'nondimensional'} units, ` +
                                  `${new Date().toISOString().slice(0, 16).replace('T', ' ')} UTC`]];
    for (const [name, value] of rows) {
        const tr = tb.insertRow();
        const th = element('th', name);
        th.scope = 'row';
        tr.append(th);
        tr.insertCell().textContent = value;
    }
    return t;
}

/* The recommendation: the applied design's row of the table T, every
 * deciding number named, then the viscous baseline's. */
function recommendation(t, applied) {
    const row = t && applied && t.rows.find((r) => r.name === applied && r.cells);
    if (!row) return [element('p', 'No design was applied: the report shows the system as entered. Apply a design ' +
                                   'in the Designs card to recommend it.')];
    /* each number after its column's name, without the name's own unit */
    const named = (r) => r.cells.map((c, j) => [t.columns[j + 1].replace(` (${c[1]})`, ''), cellText(c)])
        .filter(([, text]) => text !== '–');
    const [verdict, ...numbers] = named(row);
    const out = [element('p', `Recommended: the ${row.name} design. ${verdict[0]}: ${verdict[1]}.`, 'recommendation'),
                 element('p', numbers.map(([n, text]) => `${n} ${text}`).join('; ') + '.')];
    const base = t.rows.find((r) => r.key === 'baseline' && r.cells && r !== row);
    if (base) out.push(element('p', `Against the ${base.name}: ` +
                               named(base).slice(1).map(([n, text]) => `${n} ${text}`).join('; ') + '.'));
    return out;
}

/* The primary's peak acceleration on the response shown (the server's
 * `acceleration`, the comfort number of footbridges and floors), in m/s²
 * and in g in SI. */
function peakAcceleration(state, si) {
    const a = state.response && state.response.answer;
    const v = a && a.acceleration && view(si, a);
    if (!v) return [];
    const acc = v.of(a, 'acceleration'), i = acc.indexOf(Math.max(...acc));
    const g = si ? ` (${showValue(acc[i] / 9.80665, 'g')})` : '';
    return [element('p', `Peak acceleration of the primary on the response shown: ${showValue(acc[i], v.u.acc)}${g} ` +
                         `at ${v.freqName} = ${showValue(v.of(a, 'omega')[i], v.u.freq)} (${a.method} method).`,
                    'peak-acceleration')];
}

/* The design table as printed: without its buttons, the chosen row marked. */
function designsCopy(applied) {
    const copy = $('design-table').cloneNode(true);
    copy.removeAttribute('id');
    for (const el of copy.querySelectorAll('.actions')) el.remove();
    for (const th of copy.querySelectorAll('tbody th[scope=row]')) {
        if (th.textContent !== applied) continue;
        th.closest('tr').className = 'chosen';
        th.textContent += ' (recommended)';
    }
    return copy;
}

/* The report of STATE (store.js), the page being in SI or not. */
export function buildReport(state, si) {
    const body = $('report-body');
    body.innerHTML = '';
    body.append(masthead(state, si));
    const t = state.designs && designTable(state.designs, si);
    body.append(element('h3', 'Recommendation'), ...recommendation(t, state.applied),
                ...peakAcceleration(state, si));
    body.append(element('h3', 'Inputs'));
    const inputs = element('table');
    inputs.createCaption().textContent = 'The system as entered';
    const tb = inputs.createTBody();
    /* the inputs of the computation, not the display's (the acceleration's unit) */
    for (const input of document.querySelectorAll('#system-form input:enabled:not([type=radio]):not([type=checkbox]), #system-form select:not(#accel-unit)')) {
        const tr = tb.insertRow();
        const th = element('th', document.querySelector(`label[for="${input.id}"]`).textContent);
        th.scope = 'row';
        tr.append(th);
        tr.insertCell().textContent = input.tagName === 'SELECT' ? input.options[input.selectedIndex].text : (input.value || input.placeholder);
    }
    body.append(inputs);
    if (si) body.append(element('p', $('si-derived').textContent));
    if (state.designs) body.append(element('h3', state.applied ? `Chosen design: ${state.applied}; alternatives` : 'Designs'),
                                   designsCopy(state.applied));
    body.append(element('h3', 'Method and caveats'));
    const ul = element('ul');
    for (const s of [
        `Response: ${state.response ? state.response.answer.method : '–'} method. Equivalent damping (physics.md §2) replaces friction by a ` +
        'dashpot dissipating the same energy per cycle: within about 1 % of the exact solution far from the stick–slip ' +
        'boundary, typically 5–8 % off near it. The time-domain method integrates the exact stick–slip motion.',
        state.exact ? $('exact-readout').textContent : 'No exact check was run for the response shown.',
        'Equal-resonance designs aim at the stuck amplitude; the slipping peak can exceed it. Min-max minimises the ' +
        'equivalent peak; exact min-max the exact peak. "Meets target" is the server\'s verdict on the certified exact peak.',
        'Amplitudes are peak values of the steady harmonic motion, not RMS. Stroke and friction force on the response: ' +
        'from the equivalent-damping solution; on the time history: from the sampled motion.',
        'Robustness: equivalent-damping peaks of the current system at scaled force and absorber tuning; a robust ' +
        'design\'s worst case over its force range is the server\'s exact study.',
    ]) ul.append(element('li', s));
    body.append(ul);
    body.dataset.ready = String(Date.now());
}
