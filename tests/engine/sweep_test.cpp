// Sweep files: expansion into cases, the samplers, errors that name file and line, and the
// micro-macro fits (closed forms).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "triaxlab/analysis.h"
#include "triaxlab/config.h"
#include "triaxlab/io/sweep.h"

namespace triaxlab {
namespace {
namespace fs = std::filesystem;

const std::string kPreset = std::string(TRIAXLAB_SOURCE_DIR) + "/resources/presets/hai-duong-paper.json";

// Writes a sweep file next to a temporary folder and returns its path.
std::string writeSweep(const std::string& name, const std::string& body) {
    const fs::path dir = fs::temp_directory_path() / "triaxlab_sweep_test";
    fs::create_directories(dir);
    const fs::path file = dir / (name + ".json");
    std::ofstream(file) << body;
    return file.string();
}

std::string withBase(const std::string& rest) {
    return "{\n  \"base\": \"" + kPreset + "\",\n" + rest + "\n}\n";
}

TEST(Sweep, GridIsTheFullFactorialInFileOrderLastAxisFastest) {
    const auto spec = io::loadSweep(writeSweep("grid", withBase(
        "  \"confining_kPa\": [150],\n"
        "  \"vary\": [\n"
        "    {\"param\": \"contact.rolling\", \"values\": [\"blocked\", \"free\"]},\n"
        "    {\"param\": \"material.shear_modulus_Pa\", \"log_range\": [1e8, 1e9, 3]}\n"
        "  ]")));
    const auto cases = io::expandSweep(spec);
    ASSERT_EQ(cases.size(), 6u);
    EXPECT_EQ(cases[0].config.contact.rolling, "blocked");
    EXPECT_EQ(cases[2].config.contact.rolling, "blocked");
    EXPECT_EQ(cases[3].config.contact.rolling, "free");
    EXPECT_DOUBLE_EQ(cases[0].config.material.shearModulus, 1e8);   // ends exact
    EXPECT_DOUBLE_EQ(cases[2].config.material.shearModulus, 1e9);
    EXPECT_NEAR(cases[1].config.material.shearModulus, std::sqrt(1e8 * 1e9), 1.0);
    std::set<std::string> hashes;
    for (const auto& c : cases) {
        hashes.insert(c.hash);
        ASSERT_EQ(c.config.protocol.confining_kPa.size(), 1u);
        EXPECT_DOUBLE_EQ(c.config.protocol.confining_kPa[0], 150.0);
        EXPECT_FALSE(c.config.output.writeVtk);
    }
    EXPECT_EQ(hashes.size(), 6u);
    // The same file gives the same cases (the resume and MPI ranks rely on it).
    const auto again = io::expandSweep(spec);
    for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].hash, again[i].hash);
}

TEST(Sweep, LatinHypercubeHasOnePointPerStratumInEveryDimension) {
    const int n = 20, dims = 3;
    const auto points = io::latinHypercube(n, dims, 42);
    ASSERT_EQ(points.size(), std::size_t(n));
    for (int d = 0; d < dims; ++d) {
        std::vector<int> count(n, 0);
        for (const auto& p : points) {
            ASSERT_GE(p[d], 0.0);
            ASSERT_LT(p[d], 1.0);
            ++count[static_cast<int>(p[d] * n)];
        }
        for (int c : count) EXPECT_EQ(c, 1);
    }
    EXPECT_NE(io::latinHypercube(n, dims, 43)[0], points[0]);
}

TEST(Sweep, SobolPointsAreTheKnownLowDiscrepancySequence) {
    const auto p = io::sobolPoints(3, 2);
    ASSERT_EQ(p.size(), 3u);
    // The first points after the origin of every Sobol sequence: (1/2, 1/2), then the two
    // quarters in opposite order.
    EXPECT_DOUBLE_EQ(p[0][0], 0.5);
    EXPECT_DOUBLE_EQ(p[0][1], 0.5);
    EXPECT_DOUBLE_EQ(p[1][0] + p[2][0], 1.0);
    EXPECT_TRUE((p[1][0] == 0.75 && p[2][0] == 0.25) || (p[1][0] == 0.25 && p[2][0] == 0.75));
}

TEST(Sweep, SampleStaysInItsRangeAndCombinesWithTheGrid) {
    const auto spec = io::loadSweep(writeSweep("sample", withBase(
        "  \"vary\": [{\"param\": \"contact.rolling\", \"values\": [\"blocked\", \"free\"]}],\n"
        "  \"sample\": {\"method\": \"lhs\", \"count\": 5, \"seed\": 3, \"params\": [\n"
        "    {\"param\": \"material.friction\", \"range\": [0.1, 0.5]},\n"
        "    {\"param\": \"material.shear_modulus_Pa\", \"log_range\": [1e8, 1e9]},\n"
        "    {\"param\": \"contact.rolling_factor\", \"range\": [0, 20], \"integer\": true}]}")));
    const auto cases = io::expandSweep(spec);
    ASSERT_EQ(cases.size(), 10u);
    for (const auto& c : cases) {
        EXPECT_GE(c.config.material.friction, 0.1);
        EXPECT_LE(c.config.material.friction, 0.5);
        EXPECT_GE(c.config.material.shearModulus, 1e8);
        EXPECT_LE(c.config.material.shearModulus, 1e9);
        EXPECT_GE(c.config.contact.rollingFactor, 0);
        EXPECT_LE(c.config.contact.rollingFactor, 20);
    }
    EXPECT_EQ(cases[0].config.material.friction, cases[5].config.material.friction);   // same sample, other grid point
}

// Each malformed file gives a ConfigError whose message names the file, the line and the key.
void expectError(const std::string& name, const std::string& body, const std::string& fragment, int line) {
    const std::string path = writeSweep(name, body);
    try {
        io::loadSweep(path);
        ADD_FAILURE() << name << ": no error";
    } catch (const ConfigError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(path + ":" + std::to_string(line) + ":"), std::string::npos) << m;
        EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
}

TEST(Sweep, MalformedFilesAreReportedWithFileLineAndKey) {
    expectError("json", "{\n  \"base\": \"x\",\n  oops\n}", "not valid JSON", 3);
    expectError("nobase", "{\n  \"vary\": []\n}", "base", 1);
    expectError("unknown", withBase("  \"varry\": []"), "unknown key", 3);
    expectError("param", withBase("  \"vary\": [\n    {\"param\": \"material.frictoin\", \"values\": [0.2]}]"), "material.frictoin", 3);
    expectError("range", withBase("  \"vary\": [\n    {\"param\": \"material.friction\", \"range\": [0.1, 0.5]}]"), "[first, last, count]", 3);
    expectError("twice", withBase("  \"vary\": [\n    {\"param\": \"material.friction\", \"values\": [0.2]},\n    {\"param\": \"material.friction\", \"values\": [0.3]}]"),
                "varied twice", 3);
    // A value out of the field's range: the case and its value are named.
    expectError("value", withBase("  \"vary\": [\n    {\"param\": \"specimen.porosity\", \"values\": [0.4, 0.95]}]"), "specimen.porosity=0.95", 4);
    expectError("family", withBase("  \"vary\": [{\"param\": \"material.friction\", \"values\": [0.2]}],\n  \"relations\": [\n    {\"kind\": \"linear\", \"x\": \"material.friction\", \"y\": \"phi_peak_deg\", \"family\": \"contact.rolling\"}]"),
                "not a varied field", 4);
}

TEST(Fits, PowerLawRecoversExactExponentAndPrefactor) {
    std::vector<double> x{1e8, 2e8, 5e8, 1e9}, y;
    for (double v : x) y.push_back(3.0 * std::pow(v, 0.45));
    const PowerLawFit f = fitPowerLaw(x, y);
    ASSERT_TRUE(f.valid);
    EXPECT_NEAR(f.b, 0.45, 1e-12);
    EXPECT_NEAR(f.a / 3.0, 1.0, 1e-9);
    EXPECT_NEAR(f.r2, 1.0, 1e-12);
    EXPECT_EQ(f.points, 4);
}

TEST(Fits, LineGivesTheLeastSquaresSlopeAndR2) {
    // Four points in two steps: the least-squares line by hand.
    const LineFit f = fitLine({0, 1, 2, 3}, {2, 2, 6, 6});
    ASSERT_TRUE(f.valid);
    EXPECT_NEAR(f.slope, 1.6, 1e-12);        // sum(dx dy)/sum(dx^2) = 8/5
    EXPECT_NEAR(f.intercept, 1.6, 1e-12);    // 4 - 1.6 * 1.5
    EXPECT_NEAR(f.r2, 0.8, 1e-12);           // 1 - 3.2/16
    EXPECT_FALSE(fitLine({1, 1}, {2, 3}).valid);   // no spread in x
    EXPECT_FALSE(fitPowerLaw({1, -2}, {1, 2}).valid);   // one usable point
}

}  // namespace
}  // namespace triaxlab
