#pragma once
// What every fuzz target shares: the input written to a scratch file for readers that take a
// path, and the rule a reader must keep. A reader may refuse its input only with the project's
// ConfigError (bad input: a message naming the file, line and field, exit code 2); any other
// exception, a crash, a hang or a sanitizer report is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "triaxlab/config.h"

namespace triaxlab::fuzz {

/// A folder of this process's own for scratch files (in /dev/shm when there is one).
inline const std::filesystem::path& scratchFolder() {
    static const std::filesystem::path dir = [] {
        const std::filesystem::path base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
        std::filesystem::path d = base / ("triaxlab-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::atexit([] {
            std::error_code ignored;
            std::filesystem::remove_all(scratchFolder(), ignored);
        });
        return d;
    }();
    return dir;
}

/// Removes `name` from the scratch folder (a file an earlier input wrote).
inline void removeScratchFile(const std::string& name) {
    std::error_code ignored;
    std::filesystem::remove(scratchFolder() / name, ignored);
}

/// Writes `bytes` to `name` in the scratch folder and returns its path.
inline std::string scratchFile(const std::string& name, std::string_view bytes) {
    const std::filesystem::path p = scratchFolder() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write the scratch file %s\n", p.c_str());
        std::abort();
    }
    return p.string();
}

/// Runs `read`; a ConfigError is a clean refusal, anything else thrown aborts (a finding).
template <class Read>
void expectCleanRefusal(Read&& read) {
    try {
        read();
    } catch (const ConfigError&) {
        // bad input, reported as such
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz: the reader threw something other than a ConfigError: %s\n", e.what());
        std::abort();
    }
}

}  // namespace triaxlab::fuzz
