/* Numbers as a designer reads them: engineering prefixes (mm, µm, kN),
 * axis ticks that are always distinct, inputs read only where unambiguous.
 * Pure functions, no DOM. */
const PREFIX = {'-12': 'p', '-9': 'n', '-6': 'µ', '-3': 'm', '0': '', '3': 'k', '6': 'M', '9': 'G'};
/* Units that take no prefix: a kilo-kilogram or a milli-percent reads badly. */
const BARE = new Set(['', '%', 'kg', '–']);

/* The exponent (a multiple of 3) of the prefix that shows V with 1 to 3
 * digits before the point. */
function exponent3(v) {
    if (!Number.isFinite(v) || v === 0) return 0;
    const e = Math.floor(Math.log10(Math.abs(v)) / 3) * 3;
    return Math.max(-12, Math.min(9, e));
}
const trim = (s) => (/^-0(\.0*)?$/.test(s) ? s.slice(1) : s);

/* V with DIGITS significant digits and the prefixed UNIT: 9.9023 µm. */
export function eng(v, unit, digits) {
    if (v == null || !Number.isFinite(v)) return '–';
    const d = digits || 5;
    if (BARE.has(unit || '')) {
        const s = String(Number(v.toPrecision(d)));
        return unit ? s + ' ' + unit : s;
    }
    const e = exponent3(v);
    const s = String(Number((v / 10 ** e).toPrecision(d)));
    return `${s} ${PREFIX[e]}${unit}`;
}

/* The decimals that write every multiple of STEP exactly. */
function decimalsOf(step) {
    for (let d = 0; d <= 12; d++) {
        const scaled = step * 10 ** d;
        if (Math.abs(Math.round(scaled) - scaled) < 1e-6 * Math.max(1, Math.abs(scaled))) return d;
    }
    return 12;
}

/* Tick labels for evenly spaced SPLITS (step STEP): one prefix for the
 * axis, chosen by its largest tick, and enough decimals that two ticks
 * never read the same. */
export function ticks(splits, step, unit) {
    const finite = splits.filter((s) => Number.isFinite(s));
    if (!finite.length) return splits.map(() => '');
    const big = Math.max(...finite.map(Math.abs));
    const e = BARE.has(unit || '') ? 0 : exponent3(big || step);
    const scale = 10 ** e;
    const d = decimalsOf((step || big) / scale);
    const suffix = unit ? ' ' + PREFIX[e] + unit : '';
    return splits.map((s) => (s == null ? '' : trim((s / scale).toFixed(d)) + suffix));
}

/* Ticks of a logarithmic axis: each a power or a multiple of one, so
 * each gets its own prefix and 3 significant digits. */
export function logTicks(splits, unit) {
    return splits.map((s) => (s == null ? '' : eng(s, unit, 3)));
}

/* Digit grouping and decimal marks, read only where one reading is
 * possible: "45 000", "45,000.5", "45.000,5", "1,000,000" and "1,9" are
 * numbers; "45,000" (45 000 or 45.000?) is a question, never a guess. */
const SPACES = /[\s\u00a0\u2009\u202f]+/g;
const GROUPED = (mark) => new RegExp(`^[-+]?\\d{1,3}(\\${mark}\\d{3})+$`);

/* TEXT as a number: {value} (null for an empty input, NaN for text that
 * is no number) or {question} when it reads two ways. */
export function readNumber(text) {
    const s = String(text).trim().replace(SPACES, ' ');
    if (s === '') return {value: null};
    const [, mantissa, exp = ''] = /^(.*?)(e[-+]?\d+)?$/i.exec(s);
    const number = (t) => { const n = Number(t + exp); return {value: Number.isFinite(n) ? n : NaN}; };
    const split = (t, mark) => t.split(mark).join('');
    /* Spaces group thousands: the one mark left is the decimal mark. */
    if (mantissa.includes(' '))
        return GROUPED(' ').test(mantissa.replace(/[.,]\d+$/, '')) ? number(split(mantissa, ' ').replace(',', '.')) : {value: NaN};
    const commas = (mantissa.match(/,/g) || []).length, points = (mantissa.match(/\./g) || []).length;
    if (!commas && points <= 1) return number(mantissa);
    /* Both marks: the last is the decimal mark, the other groups. */
    if (commas && points) {
        const dec = mantissa.lastIndexOf(',') > mantissa.lastIndexOf('.') ? ',' : '.';
        const at = mantissa.lastIndexOf(dec), whole = mantissa.slice(0, at), frac = mantissa.slice(at + 1);
        return GROUPED(dec === ',' ? '.' : ',').test(whole) && /^\d+$/.test(frac)
            ? number(split(whole, dec === ',' ? '.' : ',') + '.' + frac) : {value: NaN};
    }
    const mark = commas ? ',' : '.';
    if (commas + points > 1) return GROUPED(mark).test(mantissa) ? number(split(mantissa, mark)) : {value: NaN};
    /* One comma: a decimal comma unless it could group thousands. */
    if (GROUPED(',').test(mantissa) && !/^[-+]?0/.test(mantissa)) {
        const big = split(mantissa, ',') + exp, small = mantissa.replace(',', '.') + exp;
        return {question: `"${s}" reads two ways: ${big} (the comma grouping thousands) or ${small} ` +
                          `(a decimal comma). Type ${big} or ${small}.`};
    }
    return number(mantissa.replace(',', '.'));
}

/* The number typed in an input: null for an empty input, NaN for text
 * that is no number or reads two ways (readNumber says which). */
export function parseNumber(text) {
    const r = readNumber(text);
    return 'question' in r ? NaN : r.value;
}
