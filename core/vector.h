/* Plumbing of the vectorised response kernel (core/response.c): how it is
 * compiled and its square roots; not installed. */
#ifndef FTMD_VECTOR_H
#define FTMD_VECTOR_H

#include <stddef.h>

/* The helpers of the batch kernel are always inlined: GCC does not inline
 * into a function compiled with other options (the kernel's) otherwise. */
#if defined(__GNUC__)
#define FTMD_INLINE static inline __attribute__((always_inline))
#else
#define FTMD_INLINE static inline
#endif

/* The kernel itself: built by GCC for AVX-512, AVX2 and baseline x86-64,
 * one picked at load time, at O3 with contraction off (so that a point's
 * result does not depend on the instruction set). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FTMD_VECTOR_KERNEL                                                     \
    __attribute__((target_clones("avx512f", "avx2", "default"),                \
                   optimize("O3", "no-trapping-math", "fp-contract=off")))
#else
#define FTMD_VECTOR_KERNEL
#endif

/* x[i] = √x[i] for i < n.  The sqrt instructions need no errno check (with
 * math-errno GCC cannot vectorise a loop that calls sqrt): x86-64 has SSE2,
 * and AVX or AVX-512 are used when the CPU has them. */
void ftmdi_sqrt_all(double *x, size_t n);

#endif
