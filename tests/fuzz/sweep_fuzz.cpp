// Fuzz target: a sweep file (io::loadSweep, which also expands and validates every case) whose
// base is the paper's preset, named "base.json" beside it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string base = triaxlab::fuzz::scratchFile(
        "base.json", triaxlab::io::readInputFile(TRIAXLAB_SOURCE_DIR "/resources/presets/hai-duong-paper.json", "preset"));
    const std::string path = triaxlab::fuzz::scratchFile("sweep.json", std::string_view(reinterpret_cast<const char*>(data), size));
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::io::loadSweep(path); });
    return 0;
}
