/* What the page still derives from an answer, because no answer carries it
 * yet: the primary's acceleration, and the stroke of a sampled motion.
 * Pure functions, no DOM. */

/* The acceleration amplitude of a harmonic amplitude X at angular
 * frequency W (the response's points): W² X. */
export const harmonic = (w, x) => w * w * x;

/* Second differences of a uniformly sampled signal (null at the ends): the
 * acceleration of a time history. */
export function second(t, y) {
    return y.map((_, i) => {
        if (i === 0 || i === y.length - 1) return null;
        const h = (t[i + 1] - t[i - 1]) / 2;
        return (y[i + 1] - 2 * y[i] + y[i - 1]) / (h * h);
    });
}

/* The stroke of a time history at each sample, y2 − y1. */
export const relative = (y1, y2) => y1.map((y, i) => y2[i] - y);
