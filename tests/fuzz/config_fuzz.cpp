// Fuzz target: a configuration document (io::parseConfig), as `run CONFIG` reads it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "triaxlab/io/config_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::io::parseConfig(text, "fuzz.json"); });
    return 0;
}
