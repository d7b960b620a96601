#pragma once
// Shear band detection from a per-sphere shear strain field (docs/physics.md, "Local strain and shear bands"): how
// localised the shear is, and the plane, inclination and thickness of the band when there is
// one, compared with the Coulomb, Roscoe and Arthur angles.
#include <vector>

#include "triaxlab/particles.h"

namespace triaxlab {

struct BandOptions {
    double topShare = 0.10;            ///< share of the spheres counted as "most strained" [-]
    /// A band is reported when the slab of the best plane carries this many times the mean
    /// shear strain of all spheres [-].
    double contrastThreshold = 1.4;
    /// Thickness of the slab scanned for the band, in mean sphere spacings; 0 = 0.12 x the
    /// extent of the points along the plane's normal [-].
    double slabThickness = 0;
    /// Below this mean shear strain nothing has deformed (rounding noise): no band [-].
    double minMeanStrain = 1e-7;
};

struct ShearBand {
    /// Share of the total shear strain carried by the most strained topShare of the spheres:
    /// topShare for a perfectly uniform field, towards 1 when a thin band carries it all [-].
    double localisationIndex = 0;
    /// Mean shear strain in the band's slab over the mean of all spheres: 1 when uniform [-].
    double contrast = 0;
    bool localised = false;
    Vec3 centre = Vec3::Zero();        ///< a point of the band plane [m]
    Vec3 normal = Vec3::UnitZ();       ///< unit normal of the band plane
    double inclination_deg = 0;        ///< angle between the band plane and the horizontal [deg]
    double thickness = 0;              ///< width of the band's strain profile at half its height above the rest [m]
    int spheres = 0;                   ///< spheres in the band's slab
};

/// Finds the band as the slab (plane and thickness) that best splits the shear strain into a
/// strained inside and a quieter outside (Otsu's between-class spread): every direction
/// (inclination 0-87 deg every 3, azimuth every 10, then 0.5 and 1 deg around the best) and
/// offset is scanned through a histogram of the projections, so the noise of single spheres
/// averages out over the slab; then refined by the weighted least-squares plane of the excess
/// strain near it.
/// `shearStrain` per sphere, same order as `positions`.
ShearBand detectShearBand(const std::vector<Vec3>& positions, const std::vector<double>& shearStrain, const BandOptions& options = {});

/// Per-sphere field averaged over the spheres within `radius` [m] of each (Gaussian weights of
/// standard deviation radius / 2): the coarse-grained field, in which a band is a continuous
/// zone rather than scattered strained grains.
std::vector<double> coarseGrain(const std::vector<Vec3>& positions, const std::vector<double>& field, double radius);

/// The whole analysis of a state: local strain from `reference` to `current` over
/// cutoffDiameters mean diameters, coarse-grained over smoothDiameters, spheres within
/// marginDiameters of the platens (`bottom`, `top`) or of the side (`sideRadius`) left out,
/// then detectShearBand.
struct BandAnalysis {
    double cutoffDiameters = 1.5;
    double smoothDiameters = 2.0;
    double marginDiameters = 1.0;
    BandOptions band;
};
ShearBand analyseShearBand(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                           const std::vector<double>& radius, double bottom, double top, double sideRadius,
                           const BandAnalysis& options = {});

/// Classical band inclinations to the horizontal [deg]: Coulomb 45 + phi/2, Roscoe 45 + psi/2,
/// Arthur 45 + (phi + psi)/4.
struct BandTheories {
    double coulomb_deg, roscoe_deg, arthur_deg;
};
BandTheories bandTheories(double phi_deg, double psi_deg);

}  // namespace triaxlab
