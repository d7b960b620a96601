#include "triaxlab/io/files.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <fcntl.h>
#include <unistd.h>

#include "triaxlab/config.h"

namespace triaxlab::io {
namespace fs = std::filesystem;

namespace {

std::string reason() { return errno != 0 ? std::strerror(errno) : "No space left on the device, or an I/O error"; }

// What a path is when it is not a regular file, for the refusal.
const char* kindOf(const fs::file_status& s) {
    switch (s.type()) {
        case fs::file_type::directory: return "a folder";
        case fs::file_type::fifo: return "a FIFO";
        case fs::file_type::character:
        case fs::file_type::block: return "a device";
        case fs::file_type::socket: return "a socket";
        default: return "not a regular file";
    }
}

// A name beside `target` that no other writer of this process or another one uses.
fs::path temporaryBeside(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    return fs::path(target).concat(".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

}  // namespace

void checkInputFile(const std::string& path, const char* what, std::uintmax_t maxBytes) {
    std::error_code ec;
    const fs::file_status s = fs::status(path, ec);
    if (ec || !fs::exists(s)) throw ConfigError("", path + ": cannot open the " + what + ": no such file");
    if (!fs::is_regular_file(s)) throw ConfigError("", path + ": cannot read the " + what + ": it is " + kindOf(s));
    const std::uintmax_t bytes = fs::file_size(path, ec);
    if (!ec && bytes > maxBytes)
        throw ConfigError("", path + ": the " + what + " is " + std::to_string(bytes >> 20) + " MiB, more than the " +
                                  std::to_string(maxBytes >> 20) + " MiB this reader takes");
}

std::string readInputFile(const std::string& path, const char* what, std::uintmax_t maxBytes) {
    checkInputFile(path, what, maxBytes);
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError("", path + ": cannot open the " + what + ": " + reason());
    std::string text;
    text.resize(static_cast<std::size_t>(fs::file_size(path)));
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (in.bad() || static_cast<std::size_t>(in.gcount()) != text.size())
        throw ConfigError("", path + ": cannot read the " + what + ": " + reason());
    return text;
}

AtomicFile::AtomicFile(fs::path path) : m_path(std::move(path)), m_temporary(temporaryBeside(m_path)) {
    errno = 0;
    m_out.open(m_temporary, std::ios::binary | std::ios::trunc);
    if (!m_out) throw std::runtime_error(m_path.string() + ": cannot write: " + reason());
}

AtomicFile::~AtomicFile() {
    if (m_done) return;
    m_out.close();
    std::error_code ignored;
    fs::remove(m_temporary, ignored);
}

void AtomicFile::commit() {
    errno = 0;
    m_out.flush();
    m_out.close();
    bool written = !m_out.fail();
    if (written) {
        // On the disk before it replaces the earlier file: a power cut after the rename must
        // not leave an empty file where a result was (the rename itself is then made durable
        // by syncing the folder).
        const int fd = ::open(m_temporary.c_str(), O_RDONLY | O_CLOEXEC);
        written = fd >= 0 && ::fsync(fd) == 0;
        if (fd >= 0) ::close(fd);
    }
    std::error_code ec;
    if (!written) {
        const std::string why = reason();
        fs::remove(m_temporary, ec);
        m_done = true;
        throw std::runtime_error(m_path.string() + ": write failed (" + why + "); the file was left as it was");
    }
    fs::rename(m_temporary, m_path, ec);
    m_done = true;
    if (ec) {
        fs::remove(m_temporary, ec);
        throw std::runtime_error(m_path.string() + ": cannot put the written file in place: " + ec.message());
    }
    const fs::path folder = m_path.has_parent_path() ? m_path.parent_path() : fs::path(".");
    if (const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
        ::fsync(dir);   // best effort: some file systems cannot sync a folder
        ::close(dir);
    }
}

void writeFileAtomically(const fs::path& path, std::string_view text) {
    AtomicFile file(path);
    file.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
    file.commit();
}

namespace {
void tryWritingInto(const fs::path& dir, const std::string& what) {
    const fs::path probe = temporaryBeside(dir / ".triaxlab-write-check");
    errno = 0;
    {
        std::ofstream out(probe);
        if (!out) throw ConfigError("", what + ": cannot write into " + (dir.empty() ? "." : dir.string()) + ": " + reason());
    }
    std::error_code ignored;
    fs::remove(probe, ignored);
}
}  // namespace

void checkOutputFile(const std::string& path, const char* option) {
    const std::string what = std::string(option) + " " + path;
    if (path.empty()) throw ConfigError("", std::string(option) + ": an empty path");
    std::error_code ec;
    const fs::file_status s = fs::status(path, ec);
    if (fs::exists(s) && !fs::is_regular_file(s)) throw ConfigError("", what + ": it is " + kindOf(s) + ", not a file to write");
    const fs::path folder = fs::path(path).parent_path();
    if (!folder.empty() && !fs::is_directory(folder, ec))
        throw ConfigError("", what + ": the folder " + folder.string() + " does not exist");
    tryWritingInto(folder.empty() ? fs::path(".") : folder, what);
}

void checkOutputFolder(const std::string& dir, const char* option) {
    const std::string what = std::string(option) + " " + dir;
    if (dir.empty()) throw ConfigError("", std::string(option) + ": an empty path");
    std::error_code ec;
    const fs::file_status s = fs::status(dir, ec);
    if (fs::exists(s) && !fs::is_directory(s)) throw ConfigError("", what + ": it is " + kindOf(s) + ", not a folder");
    fs::create_directories(dir, ec);
    if (ec) throw ConfigError("", what + ": cannot create the folder: " + ec.message());
    tryWritingInto(dir, what);
}

std::string Digest::hex() const {
    std::ostringstream s;
    s << std::hex << std::setw(16) << std::setfill('0') << m_h;
    return s.str();
}

std::string digest(std::string_view text) {
    Digest d;
    d.add(text.data(), text.size());
    return d.hex();
}

}  // namespace triaxlab::io
