// Macroscopic parameters of triaxial tests, docs/physics.md, "Macroscopic parameters" (the paper's Figure 4).
#include "triaxlab/analysis.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace triaxlab {
namespace {

constexpr double kPaPerKPa = 1e3;
constexpr double kPaPerMPa = 1e6;
constexpr double kPercent = 100.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr std::size_t kMinPoints = 3;
/// Fraction of the points averaged for the residual strength.
constexpr double kResidualFraction = 0.05;
/// A peak inside the last 10 % of the strain range is taken as "still hardening".
constexpr double kPeakStrainFraction = 0.9;
/// q_res must fall this far below q_peak for a genuine softening peak.
constexpr double kSofteningRatio = 0.98;
/// Relative tolerance for "equal" sigma3 values and window edges: values that come out of
/// arithmetic like i * step must not fall out of a window or look like distinct levels.
constexpr double kRelTolerance = 1e-9;

struct NamedArray {
    const char* name;
    const std::vector<double>* values;
};

void validate(const TestCurve& curve, const FeatureOptions& options) {
    const NamedArray arrays[] = {{"axialStrain", &curve.axialStrain},
                                 {"volumetricStrain", &curve.volumetricStrain},
                                 {"deviatoricStress", &curve.deviatoricStress},
                                 {"confiningStress", &curve.confiningStress}};
    const std::size_t n = curve.axialStrain.size();
    for (const NamedArray& a : arrays) {
        if (a.values->size() != n) {
            throw std::invalid_argument(
                "TestCurve arrays differ in length: axialStrain has " + std::to_string(n) +
                " points but " + a.name + " has " + std::to_string(a.values->size()));
        }
    }
    if (n < kMinPoints) {
        throw std::invalid_argument("TestCurve needs at least 3 points, got " +
                                    std::to_string(n));
    }
    for (const NamedArray& a : arrays) {
        for (std::size_t i = 0; i < n; ++i) {
            if (!std::isfinite((*a.values)[i])) {
                throw std::invalid_argument(std::string("TestCurve ") + a.name +
                                            " contains NaN or infinity at index " +
                                            std::to_string(i));
            }
        }
    }
    for (std::size_t i = 1; i < n; ++i) {
        if (curve.axialStrain[i] < curve.axialStrain[i - 1]) {
            throw std::invalid_argument(
                "TestCurve axialStrain must be non-decreasing, but it decreases at index " +
                std::to_string(i) + " (" + std::to_string(curve.axialStrain[i]) + " < " +
                std::to_string(curve.axialStrain[i - 1]) + ")");
        }
    }
    if (!(options.dilatancyWindow > 0.0) || !std::isfinite(options.dilatancyWindow)) {
        throw std::invalid_argument("FeatureOptions dilatancyWindow must be positive and finite");
    }
}

/// Least-squares slope dy/dx over the points [first, last]. Centred sums avoid the
/// cancellation of sum(x^2) - n mean^2 when strains sit far from zero.
/// nullopt when the x values do not vary (the slope is undefined).
std::optional<double> slope(const std::vector<double>& x, const std::vector<double>& y,
                            std::size_t first, std::size_t last) {
    const double count = static_cast<double>(last - first + 1);
    double meanX = 0.0;
    double meanY = 0.0;
    for (std::size_t i = first; i <= last; ++i) {
        meanX += x[i];
        meanY += y[i];
    }
    meanX /= count;
    meanY /= count;
    double sxx = 0.0;
    double sxy = 0.0;
    for (std::size_t i = first; i <= last; ++i) {
        sxx += (x[i] - meanX) * (x[i] - meanX);
        sxy += (x[i] - meanX) * (y[i] - meanY);
    }
    if (!(sxx > 0.0)) {
        return std::nullopt;
    }
    return sxy / sxx;
}

/// Axial strain where q first reaches `level`, linearly interpolated from the previous point.
double strainAtFirstCrossing(const TestCurve& curve, double level) {
    const auto& q = curve.deviatoricStress;
    const auto& eps = curve.axialStrain;
    for (std::size_t i = 0; i < q.size(); ++i) {
        if (q[i] >= level) {
            if (i == 0 || q[i] == q[i - 1]) {
                return eps[i];
            }
            const double t = (level - q[i - 1]) / (q[i] - q[i - 1]);
            return eps[i - 1] + t * (eps[i] - eps[i - 1]);
        }
    }
    return eps.back(); // unreachable for level <= max(q)
}

// The initial slope of the paper's Figure 4: the points up to this share of q_peak.
constexpr double kInitialShare = 0.2;

double poissonRatio(const TestCurve& curve, double qLimit) {
    const std::size_t n = curve.axialStrain.size();
    std::vector<double> radial(n);
    for (std::size_t i = 0; i < n; ++i) {
        // Small-strain split eps_v = eps_a + 2 eps_r (docs/physics.md, "Conventions").
        radial[i] = 0.5 * (curve.volumetricStrain[i] - curve.axialStrain[i]);
    }
    // Only the leading run counts: points after the peak that drop below q_peak/2 again
    // belong to softening, not to the initial elastic slope.
    std::size_t leading = 0;
    while (leading < n && curve.deviatoricStress[leading] <= qLimit) {
        ++leading;
    }
    const std::size_t count = std::max(leading, kMinPoints);
    const std::optional<double> s = slope(curve.axialStrain, radial, 0, count - 1);
    return s ? -*s : 0.0;
}

/// sin psi = -d eps_v / (2 d eps_a - d eps_v), written with r = d eps_v / d eps_a.
double dilatancyAngleDeg(double rate) {
    const double denominator = 2.0 - rate;
    if (!(denominator > 0.0)) {
        return -90.0; // radial contraction steeper than any physical limit: pure compaction
    }
    return std::asin(std::clamp(-rate / denominator, -1.0, 1.0)) * kDegPerRad;
}

double maxDilatancyAngleDeg(const TestCurve& curve, double window) {
    const auto& eps = curve.axialStrain;
    const std::size_t n = eps.size();
    const double reach = window * (1.0 + kRelTolerance);
    std::optional<double> best;
    std::size_t end = 0; // last point inside the window; moves forward only (O(n) overall)
    for (std::size_t start = 0; start + 1 < n; ++start) {
        end = std::max(end, start);
        while (end + 1 < n && eps[end + 1] - eps[start] <= reach) {
            ++end;
        }
        // At least 3 points: a 2-point secant on coarse or noisy data is too jumpy.
        const std::size_t last = std::max(end, std::min(start + kMinPoints - 1, n - 1));
        if (const auto rate = slope(eps, curve.volumetricStrain, start, last)) {
            const double psi = dilatancyAngleDeg(*rate);
            best = best ? std::max(*best, psi) : psi;
        }
        // Later windows would be truncated by the end of the data, i.e. shorter than asked.
        if (last == n - 1) {
            break;
        }
    }
    return best.value_or(0.0);
}

} // namespace

TestFeatures deriveFeatures(const TestCurve& curve, const FeatureOptions& options) {
    validate(curve, options);
    const auto& eps = curve.axialStrain;
    const auto& q = curve.deviatoricStress;
    const auto& sigma3 = curve.confiningStress;
    const std::size_t n = eps.size();

    TestFeatures f;
    double sigma3Sum = 0.0;
    for (double s : sigma3) {
        sigma3Sum += s;
    }
    f.sigma3_kPa = sigma3Sum / static_cast<double>(n) / kPaPerKPa;

    const std::size_t peak =
        static_cast<std::size_t>(std::max_element(q.begin(), q.end()) - q.begin());
    const double qPeak = q[peak];
    f.q_peak_kPa = qPeak / kPaPerKPa;
    f.eps_a_peak_pct = eps[peak] * kPercent;

    const double halfPeak = 0.5 * qPeak;
    if (qPeak > 0.0) {
        const double epsHalf = strainAtFirstCrossing(curve, halfPeak);
        if (epsHalf > 0.0) {
            f.E50_MPa = halfPeak / epsHalf / kPaPerMPa;
        }
    }
    f.poisson = poissonRatio(curve, halfPeak);
    f.poisson_initial = poissonRatio(curve, kInitialShare * qPeak);
    f.psi_max_deg = maxDilatancyAngleDeg(curve, options.dilatancyWindow);

    const double sumPrincipal = qPeak + 2.0 * sigma3[peak]; // sigma1 + sigma3
    if (sumPrincipal > 0.0) {
        f.phi_peak_deg = std::asin(std::clamp(qPeak / sumPrincipal, -1.0, 1.0)) * kDegPerRad;
    }

    const std::size_t tail = std::max<std::size_t>(
        1, static_cast<std::size_t>(kResidualFraction * static_cast<double>(n)));
    double tailSum = 0.0;
    for (std::size_t i = n - tail; i < n; ++i) {
        tailSum += q[i];
    }
    const double qRes = tailSum / static_cast<double>(tail);
    f.q_res_kPa = qRes / kPaPerKPa;
    f.eps_v_end_pct = curve.volumetricStrain.back() * kPercent;

    const double peakLimit = eps.front() + kPeakStrainFraction * (eps.back() - eps.front());
    f.hasPeak = qPeak > 0.0 && eps[peak] < peakLimit && qRes < kSofteningRatio * qPeak;
    return f;
}

FailureEnvelope fitFailureEnvelope(const std::vector<FailurePoint>& points, bool cohesionless) {
    FailureEnvelope env;
    if (points.empty()) {
        return env;
    }
    double minS3 = points.front().sigma3;
    double maxS3 = minS3;
    double meanS3 = 0.0;
    double meanS1 = 0.0;
    for (const FailurePoint& p : points) {
        if (!std::isfinite(p.sigma1) || !std::isfinite(p.sigma3)) {
            return env;
        }
        minS3 = std::min(minS3, p.sigma3);
        maxS3 = std::max(maxS3, p.sigma3);
        meanS3 += p.sigma3;
        meanS1 += p.sigma1;
    }
    const double count = static_cast<double>(points.size());
    meanS3 /= count;
    meanS1 /= count;

    double slopeN = 0.0;
    double intercept = 0.0;
    const bool distinct = maxS3 - minS3 > kRelTolerance * std::max(std::abs(maxS3), std::abs(minS3));
    if (cohesionless && distinct) {
        // The line sigma1 = N sigma3 through the origin, least squares.
        double sxx = 0.0;
        double sxy = 0.0;
        for (const FailurePoint& p : points) {
            sxx += p.sigma3 * p.sigma3;
            sxy += p.sigma3 * p.sigma1;
        }
        if (!(sxx > 0.0)) {
            return env;
        }
        slopeN = sxy / sxx;
    } else if (distinct) {
        double sxx = 0.0;
        double sxy = 0.0;
        for (const FailurePoint& p : points) {
            sxx += (p.sigma3 - meanS3) * (p.sigma3 - meanS3);
            sxy += (p.sigma3 - meanS3) * (p.sigma1 - meanS1);
        }
        slopeN = sxy / sxx;
        intercept = meanS1 - slopeN * meanS3;
    } else {
        // One confining level cannot separate c from phi; a sand is taken as cohesionless.
        if (!(meanS3 > 0.0)) {
            return env;
        }
        double ratioSum = 0.0;
        for (const FailurePoint& p : points) {
            ratioSum += p.sigma1 / p.sigma3;
        }
        slopeN = ratioSum / count;
    }
    if (!(slopeN > 0.0)) {
        return env; // N = tan^2(45 + phi/2) > 0 for every phi in (-90, 90)
    }

    double ssRes = 0.0;
    double ssTot = 0.0;
    for (const FailurePoint& p : points) {
        const double residual = p.sigma1 - (slopeN * p.sigma3 + intercept);
        ssRes += residual * residual;
        ssTot += (p.sigma1 - meanS1) * (p.sigma1 - meanS1);
    }
    // Two points are fitted exactly; report 1 rather than round-off like 0.9999999999999998.
    env.r2 = (points.size() == 2 && distinct) || !(ssTot > 0.0) ? 1.0 : 1.0 - ssRes / ssTot;

    const double rootN = std::sqrt(slopeN);
    // N = tan^2(45 + phi/2)  =>  phi = 2 atan(sqrt N) - 90 deg.
    env.phi_deg = 2.0 * std::atan(rootN) * kDegPerRad - 90.0;
    env.c_kPa = intercept / (2.0 * rootN) / kPaPerKPa;
    env.valid = true;
    return env;
}

MohrCircle mohrCircle(const FailurePoint& point) {
    return MohrCircle{0.5 * (point.sigma1 + point.sigma3),
                      0.5 * std::abs(point.sigma1 - point.sigma3)};
}

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
    LineFit fit;
    const std::size_t n = std::min(x.size(), y.size());
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i])) return fit;
        sx += x[i];
        sy += y[i];
    }
    fit.points = static_cast<int>(n);
    if (n < 2) return fit;
    const double mx = sx / double(n), my = sy / double(n);
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
    }
    if (!(sxx > 0)) return fit;
    fit.slope = sxy / sxx;
    fit.intercept = my - fit.slope * mx;
    double residual = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double e = y[i] - (fit.intercept + fit.slope * x[i]);
        residual += e * e;
    }
    fit.r2 = syy > 0 ? 1.0 - residual / syy : 1.0;
    fit.valid = true;
    return fit;
}

PowerLawFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y) {
    std::vector<double> lx, ly;
    for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
        if (x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i])) {
            lx.push_back(std::log(x[i]));
            ly.push_back(std::log(y[i]));
        }
    const LineFit line = fitLine(lx, ly);
    PowerLawFit fit;
    fit.points = line.points;
    if (!line.valid) return fit;
    fit.a = std::exp(line.intercept);
    fit.b = line.slope;
    fit.r2 = line.r2;
    fit.valid = true;
    return fit;
}

}  // namespace triaxlab
