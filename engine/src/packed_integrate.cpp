// The batch kernel's integration (hertz_batch.h, integratePacked): World::integrate's
// arithmetic on the packed rows, one sphere per instruction. This file is compiled with
// -ffp-contract=off, as world.cpp is: neither may fuse a multiply and an add on its own, or the
// two would round differently.
#include "hertz_batch.h"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TRIAXLAB_HAVE_AVX2_KERNEL 1
#endif

namespace triaxlab::detail {
namespace {

#ifdef TRIAXLAB_HAVE_AVX2_KERNEL
// One sphere per instruction, lane 3 (its mass in the velocity row, its radius in the position
// row) carried through unchanged; AVX2 with no fused multiply-add: the scalar loop's roundings.
__attribute__((target("avx2"))) PackedStepCheck avx2Integrate(const PackedStep& s, std::int64_t begin, std::int64_t end) {
    const double dtScalar = s.timeStep;
    const __m256d dt = _mm256_set1_pd(dtScalar), alpha = _mm256_set1_pd(s.localDamping);
    const __m256d zero = _mm256_setzero_pd(), signBit = _mm256_set1_pd(-0.0);
    PackedStepCheck check;
    for (std::int64_t i = begin; i < end; ++i) {
        const __m256d F = _mm256_load_pd(s.packedForce + 4 * i);
        const __m256d V = _mm256_load_pd(s.packedVelocity + 4 * i);
        const __m256d X = _mm256_load_pd(s.packedPosition + 4 * i);
        const __m256d scale = _mm256_div_pd(dt, _mm256_permute4x64_pd(V, 0xFF));   // dt / m
        // F - alpha |F| sign(v), sign(0) = 0: subtracting or adding alpha |F| is exact as
        // multiplying it by -1 or 1 is.
        const __m256d t = _mm256_mul_pd(alpha, _mm256_andnot_pd(signBit, F));
        const __m256d up = _mm256_and_pd(t, _mm256_cmp_pd(V, zero, _CMP_GT_OQ));
        const __m256d down = _mm256_and_pd(t, _mm256_cmp_pd(V, zero, _CMP_LT_OQ));
        const __m256d f = _mm256_add_pd(_mm256_sub_pd(F, up), down);
        const __m256d v = _mm256_add_pd(V, _mm256_mul_pd(f, scale));              // lane 3: m + 0
        const __m256d move = _mm256_blend_pd(_mm256_mul_pd(v, dt), zero, 0b1000);
        const __m256d x = _mm256_add_pd(X, move);                                   // lane 3: R + 0
        alignas(32) double vv[4], xx[4];
        _mm256_store_pd(vv, v);
        _mm256_store_pd(xx, x);
        double* const pv = s.velocity + 3 * i;
        double* const px = s.position + 3 * i;
        double* const pf = s.force + 3 * i;
        const double* const x0 = s.positionAtBuild + 3 * i;
        double speed2 = 0, disp2 = 0;
        for (int c = 0; c < 3; ++c) {
            pv[c] = vv[c];
            px[c] = xx[c];
            pf[c] = s.packedForce[4 * i + c];
            speed2 += vv[c] * vv[c];
            const double d = xx[c] - x0[c];
            disp2 += d * d;
        }
        check.maxDisplacement2 = std::max(check.maxDisplacement2, disp2);
        const double step2 = speed2 * dtScalar * dtScalar;
        check.unstable += !(step2 < 0.01 * xx[3] * xx[3]);
    }
    if (!s.packedSpin) return check;
    // The rotation loop of World::integrate: spin from the damped torque, then the turn.
    for (std::int64_t i = begin; i < end; ++i) {
        const __m256d T = _mm256_load_pd(s.packedTorque + 4 * i);
        const __m256d Wr = _mm256_load_pd(s.packedSpin + 4 * i);
        const __m256d scale = _mm256_div_pd(dt, _mm256_permute4x64_pd(Wr, 0xFF));   // dt / I
        const __m256d t = _mm256_mul_pd(alpha, _mm256_andnot_pd(signBit, T));
        const __m256d up = _mm256_and_pd(t, _mm256_cmp_pd(Wr, zero, _CMP_GT_OQ));
        const __m256d down = _mm256_and_pd(t, _mm256_cmp_pd(Wr, zero, _CMP_LT_OQ));
        const __m256d torque = _mm256_add_pd(_mm256_sub_pd(T, up), down);
        const __m256d w = _mm256_add_pd(Wr, _mm256_mul_pd(torque, scale));           // lane 3: I + 0
        alignas(32) double ww[4], turn[4];
        _mm256_store_pd(ww, w);
        _mm256_store_pd(turn, _mm256_mul_pd(w, dt));
        double* const pw = s.spin + 3 * i;
        double* const pr = s.rotation + 3 * i;
        double* const pt = s.torque + 3 * i;
        for (int c = 0; c < 3; ++c) {
            pw[c] = ww[c];
            pr[c] += turn[c];
            pt[c] = s.packedTorque[4 * i + c];
        }
    }
    return check;
}
#endif

}  // namespace

PackedStepCheck integratePacked(const PackedStep& step, std::int64_t begin, std::int64_t end) {
#ifdef TRIAXLAB_HAVE_AVX2_KERNEL
    return avx2Integrate(step, begin, end);
#else
    (void)step, (void)begin, (void)end;
    return {};   // never called: no packed rows without the AVX2 kernel
#endif
}

}  // namespace triaxlab::detail
