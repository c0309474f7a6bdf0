/* The forms: their inputs as a snapshot for the model, the fields each
 * unit shows, the derived SI values, and the link that holds the view. */
import {eng, parseNumber} from './format.js';
import {plausibility, r9, shown} from './model.js';
import {showNotes} from './view-errors.js';
import {$} from './view-cards.js';

const INPUTS = 'aside input, aside select, #sim-at';
export const si = () => $('units-si').checked;
/* The acceleration as view V shows it: in SI the unit chosen and its size
 * in m/s² (g is standard gravity, a definition). */
export const accelUnit = (v) => (v.si && $('accel-unit').value === 'g' ? {unit: 'g', size: 9.80665} : {unit: v.u.acc, size: 1});

/* Every input by id: its text, or for a box its value when checked (else
 * null). */
export function readValues() {
    const v = {};
    for (const el of document.querySelectorAll(INPUTS))
        v[el.id] = el.type === 'checkbox' || el.type === 'radio' ? (el.checked ? el.value : null) : el.value;
    return v;
}
/* Sets the inputs of PATCH (id -> text), radios and boxes included. */
export function writeValues(patch) {
    for (const [id, x] of Object.entries(patch)) {
        const el = $(id);
        if (el.type === 'checkbox' || el.type === 'radio') el.checked = x != null;
        else el.value = x;
    }
}

/* The fields of the units chosen, enabled; the others hidden and disabled
 * (so that no refusal is shown next to them). */
export function setUnits() {
    const on = si();
    $('nd').hidden = $('nd').disabled = on;
    $('si').hidden = $('si').disabled = !on;
    for (const el of document.querySelectorAll('.nd-only, .si-only')) {
        const show = el.classList.contains('si-only') === on;
        el.hidden = !show;
        for (const i of el.querySelectorAll('input')) i.disabled = !show;
    }
    $('sim-at-label').textContent = on ? 'at f (Hz)' : 'at ω';
    $('des-xi2-label').textContent = on ? 'ζ2 for min-max (%)' : 'ξ2 for min-max';
    $('inv-xi2-label').textContent = on ? 'ζ2 for min-max (%)' : 'ξ2 for min-max';
    /* one name a unit system: ξ (the paper's) nondimensional, ζ in SI */
    for (const el of document.querySelectorAll('.damp')) el.textContent = on ? 'ζ2' : 'ξ2';
    setRobust();
}
export function setRobust() {
    for (const el of document.querySelectorAll('.robust-only')) {
        el.hidden = !$('des-robust').checked;
        for (const i of el.querySelectorAll('input')) i.disabled = el.hidden;
    }
}

/* What the page sends for the inputs of model M (in SI: k and c from the
 * natural frequencies and damping ratios), and the values to check. */
export function showDerived(m) {
    showNotes(m.errors.length ? [] : plausibility(m));
    if (!m.si) return;
    if (m.errors.length) { $('si-derived').textContent = ''; return; }
    const p = m.request.physical;
    $('si-derived').textContent = `Derived: k1 = ${eng(p.k1, 'N/m')}, c1 = ${eng(p.c1, 'N s/m')}, ` +
        `k2 = ${eng(p.k2, 'N/m')}, c2 = ${eng(p.c2, 'N s/m')}, μ = ${eng(p.mu, '')} ` +
        `(N = ${eng(p.normal_force, 'N')}), r = ${eng(m.ratios.r, '')}, ωa = ${eng(m.ratios.omega_a, '')}.`;
}
/* The two absorber mass inputs (kg and % of m1) kept in step. */
export function syncMass(changed) {
    const m1 = parseNumber($('si-m1').value);
    if (!Number.isFinite(m1)) return;
    if (changed === 'si-m2') {
        const m2 = parseNumber($('si-m2').value);
        if (Number.isFinite(m2)) $('si-ratio').value = shown(m2 / m1 * 100);
    } else {
        const ratio = parseNumber($('si-ratio').value);
        if (Number.isFinite(ratio)) $('si-m2').value = shown(ratio / 100 * m1);
    }
}

/* ---- the URL holds the view -------------------------------------------- */

/* The pins ([{label, request, exact, worst}], plain data) as text, kept
 * in the link and in local storage so that a comparison survives a reload. */
const PINS_KEY = 'ftmd-pins';
const pinsText = (pins) => JSON.stringify(pins, (k, v) => r9(v));
/* The pins of the link Q, else those kept from the last visit; only those
 * in the units the page opens in (a pin is a `physical` or a `system`
 * request). */
export function loadPins(q) {
    try {
        const pins = JSON.parse(q.get('pins') || localStorage.getItem(PINS_KEY) || '[]');
        const own = si() ? 'physical' : 'system';
        return Array.isArray(pins) ? pins.filter((p) => p && typeof p.label === 'string' && p.request && p.request[own]) : [];
    } catch (e) { return []; }  /* a damaged link or store: no pins */
}

/* The inputs that differ from the page's defaults, the time-history
 * frequency when the user chose it (AT_USER), the design TABLE shown and
 * the PINS. */
export function saveUrl(atUser, table, pins) {
    const q = new URLSearchParams();
    if (si()) q.set('units', 'si');
    for (const el of document.querySelectorAll('aside input[name]:not([type=radio]), aside select')) {
        if (el.type === 'checkbox') {
            if (el.checked !== el.defaultChecked) q.set(el.name, el.checked ? '1' : '0');
            continue;
        }
        const changed = el.tagName === 'SELECT' ? el.value !== el.options[0].value : el.value !== el.defaultValue;
        if (changed) q.set(el.name, el.value);
    }
    if (atUser) q.set('at', $('sim-at').value);
    if (table) q.set('table', table);
    if (pins.length) q.set('pins', pinsText(pins));
    try {
        if (pins.length) localStorage.setItem(PINS_KEY, pinsText(pins));
        else localStorage.removeItem(PINS_KEY);
    } catch (e) { /* storage refused (private mode): the link keeps them */ }
    const s = q.toString();
    history.replaceState(null, '', s ? '?' + s : location.pathname);
}
/* The inputs from the URL; its parameters. */
export function loadUrl() {
    const q = new URLSearchParams(location.search);
    if (q.get('units') === 'si') $('units-si').checked = true;
    if (q.get('log') === '1') q.set('logy', '1');
    for (const [k, v] of q) {
        const el = document.querySelector(`aside [name="${CSS.escape(k)}"]:not([type=radio])`);
        if (!el) continue;
        if (el.type === 'checkbox') el.checked = v === '1';
        else el.value = v;
    }
    if (q.has('at')) $('sim-at').value = q.get('at');
    setUnits();
    return q;
}
