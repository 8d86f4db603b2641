/* What this machine's cores sustain in fused multiply-adds: independent
 * chains from registers, and the same with one operand loaded from a 10 KB
 * table (the time loop's situation: every matrix vector of a step is a load).
 * The README's and docs/performance.md's fractions of the limit come from it.
 * Built for the widest vectors the compiler is told of:
 *
 *   gcc -O2 -mavx512f -mfma benches/fma_limit.c -o /tmp/fma_limit && /tmp/fma_limit
 *   gcc -O2 -mavx2 -mfma benches/fma_limit.c -o /tmp/fma_limit && /tmp/fma_limit
 *
 * It prints vector multiply-adds a second and the doubles that makes (lanes ×
 * vectors), the figure to set against the kernel's per-lane count.
 */
#include <immintrin.h>
#include <stdio.h>
#include <time.h>

#if defined(__AVX512F__)
typedef __m512d vec;
#define LANES 8
#define CHAINS 16
#define SET1 _mm512_set1_pd
#define FMADD _mm512_fmadd_pd
#define NAME "512-bit (AVX-512)"
#elif defined(__AVX2__) && defined(__FMA__)
typedef __m256d vec;
#define LANES 4
#define CHAINS 12 /* sixteen registers: twelve chains, the multiplier, the addend */
#define SET1 _mm256_set1_pd
#define FMADD _mm256_fmadd_pd
#define NAME "256-bit (AVX2)"
#else
#error "build with -mavx512f -mfma or -mavx2 -mfma"
#endif

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double first(vec v) {
    double d[LANES];
    __builtin_memcpy(d, &v, sizeof d);
    return d[0];
}

int main(void) {
    static vec table[10 * CHAINS];
    for (int i = 0; i < 10 * CHAINS; i++) table[i] = SET1(0.999999);
    const vec m = SET1(0.999999), c = SET1(1e-9);
    vec a[CHAINS];
    double sum = 0.0;

    for (int i = 0; i < CHAINS; i++) a[i] = SET1(i);
    const long n = 200000000 / CHAINS;
    double t = now();
    for (long k = 0; k < n; k++) {
#pragma GCC unroll 16
        for (int i = 0; i < CHAINS; i++) a[i] = FMADD(a[i], m, c);
    }
    t = now() - t;
    for (int i = 0; i < CHAINS; i++) sum += first(a[i]);
    double g = (double)n * CHAINS / t / 1e9;
    printf("%s, from registers:          %.2f G vector FMA/s = %.2f G double FMA/s\n", NAME, g,
           g * LANES);

    for (int i = 0; i < CHAINS; i++) a[i] = SET1(i);
    const long rounds = 20000000 / CHAINS;
    t = now();
    for (long k = 0; k < rounds; k++) {
#pragma GCC unroll 10
        for (int r = 0; r < 10; r++) {
#pragma GCC unroll 16
            for (int i = 0; i < CHAINS; i++) a[i] = FMADD(a[i], table[r * CHAINS + i], c);
        }
    }
    t = now() - t;
    for (int i = 0; i < CHAINS; i++) sum += first(a[i]);
    g = (double)rounds * 10 * CHAINS / t / 1e9;
    printf("%s, one operand from memory: %.2f G vector FMA/s = %.2f G double FMA/s (checksum %g)\n",
           NAME, g, g * LANES, sum);
    return 0;
}
