/* Matrix exponential (see numeric.h). */
#include <math.h>
#include <string.h>

#include "numeric.h"

#define EXPM_TERMS 20   /* at most */
#define EXPM_TINY 1e-19 /* a term's bound that adds nothing */

/* out = a b for a rows x n, b n x n. */
static void mat_mul(size_t rows, size_t n, const double *restrict a,
                    const double *restrict b, double *restrict out)
{
    for (size_t i = 0; i < rows; i++)
        for (size_t j = 0; j < n; j++) {
            double s = 0;
            for (size_t k = 0; k < n; k++)
                s += a[i * n + k] * b[k * n + j];
            out[i * n + j] = s;
        }
}

void ftmdi_expm(size_t n, size_t rows, const double *a, double norm,
                double *out)
{
    enum { MAX = FTMDI_EXPM_MAX * FTMDI_EXPM_MAX };
    double x[MAX], term[MAX], sum[MAX], tmp[MAX];
    int squarings = 0;
    while (norm > 0.5 && squarings < 60) {
        norm /= 2;
        squarings++;
    }
    /* Row i of a^k is row i of a^(k-1) times a: the series needs only the
     * rows asked for, unless squaring needs them all. */
    size_t m = squarings ? n : rows;
    double scale = ldexp(1.0, -squarings);
    for (size_t i = 0; i < n * n; i++)
        x[i] = a[i] * scale;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < n; j++)
            term[i * n + j] = sum[i * n + j] = (i == j);
    /* The k-th term is at most norm^k / k! (after scaling norm <= 1/2):
     * stop once that is below rounding of the identity's terms. */
    double bound = 1;
    for (int k = 1; k <= EXPM_TERMS && bound > EXPM_TINY; k++) {
        bound *= norm / k;
        mat_mul(m, n, term, x, tmp);
        for (size_t i = 0; i < m * n; i++) {
            term[i] = tmp[i] / k;
            sum[i] += term[i];
        }
    }
    for (int s = 0; s < squarings; s++) {
        mat_mul(n, n, sum, sum, tmp);
        memcpy(sum, tmp, n * n * sizeof *sum);
    }
    memcpy(out, sum, rows * n * sizeof *out);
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
