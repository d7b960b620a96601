// Fuzz target: a laboratory CSV (io::readMeasuredCsv), as `compare`, `diagnose` and
// `calibrate` read it.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "triaxlab/io/measurements.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = triaxlab::fuzz::scratchFile("lab.csv", std::string_view(reinterpret_cast<const char*>(data), size));
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::io::readMeasuredCsv(path); });
    return 0;
}
