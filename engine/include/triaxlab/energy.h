#pragma once
// The energy ledger of a world (docs/physics.md, "Energy balance"): the work the walls do on
// the grains, where it goes (kinetic energy, elastic energy stored in the contacts) and what
// each dissipative mechanism takes, tallied step by step. What is left over, the residual,
// is the energy the time integration and the incremental contact laws create or lose: a
// drifting residual is an engine fault, not physics.
#include <string>

namespace triaxlab {

/// Energy taken out or put in since the ledger was started (World::startEnergyLedger) [J].
/// Every term but the boundary work is a loss, positive when energy leaves the grains.
struct EnergyTallies {
    double boundaryWork = 0;     ///< work of the platens and lateral walls on the grains
    double localDamping = 0;     ///< Cundall's local damping, translation and rotation
    double viscousDamping = 0;   ///< normal and tangential dashpots
    double frictionSlip = 0;     ///< Coulomb slip between grains: cap times slip distance
    double platenSlip = 0;       ///< Coulomb slip at the platens
    double rollingSlip = 0;      ///< the rolling spring's plastic rotation
    double blockedSpin = 0;      ///< spins zeroed by the rolling factor's blocked steps
    double losses() const { return localDamping + viscousDamping + frictionSlip + platenSlip + rollingSlip + blockedSpin; }
};

/// Energy held by the grains and their contacts at one instant [J].
struct StoredEnergy {
    double kinetic = 0;      ///< translational and rotational, 1/2 m v^2 + 1/2 I w^2
    double normal = 0;       ///< normal springs between grains (the normal law's integral)
    double tangential = 0;   ///< tangential springs between grains, |F_t|^2 / (2 k_t)
    double rolling = 0;      ///< rolling springs, |M_r|^2 / (2 k_r)
    double walls = 0;        ///< grain-wall contacts: normal springs and the platens' tangential springs
    double total() const { return kinetic + normal + tangential + rolling + walls; }
};

/// The balance since the ledger was started: boundary work = change of stored energy +
/// losses + residual.
struct EnergyBalance {
    EnergyTallies tallies;
    StoredEnergy start, now;
    double residual() const { return tallies.boundaryWork - (now.total() - start.total()) - tallies.losses(); }
    /// |residual| over the boundary work (0 while no work was done) [-].
    double relativeResidual() const;
};

}  // namespace triaxlab
