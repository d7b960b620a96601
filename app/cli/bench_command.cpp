// `bench`: particle-steps per second of the step loop on dense packings, per size and thread
// count. The packing is made once per size by the lab's own generator (narrow grading, jammed
// by growth in fixed walls, relaxed under a 100 kPa servo), then stepped under constant walls.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "commands.h"
#include "triaxlab/triaxial_test.h"

namespace triaxlab::cli {
namespace {

SimulationConfig benchConfig(long particles) {
    SimulationConfig c;
    c.name = "bench";
    c.grainSize.sieveSize_mm = {2.0, 3.0};
    c.grainSize.passing_pct = {0.0, 100.0};
    c.grainSize.tailCut_pct = 0;
    c.grainSize.upscaling = 1.0;
    c.specimen.porosity = 0.37;
    const double meanVolume = std::numbers::pi / 6.0 * (std::pow(3e-3, 4) - std::pow(2e-3, 4)) / (4 * 1e-3);
    const double volume = particles * meanVolume / (1 - c.specimen.porosity);
    const double diameter = std::cbrt(2.0 * volume / std::numbers::pi);   // H = 2 D
    c.specimen.diameter_mm = diameter * 1e3;
    c.specimen.height_mm = 2 * diameter * 1e3;
    c.protocol.confining_kPa = {100};
    c.protocol.growthStages = 8;
    c.protocol.relaxSteps = 200;
    c.protocol.consolidationMaxSteps = 1000000;
    return c;
}

}  // namespace

int benchCommand(const BenchOptions& options) {
    nlohmann::json runs = nlohmann::json::array();
    std::printf("%10s %8s %22s %22s %12s\n", "particles", "threads", "particle_steps_per_s", "contacts_per_particle", "steps");
    for (long n : options.sizes) {
        TriaxialTest test(benchConfig(n));
        test.world().setThreads(2);
        test.advance(1LL << 40, true);            // generation
        test.advance(3000);                        // relax under the servo
        if (test.stage() == Stage::Failed) {
            std::fprintf(stderr, "bench: packing of %ld failed: %s\n", n, test.failure().c_str());
            return 1;
        }
        const long actual = static_cast<long>(test.world().particles().size());
        const int steps = options.steps > 0 ? options.steps : static_cast<int>(std::clamp(1e8 / actual, 200.0, 2000.0));
        for (int threads : options.threads) {
            World world = test.world();
            world.setThreads(threads);
            for (int s = 0; s < 20; ++s) world.step();   // warm caches and the pair list
            const auto t0 = std::chrono::steady_clock::now();
            for (int s = 0; s < steps; ++s) world.step();
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double rate = double(actual) * steps / secs;
            const double cpp = 2.0 * double(world.particleContacts()) / actual;
            std::printf("%10ld %8d %22.0f %22.2f %12d\n", actual, threads, rate, cpp, steps);
            std::fflush(stdout);
            runs.push_back({{"particles", actual}, {"threads", threads}, {"particle_steps_per_s", rate},
                            {"contacts_per_particle", cpp}, {"steps", steps}, {"seconds", secs},
                            {"pairs_in_list", world.neighbours().pairCount()}});
        }
    }
    if (!options.json.empty()) {
        std::ofstream out(options.json);
        out << nlohmann::json{{"runs", runs}}.dump(2) << "\n";
    }
    return 0;
}

}  // namespace triaxlab::cli
