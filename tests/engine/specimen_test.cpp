// Reusable specimens: a test sheared from a saved consolidated specimen is the test that
// saved it, bit for bit (the start of shearing is a restart point of every test), through a
// file and back; a damaged or foreign file is refused with what is wrong; a config that
// differs before shearing is refused, one that differs in shearing only is taken.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "test_support.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/specimen_file.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {
namespace fs = std::filesystem;

SimulationConfig shortTest() {
    SimulationConfig c = test::smallSpecimen();
    c.protocol.finalAxialStrain_pct = 1.5;
    c.output.interval_pct = 0.1;
    c.output.bandInterval_pct = 0.5;
    c.output.bandWindow_pct = 0.5;
    return c;
}

void runToEnd(TriaxialTest& t) {
    while (t.stage() != Stage::Finished && t.stage() != Stage::Failed) t.advance(100000);
    ASSERT_EQ(t.stage(), Stage::Finished) << t.failure();
}

// To the start of shearing, keeping the specimen.
void consolidate(TriaxialTest& t) {
    t.keepSpecimen(true);
    while (t.stage() != Stage::Shearing && t.stage() != Stage::Failed) t.advance(100000, true);
    ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
}

// Every number of every row, exactly.
void expectSameRows(const TriaxialTest& a, const TriaxialTest& b) {
    const auto& ma = a.measurements();
    const auto& mb = b.measurements();
    ASSERT_EQ(ma.size(), mb.size());
    ASSERT_GT(ma.size(), 10u);
    for (std::size_t k = 0; k < ma.size(); ++k) {
        SCOPED_TRACE("row " + std::to_string(k));
        EXPECT_EQ(ma[k].step, mb[k].step);
        EXPECT_EQ(ma[k].q, mb[k].q);
        EXPECT_EQ(ma[k].sigma3, mb[k].sigma3);
        EXPECT_EQ(ma[k].axialStrain, mb[k].axialStrain);
        EXPECT_EQ(ma[k].volumetricStrain, mb[k].volumetricStrain);
        EXPECT_EQ(ma[k].coordination, mb[k].coordination);
        EXPECT_EQ(ma[k].unbalanced, mb[k].unbalanced);
        EXPECT_EQ(ma[k].kineticEnergy, mb[k].kineticEnergy);
        for (int i = 0; i < 6; ++i) EXPECT_EQ(ma[k].particleStress[i], mb[k].particleStress[i]);
        EXPECT_EQ(ma[k].band.localisationIndex, mb[k].band.localisationIndex);
    }
    const auto& pa = a.world().particles();
    const auto& pb = b.world().particles();
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t i = 0; i < pa.size(); ++i) {
        ASSERT_EQ(pa.position[i], pb.position[i]) << "sphere " << i;
        ASSERT_EQ(pa.angularVelocity[i], pb.angularVelocity[i]) << "sphere " << i;
    }
}

std::string tempPath(const std::string& name) {
    return (fs::temp_directory_path() / ("triaxlab_specimen_" + std::to_string(::getpid()) + "_" + name)).string();
}

// Sheared straight through, and again from its specimen written to a file and read back.
void expectRestartIsExact(const SimulationConfig& c, const std::string& name) {
    TriaxialTest straight(c);
    straight.keepSpecimen(true);
    runToEnd(straight);
    ASSERT_TRUE(straight.specimen().has_value());
    const std::string path = tempPath(name);
    io::writeSpecimen(path, *straight.specimen());
    const Specimen loaded = io::readSpecimen(path);
    std::remove(path.c_str());
    TriaxialTest again(c, loaded);
    EXPECT_EQ(again.stage(), Stage::Shearing);
    EXPECT_EQ(again.porosityAtShearing(), straight.porosityAtShearing());
    EXPECT_EQ(again.consolidationSteps(), straight.consolidationSteps());
    runToEnd(again);
    expectSameRows(straight, again);
    // reset() goes back to the specimen, not to a new generation.
    again.reset();
    EXPECT_EQ(again.stage(), Stage::Shearing);
    runToEnd(again);
    expectSameRows(straight, again);
}

TEST(Specimen, ShearsBitForBitAsTheTestThatSavedIt) {
    SimulationConfig c = shortTest();
    c.contact.rolling = "rrlinear";        // rolling springs in the pair history
    c.boundary.lateral = "segmented";      // per-segment servo state
    c.boundary.segments = 5;
    c.boundary.platenFriction = 0.3;       // platen springs from the start of shearing
    expectRestartIsExact(c, "segmented.specimen");
}

TEST(Specimen, KeepsTheMembraneYieldAndBridgesExactly) {
    SimulationConfig c = shortTest();
    c.boundary.lateral = "membrane";
    c.contact.yieldPressure = 3e7;         // plastic history in the contacts
    c.contact.waterContent = 0.02;         // bridges formed on the restarted contacts
    expectRestartIsExact(c, "membrane.specimen");
}

TEST(Specimen, StateOfARestartedWorldIsTheStateItRestartedFrom) {
    SimulationConfig c = shortTest();
    TriaxialTest t(c);
    ASSERT_NO_FATAL_FAILURE(consolidate(t));
    const WorldState& s = t.specimen()->world;
    World w(c);
    w.restart(s);
    const WorldState again = w.state();
    EXPECT_EQ(again.pairFirst, s.pairFirst);
    EXPECT_EQ(again.pairSecond, s.pairSecond);
    EXPECT_EQ(again.particles.position, s.particles.position);
    EXPECT_EQ(again.wallForce, s.wallForce);
    EXPECT_EQ(again.stepCount, s.stepCount);
    // The contacts kept are the touching ones (and any with history): the specimen's
    // coordination at rest is that of a dense sand, 4-7.
    const double coordination = 2.0 * double(s.pairFirst.size()) / double(s.particles.size());
    EXPECT_GT(coordination, 3.5);
    EXPECT_LT(coordination, 8.0);
}

TEST(Specimen, ShearingOnlyFieldsMayDifferOthersAreRefused) {
    SimulationConfig c = shortTest();
    TriaxialTest t(c);
    ASSERT_NO_FATAL_FAILURE(consolidate(t));
    const std::vector<Specimen> specimens{*t.specimen()};
    const std::vector<std::string> paths{"a.specimen"};

    SimulationConfig faster = c;
    faster.protocol.strainRate = 2.0 * c.protocol.strainRate;
    faster.boundary.platenFriction = 0.4;
    faster.protocol.confining_kPa = {50, 100, 400};
    const SimulationConfig run = io::configForSpecimens(&faster, specimens, paths);
    EXPECT_EQ(run.protocol.confining_kPa, std::vector<double>{100});
    EXPECT_EQ(run.protocol.strainRate, 2.0 * c.protocol.strainRate);

    SimulationConfig stiffer = c;
    stiffer.material.shearModulus = 2e9;
    stiffer.material.friction = 0.5;
    try {
        io::configForSpecimens(&stiffer, specimens, paths);
        FAIL() << "a config prepared otherwise was taken";
    } catch (const ConfigError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("a.specimen"), std::string::npos) << m;
        EXPECT_NE(m.find("material.shear_modulus_Pa"), std::string::npos) << m;
        EXPECT_NE(m.find("material.friction"), std::string::npos) << m;
    }
    const std::vector<Specimen> twice{specimens[0], specimens[0]};
    EXPECT_THROW(io::configForSpecimens(nullptr, twice, {"a.specimen", "b.specimen"}), ConfigError);

    // A faster test from the same specimen starts from the same state and shears otherwise.
    TriaxialTest fast(run, specimens[0]);
    EXPECT_EQ(fast.porosityAtShearing(), t.porosityAtShearing());
    fast.advance(3000);
    t.advance(3000);
    EXPECT_GT(fast.measure().wallAxialStrain, 1.9 * t.measure().wallAxialStrain);
}

TEST(Specimen, DamagedAndForeignFilesAreRefusedWithTheReason) {
    SimulationConfig c = shortTest();
    TriaxialTest t(c);
    ASSERT_NO_FATAL_FAILURE(consolidate(t));
    const std::string path = tempPath("good.specimen");
    io::writeSpecimen(path, *t.specimen());
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::remove(path.c_str());
    auto refusal = [&](const std::string& content) {
        const std::string bad = tempPath("bad.specimen");
        {
            std::ofstream out(bad, std::ios::binary);
            out << content;
        }
        std::string message;
        try {
            io::readSpecimen(bad);
        } catch (const ConfigError& e) {
            message = e.what();
        }
        std::remove(bad.c_str());
        EXPECT_NE(message.find(bad), std::string::npos) << "no file named in: " << message;
        return message;
    };
    EXPECT_NE(refusal("{\"name\": \"a config\"}\n").find("not a triaxlab specimen"), std::string::npos);
    EXPECT_NE(refusal(bytes.substr(0, bytes.size() - 100)).find("truncated"), std::string::npos);
    std::string flipped = bytes;
    flipped[flipped.size() - 5] ^= 0x10;
    EXPECT_NE(refusal(flipped).find("damaged"), std::string::npos);
    const std::size_t header = bytes.find('\n') + 1;
    const std::size_t headerEnd = bytes.find('\n', header);
    std::string wrongCount = bytes;
    const std::size_t at = wrongCount.find("\"spheres\":", wrongCount.find("\"counts\"", header));
    ASSERT_LT(at, headerEnd);
    wrongCount.insert(at + 10, "1");
    const std::string m = refusal(wrongCount);
    EXPECT_TRUE(m.find("counts.spheres") != std::string::npos || m.find("blocks[") != std::string::npos) << m;
    // A changed value in the header (the time step) is damage too, as a changed block is.
    std::string header2 = bytes;
    const std::size_t dt = header2.find("\"time_step_s\":", header);
    ASSERT_LT(dt, headerEnd);
    const std::size_t digit = header2.find_first_of("123456789", dt + 14);
    header2[digit] = header2[digit] == '9' ? '8' : char(header2[digit] + 1);
    EXPECT_NE(refusal(header2).find("damaged"), std::string::npos);
    std::string badJson = bytes;
    badJson.insert(header + 1, "\"engine\": 1, ");
    EXPECT_NE(refusal(badJson).find("twice"), std::string::npos);
}

}  // namespace
}  // namespace triaxlab
