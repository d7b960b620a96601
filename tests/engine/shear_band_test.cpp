// Band detection on planted fields: a shear band of known inclination and thickness through a
// cylinder of spheres is found with its angle; homogeneous deformation is not localised.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <iostream>
#include <random>

#include "triaxlab/local_strain.h"
#include "triaxlab/shear_band.h"

namespace triaxlab {
namespace {

constexpr double kPi = std::numbers::pi;

// Random points in a 38 x 80 mm cylinder (a specimen's sphere centres).
std::vector<Vec3> cylinderPoints(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), h(0.0, 0.08);
    std::vector<Vec3> p;
    while (static_cast<int>(p.size()) < n) {
        const double x = 0.019 * u(rng), y = 0.019 * u(rng);
        if (x * x + y * y < 0.019 * 0.019) p.emplace_back(x, y, h(rng));
    }
    return p;
}

// Slip of the upper block along a plane through the centre at `angle` to the horizontal,
// smeared over a band of the given thickness: the displacement field of a shear band.
std::vector<Vec3> slip(const std::vector<Vec3>& ref, double angle_deg, double thickness, double amount) {
    const double a = angle_deg * kPi / 180.0;
    const Vec3 n(-std::sin(a), 0, std::cos(a));   // normal of a plane dipping along x
    const Vec3 s(std::cos(a), 0, std::sin(a));    // slip direction in the plane
    const Vec3 c(0, 0, 0.04);
    std::vector<Vec3> cur;
    for (const Vec3& x : ref) {
        const double d = (x - c).dot(n);
        const double t = std::clamp(d / thickness + 0.5, 0.0, 1.0);   // 0 below, 1 above the band
        cur.push_back(x + amount * t * s);
    }
    return cur;
}

TEST(ShearBand, APlantedBandIsFoundWithItsInclination) {
    const auto ref = cylinderPoints(4000, 3);
    for (double angle : {50.0, 60.0, 65.0}) {
        const auto cur = slip(ref, angle, 0.006, 0.004);
        const LocalStrain strain = computeLocalStrain(ref, cur, 0.005);
        const ShearBand band = detectShearBand(ref, strain.shearStrain);
        EXPECT_TRUE(band.localised) << angle << ": index " << band.localisationIndex;
        EXPECT_GT(band.localisationIndex, 0.4) << angle;
        EXPECT_NEAR(band.inclination_deg, angle, 3.0) << angle;
        EXPECT_LT(band.thickness, 0.012) << angle;   // a band, not the specimen (80 mm)
        EXPECT_NEAR(band.centre.z(), 0.04, 0.008) << angle;
        std::cout << "planted " << angle << " deg: found " << band.inclination_deg << " deg, index " << band.localisationIndex
                  << ", thickness " << 1e3 * band.thickness << " mm\n";
    }
}

TEST(ShearBand, HomogeneousDeformationIsNotLocalised) {
    const auto ref = cylinderPoints(4000, 5);
    std::vector<Vec3> cur;
    for (const Vec3& x : ref) cur.emplace_back(1.01 * x.x(), 1.01 * x.y(), 0.98 * x.z());   // triaxial compression
    const LocalStrain strain = computeLocalStrain(ref, cur, 0.005);
    const ShearBand band = detectShearBand(ref, strain.shearStrain);
    EXPECT_FALSE(band.localised) << "index " << band.localisationIndex;
    EXPECT_LT(band.localisationIndex, 0.15);   // uniform: about the 10 % share itself
    std::cout << "homogeneous: index " << band.localisationIndex << "\n";
}

TEST(ShearBand, TheoriesGiveTheClassicalAngles) {
    const BandTheories t = bandTheories(40.0, 12.0);
    EXPECT_DOUBLE_EQ(t.coulomb_deg, 65.0);
    EXPECT_DOUBLE_EQ(t.roscoe_deg, 51.0);
    EXPECT_DOUBLE_EQ(t.arthur_deg, 58.0);
}

}  // namespace
}  // namespace triaxlab
