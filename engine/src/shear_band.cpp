#include "triaxlab/shear_band.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "point_grid.h"
#include "triaxlab/local_strain.h"

namespace triaxlab {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Vec3 normalOf(double inclination_deg, double azimuth_deg) {
    const double t = inclination_deg * kDeg, a = azimuth_deg * kDeg;
    return {std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t)};
}

// Sum and count of the field in bins of the projections n . x, from the smallest up.
struct Profile {
    double lo = 0, bin = 0, total = 0;
    std::vector<double> sum;
    std::vector<int> count;
};

void profileAlong(const std::vector<Vec3>& x, const std::vector<double>& f, const Vec3& n, double bin, Profile& p) {
    double hi = -1e300;
    p.lo = 1e300;
    for (const Vec3& q : x) {
        const double s = n.dot(q);
        p.lo = std::min(p.lo, s);
        hi = std::max(hi, s);
    }
    p.bin = bin;
    const int bins = static_cast<int>((hi - p.lo) / bin) + 1;
    p.sum.assign(bins, 0.0);
    p.count.assign(bins, 0);
    p.total = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const int b = std::min(bins - 1, static_cast<int>((n.dot(x[i]) - p.lo) / bin));
        p.sum[b] += f[i];
        ++p.count[b];
        p.total += f[i];
    }
}

struct SlabFit {
    double mean = -1;       ///< mean field in the best slab
    double offset = 0;      ///< plane offset n . x at the slab's middle [m]
    int count = 0;
    double score = -1;      ///< what the slab is chosen by
};

// Best slab of 4 bins of a profile of `points` points; slabs with fewer than minCount points
// are not considered.
SlabFit bestSlab(const Profile& p, std::size_t points, int minCount) {
    SlabFit best;
    const int bins = static_cast<int>(p.sum.size());
    for (int b = 0; b + 4 <= bins; ++b) {
        double s = 0;
        int c = 0;
        for (int k = b; k < b + 4; ++k) {
            s += p.sum[k];
            c += p.count[k];
        }
        if (c < minCount || c >= static_cast<int>(points)) continue;
        // Between-class spread n_in n_out (m_in - m_out)^2 / n^2 (Otsu): the mean alone
        // favours short slabs, which keep a larger share of a misaligned band.
        const double inside = s / c, outside = (p.total - s) / (static_cast<double>(points) - c);
        const double score = inside > outside ? double(c) * (double(points) - c) * (inside - outside) * (inside - outside) : 0.0;
        if (score > best.score) best = {inside, p.lo + (b + 2) * p.bin, c, score};
    }
    return best;
}

}  // namespace

ShearBand detectShearBand(const std::vector<Vec3>& positions, const std::vector<double>& shearStrain, const BandOptions& options) {
    ShearBand band;
    const std::size_t n = std::min(positions.size(), shearStrain.size());
    if (n < 10) return band;
    std::vector<Vec3> x(positions.begin(), positions.begin() + n);
    std::vector<double> f(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = std::max(0.0, shearStrain[i]);
    std::vector<double> sorted = f;
    std::sort(sorted.begin(), sorted.end(), std::greater<>());
    const std::size_t top = std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(options.topShare * double(n))));
    const double total = std::accumulate(sorted.begin(), sorted.end(), 0.0);
    if (total <= 0) return band;
    band.localisationIndex = std::accumulate(sorted.begin(), sorted.begin() + std::min(top, n), 0.0) / total;
    const double mean = total / double(n);
    if (mean < options.minMeanStrain) return band;

    // Slab width: a fraction of the point cloud's extent (about 10 mean spacings in a
    // specimen of some thousand spheres).
    Vec3 lo = x[0], hi = x[0];
    for (const Vec3& p : x) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const double volume = (hi - lo).prod();
    const double spacing = std::cbrt(volume / double(n));
    const double slab = options.slabThickness > 0 ? options.slabThickness * spacing : 0.12 * (hi - lo).maxCoeff();
    const int minCount = std::max(5, static_cast<int>(0.05 * double(n)));
    Profile profile;
    double bestTheta = 0, bestPhi = 0;
    SlabFit best;
    auto tryDirection = [&](double theta, double phi) {
        profileAlong(x, f, normalOf(theta, phi), slab / 4.0, profile);
        const SlabFit fit = bestSlab(profile, n, minCount);
        if (fit.score > best.score) {
            best = fit;
            bestTheta = theta;
            bestPhi = phi;
        }
    };
    for (double theta = 0; theta < 89.9; theta += 3.0)
        for (double phi = 0; phi < 360.0; phi += theta == 0 ? 360.0 : 10.0) tryDirection(theta, phi);
    const double coarseTheta = bestTheta, coarsePhi = bestPhi;
    for (double dt = -3.0; dt <= 3.0; dt += 0.5)
        for (double dp = -10.0; dp <= 10.0; dp += 1.0) tryDirection(std::clamp(coarseTheta + dt, 0.0, 89.5), coarsePhi + dp);
    if (best.count == 0) return band;
    // Refine: the least-squares plane of the strain in excess of the rest, over the points
    // within a slab width of the scanned plane (the scan's grid and its preference for
    // shorter slabs bias the angle by a few degrees; the weighted fit does not).
    Vec3 normal = normalOf(bestTheta, bestPhi);
    double offset = best.offset;
    const double outside = (total - best.mean * best.count) / std::max(1.0, double(n) - best.count);
    for (int pass = 0; pass < 3; ++pass) {
        double weight = 0;
        Vec3 m = Vec3::Zero();
        for (std::size_t i = 0; i < n; ++i) {
            const double w = f[i] - outside;
            if (w <= 0 || std::abs(normal.dot(x[i]) - offset) > slab) continue;
            m += w * x[i];
            weight += w;
        }
        if (weight <= 0) break;
        m /= weight;
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (std::size_t i = 0; i < n; ++i) {
            const double w = f[i] - outside;
            if (w <= 0 || std::abs(normal.dot(x[i]) - offset) > slab) continue;
            cov += w * (x[i] - m) * (x[i] - m).transpose();
        }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / weight);
        Vec3 refined = eig.eigenvectors().col(0);
        if (refined.dot(normal) < 0) refined = -refined;
        if (refined.dot(normal) < std::cos(15.0 * kDeg)) break;   // the fit left the band: keep the scan's plane
        normal = refined;
        offset = normal.dot(m);
    }
    if (normal.z() < 0) {
        normal = -normal;
        offset = -offset;
    }
    band.normal = normal;
    // The plane's angle to the horizontal is the normal's to the vertical.
    band.inclination_deg = std::acos(std::clamp(std::abs(normal.z()), 0.0, 1.0)) / kDeg;
    // Contrast and centre from the refined plane's slab.
    Vec3 centre = Vec3::Zero();
    double inside = 0;
    int inSlab = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (std::abs(normal.dot(x[i]) - offset) <= 0.5 * slab) {
            centre += x[i];
            inside += f[i];
            ++inSlab;
        }
    band.centre = inSlab > 0 ? Vec3(centre / double(inSlab)) : Vec3(offset * normal);
    band.spheres = inSlab;
    band.contrast = inSlab > 0 ? inside / inSlab / mean : best.mean / mean;
    band.localised = band.contrast > options.contrastThreshold;
    // Thickness: width of the strain profile along the normal at half its height above the mean.
    const double bin = slab / 4.0;
    profileAlong(x, f, normal, bin, profile);
    std::vector<double> level(profile.sum.size(), 0.0);
    for (std::size_t b = 0; b < level.size(); ++b) level[b] = profile.count[b] > 0 ? profile.sum[b] / profile.count[b] : 0.0;
    const int peak = std::clamp(static_cast<int>((offset - profile.lo) / bin), 0, static_cast<int>(level.size()) - 1);
    const double half = 0.5 * (level[peak] + mean);
    int left = peak, right = peak;
    while (left > 0 && level[left - 1] > half) --left;
    while (right + 1 < static_cast<int>(level.size()) && level[right + 1] > half) ++right;
    band.thickness = (right - left + 1) * bin;
    return band;
}

std::vector<double> coarseGrain(const std::vector<Vec3>& x, const std::vector<double>& field, double radius) {
    const std::size_t n = std::min(x.size(), field.size());
    std::vector<double> out(n, 0.0);
    if (n == 0 || radius <= 0) return out;
    detail::PointGrid grid(radius);
    for (std::size_t i = 0; i < n; ++i) grid.insert(i, x[i]);
    const double r2 = radius * radius, twoSigma2 = 2.0 * 0.25 * r2;
// Serial below 20,000 spheres: a test thread that analyses its band must not start a team
// of threads that waits on the cores the other tests run on.
#pragma omp parallel for schedule(dynamic, 64) if (n >= 20000)
    for (std::size_t i = 0; i < n; ++i) {
        double sum = 0, weight = 0;
        grid.forEachNear(x[i], [&](std::size_t j) {
            const double d2 = (x[j] - x[i]).squaredNorm();
            if (d2 > r2) return;
            const double w = std::exp(-d2 / twoSigma2);
            sum += w * field[j];
            weight += w;
        });
        out[i] = weight > 0 ? sum / weight : field[i];
    }
    return out;
}

ShearBand analyseShearBand(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                           const std::vector<double>& radius, double bottom, double top, double sideRadius,
                           const BandAnalysis& o) {
    const std::size_t n = std::min({reference.size(), current.size(), radius.size()});
    if (n == 0) return {};
    double meanD = 0;
    for (std::size_t i = 0; i < n; ++i) meanD += 2.0 * radius[i];
    meanD /= static_cast<double>(n);
    const LocalStrain strain = computeLocalStrain(reference, current, o.cutoffDiameters * meanD);
    const std::vector<double> smooth =
        o.smoothDiameters > 0 ? coarseGrain(current, strain.shearStrain, o.smoothDiameters * meanD) : strain.shearStrain;
    // Spheres near a platen or the side have a one-sided neighbourhood and a biased strain.
    const double margin = o.marginDiameters * meanD;
    std::vector<Vec3> inner;
    std::vector<double> gamma;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& x = current[i];
        if (x.z() < bottom + margin || x.z() > top - margin || x.head<2>().norm() > sideRadius - margin) continue;
        inner.push_back(x);
        gamma.push_back(smooth[i]);
    }
    return detectShearBand(inner, gamma, o.band);
}

BandTheories bandTheories(double phi_deg, double psi_deg) {
    return {45.0 + phi_deg / 2.0, 45.0 + psi_deg / 2.0, 45.0 + (phi_deg + psi_deg) / 4.0};
}

}  // namespace triaxlab
