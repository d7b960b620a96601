#include "triaxlab/neighbour_list.h"

#include <algorithm>
#include <cmath>

namespace triaxlab {

void NeighbourList::clearHistory() { std::fill(m_history.begin(), m_history.end(), PairHistory{}); }

void NeighbourList::assign(std::size_t spheres, const std::vector<std::int32_t>& first, const std::vector<std::int32_t>& second,
                           const std::vector<PairHistory>& history) {
    m_spheres = spheres;
    m_first = first;
    m_second = second;
    m_history = history;
    m_runStart.assign(1, 0);   // no slabs until the next build
    m_runs.clear();
}

std::vector<std::int64_t> NeighbourList::rowStarts() const {
    std::vector<std::int64_t> start(m_spheres + 1, 0);
    for (std::int32_t i : m_first) ++start[static_cast<std::size_t>(i) + 1];
    for (std::size_t i = 0; i < m_spheres; ++i) start[i + 1] += start[i];
    return start;
}

std::vector<std::int64_t> NeighbourList::orderByFirst() const {
    // A counting sort by first: stable, so each sphere's pairs keep their list order.
    std::vector<std::int64_t> next = rowStarts();
    std::vector<std::int64_t> order(m_first.size());
    for (std::size_t k = 0; k < m_first.size(); ++k) order[next[m_first[k]]++] = static_cast<std::int64_t>(k);
    return order;
}

void NeighbourList::build(const ParticleStore& p, double skin, int threads) {
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    ++m_builds;
    // The old pairs by first sphere, to carry their history to the new list.
    const bool haveOld = static_cast<std::int64_t>(m_spheres) == n && !m_first.empty();
    std::vector<std::int64_t> oldStart, oldOrder;
    if (haveOld) {
        oldOrder = orderByFirst();
        oldStart = rowStarts();
    }
    const std::vector<std::int32_t> oldSecond = std::move(m_second);
    const std::vector<PairHistory> oldHistory = std::move(m_history);
    m_first.clear();
    m_spheres = static_cast<std::size_t>(n);

    // Sorted grid with cells as wide as the largest possible pair distance.
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    double rMax = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        lo = lo.cwiseMin(p.position[i]);
        hi = hi.cwiseMax(p.position[i]);
        rMax = std::max(rMax, p.radius[i]);
    }
    const double reach = 2.0 * rMax + skin;
    double cell = reach;
    if (!(lo.allFinite() && hi.allFinite()) || n == 0) {   // NaN state: the integrator reports it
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

    // Slabs along z, each at least one pair reach thick, so a pair spans at most two
    // neighbouring slabs. Their number depends on the geometry only, never on the threads.
    // (A margin of 1e-9 keeps the rounded thickness from falling below the reach.)
    const double height = hi.z() - lo.z();
    const double perSlab = height / (reach * (1.0 + 1e-9));
    const int slabs = reach > 0 && std::isfinite(perSlab) ? static_cast<int>(std::clamp(perSlab, 1.0, double(1 << 16))) : 1;
    const double thickness = slabs > 1 ? height / slabs : 1.0;
    std::vector<std::int32_t> slabOf(n);
    for (std::int64_t i = 0; i < n; ++i)
        slabOf[i] = slabs > 1 ? std::clamp(static_cast<int>((p.position[i].z() - lo.z()) / thickness), 0, slabs - 1) : 0;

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
                        const double r = p.radius[i] + p.radius[j] + skin;
                        if ((p.position[j] - xi).squaredNorm() < r * r) emit(j);
                    }
                }
            }
        }
    };
    // First in rows by i (CSR), then copied into the schedule's order below.
    std::vector<std::int64_t> start(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) {
        std::int64_t count = 0;
        visit(i, [&](std::int32_t) { ++count; });
        start[i + 1] = count;
    }
    for (std::int64_t i = 0; i < n; ++i) start[i + 1] += start[i];
    std::vector<std::int32_t> rowSecond(start[n]);
    std::vector<PairHistory> rowHistory(start[n]);
    std::vector<std::int32_t> lowerCount(n, 0);   // partners in the slab below, first in each row
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) {
        std::int64_t k = start[i];
        visit(i, [&](std::int32_t j) { rowSecond[k++] = j; });
        const std::int32_t si = slabOf[i];
        auto rowBegin = rowSecond.begin() + start[i], rowEnd = rowSecond.begin() + start[i + 1];
        std::sort(rowBegin, rowEnd, [&](std::int32_t a, std::int32_t b) {
            const bool la = slabOf[a] < si, lb = slabOf[b] < si;
            return la != lb ? la : a < b;
        });
        lowerCount[i] = static_cast<std::int32_t>(std::count_if(rowBegin, rowEnd, [&](std::int32_t j) { return slabOf[j] < si; }));
        if (!haveOld) continue;
        // Carry the history of surviving pairs (rows are short: a linear search each).
        for (std::int64_t q = start[i]; q < start[i + 1]; ++q)
            for (std::int64_t o = oldStart[i]; o < oldStart[i + 1]; ++o)
                if (oldSecond[oldOrder[o]] == rowSecond[q]) {
                    rowHistory[q] = oldHistory[oldOrder[o]];
                    break;
                }
    }

    // The schedule: slab s works on the upper rows of its own spheres, then on the lower rows
    // of the spheres of slab s + 1 (their partners in slab s), each in index order.
    std::vector<std::int64_t> slabCount(slabs + 1, 0);
    for (std::int64_t i = 0; i < n; ++i) ++slabCount[slabOf[i] + 1];
    for (int s = 0; s < slabs; ++s) slabCount[s + 1] += slabCount[s];
    std::vector<std::int32_t> bySlab(n);
    {
        std::vector<std::int64_t> fill(slabCount.begin(), slabCount.end() - 1);
        for (std::int64_t i = 0; i < n; ++i) bySlab[fill[slabOf[i]]++] = static_cast<std::int32_t>(i);
    }
    m_runs.clear();
    m_runs.reserve(static_cast<std::size_t>(n) + 1);
    m_runStart.assign(slabs + 1, 0);
    m_first.resize(start[n]);
    m_second.resize(start[n]);
    m_history.resize(start[n]);
    std::int64_t next = 0;   // the pairs are stored in the order they are worked on
    auto addRun = [&](std::int32_t i, std::int64_t b, std::int64_t e) {
        m_runs.push_back({i, next, next + (e - b)});
        for (std::int64_t q = b; q < e; ++q, ++next) {
            m_first[next] = i;
            m_second[next] = rowSecond[q];
            m_history[next] = rowHistory[q];
        }
    };
    for (int s = 0; s < slabs; ++s) {
        for (std::int64_t q = slabCount[s]; q < slabCount[s + 1]; ++q) {
            const std::int32_t i = bySlab[q];
            const std::int64_t b = start[i] + lowerCount[i], e = start[i + 1];
            if (b < e) addRun(i, b, e);
        }
        if (s + 1 < slabs)
            for (std::int64_t q = slabCount[s + 1]; q < slabCount[s + 2]; ++q) {
                const std::int32_t i = bySlab[q];
                if (lowerCount[i] > 0) addRun(i, start[i], start[i] + lowerCount[i]);
            }
        m_runStart[s + 1] = static_cast<std::int64_t>(m_runs.size());
    }
}

}  // namespace triaxlab
