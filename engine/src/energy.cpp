// The energy ledger's stored energies and its start (energy.h). The tallies themselves are
// taken where the work is done: the pair loop and the platens' friction (world.cpp's
// pairForces and wallContacts), the integrator (local damping, blocked spins) and the step
// (the walls' work).
#include <cmath>
#include <sstream>
#include <type_traits>

#include "triaxlab/world.h"

namespace triaxlab {

double EnergyBalance::relativeResidual() const {
    return tallies.boundaryWork != 0 ? std::abs(residual()) / std::abs(tallies.boundaryWork) : 0.0;
}

void World::startEnergyLedger() {
    m_ledger = true;
    m_tallies = EnergyTallies{};
    m_dampingLoss.assign(m_particles.size(), 0.0);
    m_platenSlipLoss.assign(m_particles.size(), 0.0);
    m_ledgerStart = storedEnergy();
}

EnergyBalance World::energyBalance() const {
    EnergyBalance b;
    b.tallies = m_tallies;
    // The per-sphere sums, in sphere order.
    for (double loss : m_dampingLoss) b.tallies.localDamping += loss;
    for (double loss : m_platenSlipLoss) b.tallies.platenSlip += loss;
    b.start = m_ledgerStart;
    b.now = storedEnergy();
    return b;
}

namespace {
template <class Normal>
double normalEnergy(const Normal& law, double overlap, double rStar, const PairHistory& h) {
    if constexpr (std::is_same_v<Normal, ThorntonNormal>) return law.energy(overlap, rStar, h.maxOverlap);
    else return law.energy(overlap, rStar);
}
}  // namespace

StoredEnergy World::storedEnergy() const {
    StoredEnergy e;
    const auto& p = m_particles;
    for (std::size_t i = 0; i < p.size(); ++i)
        e.kinetic += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() + 0.5 * p.inertia[i] * p.angularVelocity[i].squaredNorm();
    // The contacts of the pair list as they are now: the springs as the last step left them,
    // their stiffness at the overlap now.
    const auto& first = m_neighbours.first();
    const auto& second = m_neighbours.second();
    const auto& history = m_neighbours.history();
    std::visit([&](const auto& law) {
        for (std::size_t k = 0; k < second.size(); ++k) {
            const std::int32_t i = first[k], j = second[k];
            const double reach = p.radius[i] + p.radius[j];
            const double dist = (p.position[j] - p.position[i]).norm();
            if (!(dist < reach)) continue;
            const double overlap = reach - dist, rStar = p.radius[i] * p.radius[j] / reach;
            const PairHistory& h = history[k];
            e.normal += normalEnergy(law, overlap, rStar, h);
            NormalResponse resp;
            if constexpr (std::is_same_v<std::decay_t<decltype(law)>, ThorntonNormal>) {
                double largest = h.maxOverlap;
                resp = law.compute(overlap, rStar, largest);
            } else {
                resp = law.compute(overlap, rStar);
            }
            if (resp.tangentialStiffness > 0) {
                e.tangential += h.shear.squaredNorm() / (2.0 * resp.tangentialStiffness);
                e.rolling += h.rolling.squaredNorm() / (2.0 * resp.tangentialStiffness * rStar * rStar);
            }
        }
    }, m_normalLaw);
    e.walls = std::visit([&](const auto& law) { return wallEnergy(law); }, m_wallLaw);
    return e;
}

template <class WallLaw>
double World::wallEnergy(const WallLaw& law) const {
    // The contacts of wallContacts (world.cpp), for every sphere, with the walls where they are now.
    const auto& p = m_particles;
    const WallSystem& w = m_walls;
    const bool membrane = w.membrane.active();
    const double h = w.segmentHeight();
    double energy = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3& x = p.position[i];
        const double r = p.radius[i];
        const double bottom = w.bottom + r - x.z(), top = x.z() + r - w.top;
        if (bottom > 0) energy += law.energy(bottom, r);
        if (top > 0) energy += law.energy(top, r);
        auto platenSpring = [&](double overlap, const std::vector<Vec3>& shear) {
            if (overlap <= 0 || shear.size() != p.size()) return;
            const double kt = law.compute(overlap, r).tangentialStiffness;
            if (kt > 0) energy += shear[i].squaredNorm() / (2.0 * kt);
        };
        platenSpring(bottom, m_platenShearBottom);
        platenSpring(top, m_platenShearTop);
        if (membrane || w.radius.empty()) continue;
        const double rho = std::hypot(x.x(), x.y());
        const int firstSegment = w.segmentAt(x.z() - r), lastSegment = w.segmentAt(x.z() + r);
        int slots = 0;
        for (int seg = firstSegment; seg <= lastSegment && slots < WorldState::kWallSlots; ++seg) {
            double overlap, nr, nz;
            if (!w.bandContact(rho, x.z(), r, seg, h, overlap, nr, nz)) continue;
            energy += law.energy(overlap, r);
            ++slots;
        }
    }
    return energy;
}

std::string energyLedgerGaps(const SimulationConfig& config) {
    std::ostringstream gaps;
    auto add = [&](const char* what) { gaps << (gaps.tellp() > 0 ? "; " : "") << what; };
    if (config.contact.yieldPressure > 0) add("the plastic work of yielding contacts (contact.yield_pressure_Pa)");
    if (config.contact.waterContent > 0) add("the liquid bridges' work (contact.water_content)");
    if (config.boundary.lateral == "membrane") add("the membrane's work and energy (boundary.lateral = membrane)");
    return gaps.str();
}

}  // namespace triaxlab
