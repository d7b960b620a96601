// `triaxlab-cli sweep`: runs the cases of a sweep file over this machine's cores, or over MPI
// ranks (rank 0 hands out cases and stores the results that come back), skipping cases that
// are already stored, then writes the table, the relations and the plots.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <unistd.h>

#ifdef TRIAXLAB_HAVE_MPI
#include <mpi.h>
#endif

#include "commands.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/output_folder.h"
#include "triaxlab/io/sweep.h"

namespace triaxlab::cli {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
using Clock = std::chrono::steady_clock;

std::string duration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    char buf[32];
    if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
    else if (s < 5400) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
    return buf;
}

// Overall progress of a sweep: one line per finished case, with an estimate of the time left
// from the mean wall time of the cases run so far and the number of workers.
class SweepProgress {
public:
    SweepProgress(int total, int skipped, int workers, bool quiet)
        : m_total(total), m_done(skipped), m_workers(workers), m_quiet(quiet), m_start(Clock::now()) {}
    void caseDone(const json& packed, int running, int rank) {
        ++m_done;
        ++m_ran;
        m_caseSeconds += packed.value("wall_s", 0.0);
        if (!packed.value("ok", false)) ++m_failed;
        if (m_quiet) return;
        const int left = m_total - m_done;
        const double elapsed = std::chrono::duration<double>(Clock::now() - m_start).count();
        const double perCase = m_caseSeconds / m_ran;
        const double eta = left == 0 ? 0.0 : perCase * std::ceil(double(left) / m_workers);
        std::cerr << "[sweep] " << m_done << "/" << m_total << " " << (packed.value("ok", false) ? "done" : "FAILED")
                  << ": case " << packed.value("index", -1) << " (" << packed.value("label", "") << ") in "
                  << duration(packed.value("wall_s", 0.0)) << (rank >= 0 ? " on rank " + std::to_string(rank) : "")
                  << "; " << running << " running, elapsed " << duration(elapsed) << ", about " << duration(eta) << " left";
        if (!packed.value("ok", false)) std::cerr << "\n        " << packed.value("error", "");
        std::cerr << std::endl;
    }
    int failed() const { return m_failed; }

private:
    int m_total, m_done, m_workers;
    bool m_quiet;
    Clock::time_point m_start;
    int m_ran = 0, m_failed = 0;
    double m_caseSeconds = 0;
};

// One local worker: a thread running one case at a time.
struct LocalSlot {
    std::thread thread;
    std::atomic<bool> finished{false};
    bool busy = false;
    json result;
};

#ifdef TRIAXLAB_HAVE_MPI
constexpr int kTagReady = 1;   // worker -> rank 0: a result (or empty) and a request for work
constexpr int kTagCase = 2;    // rank 0 -> worker: a case index, or -1 to stop

bool launchedByMpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
        if (std::getenv(v)) return true;
    return false;
}

void sendText(const std::string& text, int dest, int tag) {
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

// Ranks other than 0: ask for a case, run it, send the packed result back, repeat.
void mpiWorker(const std::vector<io::SweepCase>& cases, const std::string& workDir, int cores) {
    std::string message;
    for (;;) {
        sendText(message, 0, kTagReady);
        int index = -1;
        MPI_Recv(&index, 1, MPI_INT, 0, kTagCase, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (index < 0) return;
        message = io::runSweepCase(cases[static_cast<std::size_t>(index)], workDir, cores).dump();
    }
}
#endif

// The sweep folder holds what it needs to be reported on again later: the base config as
// base.json and the sweep file as sweep.json, pointing at it, with `--set` folded into `set`;
// loading that copy gives the same cases and hashes.
json sweepFolderDocument(const SweepOptions& options) {
    json doc = io::parseJsonDocument(io::readInputFile(options.sweep, "sweep file"), options.sweep);
    doc["base"] = "base.json";
    for (const std::string& o : options.overrides) {
        const auto eq = o.find('=');
        doc["set"][o.substr(0, eq)] = io::parseOverrideValue(o.substr(eq + 1));
    }
    return doc;
}

void writeSweepFolder(const SweepOptions& options, const io::SweepSpec& spec, const std::vector<io::SweepCase>& cases) {
    const fs::path dir(options.outDir);
    io::writeFileAtomically(dir / "base.json", io::readInputFile(spec.basePath, "base configuration"));
    io::writeFileAtomically(dir / "sweep.json", sweepFolderDocument(options).dump(2) + "\n");
    std::ostringstream manifest;
    manifest << "case,config_hash,label\n";
    for (const io::SweepCase& c : cases) manifest << c.index << "," << c.hash << ",\"" << c.label() << "\"\n";
    io::writeFileAtomically(dir / "cases.csv", manifest.str());
}

// The folder a sweep writes into: new or empty; the same sweep again only with --resume (its
// stored cases are kept); another sweep, a run or other files only with --force (a sweep's
// tables and cases are deleted, other files stay). ConfigError before anything is written.
void prepareSweepFolder(const SweepOptions& options, const io::SweepSpec& spec) {
    const io::FolderContents found = io::inspectFolder(options.outDir);
    const std::string where = "--out " + options.outDir;
    if (found.kind == io::FolderKind::Sweep) {
        const fs::path dir(options.outDir);
        bool same = false;
        std::string name = "?";
        try {
            const json stored = io::parseJsonDocument(io::readInputFile((dir / "sweep.json").string(), "sweep file"), (dir / "sweep.json").string());
            name = stored.value("name", std::string("?"));
            same = stored == sweepFolderDocument(options) &&
                   io::readInputFile((dir / "base.json").string(), "base configuration") == io::readInputFile(spec.basePath, "base configuration");
        } catch (const std::exception&) {
            same = false;   // a torn or missing sweep.json: not provably the same sweep
        }
        if (options.force) {
            for (const char* f : {"sweep.json", "base.json", "cases.csv", "results.csv", "relations.json", "plots", "cases", ".work"}) {
                std::error_code ec;
                fs::remove_all(dir / f, ec);
                if (ec) throw ConfigError("", where + ": cannot remove the earlier " + f + ": " + ec.message());
            }
        } else if (!options.resume) {
            throw ConfigError("", where + ": the folder holds " + (same ? "this sweep ('" + name + "')" : "another sweep ('" + name + "')") +
                                      (same ? "; add --resume to go on with it (stored cases are not run again)"
                                            : "; choose another folder, or add --force to replace it (its cases are deleted)"));
        } else if (!same) {
            throw ConfigError("", where + ": the folder holds another sweep ('" + name +
                                      "': its sweep.json or base.json differs from this one); --resume goes on with the same sweep only; "
                                      "choose another folder, or add --force to replace it");
        }
    } else if (found.kind != io::FolderKind::Missing && found.kind != io::FolderKind::Empty && !options.force) {
        throw ConfigError("", where + ": the folder already holds " + found.description +
                                  "; choose another folder, or add --force to write the sweep beside it");
    }
    io::checkOutputFolder(options.outDir, "--out");
}

}  // namespace

int sweepCommand(const SweepOptions& options) {
    int rank = 0, ranks = 1;
#ifdef TRIAXLAB_HAVE_MPI
    const bool mpi = launchedByMpi();
    if (mpi) {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    }
    struct Finalize { bool on; ~Finalize() { if (on) MPI_Finalize(); } } finalize{mpi};
#endif
    // Every rank expands the same cases from the same file; only indices travel.
    const io::SweepSpec spec = io::loadSweep(options.sweep, options.overrides);
    const std::vector<io::SweepCase> cases = io::expandSweep(spec);
    const std::string workDir = (fs::path(options.outDir) / ".work" / ("rank" + std::to_string(rank) + "-" + std::to_string(::getpid()))).string();
    const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    // Without MPI the cases share this machine's cores (`--cores`, default all); under MPI each
    // rank is one worker with `--cores` threads (default 1: the ranks fill the cores).
    const int totalCores = options.cores > 0 ? options.cores : hardware;

    // Rank 0 checks the folder (the others would race with it); they all stop on its verdict.
    int refused = 0;
    std::string refusal;
    if (rank == 0 && !options.list) {
        try {
            prepareSweepFolder(options, spec);
        } catch (const ConfigError& e) {
            refused = 1;
            refusal = e.what();
        }
    }
#ifdef TRIAXLAB_HAVE_MPI
    if (ranks > 1) MPI_Bcast(&refused, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    if (refused) {
        if (rank == 0) throw ConfigError("", refusal);
        return 2;
    }

#ifdef TRIAXLAB_HAVE_MPI
    if (rank != 0 && options.list) return 0;
    if (rank != 0) {
        mpiWorker(cases, workDir, options.cores > 0 ? options.cores : 1);
        std::error_code ignored;
        fs::remove_all(workDir, ignored);
        return 0;
    }
#endif

    if (options.list) {   // what would run, and nothing else
        std::cout << "case,config_hash,stored,label\n";
        for (const io::SweepCase& c : cases) {
            const json stored = io::storedSweepCase(options.outDir, c.hash);
            std::cout << c.index << "," << c.hash << ","
                      << (stored.is_null() ? "no" : !io::storedByThisEngine(stored) ? "other-engine" : stored.value("ok", false) ? "ok" : "failed")
                      << ",\"" << c.label() << "\"\n";
        }
        return 0;
    }
    fs::create_directories(fs::path(options.outDir) / "cases");
    writeSweepFolder(options, spec, cases);
    std::deque<int> queue;
    int skipped = 0;
    for (const io::SweepCase& c : cases) {
        const json stored = io::storedSweepCase(options.outDir, c.hash);
        if (io::storedByThisEngine(stored) && (stored.value("ok", false) || !options.retryFailed)) {
            ++skipped;
            continue;
        }
        queue.push_back(c.index);
    }
    // Local slots: under MPI rank 0 works too, as one worker; without, one slot per core.
    const int localSlots = ranks > 1 ? 1 : std::clamp(static_cast<int>(queue.size()), 1, totalCores);
    const int slotCores = ranks > 1 ? (options.cores > 0 ? options.cores : 1) : std::max(1, totalCores / localSlots);
    const int workers = localSlots + ranks - 1;
    if (!options.quiet)
        std::cerr << "[sweep] " << spec.name << ": " << cases.size() << " cases x " << cases.front().config.protocol.confining_kPa.size()
                  << " confining stresses; " << skipped << " already done in " << options.outDir << ", " << queue.size()
                  << " to run on " << workers << " worker(s)" << (ranks > 1 ? " over " + std::to_string(ranks) + " MPI ranks" : "")
                  << ", " << slotCores << " thread(s) each" << std::endl;

    SweepProgress progress(static_cast<int>(cases.size()), skipped, workers, options.quiet);
    std::vector<std::unique_ptr<LocalSlot>> slots;
    for (int i = 0; i < localSlots; ++i) slots.push_back(std::make_unique<LocalSlot>());
    // When storing a result fails (a full disk), the error leaves this function while other
    // cases still run: their threads are joined first (a joinable std::thread would abort).
    struct JoinOnExit {
        std::vector<std::unique_ptr<LocalSlot>>& slots;
        ~JoinOnExit() {
            for (auto& slot : slots)
                if (slot->thread.joinable()) slot->thread.join();
        }
    } joinOnExit{slots};
    int remoteActive = ranks - 1;
    auto running = [&] {
        int n = 0;
        for (const auto& s : slots) n += s->busy;
        return n;
    };
    auto record = [&](const json& packed, int fromRank) {
        try {
            io::storeSweepCase(options.outDir, packed);
        } catch (const std::exception& e) {
            // Said now: the cases still running are waited for (JoinOnExit) before the error ends the sweep.
            if (const int others = running(); others > 0)
                std::cerr << "error: " << e.what() << "\n[sweep] stopping: waiting for the " << others
                          << " case(s) still running (their results cannot be stored either)" << std::endl;
            throw;
        }
        progress.caseDone(packed, running(), ranks > 1 ? fromRank : -1);
    };
    for (;;) {
        bool acted = false;
        for (auto& slot : slots) {
            if (slot->busy && slot->finished) {
                slot->thread.join();
                slot->busy = false;
                record(slot->result, 0);
                acted = true;
            }
            if (!slot->busy && !queue.empty()) {
                const int index = queue.front();
                queue.pop_front();
                slot->busy = true;
                slot->finished = false;
                LocalSlot* s = slot.get();
                slot->thread = std::thread([s, &cases, index, &workDir, slotCores] {
                    s->result = io::runSweepCase(cases[static_cast<std::size_t>(index)], workDir, slotCores);
                    s->finished = true;
                });
                acted = true;
            }
        }
#ifdef TRIAXLAB_HAVE_MPI
        while (remoteActive > 0) {
            int flag = 0;
            MPI_Status status;
            MPI_Iprobe(MPI_ANY_SOURCE, kTagReady, MPI_COMM_WORLD, &flag, &status);
            if (!flag) break;
            int length = 0;
            MPI_Get_count(&status, MPI_CHAR, &length);
            std::string text(static_cast<std::size_t>(length), '\0');
            MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagReady, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (!text.empty()) record(json::parse(text), status.MPI_SOURCE);
            int next = -1;
            if (!queue.empty()) {
                next = queue.front();
                queue.pop_front();
            } else {
                --remoteActive;
            }
            MPI_Send(&next, 1, MPI_INT, status.MPI_SOURCE, kTagCase, MPI_COMM_WORLD);
            acted = true;
        }
#endif
        if (queue.empty() && running() == 0 && remoteActive == 0) break;
        if (!acted) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::error_code ignored;
    fs::remove_all(fs::path(options.outDir) / ".work", ignored);
    return sweepReport(options.outDir, options.quiet, options.plots) == 0 && progress.failed() == 0 ? 0 : 1;
}

int sweepReport(const std::string& sweepDir, bool quiet, bool plots) {
    const std::string sweepFile = (fs::path(sweepDir) / "sweep.json").string();
    if (!fs::exists(sweepFile)) {
        std::cerr << "error: " << sweepDir << ": not a sweep folder (no sweep.json)\n";
        return 2;
    }
    const io::SweepSpec spec = io::loadSweep(sweepFile, {});
    const std::vector<io::SweepCase> cases = io::expandSweep(spec);
    const std::string table = io::sweepTable(spec, cases, sweepDir);
    io::writeFileAtomically(fs::path(sweepDir) / "results.csv", table);
    const json relations = io::sweepRelations(spec, cases, sweepDir);
    io::writeFileAtomically(fs::path(sweepDir) / "relations.json", relations.dump(2) + "\n");
    int stored = 0;
    for (const io::SweepCase& c : cases) stored += !io::storedSweepCase(sweepDir, c.hash).is_null();
    if (!quiet) {
        std::cout << spec.name << ": " << stored << "/" << cases.size() << " cases in " << sweepDir << "/results.csv\n";
        for (const json& r : relations) {
            std::cout << "  " << r["name"].get<std::string>() << " (" << r["kind"].get<std::string>() << ", " << r["y"].get<std::string>()
                      << " against " << r["x"].get<std::string>() << ")\n";
            for (const json& f : r["fits"]) {
                std::cout << "    " << (r["family"].get<std::string>().empty() ? "" : r["family"].get<std::string>() + "=")
                          << f["family"].get<std::string>() << " at " << f["sigma3_kPa"].get<double>() << " kPa: ";
                if (!f["valid"].get<bool>()) std::cout << "no fit (" << f["points"] << " points)\n";
                else if (r["kind"] == "power_law")
                    std::cout << "y = " << f["a"].get<double>() << " x^" << f["b"].get<double>() << ", R^2 = " << f["r2"].get<double>() << " (" << f["points"] << " points)\n";
                else
                    std::cout << "y = " << f["intercept"].get<double>() << " + " << f["slope"].get<double>() << " x, R^2 = " << f["r2"].get<double>() << " (" << f["points"] << " points)\n";
            }
        }
    }
    if (plots) {
#ifdef TRIAXLAB_HAVE_PLOTS
        const int written = writeSweepPlots(sweepDir);
        if (!quiet) std::cout << "  " << written << " plots in " << sweepDir << "/plots/\n";
#else
        if (!quiet) std::cout << "  (no plots: this triaxlab-cli was built without the Qt plots, -DTRIAXLAB_BUILD_GUI=ON)\n";
#endif
    }
    return 0;
}

}  // namespace triaxlab::cli
