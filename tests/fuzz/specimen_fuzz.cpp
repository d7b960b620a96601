// Fuzz target: a specimen file (io::readSpecimen), as `run --from-specimen` reads it.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "triaxlab/io/specimen_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = triaxlab::fuzz::scratchFile("test_100kPa.specimen", std::string_view(reinterpret_cast<const char*>(data), size));
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::io::readSpecimen(path); });
    return 0;
}
