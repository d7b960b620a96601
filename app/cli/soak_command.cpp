// `soak`: one long drained shear with the energy ledger (triaxlab/energy.h) and the force
// balance reported as it goes. The config's specimen (scaled to --spheres) is prepared and
// consolidated at its first confining stress, then sheared to the config's final strain in
// --steps steps (the strain rate is set for it). Every report row says where the walls' work
// went and what is left over (the residual), and whether the forces balance: the platens
// against each other, the grains' average stress against the walls', the net force on each
// grain against its contact forces. The run fails (exit 1) when the residual exceeds its bound.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "commands.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/output_folder.h"
#include "triaxlab/io/resources.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::cli {
namespace {

// The config with its grains scaled (grain_size.upscaling) to about `spheres` spheres.
SimulationConfig scaledTo(SimulationConfig c, std::int64_t spheres) {
    for (int pass = 0; pass < 3; ++pass) {
        const std::int64_t n = nominalDistribution(c).particleCount();
        if (n <= 0) throw ConfigError("grain_size", "soak: the grain size curve gives no spheres");
        c.grainSize.upscaling *= std::cbrt(static_cast<double>(n) / static_cast<double>(spheres));
    }
    return c;
}

struct Row {
    std::int64_t step = 0;
    double axialStrain = 0;
    EnergyBalance energy;
    double platenImbalance = 0;   ///< |F_bottom - F_top| / their mean [-]
    double axialStressGap = 0;    ///< (sigma_zz of the grains - sigma_1) / sigma_1 [-]
    double lateralStressGap = 0;  ///< ((sigma_xx + sigma_yy) / 2 of the grains - sigma_3) / sigma_3 [-]
    double unbalanced = 0;        ///< mean |net force| / mean |contact force| [-]
    double inertialNumber = 0;    ///< eps_rate d50 sqrt(rho / p) [-]
};

const char* const kCsvHeader =
    "step,axial_strain,boundary_work_J,kinetic_J,normal_strain_J,tangential_strain_J,rolling_strain_J,wall_strain_J,"
    "local_damping_J,viscous_damping_J,friction_slip_J,platen_slip_J,rolling_slip_J,blocked_spin_J,residual_J,"
    "residual_over_work,platen_imbalance,axial_stress_gap,lateral_stress_gap,unbalanced_ratio,inertial_number\n";

std::string csvRow(const Row& r) {
    std::ostringstream out;
    out.precision(10);
    const EnergyTallies& t = r.energy.tallies;
    const StoredEnergy& e = r.energy.now;
    out << r.step << ',' << r.axialStrain << ',' << t.boundaryWork << ',' << e.kinetic << ',' << e.normal << ',' << e.tangential << ','
        << e.rolling << ',' << e.walls << ',' << t.localDamping << ',' << t.viscousDamping << ',' << t.frictionSlip << ','
        << t.platenSlip << ',' << t.rollingSlip << ',' << t.blockedSpin << ',' << r.energy.residual() << ','
        << (t.boundaryWork != 0 ? r.energy.residual() / t.boundaryWork : 0.0) << ',' << r.platenImbalance << ',' << r.axialStressGap << ','
        << r.lateralStressGap << ',' << r.unbalanced << ',' << r.inertialNumber << '\n';
    return out.str();
}

Row rowOf(const TriaxialTest& test, std::int64_t step0) {
    Row r;
    const World& w = test.world();
    const Measurement m = test.measure();
    r.step = w.stepCount() - step0;
    r.axialStrain = m.wallAxialStrain;
    r.energy = w.energyBalance();
    const WallSystem& walls = w.walls();
    const double platens = 0.5 * (walls.bottomForce + walls.topForce);
    r.platenImbalance = platens > 0 ? std::abs(walls.bottomForce - walls.topForce) / platens : 0.0;
    r.axialStressGap = m.sigma1 > 0 ? (m.particleStress[2] - m.sigma1) / m.sigma1 : 0.0;
    r.lateralStressGap = m.sigma3 > 0 ? (0.5 * (m.particleStress[0] + m.particleStress[1]) - m.sigma3) / m.sigma3 : 0.0;
    r.unbalanced = m.unbalanced;
    // (measure() gives it while shearing; the row after the last step takes the last output's)
    r.inertialNumber = test.stage() == Stage::Shearing || test.measurements().empty() ? m.inertialNumber : test.measurements().back().inertialNumber;
    return r;
}

std::string duration(double seconds) {
    char buf[32];
    if (seconds >= 3600) std::snprintf(buf, sizeof buf, "%.0f h %02.0f min", std::floor(seconds / 3600), std::fmod(seconds, 3600) / 60);
    else if (seconds >= 60) std::snprintf(buf, sizeof buf, "%.0f min %02.0f s", std::floor(seconds / 60), std::fmod(seconds, 60));
    else std::snprintf(buf, sizeof buf, "%.0f s", seconds);
    return buf;
}

}  // namespace

int soakCommand(const SoakOptions& o) {
    using Clock = std::chrono::steady_clock;
    // (The default, a preset's name, has not been through the option's check.)
    const std::string path = io::resolveConfigArgument(o.config);
    SimulationConfig config = io::loadConfig(path.empty() ? o.config : path, o.overrides);
    // Refused before any work: what the ledger cannot account for, too many rows, an output
    // folder that cannot take the results.
    if (const std::string gaps = energyLedgerGaps(config); !gaps.empty())
        throw ConfigError("", "soak: the energy ledger does not cover " + gaps + "; leave it out of the config");
    const double steps = std::floor(o.steps);
    const std::int64_t every = o.reportEvery > 0 ? o.reportEvery : std::max<std::int64_t>(1, static_cast<std::int64_t>(steps / 200));
    constexpr double kMaxRows = 1e6;
    if (steps / static_cast<double>(every) > kMaxRows)
        throw ConfigError("", "--report-every " + std::to_string(every) + " gives " + std::to_string(static_cast<long long>(steps / every)) +
                                  " rows of " + std::to_string(static_cast<long long>(steps)) + " steps: at most 1000000");
    if (o.spheres > 0) config = scaledTo(config, o.spheres);
    config.protocol.confining_kPa.resize(1);
    io::prepareOutputFolder(o.outDir, o.force);
    // The strain rate that takes the shear to its final strain in --steps steps.
    {
        const TriaxialTest probe(config);
        World w = probe.world();
        w.particles().setRadiusScale(1.0);
        const double dt = w.stableTimeStep(config.protocol.timestepSafety);
        // (half a step's strain faster, so that rounding does not leave the last step one short)
        config.protocol.strainRate = config.protocol.finalAxialStrain_pct / 100.0 / (steps * dt) * (1 + 0.5 / steps);
    }
    const int cores = o.cores > 0 ? o.cores : std::max(1u, std::thread::hardware_concurrency());

    TriaxialTest test(config);
    test.world().setThreads(cores);
    const std::size_t spheres = test.world().particles().size();
    std::fprintf(stderr, "soak: %zu spheres, %.3g kPa, %.0f shearing steps to %.3g %% axial strain, %d thread(s)\n", spheres,
                 config.protocol.confining_kPa[0], steps, config.protocol.finalAxialStrain_pct, cores);
    const auto start = Clock::now();
    // Progress redrawn in place on a terminal, a line every 10 % in a log.
    const bool tty = isatty(fileno(stderr)) != 0;
    Stage shown = test.stage();
    while (test.stage() != Stage::Shearing && test.stage() != Stage::Failed && test.stage() != Stage::Finished) {
        test.advance(20000, true);
        if (!o.quiet && tty) std::fprintf(stderr, "\r  preparing: %-13s %3.0f %%   ", stageName(test.stage()), 100 * test.stageProgress());
        if (!o.quiet && !tty && test.stage() != shown) std::fprintf(stderr, "  preparing: %s done\n", stageName(shown));
        shown = test.stage();
    }
    if (!o.quiet && tty) std::fprintf(stderr, "\n");
    if (test.stage() != Stage::Shearing) {
        std::fprintf(stderr, "soak: the specimen was not prepared: %s\n", test.failure().c_str());
        return 1;
    }
    const double preparation = std::chrono::duration<double>(Clock::now() - start).count();

    World& world = test.world();
    world.startEnergyLedger();
    const std::int64_t step0 = world.stepCount();
    Row first = rowOf(test, step0), last = first;
    // The rows are appended as they come, one write each: an interrupted soak keeps them.
    const std::string csvPath = o.outDir + "/soak.csv";
    io::markIncomplete(o.outDir, "soak");
    std::ofstream csv(csvPath, std::ios::trunc);
    auto append = [&](const std::string& text) {
        csv << text << std::flush;
        if (!csv) throw std::runtime_error(csvPath + ": cannot write: " + std::strerror(errno));
    };
    append(std::string(kCsvHeader) + csvRow(first));
    const auto shearStart = Clock::now();
    // The residual is judged against the work done so far from 5 % of the steps on (before,
    // it is a ratio of two small numbers) and at the last row; NaN fails it.
    double worstResidual = 0, worstAfterHalf = 0;
    double worstImbalance = 0, worstAxialGap = 0, worstLateralGap = 0;
    bool finite = true;
    int lastDecile = -1;
    auto judge = [&](const Row& r, bool lastRow) {
        const double relative = r.energy.relativeResidual();
        if (!std::isfinite(relative) || !std::isfinite(r.energy.tallies.boundaryWork)) finite = false;
        if (r.step >= 0.05 * steps || lastRow) worstResidual = std::max(worstResidual, relative);
        if (r.step >= steps / 2) {
            worstAfterHalf = std::max(worstAfterHalf, relative);
            worstImbalance = std::max(worstImbalance, r.platenImbalance);
            worstAxialGap = std::max(worstAxialGap, std::abs(r.axialStressGap));
            worstLateralGap = std::max(worstLateralGap, std::abs(r.lateralStressGap));
        }
    };
    while (test.stage() == Stage::Shearing) {
        test.advance(every);
        last = rowOf(test, step0);
        const Row& r = last;
        judge(r, test.stage() != Stage::Shearing);
        const double work = r.energy.tallies.boundaryWork;
        append(csvRow(r));
        const double done = std::min(1.0, static_cast<double>(r.step) / steps);
        const int decile = static_cast<int>(10 * done);
        if (!o.quiet && (tty || decile != lastDecile)) {
            lastDecile = decile;
            const double elapsed = std::chrono::duration<double>(Clock::now() - shearStart).count();
            std::fprintf(stderr, "%s  shearing %5.1f %%  eps_a %.2f %%  work %.4g J  residual %+.2e of it  %s left%s", tty ? "\r" : "",
                         100 * done, 100 * r.axialStrain, work, work != 0 ? r.energy.residual() / work : 0.0,
                         done > 0 ? duration(elapsed * (1 - done) / done).c_str() : "?", tty ? "   " : "\n");
        }
    }
    if (!o.quiet && tty) std::fprintf(stderr, "\n");
    const double shearing = std::chrono::duration<double>(Clock::now() - shearStart).count();
    csv.close();
    if (!csv) throw std::runtime_error(csvPath + ": cannot write: " + std::strerror(errno));
    const bool failed = test.stage() == Stage::Failed;
    const bool withinBound = finite && worstResidual <= o.maxResidual;

    nlohmann::ordered_json j;
    j["spheres"] = spheres;
    j["threads"] = cores;
    j["confining_kPa"] = config.protocol.confining_kPa[0];
    j["shearing_steps"] = last.step;
    j["time_step_s"] = world.timeStep();
    j["strain_rate_per_s"] = config.protocol.strainRate;
    j["final_axial_strain"] = last.axialStrain;
    j["preparation_s"] = preparation;
    j["shearing_s"] = shearing;
    j["particle_steps_per_s"] = shearing > 0 ? static_cast<double>(spheres) * static_cast<double>(last.step) / shearing : 0.0;
    j["boundary_work_J"] = last.energy.tallies.boundaryWork;
    j["stored_change_J"] = last.energy.now.total() - last.energy.start.total();
    j["losses_J"] = {{"local_damping", last.energy.tallies.localDamping},   {"viscous_damping", last.energy.tallies.viscousDamping},
                     {"friction_slip", last.energy.tallies.frictionSlip},   {"platen_slip", last.energy.tallies.platenSlip},
                     {"rolling_slip", last.energy.tallies.rollingSlip},     {"blocked_spin", last.energy.tallies.blockedSpin}};
    j["friction_slip_share"] = last.energy.tallies.boundaryWork > 0 ? last.energy.tallies.frictionSlip / last.energy.tallies.boundaryWork : 0.0;
    j["residual_J"] = last.energy.residual();
    j["residual_over_work_final"] = last.energy.relativeResidual();
    j["residual_over_work_max"] = worstResidual;
    j["residual_over_work_max_second_half"] = worstAfterHalf;
    j["residual_bound"] = o.maxResidual;
    j["platen_imbalance_max_second_half"] = worstImbalance;
    j["axial_stress_gap_max_second_half"] = worstAxialGap;
    j["lateral_stress_gap_max_second_half"] = worstLateralGap;
    j["unbalanced_ratio_final"] = last.unbalanced;
    const double inertialMax = test.maxInertialNumber();   // over every output of the shear
    j["inertial_number_max"] = inertialMax;
    j["quasi_static"] = test.quasiStatic();
    j["failure"] = failed ? test.failure() : "";
    j["passed"] = !failed && withinBound;
    io::writeFileAtomically(o.outDir + "/soak.json", j.dump(2) + "\n");
    io::markComplete(o.outDir);

    std::printf("soak: %zu spheres, %lld shearing steps in %s (%.3g particle-steps/s), eps_a %.2f %%\n", spheres,
                static_cast<long long>(last.step), duration(shearing).c_str(), j["particle_steps_per_s"].get<double>(),
                100 * last.axialStrain);
    std::printf("  boundary work %.6g J = stored change %.6g J + losses %.6g J + residual %.3g J (%.2e of the work; "
                "largest %.2e, bound %.2e)\n",
                last.energy.tallies.boundaryWork, j["stored_change_J"].get<double>(), last.energy.tallies.losses(), last.energy.residual(),
                last.energy.relativeResidual(), worstResidual, o.maxResidual);
    std::printf("  second half: platens differ by at most %.2e, the grains' stress differs from the walls' by at most %.2e "
                "(axial), %.2e (lateral)\n", worstImbalance, worstAxialGap, worstLateralGap);
    std::printf("  inertial number at most %.2e (%s)\n", inertialMax,
                inertialMax <= config.protocol.maxInertialNumber ? "quasi-static" : "NOT quasi-static: fewer steps shear too fast");
    std::printf("  rows in %s/soak.csv, summary in %s/soak.json\n", o.outDir.c_str(), o.outDir.c_str());
    if (failed) {
        std::fprintf(stderr, "soak: the test failed: %s\n", test.failure().c_str());
        return 1;
    }
    if (!withinBound) {
        char reached[32] = "a non-finite value";
        if (finite) std::snprintf(reached, sizeof reached, "%.2e", worstResidual);
        std::fprintf(stderr, "soak: the energy residual reached %s of the walls' work, above the bound %.2e\n", reached, o.maxResidual);
        return 1;
    }
    return 0;
}

}  // namespace triaxlab::cli
