#include "hertz_batch.h"

#include "triaxlab/world.h"

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TRIAXLAB_HAVE_AVX2_KERNEL 1
#endif

namespace triaxlab::detail {
namespace {

static_assert(std::is_standard_layout_v<PairHistory> && sizeof(PairHistory) == 8 * sizeof(double),
              "the batch reads a pair's history as eight doubles, the tangential spring first");
constexpr std::ptrdiff_t kHistoryStride = sizeof(PairHistory) / sizeof(double);

// The same arithmetic as World::pairForces, written without branches so that the compiler
// can run it in SIMD lanes: what a branch would skip is computed for every lane and then
// selected away (a division by zero there gives an infinity nobody reads).
template <bool Friction, bool Viscous>
[[gnu::always_inline]] inline std::int64_t kernel(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
    const double* __restrict x = b.position;
    const double* __restrict v = b.velocity;
    const double* __restrict r = b.radius;
    const double* __restrict m = b.mass;
    const std::int32_t* __restrict first = b.first;
    const std::int32_t* __restrict second = b.second;
    double* __restrict shear = reinterpret_cast<double*>(b.history);   // shear x, y, z of pair k at 8 k
    double* __restrict fx = b.fx;
    double* __restrict fy = b.fy;
    double* __restrict fz = b.fz;
    double* __restrict touching = b.touching;
    const double forceFactor = b.forceFactor, normalFactor = b.normalFactor, tangentialFactor = b.tangentialFactor;
    const double dt = b.timeStep, mu = b.friction, viscous = b.viscous;
    std::int64_t contacts = 0;
#pragma omp simd reduction(+ : contacts)
    for (std::int64_t k = begin; k < end; ++k) {
        const std::int64_t i = first[k], j = second[k];
        const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
        const double ri = r[i], rj = r[j];
        const double dist2 = dx * dx + dy * dy + dz * dz;
        const double reach = ri + rj;
        const bool touch = !(dist2 >= reach * reach);   // a NaN distance counts as touching, as in the pair loop
        // 1 for a touching pair, 0 for an open one: a factor rather than a select, so that the
        // stores below stay unconditional (a select there becomes a branch and no SIMD on AVX2).
        const double on = touch ? 1.0 : 0.0;
        const double dist = std::sqrt(dist2);
        const double inv = 1.0 / dist;
        const double nx = dx * inv, ny = dy * inv, nz = dz * inv;   // from i to j
        const double gap = reach - dist;
        const double overlap = touch ? gap : 0.0;
        const double rStar = ri * rj * (1.0 / reach);
        // Hertz with the Mindlin tangential stiffness (contact_laws.h, HertzNormal).
        const double a = std::sqrt(rStar * overlap);
        const double fHertz = forceFactor * a * overlap;
        const double vx = v[3 * j] - v[3 * i], vy = v[3 * j + 1] - v[3 * i + 1], vz = v[3 * j + 2] - v[3 * i + 2];
        const double vn = vx * nx + vy * ny + vz * nz;
        double fn = fHertz, dampT = 0;
        if constexpr (Viscous) {
            const double mStar = m[i] * m[j] / (m[i] + m[j]);
            const double damp = viscous * std::sqrt(normalFactor * a * mStar);
            dampT = viscous * std::sqrt(tangentialFactor * a * mStar);
            const double damped = fn - damp * vn;
            fn = damped > 0 ? damped : 0.0;
        }
        double f0 = -fn * nx, f1 = -fn * ny, f2 = -fn * nz;   // on i
        if constexpr (Friction) {
            double* s = shear + kHistoryStride * k;
            double s0 = s[0], s1 = s[1], s2 = s[2];
            // Turned into the new tangent plane, keeping its length (projectKeepLength).
            const double before = s0 * s0 + s1 * s1 + s2 * s2;
            const double sn = s0 * nx + s1 * ny + s2 * nz;
            s0 -= sn * nx;
            s1 -= sn * ny;
            s2 -= sn * nz;
            const double after = s0 * s0 + s1 * s1 + s2 * s2;
            const double turned = std::sqrt(before / after);
            const double keep = (before > 0) & (after > 0) ? turned : 1.0;
            s0 *= keep;
            s1 *= keep;
            s2 *= keep;
            const double tx = vx - vn * nx, ty = vy - vn * ny, tz = vz - vn * nz;
            const double kdt = tangentialFactor * a * dt;
            s0 += kdt * tx;
            s1 += kdt * ty;
            s2 += kdt * tz;
            const double cap = mu * fHertz;
            const double len2 = s0 * s0 + s1 * s1 + s2 * s2;
            const bool slip = len2 > cap * cap;   // Coulomb
            const double capped = cap / std::sqrt(len2);
            const double scale = slip ? capped : 1.0;
            s0 *= scale;
            s1 *= scale;
            s2 *= scale;
            if constexpr (Viscous) {
                const double d = slip ? 0.0 : dampT;
                f0 += d * tx;
                f1 += d * ty;
                f2 += d * tz;
            }
            f0 += s0;
            f1 += s1;
            f2 += s2;
            s[0] = on * s0;   // an open pair's spring is zero (finite here: its cap is 0)
            s[1] = on * s1;
            s[2] = on * s2;
        }
        const std::int64_t q = k - begin;
        fx[q] = on * f0;
        fy[q] = on * f1;
        fz[q] = on * f2;
        touching[q] = on;
        contacts += static_cast<std::int64_t>(on);
    }
    return contacts;
}


#ifdef TRIAXLAB_HAVE_AVX2_KERNEL
#define TRIAXLAB_AVX2 __attribute__((target("avx2,fma")))

// Rows a0..a3 (four doubles each) into columns, in place: a0 gets the first elements, ...
TRIAXLAB_AVX2 inline void transpose(__m256d& a0, __m256d& a1, __m256d& a2, __m256d& a3) {
    const __m256d t0 = _mm256_unpacklo_pd(a0, a1), t1 = _mm256_unpackhi_pd(a0, a1);
    const __m256d t2 = _mm256_unpacklo_pd(a2, a3), t3 = _mm256_unpackhi_pd(a2, a3);
    a0 = _mm256_permute2f128_pd(t0, t2, 0x20);
    a1 = _mm256_permute2f128_pd(t1, t3, 0x20);
    a2 = _mm256_permute2f128_pd(t0, t2, 0x31);
    a3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// Four 32-byte rows (aligned) as four columns: a gets the first elements of the rows, ...
TRIAXLAB_AVX2 inline void columns(const double* r0, const double* r1, const double* r2, const double* r3, __m256d& a, __m256d& b,
                                  __m256d& c, __m256d& d) {
    a = _mm256_load_pd(r0);
    b = _mm256_load_pd(r1);
    c = _mm256_load_pd(r2);
    d = _mm256_load_pd(r3);
    transpose(a, b, c, d);
}

TRIAXLAB_AVX2 inline __m256d select(__m256d mask, __m256d yes, __m256d no) { return _mm256_blendv_pd(no, yes, mask); }

// The kernel above, four pairs per instruction. A pair's history line starts with its spring
// (x, y, z) and the first rolling component, which is written back as it was read.
template <bool Friction, bool Viscous>
TRIAXLAB_AVX2 std::int64_t avx2Kernel(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
    const double* __restrict P = b.packedPosition;
    const double* __restrict V = b.packedVelocity;
    const std::int32_t* __restrict first = b.first;
    const std::int32_t* __restrict second = b.second;
    double* __restrict history = reinterpret_cast<double*>(b.history);
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    const __m256d forceFactor = _mm256_set1_pd(b.forceFactor), normalFactor = _mm256_set1_pd(b.normalFactor);
    const __m256d tangentialFactor = _mm256_set1_pd(b.tangentialFactor), dt = _mm256_set1_pd(b.timeStep);
    const __m256d mu = _mm256_set1_pd(b.friction), viscous = _mm256_set1_pd(b.viscous);
    const std::int64_t groups = (end - begin) / 4, last = begin + 4 * groups;
    // Two passes over the stretch, each a short loop body whose iterations the core overlaps
    // (one long body would leave it waiting on each pair's chain of roots and divisions):
    // first the geometry and the normal force, into the scratch rows; then the springs, the
    // forces and their sums. Scratch row r of pair q is at scratch[r * stride + q].
    const std::int64_t stride = b.scratchStride;
    double* __restrict w = b.scratch;
    enum Row { On, Nx, Ny, Nz, Fn, Cap, Kdt, Tx, Ty, Tz, DampT };
    auto row = [&](Row r, std::int64_t q) { return w + r * stride + q; };
    std::int64_t contacts = 0;
    for (std::int64_t k = begin; k < last; k += 4) {
        const std::int32_t i0 = first[k], i1 = first[k + 1], i2 = first[k + 2], i3 = first[k + 3];
        const std::int32_t j0 = second[k], j1 = second[k + 1], j2 = second[k + 2], j3 = second[k + 3];
        __m256d xi, yi, zi, ri, xj, yj, zj, rj;
        columns(P + 4 * i0, P + 4 * i1, P + 4 * i2, P + 4 * i3, xi, yi, zi, ri);
        columns(P + 4 * j0, P + 4 * j1, P + 4 * j2, P + 4 * j3, xj, yj, zj, rj);
        const __m256d dx = _mm256_sub_pd(xj, xi), dy = _mm256_sub_pd(yj, yi), dz = _mm256_sub_pd(zj, zi);
        const __m256d dist2 = _mm256_fmadd_pd(dx, dx, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dz, dz)));
        const __m256d reach = _mm256_add_pd(ri, rj);
        const __m256d touch = _mm256_cmp_pd(dist2, _mm256_mul_pd(reach, reach), _CMP_NGE_UQ);   // NaN touches, as in the pair loop
        contacts += __builtin_popcount(static_cast<unsigned>(_mm256_movemask_pd(touch)));
        const __m256d on = _mm256_and_pd(touch, one);
        const __m256d dist = _mm256_sqrt_pd(dist2);
        const __m256d inv = _mm256_div_pd(one, dist);
        const __m256d nx = _mm256_mul_pd(dx, inv), ny = _mm256_mul_pd(dy, inv), nz = _mm256_mul_pd(dz, inv);
        const __m256d overlap = _mm256_and_pd(touch, _mm256_sub_pd(reach, dist));
        const __m256d rStar = _mm256_mul_pd(_mm256_mul_pd(ri, rj), _mm256_div_pd(one, reach));
        const __m256d a = _mm256_sqrt_pd(_mm256_mul_pd(rStar, overlap));
        const __m256d fHertz = _mm256_mul_pd(_mm256_mul_pd(forceFactor, a), overlap);
        __m256d vxi, vyi, vzi, mi, vxj, vyj, vzj, mj;
        columns(V + 4 * i0, V + 4 * i1, V + 4 * i2, V + 4 * i3, vxi, vyi, vzi, mi);
        columns(V + 4 * j0, V + 4 * j1, V + 4 * j2, V + 4 * j3, vxj, vyj, vzj, mj);
        const __m256d vx = _mm256_sub_pd(vxj, vxi), vy = _mm256_sub_pd(vyj, vyi), vz = _mm256_sub_pd(vzj, vzi);
        const __m256d vn = _mm256_fmadd_pd(vx, nx, _mm256_fmadd_pd(vy, ny, _mm256_mul_pd(vz, nz)));
        __m256d fn = fHertz;
        if constexpr (Viscous) {
            const __m256d mStar = _mm256_div_pd(_mm256_mul_pd(mi, mj), _mm256_add_pd(mi, mj));
            const __m256d damp = _mm256_mul_pd(viscous, _mm256_sqrt_pd(_mm256_mul_pd(_mm256_mul_pd(normalFactor, a), mStar)));
            _mm256_store_pd(row(DampT, k - begin),
                            _mm256_mul_pd(viscous, _mm256_sqrt_pd(_mm256_mul_pd(_mm256_mul_pd(tangentialFactor, a), mStar))));
            fn = _mm256_max_pd(zero, _mm256_fnmadd_pd(damp, vn, fn));
        }
        const std::int64_t q = k - begin;
        _mm256_store_pd(row(On, q), on);
        _mm256_store_pd(row(Nx, q), nx);
        _mm256_store_pd(row(Ny, q), ny);
        _mm256_store_pd(row(Nz, q), nz);
        _mm256_store_pd(row(Fn, q), fn);
        if constexpr (Friction) {
            _mm256_store_pd(row(Cap, q), _mm256_mul_pd(mu, fHertz));
            _mm256_store_pd(row(Kdt, q), _mm256_mul_pd(_mm256_mul_pd(tangentialFactor, a), dt));
            _mm256_store_pd(row(Tx, q), _mm256_fnmadd_pd(vn, nx, vx));
            _mm256_store_pd(row(Ty, q), _mm256_fnmadd_pd(vn, ny, vy));
            _mm256_store_pd(row(Tz, q), _mm256_fnmadd_pd(vn, nz, vz));
        }
    }
    for (std::int64_t k = begin; k < last; k += 4) {
        const std::int64_t q = k - begin;
        const __m256d on = _mm256_load_pd(row(On, q));
        const __m256d nx = _mm256_load_pd(row(Nx, q)), ny = _mm256_load_pd(row(Ny, q)), nz = _mm256_load_pd(row(Nz, q));
        const __m256d fn = _mm256_load_pd(row(Fn, q));
        __m256d f0 = _mm256_sub_pd(zero, _mm256_mul_pd(fn, nx)), f1 = _mm256_sub_pd(zero, _mm256_mul_pd(fn, ny)),
                f2 = _mm256_sub_pd(zero, _mm256_mul_pd(fn, nz));   // on i
        if constexpr (Friction) {
            double* h0 = history + kHistoryStride * k;
            __m256d s0, s1, s2, rest;   // the springs' x, y, z; rest: their rolling x
            columns(h0, h0 + kHistoryStride, h0 + 2 * kHistoryStride, h0 + 3 * kHistoryStride, s0, s1, s2, rest);
            const __m256d before = _mm256_fmadd_pd(s0, s0, _mm256_fmadd_pd(s1, s1, _mm256_mul_pd(s2, s2)));
            const __m256d sn = _mm256_fmadd_pd(s0, nx, _mm256_fmadd_pd(s1, ny, _mm256_mul_pd(s2, nz)));
            s0 = _mm256_fnmadd_pd(sn, nx, s0);
            s1 = _mm256_fnmadd_pd(sn, ny, s1);
            s2 = _mm256_fnmadd_pd(sn, nz, s2);
            const __m256d after = _mm256_fmadd_pd(s0, s0, _mm256_fmadd_pd(s1, s1, _mm256_mul_pd(s2, s2)));
            const __m256d turnable = _mm256_and_pd(_mm256_cmp_pd(before, zero, _CMP_GT_OQ), _mm256_cmp_pd(after, zero, _CMP_GT_OQ));
            const __m256d keep = select(turnable, _mm256_sqrt_pd(_mm256_div_pd(before, after)), one);
            const __m256d tx = _mm256_load_pd(row(Tx, q)), ty = _mm256_load_pd(row(Ty, q)), tz = _mm256_load_pd(row(Tz, q));
            const __m256d kdt = _mm256_load_pd(row(Kdt, q));
            s0 = _mm256_fmadd_pd(kdt, tx, _mm256_mul_pd(s0, keep));
            s1 = _mm256_fmadd_pd(kdt, ty, _mm256_mul_pd(s1, keep));
            s2 = _mm256_fmadd_pd(kdt, tz, _mm256_mul_pd(s2, keep));
            const __m256d cap = _mm256_load_pd(row(Cap, q));
            const __m256d len2 = _mm256_fmadd_pd(s0, s0, _mm256_fmadd_pd(s1, s1, _mm256_mul_pd(s2, s2)));
            const __m256d slip = _mm256_cmp_pd(len2, _mm256_mul_pd(cap, cap), _CMP_GT_OQ);
            const __m256d scale = select(slip, _mm256_div_pd(cap, _mm256_sqrt_pd(len2)), one);
            s0 = _mm256_mul_pd(s0, scale);
            s1 = _mm256_mul_pd(s1, scale);
            s2 = _mm256_mul_pd(s2, scale);
            if constexpr (Viscous) {
                const __m256d d = _mm256_andnot_pd(slip, _mm256_load_pd(row(DampT, q)));
                f0 = _mm256_fmadd_pd(d, tx, f0);
                f1 = _mm256_fmadd_pd(d, ty, f1);
                f2 = _mm256_fmadd_pd(d, tz, f2);
            }
            f0 = _mm256_add_pd(f0, s0);
            f1 = _mm256_add_pd(f1, s1);
            f2 = _mm256_add_pd(f2, s2);
            s0 = _mm256_mul_pd(on, s0);   // an open pair's spring is zero
            s1 = _mm256_mul_pd(on, s1);
            s2 = _mm256_mul_pd(on, s2);
            transpose(s0, s1, s2, rest);
            _mm256_store_pd(h0, s0);
            _mm256_store_pd(h0 + kHistoryStride, s1);
            _mm256_store_pd(h0 + 2 * kHistoryStride, s2);
            _mm256_store_pd(h0 + 3 * kHistoryStride, rest);
        }
        f0 = _mm256_mul_pd(on, f0);
        f1 = _mm256_mul_pd(on, f1);
        f2 = _mm256_mul_pd(on, f2);
        _mm256_storeu_pd(b.fx + q, f0);
        _mm256_storeu_pd(b.fy + q, f1);
        _mm256_storeu_pd(b.fz + q, f2);
        _mm256_storeu_pd(b.touching + q, on);
        // Each pair's force into its spheres' rows, pair after pair (two pairs of the four may
        // share a sphere): the same sums in the same order for any number of threads.
        __m256d pad = zero;
        transpose(f0, f1, f2, pad);   // f0..pad: the rows (fx, fy, fz, 0) of the four pairs
        double* F = b.packedForce;
        const __m256d rows[4] = {f0, f1, f2, pad};
        for (int lane = 0; lane < 4; ++lane) {
            double* fi = F + 4 * first[k + lane];
            double* fj = F + 4 * second[k + lane];
            _mm256_store_pd(fi, _mm256_add_pd(_mm256_load_pd(fi), rows[lane]));
            _mm256_store_pd(fj, _mm256_sub_pd(_mm256_load_pd(fj), rows[lane]));
        }
    }
    const std::int64_t k = last;
    // The last pairs of the stretch (fewer than four) in portable code.
    if (k < end) {
        HertzBatch tail = b;
        const std::int64_t q = k - begin;
        tail.fx += q;
        tail.fy += q;
        tail.fz += q;
        tail.touching += q;
        contacts += kernel<Friction, Viscous>(tail, k, end);
        for (std::int64_t t = k; t < end; ++t) {
            const std::int64_t u = t - begin;
            double* fi = b.packedForce + 4 * first[t];
            double* fj = b.packedForce + 4 * second[t];
            fi[0] += b.fx[u];
            fi[1] += b.fy[u];
            fi[2] += b.fz[u];
            fj[0] -= b.fx[u];
            fj[1] -= b.fy[u];
            fj[2] -= b.fz[u];
        }
    }
    return contacts;
}

bool detectPackedRows() {
    const char* simd = std::getenv("TRIAXLAB_SIMD");
    if (simd && std::strcmp(simd, "off") == 0) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
#else
bool detectPackedRows() { return false; }
#endif

#ifdef TRIAXLAB_HAVE_AVX2_KERNEL
#define TRIAXLAB_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define TRIAXLAB_BATCH_CLONES
#endif

TRIAXLAB_BATCH_CLONES std::int64_t frictionless(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
    return kernel<false, false>(b, begin, end);
}
TRIAXLAB_BATCH_CLONES std::int64_t frictional(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
    return kernel<true, false>(b, begin, end);
}
TRIAXLAB_BATCH_CLONES std::int64_t frictionlessViscous(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
    return kernel<false, true>(b, begin, end);
}
TRIAXLAB_BATCH_CLONES std::int64_t frictionalViscous(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
    return kernel<true, true>(b, begin, end);
}

}  // namespace

bool batchUsesPackedRows() {
    static const bool packed = detectPackedRows();
    return packed;
}

}  // namespace triaxlab::detail

namespace triaxlab {
const char* batchKernel() { return detail::batchUsesPackedRows() ? "avx2" : "portable"; }
}  // namespace triaxlab

namespace triaxlab::detail {

void packSpheres(const double* position, const double* velocity, const double* radius, const double* mass, const double* force,
                 double* packedPosition, double* packedVelocity, double* packedForce, std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
        double* p = packedPosition + 4 * i;
        double* v = packedVelocity + 4 * i;
        double* f = packedForce + 4 * i;
        f[0] = force[3 * i];
        f[1] = force[3 * i + 1];
        f[2] = force[3 * i + 2];
        f[3] = 0;
        p[0] = position[3 * i];
        p[1] = position[3 * i + 1];
        p[2] = position[3 * i + 2];
        p[3] = radius[i];
        v[0] = velocity[3 * i];
        v[1] = velocity[3 * i + 1];
        v[2] = velocity[3 * i + 2];
        v[3] = mass[i];
    }
}

std::int64_t hertzBatch(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
#ifdef TRIAXLAB_HAVE_AVX2_KERNEL
    if (batchUsesPackedRows()) {
        if (b.viscous > 0) return b.withFriction ? avx2Kernel<true, true>(b, begin, end) : avx2Kernel<false, true>(b, begin, end);
        return b.withFriction ? avx2Kernel<true, false>(b, begin, end) : avx2Kernel<false, false>(b, begin, end);
    }
#endif
    if (b.viscous > 0) return b.withFriction ? frictionalViscous(b, begin, end) : frictionlessViscous(b, begin, end);
    return b.withFriction ? frictional(b, begin, end) : frictionless(b, begin, end);
}

}  // namespace triaxlab::detail
