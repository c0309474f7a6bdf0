/* Zeros of a polynomial on an interval, for the simulator's event location;
 * not installed. */
#ifndef FTMD_POLY_H
#define FTMD_POLY_H

/* Terms a polynomial may have (the simulator's Taylor expansions). */
#define FTMDI_POLY_MAX 41

/* c[0] + c[1] δ + ... + c[n-1] δ^(n-1), 1 <= n <= FTMDI_POLY_MAX. */
typedef struct {
    double c[FTMDI_POLY_MAX];
    int n;
} ftmdi_poly;

/* p(d), and p'(d) in *rate (Horner). */
double ftmdi_poly_eval(const ftmdi_poly *p, double d, double *rate);

/* Whether the cubic Hermite through values p0, p1 > 0 and slopes d0, d1
 * (scaled to the unit interval) dips to near zero (1e-3 of the largest of
 * them) inside it: the cheap test for a zero that grazes. */
int ftmdi_poly_hermite_dips(double p0, double d0, double p1, double d1);

/* The first δ in (0, len] where p, positive at 0, reaches zero, to a few
 * ulps: a sign change at len, or a dip the cubic Hermite model of an
 * interval predicts (intervals refined to a depth of 4 quarters).  Returns
 * 1 with *root set, on the side where p <= 0, or 0 if none is found. */
int ftmdi_poly_first_zero(const ftmdi_poly *p, double len, double *root);

#endif
