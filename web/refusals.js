/* A server refusal in the user's terms: the Problem names an API member
 * (`/physical/c1`, `/system/mu`), the user typed another input (ζ1 in %);
 * the refusal goes to that input with the server's range read back in the
 * input's unit, by the same translation the page made on the way out
 * (model.js: k = m (2π f)², c = 2 ζ √(k m), μ = μN / N).  No DOM. */
import {eng} from './format.js';

const TWO_PI = 2 * Math.PI;
/* SI member -> [input, name, unit, back(x, physical): the member's value
 * as that input reads it]. */
const SI = {
    '/physical/m1': ['si-m1', 'm1', 'kg', (x) => x],
    '/physical/k1': ['si-f1', 'f1', 'Hz', (x, p) => Math.sqrt(x / p.m1) / TWO_PI],
    '/physical/c1': ['si-zeta1', 'ζ1', '%', (x, p) => 100 * x / (2 * Math.sqrt(p.k1 * p.m1))],
    '/physical/m2': ['si-m2', 'm2', 'kg', (x) => x],
    '/physical/k2': ['si-f2', 'f2', 'Hz', (x, p) => Math.sqrt(x / p.m2) / TWO_PI],
    '/physical/c2': ['si-zeta2', 'ζ2', '%', (x, p) => 100 * x / (2 * Math.sqrt(p.k2 * p.m2))],
    '/physical/mu': ['si-slip', 'the slip force μN', 'N', (x, p) => x * p.normal_force],
    '/physical/normal_force': ['si-normal', 'the normal force N', 'N', (x) => x],
    '/physical/force': ['si-force', 'F0', 'N', (x) => x],
    '/physical/max_displacement': ['inv-max', 'the allowed x1', 'mm', (x) => x * 1000],
    '/frequency_hz/from': ['si-from', 'f from', 'Hz', (x) => x],
    '/frequency_hz/to': ['si-to', 'f to', 'Hz', (x) => x],
    '/frequency_hz': ['sim-at', 'f', 'Hz', (x) => x],
    '/force_range/from': ['des-range-from', 'force from', '%', (x, p) => 100 * x / p.force],
    '/force_range/to': ['des-range-to', 'force to', '%', (x, p) => 100 * x / p.force],
};
const ND_NAMES = {xi1: 'ξ1', xi2: 'ξ2', omega_a: 'ωa', mu: 'μ', fe: 'fe', ya: 'ya', r: 'r'};

/* The first interval the server states, "in [a, b)": its ends and brackets. */
function interval(detail) {
    const num = '([-+]?[0-9.]+(?:e[-+]?[0-9]+)?)';
    const m = new RegExp(`in ([\\[(])${num}, ${num}([\\])])`).exec(detail || '');
    return m && {open: m[1], lo: Number(m[2]), hi: Number(m[3]), close: m[4]};
}
const bound = (x, unit) => (unit === 'mm' ? eng(x / 1000, 'm') : eng(x, unit));

/* Problem P of a request made from model M, in the user's terms:
 * {id, text} (the input to mark: null for the one the pointer names), or
 * null when the page has no better words than the server's.  XI2: the ξ2
 * input of the form sent. */
export function inUserTerms(p, m, xi2) {
    if (!p || !p.field) return null;
    if (!m.si) {
        const name = p.field.split('/').pop();
        return ND_NAMES[name] ? {id: null, text: p.detail.replace(/^(xi1|xi2|omega_a|mu|fe|ya|r)\b/, ND_NAMES[name])} : null;
    }
    const ph = m.request.physical;
    const typed = (id) => String(m.values[id] || '').trim();
    /* The normal force defaults to F0: a μ or N refused for an F0 that is
     * not positive is a matter of F0. */
    if ((p.field === '/physical/mu' || p.field === '/physical/normal_force') && !typed('si-normal') && !(m.inputs.force > 0))
        return {id: 'si-force', text: `F0 must be a force above 0 N (the normal force N is F0 unless given), not ${typed('si-force')} N`};
    if (p.field === '/xi2' && xi2) return inRange(p, m, xi2, 'ζ2 for min-max', '%', (x) => 100 * x, typed(xi2));
    const known = SI[p.field];
    if (!known) return null;
    const [id, name, unit, back] = known;
    /* a normal force not given is F0's */
    const [field, said] = p.field === '/physical/normal_force' && !typed('si-normal')
        ? ['si-force', 'F0 (the normal force N unless given)'] : [id, name];
    return inRange(p, m, field, said, unit, (x) => back(x, ph), typed(field));
}
/* "NAME must be in [a, b] UNIT here, not TYPED": the server's range read
 * back through BACK; the server's own words when it states none. */
function inRange(p, m, id, name, unit, back, typed) {
    const r = interval(p.detail);
    const ends = r && [back(r.lo), back(r.hi)];
    if (!ends || !ends.every(Number.isFinite)) return {id, text: `${name}: ${p.detail}`};
    const [lo, hi] = ends[0] <= ends[1] ? ends : [ends[1], ends[0]];
    const shownTyped = typed ? `, not ${typed} ${unit}` : '';
    const f1 = p.field.startsWith('/frequency_hz') && /for this system/.test(p.detail)
        ? ` for this structure (its natural frequency f1 = ${eng(m.inputs.f1, 'Hz')} sets the range: check f1)` : '';
    return {id, text: `${name} must be in ${r.open}${bound(lo, unit)}, ${bound(hi, unit)}${r.close}${f1}${shownTyped}`};
}
