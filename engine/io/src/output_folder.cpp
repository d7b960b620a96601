#include "triaxlab/io/output_folder.h"

#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <vector>

#include "triaxlab/config.h"
#include "triaxlab/io/files.h"
#include "triaxlab/version.h"

namespace triaxlab::io {
namespace fs = std::filesystem;

namespace {

// The files a run or a measurement set writes, by their exact names: test_<s3>kPa[_seed<k>]
// with the lab's suffixes, frames_<s3>kPa/ of --snapshot-every, and this program's temporary
// files (name.tmp-<pid>-<n>). A user's test_notes.txt or plots/ is none of them.
bool isTestFile(const std::string& name) {
    static const std::regex test(R"(test_-?[0-9]+kPa(_seed[0-9]+)?(\.csv|\.pvd|_particles\.vtp|\.specimen|_walls\.vtp|_membrane\.vtp|_series|_frames))");
    static const std::regex frames(R"(frames_-?[0-9]+kPa)");
    return std::regex_match(name, test) || std::regex_match(name, frames);
}

bool isOurTemporary(const std::string& name) {
    static const std::regex temporary(R"(.+\.tmp-[0-9]+-[0-9]+(\.png)?)");
    return std::regex_match(name, temporary);
}

// "a run of 'NAME' (100, 200, 400 kPa)", from the folder's summary.json.
std::string describeRun(const fs::path& summary) {
    try {
        const nlohmann::json s = nlohmann::json::parse(readInputFile(summary.string(), "summary"));
        std::set<long long> seen;
        std::string pressures;
        for (const auto& t : s.value("tests", nlohmann::json::array())) {
            if (!t.is_object() || !t.contains("sigma3_kPa") || !t["sigma3_kPa"].is_number()) continue;
            const long long p = std::llround(t["sigma3_kPa"].get<double>());
            if (seen.insert(p).second) pressures += (pressures.empty() ? "" : ", ") + std::to_string(p);
        }
        return "a run of '" + s.value("name", std::string("?")) + "'" + (pressures.empty() ? "" : " (" + pressures + " kPa)");
    } catch (const std::exception&) {
        return "a run whose summary.json cannot be read";
    }
}

}  // namespace

FolderContents inspectFolder(const std::string& dir) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) return {FolderKind::Missing, "nothing"};
    if (!fs::is_directory(dir, ec)) return {FolderKind::Other, "not a folder"};
    int entries = 0, testFiles = 0;
    bool summary = false, incomplete = false, sweep = false, cases = false;
    std::string example;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.find(".triaxlab-write-check") != std::string::npos) continue;
        ++entries;
        if (example.empty()) example = name;
        summary |= name == "summary.json";
        incomplete |= name == kIncompleteMarker;
        sweep |= name == "sweep.json";
        cases |= name == "cases" && e.is_directory(ec);
        testFiles += isTestFile(name);
    }
    if (ec) return {FolderKind::Other, "a folder that cannot be read (" + ec.message() + ")"};
    if (entries == 0) return {FolderKind::Empty, "nothing"};
    // A sweep writes sweep.json first; a folder named cases/ alone could be anyone's.
    if (sweep) return {FolderKind::Sweep, std::string("a sweep (sweep.json") + (cases ? ", cases/" : "") + ")"};
    if (incomplete) return {FolderKind::IncompleteRun, "an incomplete run (see its INCOMPLETE file)"};
    if (summary) return {FolderKind::Run, describeRun(fs::path(dir) / "summary.json")};
    if (testFiles > 0) return {FolderKind::MeasurementSet, std::to_string(testFiles) + " test files (a measurement set or part of a run)"};
    return {FolderKind::Other, std::to_string(entries) + " other entr" + (entries == 1 ? "y" : "ies") + " (" + example + (entries > 1 ? ", ..." : "") + ")"};
}

void prepareOutputFolder(const std::string& dir, bool replace, const char* option) {
    const FolderContents found = inspectFolder(dir);
    const std::string where = std::string(option) + " " + dir;
    if (found.kind == FolderKind::Sweep)
        throw ConfigError("", where + ": the folder holds " + found.description + "; write the run into another folder");
    std::error_code exists;
    if (fs::exists(dir, exists) && !fs::is_directory(dir, exists))
        throw ConfigError("", where + ": is a file, not a folder; choose a folder (it is created when missing)");
    if (found.kind != FolderKind::Missing && found.kind != FolderKind::Empty) {
        if (!replace)
            throw ConfigError("", where + ": the folder already holds " + found.description + "; choose another folder, or add --force to " +
                                      (found.kind == FolderKind::Other ? "write into it (its files stay)" : "replace the earlier results"));
        // The earlier run's own files only: its summary, config, marker and plots when it is a
        // run, its test files by their exact names; nothing of a folder of other files.
        const bool run = found.kind == FolderKind::Run || found.kind == FolderKind::IncompleteRun;
        std::error_code ec;
        std::vector<fs::path> earlier;
        for (const auto& e : fs::directory_iterator(dir, ec)) {
            const std::string name = e.path().filename().string();
            const bool own = isTestFile(name) || isOurTemporary(name) ||
                             (run && (name == "summary.json" || name == "config.json" || name == kIncompleteMarker || name == "plots"));
            if (own && found.kind != FolderKind::Other) earlier.push_back(e.path());
        }
        for (const fs::path& p : earlier) {
            fs::remove_all(p, ec);
            if (ec) throw ConfigError("", where + ": cannot remove the earlier " + p.filename().string() + ": " + ec.message());
        }
    }
    checkOutputFolder(dir, option);
}

void markIncomplete(const std::string& dir, const std::string& what) {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    std::string subject = what;
    if (!subject.empty()) subject[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(subject[0])));
    writeFileAtomically(fs::path(dir) / kIncompleteMarker,
                        subject + " started writing into this folder at " + when + " (triaxlab " + version() + ", commit " + commit() +
                            ") and has not finished: its files may be missing or from an interrupted run. Run it again with --force "
                            "to replace them.\n");
}

void markComplete(const std::string& dir) {
    std::error_code ignored;
    fs::remove(fs::path(dir) / kIncompleteMarker, ignored);
}

}  // namespace triaxlab::io
