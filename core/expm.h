/* Matrix exponential by scaling and squaring; not installed. */
#ifndef FTMD_EXPM_H
#define FTMD_EXPM_H

#include <stddef.h>

/* Largest order ftmdi_expm takes. */
#define FTMDI_EXPM_MAX 8

/* out = exp(a) for the n x n matrix a (row-major, n <= FTMDI_EXPM_MAX): a is
 * scaled by 2^-s until norm·2^-s <= 1/2, summed as a 20-term Taylor series
 * (20 terms leave ~0.5^20/20! ~ 4e-25 of each column), then squared s
 * times.  norm bounds the part of a that sets the scaling: its ∞-norm for a
 * general matrix; a caller may leave out columns that only enter linearly
 * (the simulator's forcing and friction columns). */
void ftmdi_expm(size_t n, const double *a, double norm, double *out);

/* ∞-norm (largest absolute row sum) of the n x n matrix a. */
double ftmdi_norm_inf(size_t n, const double *a);

#endif
