/* Numbers as a designer reads them: engineering prefixes (mm, µm, kN),
 * axis ticks that are always distinct, decimal commas accepted in inputs.
 * Pure functions, no DOM: window.ftmdFormat. */
'use strict';
(function () {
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
    function eng(v, unit, digits) {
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
    function ticks(splits, step, unit) {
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
    function logTicks(splits, unit) {
        return splits.map((s) => (s == null ? '' : eng(s, unit, 3)));
    }

    /* The number typed in an input: "0,2" and "0.2" alike, blanks around
     * it ignored; null for an empty input, NaN for text that is no number. */
    function parseNumber(text) {
        const s = String(text).trim();
        if (s === '') return null;
        const n = Number(/^[-+]?\d*,\d+(e[-+]?\d+)?$/i.test(s) ? s.replace(',', '.') : s);
        return Number.isFinite(n) ? n : NaN;
    }

    window.ftmdFormat = {eng, ticks, logTicks, parseNumber, decimalsOf};
})();
