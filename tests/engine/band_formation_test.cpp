// Watching a shear band form (issue 5): the paper's dense specimen sheared inside the flexible
// membrane forms a band between the Roscoe and Coulomb inclinations once past the peak, and
// softens; the same packing inside the rigid cylinder deforms without one.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <thread>

#include "triaxlab/io/config_json.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {

struct Sheared {
    io::SeriesResult result;
    nlohmann::json test;   // summary.json's entry
};

Sheared shear(const std::string& lateral) {
    const SimulationConfig c = io::loadConfig(std::string(TRIAXLAB_SOURCE_DIR) + "/resources/presets/hai-duong-paper.json",
                                              {"protocol.confining_kPa=[100]", "protocol.final_axial_strain_pct=12",
                                               "output.write_vtk=false", "boundary.lateral=" + lateral,
                                               // Dense: consolidated frictionless, rolling freely (porosity about
                                               // 0.37). At 0.41 the specimen hardens to 10 % without a clear peak and
                                               // diffuse bands come and go in both boundaries.
                                               "protocol.preparation=friction", "protocol.preparation_friction=0",
                                               "protocol.preparation_rolling=free"});
    io::SeriesOptions options;
    options.cores = 1;
    Sheared s;
    s.result = io::runSeries(c, options);
    s.test = io::summaryJson(c, s.result)["tests"][0];
    return s;
}

TEST(BandFormation, MembraneLetsABandFormBetweenRoscoeAndCoulombRigidWallDoesNot) {
    Sheared membrane, rigid;   // the same packing (same seed), two boundaries, one core each
    std::thread other([&] { rigid = shear("rigid"); });
    membrane = shear("membrane");
    other.join();
    ASSERT_TRUE(membrane.result.ok()) << membrane.test.dump();
    ASSERT_TRUE(rigid.result.ok()) << rigid.test.dump();
    const nlohmann::json& m = membrane.test;
    const nlohmann::json& r = rigid.test;
    std::cout << "membrane: " << m.dump() << "\nrigid: " << r.dump() << "\n";

    // Past the peak the membrane specimen has a band, inclined between Roscoe's and Coulomb's
    // angles of this very test.
    ASSERT_TRUE(m["band_localised"].get<bool>());
    const double angle = m["band_inclination_deg"], roscoe = m["band_roscoe_deg"], coulomb = m["band_coulomb_deg"];
    EXPECT_GE(angle, roscoe);
    EXPECT_LE(angle, coulomb);
    EXPECT_GT(m["band_thickness_d50"].get<double>(), 1.0);   // a band some grains thick, not a plane of spheres
    EXPECT_LT(m["band_thickness_d50"].get<double>(), 8.0);
    // Before the peak it is not localised: the band forms as the peak passes.
    const double peak = m["eps_a_peak_pct"];
    EXPECT_GT(m["band_onset_eps_a_pct"].get<double>(), peak);
    for (const Measurement& row : membrane.result.tests[0].measurements) {
        if (100 * row.axialStrain > peak) continue;
        EXPECT_FALSE(row.band.localised) << "at eps_a " << 100 * row.axialStrain << " %";
    }

    // The rigid cylinder holds the side straight: no band forms. A lone evaluation may pass
    // the threshold (1.404 and 1.415 against 1.4 in two builds of this packing, 1.52 at 6.6 %
    // on the packing of the paired platen servo, between 1.06 and 1.19), but no two do, and
    // after the membrane's band has formed the rigid specimen's contrast stays well below it.
    EXPECT_FALSE(r["band_localised"].get<bool>());
    const auto& rows = rigid.result.tests[0].measurements;
    const auto& membraneRows = membrane.result.tests[0].measurements;
    const double onset = m["band_onset_eps_a_pct"].get<double>() / 100;
    int over = 0, after = 0;
    double rigidAfter = 0, membraneAfter = 0;
    std::cout << "band contrast at each evaluation (eps_a %: rigid, membrane):";
    for (std::size_t k = 0; k < rows.size() && k < membraneRows.size(); ++k) {
        const bool evaluation = k == 0 || rows[k].band.contrast != rows[k - 1].band.contrast;
        if (!evaluation) continue;
        std::cout << " " << 100 * rows[k].axialStrain << ": " << rows[k].band.contrast << ", " << membraneRows[k].band.contrast << ";";
        if (rows[k].band.contrast > BandOptions{}.contrastThreshold) ++over;
        if (rows[k].axialStrain >= onset) {
            rigidAfter += rows[k].band.contrast;
            membraneAfter += membraneRows[k].band.contrast;
            ++after;
        }
    }
    std::cout << "\n";
    EXPECT_LE(over, 1) << "evaluations of the rigid specimen over the threshold";
    ASSERT_GT(after, 2);
    EXPECT_LT(rigidAfter / after, membraneAfter / after - 0.15) << "mean contrast after the membrane's onset, rigid against membrane";
    // The band is a weak zone: the membrane specimen softens more after the peak.
    const double softeningMembrane = m["q_res_kPa"].get<double>() / m["q_peak_kPa"].get<double>();
    const double softeningRigid = r["q_res_kPa"].get<double>() / r["q_peak_kPa"].get<double>();
    EXPECT_LT(softeningMembrane, softeningRigid - 0.1);
}

}  // namespace
}  // namespace triaxlab
