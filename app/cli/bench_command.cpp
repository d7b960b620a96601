// `bench`: particle-steps per second of the step loop on dense packings, per size, kernel,
// rolling mode and thread count. The packing is made once per size by the lab's own generator
// (narrow grading, jammed by growth in fixed walls, relaxed under a 100 kPa servo). The
// shearing kernel is what a triaxial test spends its time on: friction with tangential
// history, platens driven at the strain rate, the lateral servo, rotation blocked or the
// rolling spring. The consolidation kernel is frictionless with free rolling, every wall servo.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "commands.h"
#include "triaxlab/io/files.h"
#include "triaxlab/triaxial_protocol.h"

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
    // Grown to 0.37 in the cylinder and compacted frictionless, rolling freely: a dense packing,
    // the same since the first benchmarks (docs/speed.md).
    c.protocol.preparation = "friction";
    c.protocol.preparationFriction = 0;
    c.protocol.preparationRolling = "free";
    return c;
}

// The world of the prepared packing, set to run the kernel to be timed.
void setKernel(World& world, const SimulationConfig& config, const std::string& kernel, const std::string& rolling) {
    StepSettings& s = world.settings();
    WallSystem& w = world.walls();
    if (kernel == "consolidation") {
        s.friction = 0;
        s.rolling = RollingMode::Free;
        return;
    }
    s.friction = config.material.friction;
    s.rolling = rolling == "blocked" ? RollingMode::Blocked : (rolling == "free" ? RollingMode::Free : RollingMode::Spring);
    s.rollingFriction = config.contact.rollingFriction;
    if (s.rolling == RollingMode::Blocked)
        for (Vec3& omega : world.particles().angularVelocity) omega.setZero();
    const double speed = 0.5 * config.protocol.strainRate * w.height();
    w.platenMode = WallMode::Velocity;
    w.bottomVelocity = speed;
    w.topVelocity = -speed;
}

long peakResidentBytes() {
    std::ifstream status("/proc/self/status");
    std::string key;
    long kb = 0;
    while (status >> key)
        if (key == "VmHWM:") {
            status >> kb;
            break;
        }
    return kb * 1024;
}

}  // namespace

int benchCommand(const BenchOptions& options) {
    if (!options.json.empty()) io::checkOutputFile(options.json, "--json");
    nlohmann::json runs = nlohmann::json::array();
    std::printf("batch kernel of this machine: %s (dry Hertz-Mindlin, rotation blocked; others pair by pair)\n", batchKernel());
    std::printf("%10s %14s %9s %8s %14s %9s %6s %6s %6s %6s %8s %7s\n", "particles", "kernel", "rolling", "threads",
                "p-steps/s", "contacts", "nbr%", "force%", "integ%", "walls%", "B/part", "steps");
    for (long n : options.sizes) {
        const SimulationConfig config = benchConfig(n);
        TriaxialTest test(config);
        test.world().setThreads(*std::max_element(options.threads.begin(), options.threads.end()));
        test.advance(1LL << 40, true);                 // generation
        test.advance(n > 500000 ? 500 : 3000);         // relax under the servo
        if (test.stage() == Stage::Failed) {
            std::fprintf(stderr, "bench: packing of %ld failed: %s\n", n, test.failure().c_str());
            return 1;
        }
        const long actual = static_cast<long>(test.world().particles().size());
        const int steps = options.steps > 0 ? options.steps : static_cast<int>(std::clamp(1e8 / actual, 200.0, 2000.0));
        for (const std::string& kernel : options.kernels) {
            const std::vector<std::string> modes = kernel == "shearing" ? options.rolling : std::vector<std::string>{"free"};
            for (const std::string& rolling : modes)
                for (int threads : options.threads) {
                    World world = test.world();
                    setKernel(world, config, kernel, rolling);
                    world.setThreads(threads);
                    for (int s = 0; s < 20; ++s) world.step();   // warm caches, the pair list, the history
                    const StepProfile before = world.profile();
                    const auto t0 = std::chrono::steady_clock::now();
                    for (int s = 0; s < steps; ++s) world.step();
                    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                    if (world.instability().detected) {
                        std::fprintf(stderr, "bench: %s\n", world.instability().message.c_str());
                        return 1;
                    }
                    const StepProfile& after = world.profile();
                    const double nbr = after.neighbours - before.neighbours, force = after.contacts - before.contacts + after.assemble - before.assemble,
                                 integ = after.integrate - before.integrate, walls = after.walls - before.walls;
                    const double total = nbr + force + integ + walls;
                    const double rate = double(actual) * steps / secs;
                    const double cpp = 2.0 * double(world.particleContacts()) / actual;
                    const double bytes = double(world.memoryBytes()) / actual;
                    std::printf("%10ld %14s %9s %8d %14.4g %9.2f %6.1f %6.1f %6.1f %6.1f %8.0f %7d\n", actual, kernel.c_str(), rolling.c_str(),
                                threads, rate, cpp, 100 * nbr / total, 100 * force / total, 100 * integ / total, 100 * walls / total, bytes, steps);
                    std::fflush(stdout);
                    runs.push_back({{"particles", actual}, {"threads", threads}, {"kernel", kernel}, {"rolling", rolling},
                                    {"particle_steps_per_s", rate}, {"contacts_per_particle", cpp}, {"steps", steps},
                                    {"seconds", secs}, {"pairs_in_list", world.neighbours().pairCount()},
                                    {"rebuilds", after.rebuilds - before.rebuilds},
                                    // Which force loop did the pairs: the batch kernel (its version) or the pair-by-pair loop.
                                    {"pair_loop", after.batchSteps - before.batchSteps == steps ? std::string("batch ") + batchKernel() : std::string("pair by pair")},
                                    {"world_bytes_per_particle", bytes}, {"peak_rss_bytes", peakResidentBytes()},
                                    {"share", {{"neighbours", nbr / total}, {"forces", force / total},
                                               {"integrate", integ / total}, {"walls", walls / total}}}});
                }
        }
    }
    if (!options.json.empty()) {
        io::writeFileAtomically(options.json, nlohmann::json{{"runs", runs}}.dump(2) + "\n");
    }
    return 0;
}

}  // namespace triaxlab::cli
