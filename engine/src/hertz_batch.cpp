#include "hertz_batch.h"

#include "triaxlab/world.h"

#include <algorithm>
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

// The kernel above, four pairs per instruction, and with Torque the rotational terms of free
// rotation (the contact velocity's spin part, the torques of the tangential force), which the
// portable version leaves to the pair-by-pair loop. A pair's history line starts with its
// spring (x, y, z) and the first rolling component, which is written back as it was read.
// The last group of a stretch may be short: its missing lanes repeat the stretch's last pair,
// count as open, and are neither stored nor summed.
template <bool Friction, bool Viscous, bool Torque, bool Spring>
TRIAXLAB_AVX2 std::int64_t avx2Kernel(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
    const double* __restrict P = b.packedPosition;
    const double* __restrict V = b.packedVelocity;
    const double* __restrict W = b.packedSpin;
    const std::int32_t* __restrict first = b.first;
    const std::int32_t* __restrict second = b.second;
    double* __restrict history = reinterpret_cast<double*>(b.history);
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
    const __m256d forceFactor = _mm256_set1_pd(b.forceFactor), normalFactor = _mm256_set1_pd(b.normalFactor);
    const __m256d tangentialFactor = _mm256_set1_pd(b.tangentialFactor), dt = _mm256_set1_pd(b.timeStep);
    const __m256d mu = _mm256_set1_pd(b.friction), viscous = _mm256_set1_pd(b.viscous);
    // Two passes over the stretch, each a short loop body whose iterations the core overlaps
    // (one long body would leave it waiting on each pair's chain of roots and divisions):
    // first the geometry and the normal force, into the scratch rows; then the springs, the
    // forces and their sums. Scratch row r of pair q is at scratch[r * stride + q].
    const std::int64_t stride = b.scratchStride;
    double* __restrict w = b.scratch;
    enum Row { On, Nx, Ny, Nz, Fn, Cap, Kdt, Tx, Ty, Tz, DampT, ArmI, ArmJ, RStar };
    static_assert(!Spring || (Friction && Torque), "the rolling spring comes with friction and torques");
    const __m256d rollingRatio = _mm256_set1_pd(b.friction > 0 ? b.rollingFriction / b.friction : 0.0);   // mu_r / mu
    auto row = [&](Row r, std::int64_t q) { return w + r * stride + q; };
    // Lane l of the group at k: pair k + l, or the stretch's last pair past its end.
    auto pair = [&](std::int64_t k, int lane) { return std::min(k + lane, end - 1); };
    std::int64_t contacts = 0;
    for (std::int64_t k = begin; k < end; k += 4) {
        const std::int32_t i0 = first[pair(k, 0)], i1 = first[pair(k, 1)], i2 = first[pair(k, 2)], i3 = first[pair(k, 3)];
        const std::int32_t j0 = second[pair(k, 0)], j1 = second[pair(k, 1)], j2 = second[pair(k, 2)], j3 = second[pair(k, 3)];
        __m256d xi, yi, zi, ri, xj, yj, zj, rj;
        columns(P + 4 * i0, P + 4 * i1, P + 4 * i2, P + 4 * i3, xi, yi, zi, ri);
        columns(P + 4 * j0, P + 4 * j1, P + 4 * j2, P + 4 * j3, xj, yj, zj, rj);
        const __m256d dx = _mm256_sub_pd(xj, xi), dy = _mm256_sub_pd(yj, yi), dz = _mm256_sub_pd(zj, zi);
        const __m256d dist2 = _mm256_fmadd_pd(dx, dx, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dz, dz)));
        const __m256d reach = _mm256_add_pd(ri, rj);
        const __m256d lanes = _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(end - k), _mm256_set_epi64x(3, 2, 1, 0)));
        const __m256d touch = _mm256_and_pd(lanes, _mm256_cmp_pd(dist2, _mm256_mul_pd(reach, reach), _CMP_NGE_UQ));   // NaN touches, as in the pair loop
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
        __m256d vx = _mm256_sub_pd(vxj, vxi), vy = _mm256_sub_pd(vyj, vyi), vz = _mm256_sub_pd(vzj, vzi);
        const std::int64_t q = k - begin;
        if constexpr (Torque) {
            // The surfaces' spin at the contact point: minus (armI wi + armJ wj) x n.
            const __m256d armI = _mm256_sub_pd(ri, _mm256_mul_pd(half, overlap)), armJ = _mm256_sub_pd(rj, _mm256_mul_pd(half, overlap));
            __m256d wxi, wyi, wzi, Ii, wxj, wyj, wzj, Ij;
            columns(W + 4 * i0, W + 4 * i1, W + 4 * i2, W + 4 * i3, wxi, wyi, wzi, Ii);
            columns(W + 4 * j0, W + 4 * j1, W + 4 * j2, W + 4 * j3, wxj, wyj, wzj, Ij);
            const __m256d sx = _mm256_add_pd(_mm256_mul_pd(armI, wxi), _mm256_mul_pd(armJ, wxj));
            const __m256d sy = _mm256_add_pd(_mm256_mul_pd(armI, wyi), _mm256_mul_pd(armJ, wyj));
            const __m256d sz = _mm256_add_pd(_mm256_mul_pd(armI, wzi), _mm256_mul_pd(armJ, wzj));
            vx = _mm256_sub_pd(vx, _mm256_fmsub_pd(sy, nz, _mm256_mul_pd(sz, ny)));
            vy = _mm256_sub_pd(vy, _mm256_fmsub_pd(sz, nx, _mm256_mul_pd(sx, nz)));
            vz = _mm256_sub_pd(vz, _mm256_fmsub_pd(sx, ny, _mm256_mul_pd(sy, nx)));
            _mm256_store_pd(row(ArmI, q), armI);
            _mm256_store_pd(row(ArmJ, q), armJ);
            if constexpr (Spring) _mm256_store_pd(row(RStar, q), rStar);
        }
        const __m256d vn = _mm256_fmadd_pd(vx, nx, _mm256_fmadd_pd(vy, ny, _mm256_mul_pd(vz, nz)));
        __m256d fn = fHertz;
        if constexpr (Viscous) {
            const __m256d mStar = _mm256_div_pd(_mm256_mul_pd(mi, mj), _mm256_add_pd(mi, mj));
            const __m256d damp = _mm256_mul_pd(viscous, _mm256_sqrt_pd(_mm256_mul_pd(_mm256_mul_pd(normalFactor, a), mStar)));
            _mm256_store_pd(row(DampT, q),
                            _mm256_mul_pd(viscous, _mm256_sqrt_pd(_mm256_mul_pd(_mm256_mul_pd(tangentialFactor, a), mStar))));
            fn = _mm256_max_pd(zero, _mm256_fnmadd_pd(damp, vn, fn));
        }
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
    double* const F = b.packedForce;
    double* const T = b.packedTorque;
    for (std::int64_t k = begin; k < end; k += 4) {
        const std::int64_t q = k - begin;
        const int count = static_cast<int>(std::min<std::int64_t>(4, end - k));   // the group's real pairs
        const __m256d on = _mm256_load_pd(row(On, q));
        const __m256d nx = _mm256_load_pd(row(Nx, q)), ny = _mm256_load_pd(row(Ny, q)), nz = _mm256_load_pd(row(Nz, q));
        const __m256d fn = _mm256_load_pd(row(Fn, q));
        __m256d f0 = _mm256_sub_pd(zero, _mm256_mul_pd(fn, nx)), f1 = _mm256_sub_pd(zero, _mm256_mul_pd(fn, ny)),
                f2 = _mm256_sub_pd(zero, _mm256_mul_pd(fn, nz));   // on i
        [[maybe_unused]] __m256d moment[3];   // the rolling spring's moment on j
        if constexpr (Friction) {
            double* h[4];
            for (int lane = 0; lane < 4; ++lane) h[lane] = history + kHistoryStride * pair(k, lane);
            __m256d s0, s1, s2, rest;   // the springs' x, y, z; rest: their rolling x
            columns(h[0], h[1], h[2], h[3], s0, s1, s2, rest);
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
            if constexpr (Spring) {
                // The rolling spring (World::pairForces, RollingMode::Spring): the moment on j,
                // turned into the tangent plane keeping its length, loaded by the relative
                // rolling, capped at mu_r R* Fn. Its x is `rest`, y and z open the line's second half.
                __m256d r1, r2, more0, more1;   // rolling y, z; the plastic overlap and the bridge, kept
                columns(h[0] + 4, h[1] + 4, h[2] + 4, h[3] + 4, r1, r2, more0, more1);
                __m256d r0 = rest;
                const __m256d mBefore = _mm256_fmadd_pd(r0, r0, _mm256_fmadd_pd(r1, r1, _mm256_mul_pd(r2, r2)));
                const __m256d mn = _mm256_fmadd_pd(r0, nx, _mm256_fmadd_pd(r1, ny, _mm256_mul_pd(r2, nz)));
                r0 = _mm256_fnmadd_pd(mn, nx, r0);
                r1 = _mm256_fnmadd_pd(mn, ny, r1);
                r2 = _mm256_fnmadd_pd(mn, nz, r2);
                const __m256d mAfter = _mm256_fmadd_pd(r0, r0, _mm256_fmadd_pd(r1, r1, _mm256_mul_pd(r2, r2)));
                const __m256d mTurnable = _mm256_and_pd(_mm256_cmp_pd(mBefore, zero, _CMP_GT_OQ), _mm256_cmp_pd(mAfter, zero, _CMP_GT_OQ));
                const __m256d mKeep = select(mTurnable, _mm256_sqrt_pd(_mm256_div_pd(mBefore, mAfter)), one);
                const std::int32_t i0 = first[pair(k, 0)], i1 = first[pair(k, 1)], i2 = first[pair(k, 2)], i3 = first[pair(k, 3)];
                const std::int32_t j0 = second[pair(k, 0)], j1 = second[pair(k, 1)], j2 = second[pair(k, 2)], j3 = second[pair(k, 3)];
                __m256d wxi, wyi, wzi, Ii, wxj, wyj, wzj, Ij;
                columns(W + 4 * i0, W + 4 * i1, W + 4 * i2, W + 4 * i3, wxi, wyi, wzi, Ii);
                columns(W + 4 * j0, W + 4 * j1, W + 4 * j2, W + 4 * j3, wxj, wyj, wzj, Ij);
                // The relative rotation of the step, without its twist about n.
                __m256d d0 = _mm256_sub_pd(wxj, wxi), d1 = _mm256_sub_pd(wyj, wyi), d2 = _mm256_sub_pd(wzj, wzi);
                const __m256d dn = _mm256_fmadd_pd(d0, nx, _mm256_fmadd_pd(d1, ny, _mm256_mul_pd(d2, nz)));
                d0 = _mm256_fnmadd_pd(dn, nx, d0);
                d1 = _mm256_fnmadd_pd(dn, ny, d1);
                d2 = _mm256_fnmadd_pd(dn, nz, d2);
                const __m256d rs = _mm256_load_pd(row(RStar, q));
                const __m256d kr = _mm256_mul_pd(_mm256_mul_pd(kdt, rs), rs);   // kt R*^2 dt
                r0 = _mm256_fnmadd_pd(kr, d0, _mm256_mul_pd(r0, mKeep));
                r1 = _mm256_fnmadd_pd(kr, d1, _mm256_mul_pd(r1, mKeep));
                r2 = _mm256_fnmadd_pd(kr, d2, _mm256_mul_pd(r2, mKeep));
                const __m256d capR = _mm256_mul_pd(_mm256_mul_pd(rollingRatio, cap), rs);   // mu_r R* Fn
                const __m256d m2 = _mm256_fmadd_pd(r0, r0, _mm256_fmadd_pd(r1, r1, _mm256_mul_pd(r2, r2)));
                const __m256d roll = _mm256_cmp_pd(m2, _mm256_mul_pd(capR, capR), _CMP_GT_OQ);
                const __m256d mScale = _mm256_mul_pd(on, select(roll, _mm256_div_pd(capR, _mm256_sqrt_pd(m2)), one));
                moment[0] = r0 = _mm256_mul_pd(r0, mScale);
                moment[1] = r1 = _mm256_mul_pd(r1, mScale);
                moment[2] = r2 = _mm256_mul_pd(r2, mScale);
                rest = r0;
                transpose(r1, r2, more0, more1);
                const __m256d tail[4] = {r1, r2, more0, more1};
                for (int lane = 0; lane < count; ++lane) _mm256_store_pd(h[lane] + 4, tail[lane]);
            }
            transpose(s0, s1, s2, rest);
            const __m256d lines[4] = {s0, s1, s2, rest};
            for (int lane = 0; lane < count; ++lane) _mm256_store_pd(h[lane], lines[lane]);
        }
        f0 = _mm256_mul_pd(on, f0);
        f1 = _mm256_mul_pd(on, f1);
        f2 = _mm256_mul_pd(on, f2);
        _mm256_storeu_pd(b.fx + q, f0);
        _mm256_storeu_pd(b.fy + q, f1);
        _mm256_storeu_pd(b.fz + q, f2);
        _mm256_storeu_pd(b.touching + q, on);
        // The torques: armI (n x f) on i, armJ (n x f) on j (an open pair's f is zero).
        __m256d ti[4], tj[4];
        if constexpr (Torque) {
            const __m256d cx = _mm256_fmsub_pd(ny, f2, _mm256_mul_pd(nz, f1));
            const __m256d cy = _mm256_fmsub_pd(nz, f0, _mm256_mul_pd(nx, f2));
            const __m256d cz = _mm256_fmsub_pd(nx, f1, _mm256_mul_pd(ny, f0));
            const __m256d armI = _mm256_load_pd(row(ArmI, q)), armJ = _mm256_load_pd(row(ArmJ, q));
            ti[0] = _mm256_mul_pd(armI, cx), ti[1] = _mm256_mul_pd(armI, cy), ti[2] = _mm256_mul_pd(armI, cz), ti[3] = zero;
            tj[0] = _mm256_mul_pd(armJ, cx), tj[1] = _mm256_mul_pd(armJ, cy), tj[2] = _mm256_mul_pd(armJ, cz), tj[3] = zero;
            if constexpr (Spring)
                for (int c = 0; c < 3; ++c) {
                    ti[c] = _mm256_sub_pd(ti[c], moment[c]);
                    tj[c] = _mm256_add_pd(tj[c], moment[c]);
                }
            transpose(ti[0], ti[1], ti[2], ti[3]);
            transpose(tj[0], tj[1], tj[2], tj[3]);
        }
        // Each pair's force into its spheres' rows, pair after pair (two pairs of the four may
        // share a sphere): the same sums in the same order for any number of threads.
        __m256d pad = zero;
        transpose(f0, f1, f2, pad);   // f0..pad: the rows (fx, fy, fz, 0) of the four pairs
        const __m256d rows[4] = {f0, f1, f2, pad};
        for (int lane = 0; lane < count; ++lane) {
            const std::int64_t i = first[k + lane], j = second[k + lane];
            double* fi = F + 4 * i;
            double* fj = F + 4 * j;
            _mm256_store_pd(fi, _mm256_add_pd(_mm256_load_pd(fi), rows[lane]));
            _mm256_store_pd(fj, _mm256_sub_pd(_mm256_load_pd(fj), rows[lane]));
            if constexpr (Torque) {
                double* Ti = T + 4 * i;
                double* Tj = T + 4 * j;
                _mm256_store_pd(Ti, _mm256_add_pd(_mm256_load_pd(Ti), ti[lane]));
                _mm256_store_pd(Tj, _mm256_add_pd(_mm256_load_pd(Tj), tj[lane]));
            }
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

// target_clones makes an ifunc resolver that the loader runs while it relocates the program,
// before a ThreadSanitizer runtime exists; instrumented, it crashes the program at start-up.
// A ThreadSanitizer build keeps the default clone (scripts/sanitize.sh tsan).
#if defined(__SANITIZE_THREAD__)
#define TRIAXLAB_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TRIAXLAB_THREAD_SANITIZER 1
#endif
#endif

#if defined(TRIAXLAB_HAVE_AVX2_KERNEL) && !defined(TRIAXLAB_THREAD_SANITIZER)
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

std::int64_t hertzBatch(const HertzBatch& b, std::int64_t begin, std::int64_t end) {
#ifdef TRIAXLAB_HAVE_AVX2_KERNEL
    if (batchUsesPackedRows()) {
        if (b.withSpring)   // with friction (World::computeForces)
            return b.viscous > 0 ? avx2Kernel<true, true, true, true>(b, begin, end) : avx2Kernel<true, false, true, true>(b, begin, end);
        if (b.withTorque) {
            if (b.viscous > 0)
                return b.withFriction ? avx2Kernel<true, true, true, false>(b, begin, end) : avx2Kernel<false, true, true, false>(b, begin, end);
            return b.withFriction ? avx2Kernel<true, false, true, false>(b, begin, end) : avx2Kernel<false, false, true, false>(b, begin, end);
        }
        if (b.viscous > 0)
            return b.withFriction ? avx2Kernel<true, true, false, false>(b, begin, end) : avx2Kernel<false, true, false, false>(b, begin, end);
        return b.withFriction ? avx2Kernel<true, false, false, false>(b, begin, end) : avx2Kernel<false, false, false, false>(b, begin, end);
    }
#endif
    if (b.viscous > 0) return b.withFriction ? frictionalViscous(b, begin, end) : frictionlessViscous(b, begin, end);
    return b.withFriction ? frictional(b, begin, end) : frictionless(b, begin, end);
}

}  // namespace triaxlab::detail
