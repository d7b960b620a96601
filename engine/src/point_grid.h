#pragma once
// Points hashed into cubic cells: the neighbour search of the local strain, the coarse
// graining and the membrane's candidate pairs. Cells are keyed by their three indices (no
// two cells share a bucket), and a query visits the 27 cells around a position in a fixed
// order, so sums over the neighbours do not depend on the hash.
#include <array>
#include <cmath>
#include <cstddef>
#include <unordered_map>
#include <vector>

#include "triaxlab/particles.h"

namespace triaxlab::detail {

class PointGrid {
public:
    /// `cell` [m]: a query reaches every point within `cell` of its position.
    explicit PointGrid(double cell) : m_cell(cell) {}

    void insert(std::size_t index, const Vec3& x) { m_cells[cellOf(x)].push_back(index); }

    /// Calls visit(index) for every point in the 27 cells around x.
    template <class Visit>
    void forEachNear(const Vec3& x, Visit&& visit) const {
        const Cell c = cellOf(x);
        for (long dz = -1; dz <= 1; ++dz)
            for (long dy = -1; dy <= 1; ++dy)
                for (long dx = -1; dx <= 1; ++dx) {
                    const auto it = m_cells.find(Cell{c[0] + dx, c[1] + dy, c[2] + dz});
                    if (it == m_cells.end()) continue;
                    for (std::size_t j : it->second) visit(j);
                }
    }

private:
    using Cell = std::array<long, 3>;
    struct CellHash {
        std::size_t operator()(const Cell& c) const {
            return static_cast<std::size_t>((c[0] * 73856093L) ^ (c[1] * 19349663L) ^ (c[2] * 83492791L));
        }
    };
    Cell cellOf(const Vec3& x) const {
        return {static_cast<long>(std::floor(x.x() / m_cell)), static_cast<long>(std::floor(x.y() / m_cell)),
                static_cast<long>(std::floor(x.z() / m_cell))};
    }
    double m_cell;
    std::unordered_map<Cell, std::vector<std::size_t>, CellHash> m_cells;
};

}  // namespace triaxlab::detail
