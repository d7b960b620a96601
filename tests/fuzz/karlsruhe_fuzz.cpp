// Fuzz target: a Karlsruhe TMD*.dat file and its tests.csv (io::readKarlsruheDat). The input
// is the .dat file, optionally followed by a line "%%tests.csv" and the tests table; without
// that line the data set's own table is used.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/measurements.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string table =
        triaxlab::io::readInputFile(TRIAXLAB_SOURCE_DIR "/resources/data/karlsruhe-fine-sand/tests.csv", "tests table");
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::string_view marker = "\n%%tests.csv\n";
    const std::size_t at = input.find(marker);
    const std::string_view dat = at == std::string_view::npos ? input : input.substr(0, at + 1);
    const std::string_view tests = at == std::string_view::npos ? std::string_view(table) : input.substr(at + marker.size());
    const std::string path = triaxlab::fuzz::scratchFile("TMD7.dat", dat);
    triaxlab::fuzz::scratchFile("tests.csv", tests);
    triaxlab::fuzz::expectCleanRefusal([&] { (void)triaxlab::io::readKarlsruheDat(path); });
    return 0;
}
