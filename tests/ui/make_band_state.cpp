// make_band_state OUT_DIR: writes two particle states for the headless snapshot checks, a
// lattice specimen with a shear band planted at 60 deg to the horizontal, once inside a
// membrane (band_membrane_particles.vtp + band_membrane_membrane.vtp) and once without
// (band_rigid_particles.vtp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "band_specimen.h"
#include "triaxlab/io/writers.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_band_state OUT_DIR\n");
        return 2;
    }
    using namespace triaxlab;
    std::filesystem::create_directories(argv[1]);
    const std::string dir = argv[1];
    Snapshot s = test::latticeSpecimen();
    const double a = 60 * std::numbers::pi / 180;
    test::plantBand(s, Vec3(0, 0, 0.020), Vec3(std::sin(a), 0, std::cos(a)), 0.004, 0.002);
    std::filesystem::remove(dir + "/band_rigid_membrane.vtp");
    io::writeParticlesVtp(dir + "/band_rigid_particles.vtp", s);
    s.walls.membrane.build(0.0105, 0.0, 0.040, 0.002);
    io::writeParticlesVtp(dir + "/band_membrane_particles.vtp", s);
    std::printf("wrote %s/band_{rigid,membrane}_particles.vtp (%zu spheres, %zu membrane triangles)\n", dir.c_str(),
                s.position.size(), s.walls.membrane.triangles.size());
    return 0;
}
