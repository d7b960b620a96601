// Watching a shear band form (issue 5): the paper's dense specimen sheared inside the flexible
// membrane forms a band once past the peak, near Roscoe's inclination, and softens; the same
// packings inside the rigid cylinder deform without one. A single packing of 2,813 spheres is
// one draw of a chaotic system (another seed, or the roundings of another engine build, move
// its band by several degrees), so every claim here is made over several packings.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "triaxlab/io/config_json.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {

constexpr int kPackings = 6;   // seeds 1..6, each in both boundaries

struct Sheared {
    io::SeriesResult result;
    nlohmann::json tests;   // summary.json's entries, one per packing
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
    options.cores = 2;
    options.seeds = kPackings;
    Sheared s;
    s.result = io::runSeries(c, options);
    s.tests = io::summaryJson(c, s.result)["tests"];
    return s;
}

struct Stats {
    double mean = 0, se = 0;
    int n = 0;
};

Stats stats(const std::vector<double>& x) {
    Stats s;
    s.n = static_cast<int>(x.size());
    for (double v : x) s.mean += v / s.n;
    double ss = 0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.se = s.n > 1 ? std::sqrt(ss / (s.n - 1) / s.n) : 0;
    return s;
}

// Mean band contrast over the evaluations at or after `from` (axial strain [-]).
double meanContrastFrom(const std::vector<Measurement>& rows, double from) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const bool evaluation = k == 0 || rows[k].band.contrast != rows[k - 1].band.contrast;
        if (!evaluation || rows[k].axialStrain < from) continue;
        sum += rows[k].band.contrast;
        ++n;
    }
    return n ? sum / n : 0;
}

TEST(BandFormation, MembraneLetsABandFormNearRoscoesAngleRigidWallDoesNot) {
    const Sheared membrane = shear("membrane");
    const Sheared rigid = shear("rigid");
    ASSERT_TRUE(membrane.result.ok()) << membrane.tests.dump();
    ASSERT_TRUE(rigid.result.ok()) << rigid.tests.dump();
    ASSERT_EQ(membrane.tests.size(), std::size_t(kPackings));
    ASSERT_EQ(rigid.tests.size(), std::size_t(kPackings));

    int membraneBands = 0, rigidBands = 0;
    std::vector<double> inclination, roscoe, arthur, coulomb, contrastGap, softeningGap;
    for (int p = 0; p < kPackings; ++p) {
        const nlohmann::json& m = membrane.tests[p];
        const nlohmann::json& r = rigid.tests[p];
        std::cout << "packing " << m["seed"] << "\n  membrane: " << m.dump() << "\n  rigid: " << r.dump() << "\n";
        if (r["band_localised"].get<bool>()) ++rigidBands;
        // The band is a weak zone: in every packing the membrane specimen softens more.
        const double softeningMembrane = m["q_res_kPa"].get<double>() / m["q_peak_kPa"].get<double>();
        const double softeningRigid = r["q_res_kPa"].get<double>() / r["q_peak_kPa"].get<double>();
        EXPECT_LT(softeningMembrane, softeningRigid) << "packing " << m["seed"];
        softeningGap.push_back(softeningRigid - softeningMembrane);
        if (!m["band_localised"].get<bool>()) continue;
        ++membraneBands;
        inclination.push_back(m["band_inclination_deg"]);
        roscoe.push_back(m["band_roscoe_deg"]);
        arthur.push_back(m["band_arthur_deg"]);
        coulomb.push_back(m["band_coulomb_deg"]);
        // A band some grains thick, not a plane of spheres.
        EXPECT_GT(m["band_thickness_d50"].get<double>(), 1.0) << "packing " << m["seed"];
        EXPECT_LT(m["band_thickness_d50"].get<double>(), 8.0) << "packing " << m["seed"];
        // It forms as the peak passes. Before the peak no evaluation finds an inclined band;
        // what localises there is a near-horizontal slab against a platen as the specimen
        // seats (2 of 6 packings, 0.4-2.3 % axial strain, 3-7 deg), not a shear band.
        const double peak = m["eps_a_peak_pct"];
        EXPECT_GT(m["band_onset_eps_a_pct"].get<double>(), peak) << "packing " << m["seed"];
        int slabs = 0;
        for (const Measurement& row : membrane.result.tests[p].measurements) {
            if (100 * row.axialStrain > peak || !row.band.localised) continue;
            if (slabs++ == 0)
                std::cout << "  localised before the peak from eps_a " << 100 * row.axialStrain << " %: " << row.band.inclination_deg
                          << " deg, centre z " << row.band.centre.z() << " m\n";
            EXPECT_LT(row.band.inclination_deg, 30.0) << "an inclined band before the peak: packing " << m["seed"] << " at eps_a "
                                                      << 100 * row.axialStrain << " %, centre at z = " << row.band.centre.z()
                                                      << " m";
        }
        // After the membrane's band has formed, the rigid specimen of the same packing is less
        // localised.
        const double onset = m["band_onset_eps_a_pct"].get<double>() / 100;
        contrastGap.push_back(meanContrastFrom(membrane.result.tests[p].measurements, onset) -
                              meanContrastFrom(rigid.result.tests[p].measurements, onset));
    }

    // The membrane lets most packings localise (4 of 6 in the builds measured); the rigid
    // cylinder, holding the side straight, none (a lone evaluation may pass the contrast
    // threshold, but the band is declared only when it persists).
    EXPECT_GE(membraneBands, kPackings / 2);
    EXPECT_LE(rigidBands, 1);
    ASSERT_GE(membraneBands, 2);

    // The inclination. These specimens are ten grains across: a coarse band, and coarse
    // sands' bands lie near Roscoe's angle 45 + psi/2 rather than Coulomb's 45 + phi/2
    // (Arthur et al. 1977; Vardoulakis 1980). Over the packings that localise, the band is
    // steeper than the plane of maximum shear stress (45 deg), no steeper than Arthur's angle
    // (their mean) and nearer Roscoe's than Coulomb's; within two standard errors of Roscoe's
    // angle. Measured over 6 packings: 48.2-56.6 deg, mean 51.7, against Roscoe 53.5, Arthur
    // 58.6, Coulomb 64.0.
    const Stats angle = stats(inclination), ro = stats(roscoe), ar = stats(arthur), co = stats(coulomb);
    std::cout << "band inclination over " << angle.n << " packings: " << angle.mean << " +- " << angle.se
              << " deg (Roscoe " << ro.mean << ", Arthur " << ar.mean << ", Coulomb " << co.mean << ")\n";
    EXPECT_GT(angle.mean, 45.0);
    EXPECT_LT(angle.mean, ar.mean);
    EXPECT_LT(std::abs(angle.mean - ro.mean), std::abs(angle.mean - co.mean));
    EXPECT_LT(std::abs(angle.mean - ro.mean), 2 * angle.se + 2 * ro.se) << "mean band inclination against Roscoe's angle";
    for (double a : inclination) EXPECT_LT(a, co.mean) << "a band steeper than Coulomb's angle";

    // Contrast and softening, packing by packing and on average.
    const Stats contrast = stats(contrastGap), softening = stats(softeningGap);
    std::cout << "mean contrast after onset, membrane minus rigid: " << contrast.mean << " +- " << contrast.se
              << "; q_res/q_peak, rigid minus membrane: " << softening.mean << " +- " << softening.se << "\n";
    EXPECT_GT(contrast.mean, 0.15);
    EXPECT_GT(contrast.mean - 2 * contrast.se, 0.0);
    EXPECT_GT(softening.mean, 0.1);
    EXPECT_GT(softening.mean - 2 * softening.se, 0.0);
}

}  // namespace
}  // namespace triaxlab
