/* Matrix exponential (see expm.h). */
#include <math.h>
#include <string.h>

#include "expm.h"

#define EXPM_TERMS 20

/* out = a b, n x n. */
static void mat_mul(size_t n, const double *a, const double *b, double *out)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            double s = 0;
            for (size_t k = 0; k < n; k++)
                s += a[i * n + k] * b[k * n + j];
            out[i * n + j] = s;
        }
}

void ftmdi_expm(size_t n, const double *a, double norm, double *out)
{
    enum { MAX = FTMDI_EXPM_MAX * FTMDI_EXPM_MAX };
    double x[MAX], term[MAX], tmp[MAX];
    int squarings = 0;
    while (norm > 0.5 && squarings < 60) {
        norm /= 2;
        squarings++;
    }
    double scale = ldexp(1.0, -squarings);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            x[i * n + j] = a[i * n + j] * scale;
            term[i * n + j] = out[i * n + j] = (i == j);
        }
    for (int k = 1; k <= EXPM_TERMS; k++) {
        mat_mul(n, term, x, tmp);
        for (size_t i = 0; i < n * n; i++) {
            term[i] = tmp[i] / k;
            out[i] += term[i];
        }
    }
    for (int s = 0; s < squarings; s++) {
        mat_mul(n, out, out, tmp);
        memcpy(out, tmp, n * n * sizeof *out);
    }
}

double ftmdi_norm_inf(size_t n, const double *a)
{
    double norm = 0;
    for (size_t i = 0; i < n; i++) {
        double row = 0;
        for (size_t j = 0; j < n; j++)
            row += fabs(a[i * n + j]);
        norm = row > norm ? row : norm;
    }
    return norm;
}
