/* What this machine's cores sustain in 512-bit fused multiply-adds: sixteen
 * independent chains from registers, and the same with one operand loaded
 * from a 10 KB table (the time loop's situation: every matrix vector of a
 * step is a load). The README's load-bound figures come from it:
 *
 *   gcc -O2 -mavx512f -mfma benches/fma_limit.c -o /tmp/fma_limit && /tmp/fma_limit
 */
#include <immintrin.h>
#include <stdio.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(void) {
    static __m512d table[160];
    for (int i = 0; i < 160; i++) table[i] = _mm512_set1_pd(0.999999);
    const __m512d m = _mm512_set1_pd(0.999999), c = _mm512_set1_pd(1e-9);
    __m512d a[16];
    double sum = 0.0;

    for (int i = 0; i < 16; i++) a[i] = _mm512_set1_pd(i);
    const long n = 12500000;
    double t = now();
    for (long k = 0; k < n; k++) {
#pragma GCC unroll 16
        for (int i = 0; i < 16; i++) a[i] = _mm512_fmadd_pd(a[i], m, c);
    }
    t = now() - t;
    for (int i = 0; i < 16; i++) sum += a[i][0];
    printf("from registers:           %.2f G FMA/s\n", n * 16 / t / 1e9);

    for (int i = 0; i < 16; i++) a[i] = _mm512_set1_pd(i);
    const long rounds = 200000;
    t = now();
    for (long k = 0; k < rounds; k++) {
#pragma GCC unroll 10
        for (int r = 0; r < 10; r++) {
#pragma GCC unroll 16
            for (int i = 0; i < 16; i++) a[i] = _mm512_fmadd_pd(a[i], table[r * 16 + i], c);
        }
    }
    t = now() - t;
    for (int i = 0; i < 16; i++) sum += a[i][0];
    printf("one operand from memory:  %.2f G FMA/s  (checksum %g)\n", rounds * 160 / t / 1e9, sum);
    return 0;
}
