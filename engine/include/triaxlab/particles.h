#pragma once
// Spheres stored as a structure of arrays (one array per quantity), double precision.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace triaxlab {

using Vec3 = Eigen::Vector3d;

struct ParticleStore {
    std::vector<Vec3> position;         ///< [m]
    std::vector<Vec3> velocity;         ///< [m/s]
    std::vector<Vec3> angularVelocity;  ///< [rad/s]
    std::vector<Vec3> rotation;         ///< accumulated rotation vector, integral of omega dt [rad]
    std::vector<Vec3> force;            ///< net force of the last step, before damping [N]
    std::vector<Vec3> torque;           ///< net torque of the last step, before damping; 0 while rotation is blocked [N m]
    std::vector<double> radius;         ///< [m]
    std::vector<double> mass;           ///< [kg]
    std::vector<double> inertia;        ///< moment of inertia 2/5 m R^2 [kg m^2]
    std::vector<double> fullRadius;     ///< radius at full size (generation grows towards it) [m]
    double density = 2650.0;            ///< [kg/m^3]

    std::size_t size() const { return position.size(); }
    void add(const Vec3& x, double r);
    /// Sets every radius to scale * fullRadius and updates masses and inertias.
    void setRadiusScale(double scale);
    void clear();
};

}  // namespace triaxlab
