#include "triaxlab/neighbour_list.h"

#include <algorithm>
#include <cmath>

namespace triaxlab {

void NeighbourList::clearHistory() { std::fill(m_history.begin(), m_history.end(), PairHistory{}); }

void NeighbourList::build(const ParticleStore& p, double skin, int threads) {
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    ++m_builds;
    std::vector<std::int64_t> oldStart = std::move(m_start);
    std::vector<std::int32_t> oldSecond = std::move(m_second);
    std::vector<PairHistory> oldHistory = std::move(m_history);

    // Sorted grid with cells as wide as the largest possible pair distance.
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    double rMax = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        lo = lo.cwiseMin(p.position[i]);
        hi = hi.cwiseMax(p.position[i]);
        rMax = std::max(rMax, p.radius[i]);
    }
    double cell = 2.0 * rMax + skin;
    if (!(lo.allFinite() && hi.allFinite())) {   // NaN state: the integrator reports it
        lo.setZero();
        hi.setZero();
    }
    // A few spheres thrown far away must not make the grid huge: cap it at ~8 cells a sphere.
    const double cap = 8.0 * static_cast<double>(n) + 64.0;
    while (((hi - lo) / cell + Vec3::Ones()).prod() > cap) cell *= 2.0;
    int dims[3];
    for (int k = 0; k < 3; ++k) dims[k] = std::max(1, static_cast<int>((hi[k] - lo[k]) / cell) + 1);
    const std::int64_t cells = std::int64_t(dims[0]) * dims[1] * dims[2];
    auto cellCoord = [&](const Vec3& x, int k) {
        return std::clamp(static_cast<int>((x[k] - lo[k]) / cell), 0, dims[k] - 1);
    };
    std::vector<std::int32_t> cellOf(n);
    m_cellStart.assign(cells + 1, 0);
    for (std::int64_t i = 0; i < n; ++i) {
        const Vec3& x = p.position[i];
        cellOf[i] = static_cast<std::int32_t>((std::int64_t(cellCoord(x, 2)) * dims[1] + cellCoord(x, 1)) * dims[0] + cellCoord(x, 0));
        ++m_cellStart[cellOf[i] + 1];
    }
    for (std::int64_t c = 0; c < cells; ++c) m_cellStart[c + 1] += m_cellStart[c];
    m_cellParticles.resize(n);
    {
        std::vector<std::int32_t> fill(m_cellStart.begin(), m_cellStart.end() - 1);
        for (std::int64_t i = 0; i < n; ++i) m_cellParticles[fill[cellOf[i]]++] = static_cast<std::int32_t>(i);
    }

    // Two passes over the same search (count, then fill) keep the output independent of the
    // thread count without per-thread buffers.
    auto visit = [&](std::int64_t i, auto&& emit) {
        const Vec3& xi = p.position[i];
        const int cx = cellCoord(xi, 0), cy = cellCoord(xi, 1), cz = cellCoord(xi, 2);
        for (int dz = -1; dz <= 1; ++dz) {
            const int z = cz + dz;
            if (z < 0 || z >= dims[2]) continue;
            for (int dy = -1; dy <= 1; ++dy) {
                const int y = cy + dy;
                if (y < 0 || y >= dims[1]) continue;
                for (int dx = -1; dx <= 1; ++dx) {
                    const int x = cx + dx;
                    if (x < 0 || x >= dims[0]) continue;
                    const std::int64_t c = (std::int64_t(z) * dims[1] + y) * dims[0] + x;
                    for (std::int32_t s = m_cellStart[c]; s < m_cellStart[c + 1]; ++s) {
                        const std::int32_t j = m_cellParticles[s];
                        if (j <= i) continue;
                        const double reach = p.radius[i] + p.radius[j] + skin;
                        if ((p.position[j] - xi).squaredNorm() < reach * reach) emit(j);
                    }
                }
            }
        }
    };
    m_start.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) {
        std::int64_t count = 0;
        visit(i, [&](std::int32_t) { ++count; });
        m_start[i + 1] = count;
    }
    for (std::int64_t i = 0; i < n; ++i) m_start[i + 1] += m_start[i];
    m_second.resize(m_start[n]);
    m_history.assign(m_start[n], PairHistory{});
    const bool haveOld = static_cast<std::int64_t>(oldStart.size()) == n + 1;
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) {
        std::int64_t k = m_start[i];
        visit(i, [&](std::int32_t j) { m_second[k++] = j; });
        std::sort(m_second.begin() + m_start[i], m_second.begin() + m_start[i + 1]);
        if (!haveOld) continue;
        // Both lists are sorted by j: merge to carry the history of surviving pairs.
        std::int64_t o = oldStart[i];
        for (std::int64_t q = m_start[i]; q < m_start[i + 1]; ++q) {
            while (o < oldStart[i + 1] && oldSecond[o] < m_second[q]) ++o;
            if (o < oldStart[i + 1] && oldSecond[o] == m_second[q]) m_history[q] = oldHistory[o];
        }
    }

    // Transposed index: for each j, the pairs (i, j).
    m_reverseStart.assign(n + 1, 0);
    for (std::int32_t j : m_second) ++m_reverseStart[j + 1];
    for (std::int64_t i = 0; i < n; ++i) m_reverseStart[i + 1] += m_reverseStart[i];
    m_reversePair.resize(m_second.size());
    std::vector<std::int64_t> fill(m_reverseStart.begin(), m_reverseStart.end() - 1);
    for (std::int64_t i = 0; i < n; ++i)
        for (std::int64_t k = m_start[i]; k < m_start[i + 1]; ++k) m_reversePair[fill[m_second[k]]++] = k;
}

}  // namespace triaxlab
