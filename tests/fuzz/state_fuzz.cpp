// Fuzz target: a particle state (*_particles.vtp) as `band` and `snapshot` read it
// (render::readSnapshotVtp; the membrane file beside it is left out).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "triaxlab/render/state_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path =
        triaxlab::fuzz::scratchFile("test_100kPa_particles.vtp", std::string_view(reinterpret_cast<const char*>(data), size));
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::render::readSnapshotVtp(path); });
    return 0;
}
