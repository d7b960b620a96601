#include "triaxlab/specimen_state.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

namespace triaxlab {

double solidVolume(const ParticleStore& p) {
    double v = 0;
    for (double r : p.radius) v += r * r * r;
    return 4.0 / 3.0 * std::numbers::pi * v;
}

GrainEnvelope grainEnvelope(const ParticleStore& p, const WallSystem& w) {
    GrainEnvelope e;
    const int segments = w.segments();
    const bool membrane = w.membrane.active();
    double bottom = 0, top = 0, bottomWeight = 0, topWeight = 0;
    std::vector<double> lateral(segments, 0.0), lateralWeight(segments, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3& x = p.position[i];
        const double r = p.radius[i];
        // Each overlap d weighs d: a contact that closes or opens enters with weight 0, so
        // the mean moves smoothly as grains come and go (a plain mean jumps by d / n).
        if (const double d = r - (x.z() - w.bottom); d > 0) bottom += d * d, bottomWeight += d;
        if (const double d = r - (w.top - x.z()); d > 0) top += d * d, topWeight += d;
        if (membrane) continue;
        // Every band the sphere reaches (as the contact forces do), at its own radius.
        const double rho = std::hypot(x.x(), x.y());
        for (int s = w.segmentAt(x.z() - r), last = w.segmentAt(x.z() + r); s <= last; ++s)
            if (const double d = rho + r - w.radius[s]; d > 0) lateral[s] += d * d, lateralWeight[s] += d;
    }
    e.bottomOverlap = bottomWeight > 0 ? bottom / bottomWeight : 0.0;
    e.topOverlap = topWeight > 0 ? top / topWeight : 0.0;
    e.height = w.height() + e.bottomOverlap + e.topOverlap;
    double area = 0, sum = 0, weight = 0;
    for (int s = 0; s < segments; ++s) {
        const double overlap = lateralWeight[s] > 0 ? lateral[s] / lateralWeight[s] : 0.0;
        const double r = w.radius[s] + overlap;
        area += std::numbers::pi * r * r;
        sum += lateral[s];
        weight += lateralWeight[s];
    }
    e.lateralOverlap = weight > 0 ? sum / weight : 0.0;
    // The membrane's radius is its equivalent radius sqrt(V / (pi H)) (walls.h).
    e.volume = area / segments * e.height;
    return e;
}

PreparationSearch::PreparationSearch(double target, double tolerance, double startFriction)
    : m_target(target), m_tolerance(tolerance), m_start(startFriction), m_friction(startFriction) {}

PreparationSearch::Next PreparationSearch::settled(double porosity) {
    ++m_rests;
    if (m_rests == 1) m_loosest = porosity;
    if (std::abs(porosity - m_target) <= m_tolerance) return Next::Accept;
    std::ostringstream note;
    note.precision(4);
    if (porosity < m_target) {
        if (m_looseFriction < 0) {
            note << "porosity " << m_target << " is looser than this grading reaches at rest: consolidated at the "
                 << "preparation friction " << m_start << " it has " << porosity
                 << "; raise protocol.preparation_friction or ask for at most that porosity";
            m_note = note.str();
            return Next::OutOfReach;
        }
        m_denseFriction = m_friction;
    } else {
        m_looseFriction = m_friction;
        m_loosePorosity = porosity;
        if (m_friction == 0) {
            note << "porosity " << m_target << " is denser than this grading reaches at rest: frictionless it has "
                 << porosity << " (at friction " << m_start << ": " << m_loosest
                 << "); the reachable range is " << porosity << " to " << m_loosest;
            m_note = note.str();
            return Next::OutOfReach;
        }
    }
    if (m_rests >= kMaxRests || (m_denseFriction >= 0 && m_looseFriction - m_denseFriction < 1e-4)) {
        note << "porosity " << m_target << " was not reached within " << m_tolerance << " in " << m_rests
             << " rests: the specimen jumps from above to below it between preparation frictions "
             << m_denseFriction << " and " << m_looseFriction << " (porosity " << porosity << " and " << m_loosePorosity
             << "); it shears from the nearer (a wider protocol.porosity_tolerance or another seed helps)";
        m_note = note.str();
        return Next::OutOfReach;
    }
    if (m_denseFriction >= 0) {
        m_friction = 0.5 * (m_looseFriction + m_denseFriction);
    } else {
        // Halving reaches the frictionless end in a few rests; below 1/100 of the start the
        // friction no longer holds a packing apart.
        m_friction = m_friction < 0.01 * m_start ? 0.0 : 0.5 * m_friction;
    }
    return porosity < m_target ? Next::Retry : Next::Lower;
}

}  // namespace triaxlab
