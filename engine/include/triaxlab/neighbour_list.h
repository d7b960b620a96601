#pragma once
// Verlet pair list over a sorted cell grid. Pairs (i, j > i) closer than R_i + R_j + skin are
// stored in CSR order (by i, then j), with a transposed index so a particle finds the pairs
// where it is the second member. Per-pair contact history travels with the pairs.
#include <cstdint>
#include <vector>

#include "triaxlab/particles.h"

namespace triaxlab {

struct PairHistory {
    Vec3 shear = Vec3::Zero();     ///< stored tangential force on i [N]
    Vec3 rolling = Vec3::Zero();   ///< stored rolling moment on j [N m]
    double maxOverlap = 0;         ///< largest overlap of the contact (Thornton yield) [m]
    double bridgeVolume = 0;       ///< liquid bridge volume, 0 = none (capillary) [m^3]
};

class NeighbourList {
public:
    /// Rebuilds the list for the current positions and radii, keeping history of surviving
    /// pairs. Deterministic for any thread count.
    void build(const ParticleStore& particles, double skin, int threads);

    std::size_t pairCount() const { return m_second.size(); }
    const std::vector<std::int64_t>& start() const { return m_start; }        ///< CSR offsets by i
    const std::vector<std::int32_t>& second() const { return m_second; }      ///< j of each pair
    const std::vector<std::int64_t>& reverseStart() const { return m_reverseStart; }
    const std::vector<std::int64_t>& reversePair() const { return m_reversePair; }  ///< pair ids by j
    std::vector<PairHistory>& history() { return m_history; }
    const std::vector<PairHistory>& history() const { return m_history; }
    /// Forgets all history (e.g. after the radii changed).
    void clearHistory();
    std::int64_t builds() const { return m_builds; }

private:
    std::vector<std::int64_t> m_start, m_reverseStart, m_reversePair;
    std::vector<std::int32_t> m_second;
    std::vector<PairHistory> m_history;
    // Cell grid.
    std::vector<std::int32_t> m_cellStart, m_cellParticles;
    std::int64_t m_builds = 0;
};

}  // namespace triaxlab
