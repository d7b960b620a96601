#include "triaxlab/io/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace triaxlab::io {

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0) {
    if (x.empty()) return 0;
    if (x0 <= x.front()) return y.front();
    if (x0 >= x.back()) return y.back();
    const auto it = std::upper_bound(x.begin(), x.end(), x0);
    const std::size_t k = static_cast<std::size_t>(it - x.begin());
    const double t = x[k] > x[k - 1] ? (x0 - x[k - 1]) / (x[k] - x[k - 1]) : 0.0;
    return y[k - 1] + t * (y[k] - y[k - 1]);
}

namespace {

std::string percentText(double relative) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f %% %s", std::abs(100 * relative), relative < 0 ? "low" : "high");
    return buf;
}

// Contiguous grid ranges where |residual| exceeds tolerance * scale, with their mean error.
void curveFailures(const char* what, const std::vector<double>& grid, const std::vector<double>& model,
                   const std::vector<double>& measured, double scale, double tolerance, std::vector<Failure>& out) {
    std::size_t k = 0;
    while (k < grid.size()) {
        if (std::abs(model[k] - measured[k]) <= tolerance * scale) { ++k; continue; }
        const double sign = model[k] > measured[k] ? 1 : -1;
        std::size_t e = k;
        double sum = 0;
        while (e < grid.size() && std::abs(model[e] - measured[e]) > tolerance * scale && (model[e] > measured[e] ? 1 : -1) == sign) {
            sum += (model[e] - measured[e]) / scale;
            ++e;
        }
        if (e - k >= 3) {   // a few grid points: not a single noisy point
            Failure f{what, 100 * grid[k], 100 * grid[e - 1], sum / double(e - k), ""};
            char buf[160];
            // Compression positive: eps_v above the measurement means less dilation.
            const char* meaning = std::string(what) == "eps_v" ? (sign > 0 ? " (model dilates less)" : " (model dilates more)") : "";
            std::snprintf(buf, sizeof buf, "%s %s over eps_a %.1f-%.1f %%%s", what, percentText(f.relative).c_str(), f.from_pct,
                          f.to_pct, meaning);
            f.text = buf;
            out.push_back(f);
        }
        k = e;
    }
}

}  // namespace

double logGridReference(double end, double eps50) {
    if (!(end > 0)) return 0;
    return std::clamp(std::isfinite(eps50) && eps50 > 0 ? eps50 : end / 20, end / 1000, end / 5);
}

std::vector<double> strainGrid(StrainGrid grid, double end, double reference, int points) {
    if (points < 2) throw std::invalid_argument("a strain grid needs at least 2 points, got " + std::to_string(points));
    std::vector<double> eps(static_cast<std::size_t>(points));
    const double last = double(eps.size() - 1);
    if (grid == StrainGrid::linear || !(end > 0)) {
        for (std::size_t k = 0; k < eps.size(); ++k) eps[k] = end * double(k) / last;
        return eps;
    }
    const double r = logGridReference(end, reference);
    const double top = std::log1p(end / r);
    for (std::size_t k = 0; k < eps.size(); ++k) eps[k] = r * std::expm1(top * double(k) / last);
    eps.back() = end;
    return eps;
}

const char* strainGridName(StrainGrid grid) { return grid == StrainGrid::log ? "log" : "linear"; }

StrainGrid parseStrainGrid(const std::string& name) {
    if (name == "log") return StrainGrid::log;
    if (name == "linear") return StrainGrid::linear;
    throw std::invalid_argument("unknown strain grid '" + name + "' (log or linear)");
}

TestComparison compareTest(const TestCurve& model, const MeasuredTest& measured, const ComparisonOptions& o) {
    TestComparison c;
    c.sigma3_kPa = measured.sigma3_kPa;
    const double end = std::min(model.axialStrain.back(), measured.axialStrain.back());
    c.comparedTo = end;
    c.modelEnd = model.axialStrain.back();
    c.measuredEnd = measured.axialStrain.back();
    // Features of both, over the same strain range.
    auto cut = [end](const TestCurve& in) {
        TestCurve t;
        for (std::size_t k = 0; k < in.axialStrain.size() && in.axialStrain[k] <= end; ++k) {
            t.axialStrain.push_back(in.axialStrain[k]);
            t.volumetricStrain.push_back(in.volumetricStrain[k]);
            t.deviatoricStress.push_back(in.deviatoricStress[k]);
            t.confiningStress.push_back(in.confiningStress[k]);
        }
        return t;
    };
    c.model = deriveFeatures(cut(model));
    c.measured = deriveFeatures(cut(measured.curve()));
    // eps_50 = (q_peak / 2) / E50 of the whole measured curve, so that every model of one
    // measured test, however far it runs, meets the same reference (the grid still ends at the
    // shorter curve's end).
    const TestFeatures whole = c.measuredEnd > end ? deriveFeatures(measured.curve()) : c.measured;
    c.measuredEps50 = whole.E50_MPa > 0 ? 0.5 * whole.q_peak_kPa / (1e3 * whole.E50_MPa) : 0.0;
    c.referenceStrain = logGridReference(end, c.measuredEps50);
    c.strainGrid = o.grid;
    c.gridQ = strainGrid(o.grid, end, c.referenceStrain, o.gridPoints);
    // Dilatancy is a rate over the whole of shearing: eps_v keeps the even grid (compare.h).
    c.gridEv = strainGrid(StrainGrid::linear, end, 0, o.gridPoints);
    std::vector<double> qm, qx, vm, vx;
    for (const double e : c.gridQ) {
        qm.push_back(interpolate(model.axialStrain, model.deviatoricStress, e));
        qx.push_back(interpolate(measured.axialStrain, measured.deviatoricStress, e));
    }
    for (const double e : c.gridEv) {
        vm.push_back(interpolate(model.axialStrain, model.volumetricStrain, e));
        vx.push_back(interpolate(measured.axialStrain, measured.volumetricStrain, e));
    }
    // q's scale: 1 Pa at least, so a flat measurement gives large errors, not a division by 0.
    double qScale = 1.0, vScale = 0.005, sq = 0, sv = 0;
    for (const double q : qx) qScale = std::max(qScale, std::abs(q));
    for (const double v : vx) vScale = std::max(vScale, std::abs(v));
    for (std::size_t k = 0; k < qx.size(); ++k) {
        sq += (qm[k] - qx[k]) * (qm[k] - qx[k]);
        sv += (vm[k] - vx[k]) * (vm[k] - vx[k]);
    }
    c.errorQ = std::sqrt(sq / double(qx.size())) / qScale;
    c.errorEv = std::sqrt(sv / double(vx.size())) / vScale;
    for (std::size_t k = 0; k < qx.size(); ++k) c.residuals.push_back((qm[k] - qx[k]) / qScale);
    for (std::size_t k = 0; k < vx.size(); ++k) c.residuals.push_back((vm[k] - vx[k]) / vScale);
    curveFailures("q", c.gridQ, qm, qx, qScale, o.curveTolerance, c.fails);
    curveFailures("eps_v", c.gridEv, vm, vx, vScale, o.curveTolerance, c.fails);
    const struct { const char* name; double m, x; } features[] = {
        {"q_peak_kPa", c.model.q_peak_kPa, c.measured.q_peak_kPa}, {"E50_MPa", c.model.E50_MPa, c.measured.E50_MPa},
        {"psi_max_deg", c.model.psi_max_deg, c.measured.psi_max_deg}, {"phi_peak_deg", c.model.phi_peak_deg, c.measured.phi_peak_deg},
        {"eps_v_end_pct", c.model.eps_v_end_pct, c.measured.eps_v_end_pct}, {"q_res_kPa", c.model.q_res_kPa, c.measured.q_res_kPa}};
    for (const auto& f : features) {
        if (std::abs(f.x) < 1e-9) continue;
        const double rel = (f.m - f.x) / std::abs(f.x);
        if (std::abs(rel) > o.featureTolerance)
            c.fails.push_back({f.name, 0, 100 * end, rel, std::string(f.name) + " " + percentText(rel)});
    }
    return c;
}

double overallError(const std::vector<TestComparison>& tests) {
    if (tests.empty()) return 0;
    double s = 0;
    for (const auto& t : tests) s += 0.5 * (t.errorQ + t.errorEv);
    return s / double(tests.size());
}

nlohmann::json comparisonJson(const std::vector<TestComparison>& tests) {
    const StrainGrid grid = tests.empty() ? StrainGrid::log : tests.front().strainGrid;
    using nlohmann::json;
    auto features = [](const TestFeatures& f) {
        return json{{"q_peak_kPa", f.q_peak_kPa}, {"eps_a_peak_pct", f.eps_a_peak_pct}, {"E50_MPa", f.E50_MPa},
                    {"poisson", f.poisson}, {"psi_max_deg", f.psi_max_deg}, {"phi_peak_deg", f.phi_peak_deg},
                    {"q_res_kPa", f.q_res_kPa}, {"eps_v_end_pct", f.eps_v_end_pct}};
    };
    json list = json::array();
    std::vector<FailurePoint> model, measured;
    for (const auto& t : tests) {
        json fails = json::array();
        for (const auto& f : t.fails)
            fails.push_back({{"what", f.what}, {"eps_a_from_pct", f.from_pct}, {"eps_a_to_pct", f.to_pct},
                             {"relative", f.relative}, {"text", f.text}});
        list.push_back({{"sigma3_kPa", t.sigma3_kPa}, {"error_q", t.errorQ}, {"error_ev", t.errorEv},
                        {"compared_eps_a_to_pct", 100 * t.comparedTo}, {"eps_50_pct", 100 * t.measuredEps50},
                        {"q_grid_reference_pct", 100 * t.referenceStrain}, {"model_eps_a_end_pct", 100 * t.modelEnd},
                        {"measured_eps_a_end_pct", 100 * t.measuredEnd},
                        {"features", {{"model", features(t.model)}, {"measured", features(t.measured)}}}, {"fails", fails}});
        model.push_back({1e3 * t.sigma3_kPa, 1e3 * (t.model.q_peak_kPa + t.sigma3_kPa)});
        measured.push_back({1e3 * t.sigma3_kPa, 1e3 * (t.measured.q_peak_kPa + t.sigma3_kPa)});
    }
    const FailureEnvelope em = fitFailureEnvelope(model), ex = fitFailureEnvelope(measured);
    const std::string n = std::to_string(tests.empty() ? 0 : tests.front().gridQ.size());
    const std::string points = grid == StrainGrid::log
                                   ? "on " + n + " points of eps_a from 0 to the shorter curve's end: for q uniform in ln(1 + eps_a / "
                                     "eps_50) (eps_50: the measured strain at half the measured peak, clamped to 1/1000-1/5 of the "
                                     "end), so that the pre-peak stiffness counts as the peak and the residual do; for eps_v, "
                                     "whose dilatancy is a rate over the whole test, uniform in eps_a"
                                   : "on " + n + " points of eps_a uniform from 0 to the shorter curve's end, for q and eps_v";
    return json{{"error", overallError(tests)},
                {"strain_grid", strainGridName(grid)},
                {"error_definition", "mean over tests of (error_q + error_ev) / 2; error_q = RMS(q_model - q_meas) / max|q_meas|, "
                                     "error_ev = RMS(ev_model - ev_meas) / max(max|ev_meas|, 0.5 %), " + points},
                {"tests", list},
                {"envelope", {{"model", {{"phi_deg", em.phi_deg}, {"c_kPa", em.c_kPa}}}, {"measured", {{"phi_deg", ex.phi_deg}, {"c_kPa", ex.c_kPa}}}}}};
}

}  // namespace triaxlab::io
