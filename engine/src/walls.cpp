#include "triaxlab/walls.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace triaxlab {

double WallSystem::volume() const {
    double v = 0;
    for (double r : radius) v += std::numbers::pi * r * r;
    return v * segmentHeight();
}

double WallSystem::segmentStress(int i) const {
    return segmentForce[i] / (2.0 * std::numbers::pi * radius[i] * segmentHeight());
}

double WallSystem::lateralStress() const {
    double force = 0, area = 0;
    for (int i = 0; i < segments(); ++i) {
        force += segmentForce[i];
        area += 2.0 * std::numbers::pi * radius[i] * segmentHeight();
    }
    return force / area;
}

double WallSystem::platenStress() const { return 0.5 * (bottomForce + topForce) / crossSection(); }

void WallSystem::setup(double radius0, double bottom0, double top0, int segmentCount) {
    bottom = bottom0;
    top = top0;
    radius.assign(1, radius0);
    divide(segmentCount);
    bottomVelocity = topVelocity = 0;
}

void WallSystem::divide(int segmentCount) {
    const double r = radius.front();
    radius.assign(segmentCount, r);
    radialVelocity.assign(segmentCount, 0.0);
    segmentForce.assign(segmentCount, 0.0);
    segmentStiffness.assign(segmentCount, 0.0);
    segmentContacts.assign(segmentCount, 0);
}

namespace {
// PFC servo: v = alpha (F - F_target) / (K dt), with K the summed contact stiffness; a wall
// with no contact moves towards the specimen at the clamp speed (docs/physics.md, "Servo").
double servoSpeed(double force, double target, double stiffness, int contacts, double alpha, double vmax, double dt) {
    if (contacts == 0 || stiffness <= 0) return -vmax;
    return std::clamp(alpha * (force - target) / (stiffness * dt), -vmax, vmax);
}
}  // namespace

void WallSystem::control(double dt) {
    if (platenMode == WallMode::Servo) {
        const double target = platenTarget * crossSection();
        if (bottomContacts > 0 && topContacts > 0 && bottomStiffness + topStiffness > 0) {
            // Both platens bear: they close or open as a pair, at equal and opposite speeds, on
            // the error of their mean force (what sigma_1 is). Servoed one by one, they would
            // also carry the specimen as a whole whenever the lateral wall holds part of the
            // axial load (the rims of unequal segments, a bridge of grains on a wall), since
            // then neither end can reach the target: the pair climbs at the clamp speed with
            // the walls and grains, forever (a coarse specimen with 11 segments did).
            const double opening = servoSpeed(0.5 * (bottomForce + topForce), target, 0.5 * (bottomStiffness + topStiffness),
                                              bottomContacts + topContacts, servoGain, maxSpeed, dt);
            topVelocity = opening;
            bottomVelocity = -opening;
        } else {
            // Approach: a platen without contact moves towards the specimen at the clamp speed.
            bottomVelocity = -servoSpeed(bottomForce, target, bottomStiffness, bottomContacts, servoGain, maxSpeed, dt);
            topVelocity = servoSpeed(topForce, target, topStiffness, topContacts, servoGain, maxSpeed, dt);
        }
    } else if (platenMode == WallMode::Fixed) {
        bottomVelocity = topVelocity = 0;
    }
    if (membrane.active() && lateralMode == WallMode::Servo && lateralTarget > 0) {
        // The stretched sleeve confines the grains beyond its pressure (its hoop tension over
        // the radius): the pressure follows the grains' mean radial stress to the target, the
        // live form of the laboratory's membrane correction. Time constant 1 / kPressureGain steps.
        constexpr double kPressureGain = 1e-3;
        membrane.pressure = std::clamp(membrane.pressure + kPressureGain * (lateralTarget - segmentStress(0)),
                                       0.2 * lateralTarget, 2.0 * lateralTarget);
    }
    const double h = segmentHeight();
    for (int i = 0; i < segments(); ++i) {
        if (lateralMode == WallMode::Servo && !membrane.active()) {
            const double target = lateralTarget * 2.0 * std::numbers::pi * radius[i] * h;
            radialVelocity[i] = servoSpeed(segmentForce[i], target, segmentStiffness[i], segmentContacts[i], servoGain, maxSpeed, dt);
        } else if (lateralMode == WallMode::Fixed || membrane.active()) {
            radialVelocity[i] = 0;
        }
        radius[i] += radialVelocity[i] * dt;
    }
    bottom += bottomVelocity * dt;
    top += topVelocity * dt;
}

}  // namespace triaxlab
