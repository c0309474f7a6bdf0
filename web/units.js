/* An answer as the page shows it, in the units the page is in.  In SI each
 * quantity is the answer's own SI member (x1, frequency_hz, stroke_m,
 * friction_force_n, time_s, ...); the few members that have no SI twin yet
 * (y1_uncontrolled, y1_uncontrolled_peak, the tuning ωa, μ, the robustness
 * levels) are shown in the units the same answer uses for its twins, read
 * off them: the page computes no scale.  Labels and unit names beside.
 * No DOM. */

const ND_LABELS = {
    si: false, u: {freq: '', len: '', force: '', acc: '', time: ''},
    freqName: 'ω', lenName: (n) => `|Y${n}|`, xLabel: 'ω (nondimensional)', timeLabel: 'τ = ω1 t',
};
const SI_LABELS = {
    si: true, u: {freq: 'Hz', len: 'm', force: 'N', acc: 'm/s²', time: 's'},
    freqName: 'f', lenName: (n) => `x${n}`, xLabel: 'f', timeLabel: 't',
};
/* Each nondimensional member: its SI twin, and the kind of unit it is in. */
const TWINS = {
    omega: ['frequency_hz', 'freq'], y1: ['x1', 'len'], y2: ['x2', 'len'], stroke: ['stroke_m', 'len'],
    friction_force: ['friction_force_n', 'force'], t: ['time_s'],
    acceleration: ['acceleration_m_s2'],
    y1_uncontrolled: [null, 'len'], y1_uncontrolled_peak: [null, 'len'],
};

/* The SI size of one nondimensional unit in answer A to a `physical`
 * request: of frequency (Hz), length (m, the x_s of docs/api.md) and force
 * (N, the normal force), from its twins. */
export function unitsOf(a) {
    const p = a.peak || {omega: a.omega, frequency_hz: a.frequency_hz, y1: a.steady.y1, x1: a.steady.x1};
    /* to the 12 digits the answer's numbers have */
    const ratio = (x, y) => Number((x / y).toPrecision(12));
    return {freq: ratio(p.frequency_hz, p.omega), len: ratio(p.x1, p.y1), force: a.physical.normal_force};
}

/* A product of two doubles to the 15 digits it carries: no float noise
 * (1.2000000000000002) in a table or a CSV. */
export const tidy = (x) => Number(x.toPrecision(15));
const scaled = (x, k) => (x == null ? null : tidy(x * k));

/* How answer A is shown when the page is in SI (SI true) or not; null when
 * the page is in SI and A, an answer to a nondimensional request, has no SI
 * members (its card is being computed again in SI); the labels alone
 * without A.  `of(obj, name)`: the
 * member NAME of OBJ (A or a part of it, such as its peak) as shown;
 * `freq`, `len`, `force`: a nondimensional value of that kind as shown. */
export function view(si, a) {
    if (!si) {
        const id = (x) => x;
        return Object.assign({of: (obj, name) => obj[name], freq: id, len: id, force: id}, ND_LABELS);
    }
    if (!a) return Object.assign({}, SI_LABELS);
    if (!a.physical) return null;
    const k = unitsOf(a);
    const to = (kind) => (x) => (Array.isArray(x) ? x.map((y) => scaled(y, k[kind])) : scaled(x, k[kind]));
    return Object.assign({
        of(obj, name) {
            const [twin, kind] = TWINS[name];
            return twin && obj[twin] !== undefined ? obj[twin] : to(kind)(obj[name]);
        },
        freq: to('freq'), len: to('len'), force: to('force'),
    }, SI_LABELS);
}
