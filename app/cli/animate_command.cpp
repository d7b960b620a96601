// `animate`: the PNG frames of `run --snapshot-every` as one video, encoded by ffmpeg run as a
// subprocess (no shell, so folder names need no quoting).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "triaxlab/io/files.h"
#include "commands.h"
#include "triaxlab/config.h"

extern char** environ;

namespace triaxlab::cli {
namespace {

namespace fs = std::filesystem;

std::string findOnPath(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "";
    std::size_t start = 0;
    while (start <= dirs.size()) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const std::string dir = dirs.substr(start, end - start);
        const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
        if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate.string();
        start = end + 1;
    }
    return {};
}

// glob(3) pattern matching exactly this folder's frame_*.png: the folder's own glob characters
// are escaped.
std::string framePattern(const fs::path& dir) {
    std::string escaped;
    for (char c : dir.string()) {
        if (c == '*' || c == '?' || c == '[' || c == ']' || c == '\\') escaped += '\\';
        escaped += c;
    }
    return escaped + "/frame_*.png";
}

// The width and height of a PNG file from its IHDR chunk; nothing when it is not a PNG.
std::optional<std::pair<std::uint32_t, std::uint32_t>> pngSize(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char head[24] = {};
    if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return std::nullopt;
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (std::memcmp(head, signature, 8) != 0 || std::memcmp(head + 12, "IHDR", 4) != 0) return std::nullopt;
    auto word = [&](int at) {
        return std::uint32_t(head[at]) << 24 | std::uint32_t(head[at + 1]) << 16 | std::uint32_t(head[at + 2]) << 8 | head[at + 3];
    };
    if (word(16) == 0 || word(20) == 0) return std::nullopt;
    return std::pair{word(16), word(20)};
}

int runProcess(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (const int rc = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ); rc != 0)
        throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw std::runtime_error("waiting for " + args[0] + ": " + std::strerror(errno));
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

int animateCommand(const AnimateOptions& o) {
    const fs::path dir(o.framesDir);
    std::size_t frames = 0;
    std::pair<std::uint32_t, std::uint32_t> size{0, 0};
    std::string first;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (!(e.is_regular_file() && name.starts_with("frame_") && name.ends_with(".png"))) continue;
        ++frames;
        // Every frame a PNG of one size, checked here so that a damaged frame is named (ffmpeg
        // would stop with its own message half-way through the video).
        const auto frameSize = pngSize(e.path());
        if (!frameSize)
            throw ConfigError::located("frames", e.path().string() + ": not a PNG image (a damaged frame? write the frames again)");
        if (first.empty()) {
            size = *frameSize, first = e.path().string();
        } else if (*frameSize != size) {
            throw ConfigError::located("frames", e.path().string() + ": " + std::to_string(frameSize->first) + "x" + std::to_string(frameSize->second) +
                                                     " pixels, but " + first + " has " + std::to_string(size.first) + "x" + std::to_string(size.second) +
                                                     " (the frames of one video have one size)");
        }
    }
    if (frames == 0)
        throw ConfigError("frames", o.framesDir + " holds no frame_*.png (write them with triaxlab-cli run --snapshot-every N; "
                                                  "they go to OUT/frames_<sigma3>kPa/)");
    io::checkOutputFile(o.out, "--out");
    static const std::set<std::string> containers{".mp4", ".mkv", ".webm", ".gif", ".mov", ".avi"};
    if (!containers.count(fs::path(o.out).extension().string()))
        throw ConfigError::located("--out", "--out " + o.out + ": not a video file name (.mp4, .mkv, .webm, .gif, .mov, .avi)");
    const std::string ffmpeg = findOnPath("ffmpeg");
    if (ffmpeg.empty())
        throw std::runtime_error("ffmpeg is not on PATH: install it to make animations "
                                 "(Debian: apt-get install --no-install-recommends ffmpeg)");
    char fps[32];
    std::snprintf(fps, sizeof fps, "%g", o.fps);
    std::vector<std::string> args{ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-framerate", fps,
                                  "-pattern_type", "glob", "-i", framePattern(dir)};
    const std::string ext = fs::path(o.out).extension().string();
    if (ext != ".gif") {
        // H.264 and most players want even sizes and 4:2:0 chroma.
        args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p"});
    }
    args.push_back(o.out);
    const int rc = runProcess(args);
    if (rc != 0) throw std::runtime_error("ffmpeg failed (exit code " + std::to_string(rc) + ") writing " + o.out);
    if (!fs::exists(o.out) || fs::file_size(o.out) == 0) throw std::runtime_error("ffmpeg wrote no " + o.out);
    std::printf("wrote %s (%zu frames at %s fps, %.1f s)\n", o.out.c_str(), frames, fps, frames / o.fps);
    return 0;
}

}  // namespace triaxlab::cli
