#include "triaxlab/io/resources.h"

#include <algorithm>
#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <vector>

#ifndef TRIAXLAB_SOURCE_RESOURCES
#define TRIAXLAB_SOURCE_RESOURCES ""
#endif

namespace triaxlab::io {
namespace fs = std::filesystem;

std::string resourceDir() {
    std::error_code ec;
    if (const char* env = std::getenv("TRIAXLAB_RESOURCES"); env && *env) return env;
    // Installed: the module holding this code (dladdr; the program itself for the CLI and the
    // GUI) is <prefix>/lib*/python3.X/site-packages/triaxlab*.so or <prefix>/bin/<program>;
    // its resources are <prefix>/share/triaxlab.
    std::vector<fs::path> places;
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&resourceDir), &info) != 0 && info.dli_fname && *info.dli_fname)
        places.push_back(fs::weakly_canonical(fs::path(info.dli_fname), ec));
    if (const fs::path exe = fs::read_symlink("/proc/self/exe", ec); !ec) places.push_back(exe);
    for (const fs::path& place : places) {
        const fs::path dir = place.parent_path();
        fs::path prefix;
        if (dir.filename() == "bin") prefix = dir.parent_path();
        else if (dir.filename() == "site-packages" || dir.filename() == "dist-packages") prefix = dir.parent_path().parent_path().parent_path();
        else continue;
        const fs::path installed = prefix / "share" / "triaxlab";
        if (fs::is_directory(installed / "presets", ec)) return installed.string();
    }
    const fs::path source = TRIAXLAB_SOURCE_RESOURCES;
    if (!source.empty() && fs::is_directory(source / "presets", ec)) return source.string();
    return "";
}

std::string resolveConfigArgument(const std::string& argument) {
    std::error_code ec;
    if (fs::exists(argument, ec)) return argument;
    const std::string dir = resourceDir();
    if (dir.empty() || argument.find('/') != std::string::npos) return "";
    const fs::path preset = fs::path(dir) / "presets" / (argument.ends_with(".json") ? argument : argument + ".json");
    return fs::is_regular_file(preset, ec) ? preset.string() : "";
}

std::string presetNames() {
    const std::string dir = resourceDir();
    std::vector<std::string> names;
    std::error_code ec;
    if (!dir.empty())
        for (const auto& e : fs::directory_iterator(fs::path(dir) / "presets", ec))
            if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    return all;
}

}  // namespace triaxlab::io
