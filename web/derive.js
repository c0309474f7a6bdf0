/* What the page still derives from an answer, because no answer carries it
 * yet: the acceleration and the stroke of a sampled motion (the response's
 * acceleration is the server's).  Pure functions, no DOM. */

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
