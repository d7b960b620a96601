// Fuzz target: `--set path=value` overrides on the paper's preset, one override per input line.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string preset =
        triaxlab::io::readInputFile(TRIAXLAB_SOURCE_DIR "/resources/presets/hai-duong-paper.json", "preset");
    std::vector<std::string> overrides;
    std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
    for (std::string line; std::getline(lines, line);) overrides.push_back(line);
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::io::parseConfig(preset, "hai-duong-paper.json", overrides); });
    return 0;
}
