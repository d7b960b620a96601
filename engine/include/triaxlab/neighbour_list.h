#pragma once
// Verlet pair list over a sorted cell grid. Pairs (i, j > i) closer than R_i + R_j + skin are
// stored in the order the force loop works on them (below); per-pair contact history travels
// with the pairs.
//
// The list also carries the schedule of the fused force loop (World::step): the specimen is
// cut along z into slabs at least one pair reach thick, fixed at each build and independent of
// the thread count. A pair is worked on by the lower of its two spheres' slabs, so slab s
// writes forces only to the spheres of slabs s and s + 1: the even slabs run in parallel, then
// the odd ones, each slab by one thread in a fixed order. Every force sum is therefore taken in
// the same order whatever the number of threads (bit-identical results), without atomics and
// without a per-pair force buffer to gather. The pairs are stored slab by slab, run by run, so
// the pairs of a slab are one contiguous stretch the force loop can work on in SIMD lanes.
#include <cstdint>
#include <vector>

#include "triaxlab/particles.h"

namespace triaxlab {

/// Aligned to a cache line: one pair's history is one line, never two.
struct alignas(64) PairHistory {
    Vec3 shear = Vec3::Zero();     ///< stored tangential force on i [N]
    Vec3 rolling = Vec3::Zero();   ///< stored rolling moment on j [N m]
    double maxOverlap = 0;         ///< largest overlap of the contact (Thornton yield) [m]
    double bridgeVolume = 0;       ///< liquid bridge volume, 0 = none (capillary) [m^3]
};

/// A run of consecutive pairs [begin, end) of the row of sphere i, worked on in one go: the
/// force on i is summed in registers and added once.
struct PairRun {
    std::int32_t i;
    std::int64_t begin, end;
};

class NeighbourList {
public:
    /// Rebuilds the list for the current positions and radii, keeping history of surviving
    /// pairs. Deterministic for any thread count.
    void build(const ParticleStore& particles, double skin, int threads);

    std::size_t pairCount() const { return m_second.size(); }
    /// The pairs (first[k], second[k]), first < second, in the schedule's order (slab by slab,
    /// run by run; a run's partners sorted by j).
    const std::vector<std::int32_t>& first() const { return m_first; }        ///< i of each pair
    const std::vector<std::int32_t>& second() const { return m_second; }      ///< j of each pair
    /// The pair indices ordered by first, then in list order (for a sphere: its partners in
    /// the slab below, then the others, each sorted by j): the order of a WorldState.
    std::vector<std::int64_t> orderByFirst() const;
    std::vector<PairHistory>& history() { return m_history; }
    const std::vector<PairHistory>& history() const { return m_history; }
    /// The pairs (first[k], second[k]) with their history, as the list of `spheres` spheres
    /// until the next build (which keeps that history); no schedule.
    void assign(std::size_t spheres, const std::vector<std::int32_t>& first, const std::vector<std::int32_t>& second,
                const std::vector<PairHistory>& history);
    /// Forgets all history (e.g. after the radii changed).
    void clearHistory();
    std::int64_t builds() const { return m_builds; }
    /// Bytes held by the list, its history, schedule and cell grid [B].
    std::size_t memoryBytes() const {
        return (m_first.capacity() + m_second.capacity()) * sizeof(std::int32_t) +
               m_history.capacity() * sizeof(PairHistory) + m_runStart.capacity() * sizeof(std::int64_t) +
               m_runs.capacity() * sizeof(PairRun) + (m_cellStart.capacity() + m_cellParticles.capacity()) * sizeof(std::int32_t);
    }

    /// Slabs of the force loop's schedule, and the pair runs of each:
    /// runs()[runStart()[s] .. runStart()[s + 1]); a slab's pairs are the contiguous
    /// [runs()[runStart()[s]].begin, runs()[runStart()[s + 1] - 1].end).
    int slabCount() const { return static_cast<int>(m_runStart.size()) - 1; }
    const std::vector<std::int64_t>& runStart() const { return m_runStart; }
    const std::vector<PairRun>& runs() const { return m_runs; }

private:
    /// Offsets of each sphere's pairs in orderByFirst() (CSR by first sphere).
    std::vector<std::int64_t> rowStarts() const;

    std::size_t m_spheres = 0;   ///< spheres the pairs refer to
    std::vector<std::int32_t> m_first, m_second;
    std::vector<PairHistory> m_history;
    std::vector<std::int64_t> m_runStart;
    std::vector<PairRun> m_runs;
    // Cell grid.
    std::vector<std::int32_t> m_cellStart, m_cellParticles;
    std::int64_t m_builds = 0;
};

}  // namespace triaxlab
