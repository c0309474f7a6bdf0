/* Quantities the page derives from the API's answers (no DOM):
 * the stroke and friction force of the equivalent solution, and
 * differences of sampled time histories.  window.ftmdDerive. */
'use strict';
(function () {
    /* The relative amplitude |Z| = |y2 − y1| of the equivalent-damping
     * solution, recovered from the API's |Y2|: physics.md §2 gives
     * Y2 = −D Z/ω² with D = ωa² + iω(2ξ2ωa + c_e/r), c_e = 4μ/(πω|Z|), so
     * (ωa²|Z|)² + (a|Z| + b)² = (|Y2| ω²)², a = 2ξ2ωaω, b = 4μ/(πr).
     * Stuck points have no relative motion. */
    function strokeOf(a) {
        const s = a.system;
        return a.omega.map((w, i) => {
            if (a.regime[i] === 'stick') return 0;
            const A = 2 * s.xi2 * s.omega_a * w, B = 4 * s.mu / (Math.PI * s.r);
            const q = s.omega_a ** 4 + A * A, rhs = a.y2[i] * w * w;
            const disc = A * A * B * B - q * (B * B - rhs * rhs);
            return disc < 0 ? 0 : Math.max(0, (-A * B + Math.sqrt(disc)) / q);
        });
    }
    /* The friction force amplitude: the slip force while slipping, the
     * force the contact transmits, μ_lim (Eq 16), while stuck. */
    function frictionOf(a) {
        return a.omega.map((w, i) => (a.regime[i] === 'stick' && a.mu_limit[i] != null ? a.mu_limit[i] : a.system.mu));
    }

    /* Second differences of a uniformly sampled signal (null at the ends). */
    function second(t, y) {
        return y.map((_, i) => {
            if (i === 0 || i === y.length - 1) return null;
            const h = (t[i + 1] - t[i - 1]) / 2;
            return (y[i + 1] - 2 * y[i] + y[i - 1]) / (h * h);
        });
    }
    function first(t, y) {
        return y.map((_, i) => (i === 0 || i === y.length - 1 ? null : (y[i + 1] - y[i - 1]) / (t[i + 1] - t[i - 1])));
    }

    window.ftmdDerive = {strokeOf, frictionOf, second, first};
})();
