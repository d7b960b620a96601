// Fuzz target: a particle state (*_particles.vtp) as `band` and `snapshot` read it
// (render::readSnapshotVtp). The input is the state, optionally followed by a line
// "%%membrane" and the membrane file that is then written beside it (*_membrane.vtp).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "triaxlab/render/state_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::string_view marker = "\n%%membrane\n";
    const std::size_t at = input.find(marker);
    const std::string path = triaxlab::fuzz::scratchFile("test_100kPa_particles.vtp", input.substr(0, at == std::string_view::npos ? input.size() : at + 1));
    if (at == std::string_view::npos) triaxlab::fuzz::removeScratchFile("test_100kPa_membrane.vtp");
    else triaxlab::fuzz::scratchFile("test_100kPa_membrane.vtp", input.substr(at + marker.size()));
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::render::readSnapshotVtp(path); });
    return 0;
}
