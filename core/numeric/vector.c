/* Vector square roots for the response kernel (see numeric.h). */
#include <math.h>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "numeric.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target("avx512f"))) static void sqrt_all_avx512(double *x,
                                                               size_t n)
{
    size_t i = 0;
    for (; i + 8 <= n; i += 8)
        _mm512_storeu_pd(x + i, _mm512_sqrt_pd(_mm512_loadu_pd(x + i)));
    for (; i < n; i++)
        x[i] = _mm_cvtsd_f64(_mm_sqrt_pd(_mm_set_sd(x[i])));
}

__attribute__((target("avx"))) static void sqrt_all_avx(double *x, size_t n)
{
    size_t i = 0;
    for (; i + 4 <= n; i += 4)
        _mm256_storeu_pd(x + i, _mm256_sqrt_pd(_mm256_loadu_pd(x + i)));
    for (; i < n; i++)
        x[i] = _mm_cvtsd_f64(_mm_sqrt_pd(_mm_set_sd(x[i])));
}
#endif

void ftmdi_sqrt_all(double *x, size_t n)
{
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    if (n < 4) /* a lone point: not worth the dispatch */
        ;
    else if (__builtin_cpu_supports("avx512f")) {
        sqrt_all_avx512(x, n);
        return;
    } else if (__builtin_cpu_supports("avx")) {
        sqrt_all_avx(x, n);
        return;
    }
#endif
#if defined(__SSE2__)
    size_t i = 0;
    for (; i + 2 <= n; i += 2)
        _mm_storeu_pd(x + i, _mm_sqrt_pd(_mm_loadu_pd(x + i)));
    if (i < n)
        x[i] = _mm_cvtsd_f64(_mm_sqrt_pd(_mm_set_sd(x[i])));
#else
    for (size_t i = 0; i < n; i++)
        x[i] = sqrt(x[i]);
#endif
}
