#pragma once
// Files in and out, safely. Inputs are read only from regular files of bounded size (a device,
// a FIFO or a folder is refused before anything is read). Results are written whole or not at
// all: the text goes to a temporary file beside the target, the stream is checked after it is
// closed, and a rename puts it in place, so a reader never sees a torn file and an earlier
// result survives a failed write. Output locations are checked before any work starts.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace triaxlab::io {

/// Largest input file read by default (configs, sweep files, measurements, states) [bytes].
inline constexpr std::uintmax_t kMaxInputBytes = 256ull << 20;

/// The whole text of an input file. ConfigError (bad input) naming the file when it is
/// missing, not a regular file, larger than `maxBytes` or unreadable; `what` says what the
/// file was meant to be ("configuration", "measurement file"...).
std::string readInputFile(const std::string& path, const char* what, std::uintmax_t maxBytes = kMaxInputBytes);

/// ConfigError unless `path` names a regular file (or nothing yet) that can be read: for
/// readers that open the file themselves (VTK).
void checkInputFile(const std::string& path, const char* what, std::uintmax_t maxBytes = kMaxInputBytes);

/// A result file written whole or not at all. Write into stream(), then commit(): close,
/// check, sync to the disk, rename over `path` (and sync its folder). Without commit() the temporary file is removed and `path` is
/// left as it was. Errors are std::runtime_error naming the file and the system's reason.
class AtomicFile {
public:
    explicit AtomicFile(std::filesystem::path path);
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    ~AtomicFile();
    std::ostream& stream() { return m_out; }
    void commit();
    const std::filesystem::path& path() const { return m_path; }

private:
    std::filesystem::path m_path, m_temporary;
    std::ofstream m_out;
    bool m_done = false;
};

/// writeFileAtomically(path, text): AtomicFile in one call.
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);

/// A path to write an output to later (a `--json`, `--plot`...): before any work, ConfigError
/// naming `option` unless it is non-empty, not an existing folder, device or FIFO, and its
/// folder exists and takes a new file (tried by creating and removing one).
void checkOutputFile(const std::string& path, const char* option);

/// A folder to write results into: created when missing, then tried with a file as
/// checkOutputFile does. ConfigError naming `option` when it cannot be.
void checkOutputFolder(const std::string& dir, const char* option);

/// A 64-bit FNV-1a digest of `text`, as 16 hex digits (the integrity check of stored results).
std::string digest(std::string_view text);
/// The same digest taken piece by piece: add() the bytes in order, then hex().
class Digest {
public:
    void add(const void* data, std::size_t bytes) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < bytes; ++i) m_h = (m_h ^ b[i]) * 1099511628211ull;
    }
    std::string hex() const;
private:
    std::uint64_t m_h = 1469598103934665603ull;
};

}  // namespace triaxlab::io
