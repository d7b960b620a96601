#pragma once
// The state of the specimen, measured on its grains, and how the preparation reaches the state
// that was asked for (docs/physics.md, "Specimen state").
//
// A wall is a spring: under 400 kPa the platens sink a third of a radius into the grains they
// touch. Strains and porosity taken from the walls' positions count that overlap as
// deformation of the specimen. GrainEnvelope adds the mean overlap of the touching grains back
// to every wall, so the height and volume are those the grains fill.
//
// A target porosity is reached the way YADE's triaxial practice does it: the specimen is
// consolidated loose, at a high preparation friction, and the friction is lowered step by
// step, each step settling under the confining stress, until the porosity at rest comes
// within the tolerance of the target (PreparationSearch).
#include <string>

#include "triaxlab/particles.h"
#include "triaxlab/walls.h"

namespace triaxlab {

/// The room the grains fill: the walls moved out by the mean overlap of the grains touching
/// each of them (each overlap weighted by itself, so the mean is continuous as contacts open
/// and close).
struct GrainEnvelope {
    double height = 0;           ///< platen distance plus both platens' mean overlap [m]
    double volume = 0;           ///< sum over segments of pi (R + overlap)^2 h [m^3]
    double bottomOverlap = 0;    ///< weighted mean overlap of the grains touching the bottom platen [m]
    double topOverlap = 0;       ///< ... the top platen [m]
    double lateralOverlap = 0;   ///< weighted mean over all segments [m]
};

/// The grain envelope of the specimen. A membrane is its own surface (it wraps the grains, so
/// its volume already is theirs): only the platens are corrected then.
GrainEnvelope grainEnvelope(const ParticleStore& particles, const WallSystem& walls);

/// Sum of the spheres' volumes, overlaps not subtracted [m^3].
double solidVolume(const ParticleStore& particles);

/// Void ratio of a porosity.
inline double voidRatio(double porosity) { return porosity / (1.0 - porosity); }

/// The search of the preparation friction that consolidates the specimen to a target porosity
/// at rest. The caller consolidates at friction(), and at each rest calls settled(porosity):
///  - Accept: the porosity is within the tolerance;
///  - Lower: too loose: keep this state (the search may come back to it) and settle again at
///    the new, lower friction();
///  - Retry: too dense: go back to the last kept state and settle at the new friction(),
///    halfway between the last too loose and the too dense one;
///  - OutOfReach: the target cannot be reached (note() says why and what can be reached):
///    go on with the state at rest.
class PreparationSearch {
public:
    enum class Next { Accept, Lower, Retry, OutOfReach };
    PreparationSearch() = default;
    PreparationSearch(double target, double tolerance, double startFriction);

    double friction() const { return m_friction; }
    double target() const { return m_target; }
    int rests() const { return m_rests; }
    const std::string& note() const { return m_note; }
    /// Porosity of the last rest that was too loose (-1 before one).
    double loosePorosity() const { return m_loosePorosity; }
    Next settled(double porosity);

    /// Fewer than this many rests reach any target a halving of the friction can reach.
    static constexpr int kMaxRests = 14;

private:
    double m_target = 0, m_tolerance = 0, m_start = 0;
    double m_friction = 0;
    double m_looseFriction = -1;   ///< lowest friction known to leave the specimen too loose
    double m_denseFriction = -1;   ///< highest friction known to make it too dense
    double m_loosest = 0;          ///< porosity at rest at the start friction
    double m_loosePorosity = -1;
    int m_rests = 0;
    std::string m_note;
};

}  // namespace triaxlab
