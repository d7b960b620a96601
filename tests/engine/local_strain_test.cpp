// Local strain from the best-fit deformation gradient (Falk and Langer): an affine field is
// recovered exactly with zero D2min; a displaced sphere shows as non-affine.
#include <gtest/gtest.h>

#include <random>

#include "triaxlab/local_strain.h"

namespace triaxlab {
namespace {

std::vector<Vec3> cloud(int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 0.02);
    std::vector<Vec3> x;
    for (int i = 0; i < n; ++i) x.emplace_back(u(rng), u(rng), u(rng));
    return x;
}

TEST(LocalStrain, AffineSimpleShearIsRecoveredExactly) {
    const auto ref = cloud(1500, 3);
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(0, 2) = 0.04;   // simple shear gamma_xz = 0.04: principal strains +-0.02
    std::vector<Vec3> cur;
    for (const Vec3& x : ref) cur.push_back(F * x + Vec3(1e-3, 0, 0));
    const LocalStrain s = computeLocalStrain(ref, cur, 0.004);
    int checked = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        if (s.shearStrain[i] == 0) continue;   // too few neighbours near a corner
        EXPECT_NEAR(s.shearStrain[i], 0.04, 1e-9);
        EXPECT_NEAR(s.volumetric[i], 0.0, 1e-12);
        EXPECT_NEAR(s.d2min[i], 0.0, 1e-20);
        ++checked;
    }
    EXPECT_GT(checked, 1400);
}

TEST(LocalStrain, UniaxialCompressionAndANonAffineJump) {
    const auto ref = cloud(1500, 4);
    std::vector<Vec3> cur;
    for (const Vec3& x : ref) cur.emplace_back(x.x(), x.y(), 0.99 * x.z());   // 1 % axial compression
    cur[100] += Vec3(0.0005, 0, 0);
    const LocalStrain s = computeLocalStrain(ref, cur, 0.004);
    std::size_t far = 0;
    for (std::size_t i = 0; i < ref.size(); ++i)
        if ((ref[i] - ref[100]).norm() > 0.005 && s.shearStrain[i] > 0) { far = i; break; }
    EXPECT_NEAR(s.volumetric[far], 0.01, 1e-9);
    EXPECT_NEAR(s.shearStrain[far], 0.01, 1e-9);
    EXPECT_GT(s.d2min[100], 1e-3);
    EXPECT_LT(s.d2min[far], 1e-20);
}

}  // namespace
}  // namespace triaxlab
