// Laboratory measurement files: the Karlsruhe data set and the lab's CSV, with errors that
// name file, line and column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "triaxlab/io/compare.h"
#include "triaxlab/io/measurements.h"

namespace triaxlab {
namespace {

std::string tempFile(const std::string& name, const std::string& text) {
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(path) << text;
    return path;
}

std::string errorOf(const std::string& path) {
    try {
        io::readMeasuredCsv(path);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

TEST(Measurements, KarlsruheDenseTestReadsWithItsMetadata) {
    const std::string dat = std::string(TRIAXLAB_DATA) + "/karlsruhe-fine-sand/TMD18.dat";
    const io::MeasuredTest t = io::readKarlsruheDat(dat);
    EXPECT_EQ(t.name, "TMD18");
    EXPECT_DOUBLE_EQ(t.sigma3_kPa, 200.3);   // tests.csv: sigma_r0
    EXPECT_DOUBLE_EQ(t.e0, 0.7483);
    EXPECT_GT(t.axialStrain.size(), 400u);
    const TestFeatures f = deriveFeatures(t.curve());
    EXPECT_TRUE(f.hasPeak);                    // dense: peak then softening
    EXPECT_LT(f.eps_v_end_pct, -5.0);          // and strong dilation
    EXPECT_GT(f.phi_peak_deg, 38.0);
    EXPECT_LT(f.phi_peak_deg, 42.0);
}

// The curves are compared up to the shorter one's end, and the comparison says where each ends
// (compare prints it when they differ): a lab curve longer than the model's is not cut silently.
TEST(Compare, SaysWhereTheComparedRangeEndsAndWhereEachCurveEnds) {
    io::MeasuredTest lab;
    lab.sigma3_kPa = 100;
    TestCurve model;
    for (int k = 0; k <= 40; ++k) {
        const double e = 0.0025 * k;   // to 10 %
        lab.axialStrain.push_back(e);
        lab.deviatoricStress.push_back(2e5 * e / (0.01 + e));
        lab.volumetricStrain.push_back(0.1 * e);
        if (e <= 0.05 + 1e-12) {   // the model stops at 5 %
            model.axialStrain.push_back(e);
            model.deviatoricStress.push_back(2e5 * e / (0.01 + e));
            model.volumetricStrain.push_back(0.1 * e);
            model.confiningStress.push_back(1e5);
        }
    }
    const io::TestComparison c = io::compareTest(model, lab);
    EXPECT_DOUBLE_EQ(c.comparedTo, 0.05);
    EXPECT_DOUBLE_EQ(c.modelEnd, 0.05);
    EXPECT_DOUBLE_EQ(c.measuredEnd, 0.10);
    EXPECT_NEAR(c.errorQ, 0.0, 1e-12);   // equal where both exist
    const nlohmann::json j = io::comparisonJson({c});
    EXPECT_DOUBLE_EQ(j["tests"][0]["compared_eps_a_to_pct"].get<double>(), 5.0);
    EXPECT_DOUBLE_EQ(j["tests"][0]["measured_eps_a_end_pct"].get<double>(), 10.0);
}

// The log grid: 0 and the end included, increasing, and the share of its points below eps_50 is
// ln 2 / ln(1 + end / eps_50), the closed form of a grid uniform in ln(1 + eps / eps_50).
TEST(Compare, TheLogGridPutsAKnownShareOfItsPointsBeforeEps50) {
    const double end = 0.2, eps50 = 0.005;
    const std::vector<double> g = io::strainGrid(io::StrainGrid::log, end, eps50, 100);
    ASSERT_EQ(g.size(), 100u);
    EXPECT_EQ(g.front(), 0.0);
    EXPECT_DOUBLE_EQ(g.back(), end);
    for (std::size_t k = 1; k < g.size(); ++k) ASSERT_GT(g[k], g[k - 1]);
    const double below = double(std::count_if(g.begin(), g.end(), [&](double e) { return e < eps50; })) / 100.0;
    EXPECT_NEAR(below, std::log(2.0) / std::log1p(end / eps50), 0.011);   // 0.187
    const std::vector<double> linear = io::strainGrid(io::StrainGrid::linear, end, eps50, 100);
    EXPECT_NEAR(double(std::count_if(linear.begin(), linear.end(), [&](double e) { return e < eps50; })) / 100.0, 0.03, 1e-12);
    // A reference outside [end/1000, end/5] (a noisy or flat measurement) is clamped.
    EXPECT_DOUBLE_EQ(io::strainGrid(io::StrainGrid::log, end, 1.0, 100)[50], io::strainGrid(io::StrainGrid::log, end, end / 5, 100)[50]);
    EXPECT_THROW(io::parseStrainGrid("logarithmic"), std::invalid_argument);
}

namespace {
// A hyperbolic lab curve q = q_a e / (e_r + e) to 20 %, eps_v = 0.1 e, sampled every 0.05 %.
io::MeasuredTest hyperbolicLab(double er) {
    io::MeasuredTest lab;
    lab.sigma3_kPa = 100;
    for (int k = 0; k <= 400; ++k) {
        const double e = 0.0005 * k;
        lab.axialStrain.push_back(e);
        lab.deviatoricStress.push_back(3e5 * e / (er + e));
        lab.volumetricStrain.push_back(0.1 * e);
    }
    return lab;
}
double errorQ(const TestCurve& model, const io::MeasuredTest& lab, io::StrainGrid grid) {
    io::ComparisonOptions o;
    o.grid = grid;
    return io::compareTest(model, lab, o).errorQ;
}
}  // namespace

// A model 40 % too stiff before the peak, with the same strength, is what the linear grid
// barely sees (the Karlsruhe calibration's E50 stayed 40 % off while the error halved): the
// log grid's error is nearly twice as large. A model wrong only in its residual state (15 %
// softening after 5 %) still counts on the log grid, with at least half the linear error.
TEST(Compare, TheLogGridSeesPrePeakStiffnessAndStillTheResidual) {
    const io::MeasuredTest lab = hyperbolicLab(0.005);
    const TestCurve stiff = hyperbolicLab(0.005 / 1.4).curve();
    TestCurve soft = lab.curve();
    for (std::size_t k = 0; k < soft.axialStrain.size(); ++k)
        if (soft.axialStrain[k] > 0.05) soft.deviatoricStress[k] *= 1 - 0.15 * (soft.axialStrain[k] - 0.05) / 0.15;
    const double stiffLinear = errorQ(stiff, lab, io::StrainGrid::linear), stiffLog = errorQ(stiff, lab, io::StrainGrid::log);
    const double softLinear = errorQ(soft, lab, io::StrainGrid::linear), softLog = errorQ(soft, lab, io::StrainGrid::log);
    EXPECT_GT(stiffLog, 1.5 * stiffLinear) << stiffLog << " against " << stiffLinear;
    std::printf("40 %% too stiff: error_q %.4f (linear grid) -> %.4f (log); residual 15 %% low: %.4f -> %.4f\n", stiffLinear, stiffLog, softLinear, softLog);
    EXPECT_GT(softLog, 0.5 * softLinear) << softLog << " against " << softLinear;
    EXPECT_LT(softLog, softLinear);
    EXPECT_NEAR(errorQ(lab.curve(), lab, io::StrainGrid::log), 0.0, 1e-12);
    // The reference strain is the measurement's, so every model of one lab test meets one grid.
    const io::TestComparison a = io::compareTest(stiff, lab), b = io::compareTest(soft, lab);
    EXPECT_EQ(a.gridQ, b.gridQ);
    EXPECT_EQ(a.gridEv, io::strainGrid(io::StrainGrid::linear, 0.2, 0, 100));   // eps_v: even, a rate over the whole test
    EXPECT_NEAR(a.referenceStrain, 0.005 * 0.5 * (3e5 * 0.2 / 0.205) / (3e5 - 0.5 * 3e5 * 0.2 / 0.205), 2e-5);
    EXPECT_EQ(io::comparisonJson({a})["strain_grid"], "log");
    // A model that stops at 10 % meets the same reference (the whole measured curve's eps_50),
    // on a grid that ends at 10 %.
    TestCurve shorter = stiff;
    const auto cut = std::find_if(shorter.axialStrain.begin(), shorter.axialStrain.end(), [](double e) { return e > 0.1 + 1e-12; });
    const std::size_t n = static_cast<std::size_t>(cut - shorter.axialStrain.begin());
    shorter.axialStrain.resize(n);
    shorter.deviatoricStress.resize(n);
    shorter.volumetricStrain.resize(n);
    shorter.confiningStress.resize(n);
    const io::TestComparison s = io::compareTest(shorter, lab);
    EXPECT_DOUBLE_EQ(s.measuredEps50, a.measuredEps50);
    EXPECT_DOUBLE_EQ(s.gridQ.back(), 0.1);
    EXPECT_THROW(io::strainGrid(io::StrainGrid::log, 0.2, 0.005, 1), std::invalid_argument);
}

TEST(Measurements, LabCsvRoundTrip) {
    io::MeasuredTest t;
    t.name = "synthetic";
    t.sigma3_kPa = 150;
    t.e0 = 0.7;
    for (int k = 0; k <= 20; ++k) {
        t.axialStrain.push_back(0.005 * k);
        t.deviatoricStress.push_back(1e3 * (300.0 * k / (2.0 + k)));
        t.volumetricStrain.push_back(0.002 * k - 0.0004 * k * k);
    }
    const std::string path = (std::filesystem::temp_directory_path() / "triaxlab_roundtrip.csv").string();
    io::writeMeasuredCsv(path, t);
    const io::MeasuredTest back = io::readMeasuredCsv(path);
    EXPECT_EQ(back.name, "synthetic");
    EXPECT_DOUBLE_EQ(back.sigma3_kPa, 150);
    ASSERT_EQ(back.axialStrain.size(), t.axialStrain.size());
    for (std::size_t k = 0; k < t.axialStrain.size(); ++k) {
        EXPECT_NEAR(back.deviatoricStress[k], t.deviatoricStress[k], 1e-3);
        EXPECT_NEAR(back.volumetricStrain[k], t.volumetricStrain[k], 1e-10);
    }
}

TEST(Measurements, BadFilesNameFileLineAndColumn) {
    const std::string head = "# sigma3_kPa: 100\n";
    const std::string missing = tempFile("m1.csv", head + "eps_a_pct,q_kPa\n0,0\n1,10\n2,20\n");
    EXPECT_NE(errorOf(missing).find("m1.csv:2: no column 'eps_v_pct'"), std::string::npos) << errorOf(missing);
    const std::string unit = tempFile("m2.csv", head + "eps_a_pct,q_psi,eps_v_pct\n0,0,0\n1,10,0\n2,20,0\n");
    EXPECT_NE(errorOf(unit).find("m2.csv:2: no column 'q_kPa' (deviator stress; the header has: eps_a_pct, q_psi, eps_v_pct)"),
              std::string::npos) << errorOf(unit);
    const std::string unitless = tempFile("m2b.csv", head + "eps_a,q (kPa),eps_v (%)\n0,0,0\n1,10,0\n2,20,0\n");
    EXPECT_NE(errorOf(unitless).find("column 1 'eps_a' (eps_a): no unit; write e.g. 'eps_a (%)'"), std::string::npos) << errorOf(unitless);
    const std::string text = tempFile("m3.csv", head + "eps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,abc,0\n2,20,0\n");
    EXPECT_NE(errorOf(text).find("m3.csv:4: column q_kPa: 'abc' is not a number"), std::string::npos) << errorOf(text);
    const std::string sign = tempFile("m4.csv", head + "eps_a_pct,q_kPa,eps_v_pct\n0,0,0\n-1,-100,0\n-2,-200,0\n");
    EXPECT_NE(errorOf(sign).find("compression positive"), std::string::npos) << errorOf(sign);
    const std::string noSigma = tempFile("m5.csv", "eps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,10,0\n2,20,0\n");
    EXPECT_NE(errorOf(noSigma).find("sigma3_kPa"), std::string::npos) << errorOf(noSigma);
    const std::string unload = tempFile("m6.csv", head + "eps_a_pct,q_kPa,eps_v_pct\n0,0,0\n2,100,0\n1,20,0\n3,120,0\n");
    EXPECT_NE(errorOf(unload).find("m6.csv:5: eps_a falls"), std::string::npos) << errorOf(unload);
    const std::string ragged = tempFile("m7.csv", head + "eps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,10\n2,20,0\n");
    EXPECT_NE(errorOf(ragged).find("m7.csv:4: 2 values for 3 columns"), std::string::npos) << errorOf(ragged);
}

TEST(Measurements, SmallStrainJitterIsDroppedAndCounted) {
    const std::string path = tempFile("m8.csv", "# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,100,0\n2,150,0\n1.95,149,0\n3,160,0\n");
    const io::MeasuredTest t = io::readMeasuredCsv(path);
    EXPECT_EQ(t.axialStrain.size(), 4u);
    EXPECT_EQ(t.metadata.at("dropped_rows"), "1");
}

}  // namespace
}  // namespace triaxlab

namespace triaxlab {
namespace {

io::MeasuredTest readText(const std::string& name, const std::string& text) { return io::readMeasuredCsv(tempFile(name, text)); }

}  // namespace

// Files as laboratories write them: other names and units, other delimiters, a decimal comma,
// sigma3 and e0 as columns, compression negative. Each reads to the same test.
TEST(Measurements, OtherLayoutsUnitsAndDelimitersReadToTheSameTest) {
    const io::MeasuredTest ref = readText("ref.csv", "# sigma3_kPa: 100\n# e0: 0.7\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,150,0.2\n2,220,-0.1\n4,250,-1\n");
    auto same = [&](const io::MeasuredTest& t, const char* what) {
        ASSERT_EQ(t.axialStrain.size(), ref.axialStrain.size()) << what;
        EXPECT_NEAR(t.sigma3_kPa, 100, 1e-9) << what;
        EXPECT_NEAR(t.e0, 0.7, 1e-12) << what;
        for (std::size_t k = 0; k < ref.axialStrain.size(); ++k) {
            EXPECT_NEAR(t.axialStrain[k], ref.axialStrain[k], 1e-12) << what << " row " << k;
            EXPECT_NEAR(t.deviatoricStress[k], ref.deviatoricStress[k], 1e-6) << what << " row " << k;
            EXPECT_NEAR(t.volumetricStrain[k], ref.volumetricStrain[k], 1e-12) << what << " row " << k;
        }
    };
    same(readText("gds.csv", "Axial Strain (%),Deviator Stress (MPa),Volumetric Strain (-),Cell Pressure (kPa),Void Ratio\n"
                             "0,0,0,100.5,0.7\n1,0.15,0.002,99.5,0.701\n2,0.22,-0.001,100,0.69\n4,0.25,-0.01,100,0.68\n"), "GDS-style header, MPa, fraction, sigma3 and e columns");
    same(readText("semi.csv", "# sigma3_kPa: 100\n# e0: 0.7\neps_a [%];q [kPa];eps_v [%]\n0;0;0\n1;150;0,2\n2;220;-0,1\n4;250;-1\n"),
         "semicolons and a decimal comma");
    same(readText("tab.csv", "# sigma3_kPa: 100\n# e0: 0.7\neps_a_pct\tq_Pa\teps_v_pct\n0\t0\t0\n1\t150000\t0.2\n2\t220000\t-0.1\n4\t250000\t-1\n"),
         "tabs and Pa");
    same(readText("neg.csv", "# sigma3_kPa: 100\n# e0: 0.7\n# convention: compression negative\neps_a_pct,q_kPa,eps_v_pct\n-0,-0,-0\n-1,-150,-0.2\n-2,-220,0.1\n-4,-250,1\n"),
         "compression negative");
    same(readText("mapped.csv", "# sigma3_kPa: 100\n# e0: 0.7\n# column eps_a: Strain A [%]\n# column q: Dev [kPa]\n# column eps_v: DV [%]\nStrain A,Dev,DV,Time\n"
                                "0,0,0,0\n1,150,0.2,10\n2,220,-0.1,20\n4,250,-1,40\n"),
         "columns named by '# column' lines");
    auto error = [](const std::string& name, const std::string& text) {
        try {
            readText(name, text);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::string e = error("vary.csv", "eps_a (%),q (kPa),eps_v (%),sigma3 (kPa)\n0,0,0,50\n1,10,0,100\n2,20,0,200\n");
    EXPECT_NE(e.find("vary.csv:1: column 'sigma3 (kPa)' varies from 50"), std::string::npos) << e;
    e = error("both.csv", "# sigma3_kPa: 200\neps_a (%),q (kPa),eps_v (%),sigma3 (kPa)\n0,0,0,100\n1,10,0,100\n2,20,0,100\n");
    EXPECT_NE(e.find("both.csv:1: '# sigma3_kPa: 200' differs from the mean 100"), std::string::npos) << e;
    e = error("two.csv", "# sigma3_kPa: 100\neps_a (%),q (kPa),eps_v (%),Deviator Stress (kPa)\n0,0,0,0\n");
    EXPECT_NE(e.find("two.csv:2: columns 2 'q (kPa)' and 4 'Deviator Stress (kPa)' are both q"), std::string::npos) << e;
    e = error("map.csv", "# sigma3_kPa: 100\n# column q: Nope\neps_a (%),q (kPa),eps_v (%)\n0,0,0\n");
    EXPECT_NE(e.find("map.csv:2: '# column q: Nope': no such column"), std::string::npos) << e;
}

}  // namespace triaxlab
