// Files in and out (io/files.h, io/output_folder.h) and the strictness of the readers: a
// result is written whole or not at all, an earlier result survives a refused or failed
// write, inputs that are not regular files or are malformed are refused with file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "triaxlab/config.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/io/output_folder.h"
#include "triaxlab/io/sweep.h"

namespace fs = std::filesystem;
using namespace triaxlab;

namespace {

fs::path freshFolder(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("triaxlab_files_test_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string contentOf(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

int entriesIn(const fs::path& dir) {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(AtomicFile, ReplacesOnCommitAndLeavesTheOldFileOtherwise) {
    const fs::path dir = freshFolder("atomic");
    const fs::path target = dir / "summary.json";
    io::writeFileAtomically(target, "old\n");
    {
        io::AtomicFile file(target);
        file.stream() << "half of a new resu";
        // Gone out of scope without commit: an exception, an interrupted write.
    }
    EXPECT_EQ(contentOf(target), "old\n");
    EXPECT_EQ(entriesIn(dir), 1) << "the temporary file was left behind";
    io::AtomicFile file(target);
    file.stream() << "new\n";
    EXPECT_EQ(contentOf(target), "old\n") << "visible before commit";
    file.commit();
    EXPECT_EQ(contentOf(target), "new\n");
    EXPECT_EQ(entriesIn(dir), 1);
}

TEST(AtomicFile, AFolderThatIsNotThereIsAnErrorNamingTheFile) {
    const fs::path dir = freshFolder("atomic_missing");
    const std::string e = errorOf([&] { io::writeFileAtomically(dir / "nodir" / "c.json", "{}"); });
    EXPECT_NE(e.find("nodir/c.json: cannot write"), std::string::npos) << e;
}

TEST(InputFile, OnlyRegularFilesOfBoundedSizeAreRead) {
    const fs::path dir = freshFolder("input");
    EXPECT_NE(errorOf([&] { io::readInputFile(dir.string(), "configuration file"); }).find("it is a folder"), std::string::npos);
    EXPECT_NE(errorOf([] { io::readInputFile("/dev/zero", "configuration file"); }).find("it is a device"), std::string::npos);
    const fs::path fifo = dir / "fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_NE(errorOf([&] { io::readInputFile(fifo.string(), "configuration file"); }).find("it is a FIFO"), std::string::npos);
    EXPECT_NE(errorOf([&] { io::readInputFile((dir / "none.json").string(), "configuration file"); }).find("no such file"), std::string::npos);
    io::writeFileAtomically(dir / "big.json", std::string(3u << 20, ' '));
    const std::string e = errorOf([&] { io::readInputFile((dir / "big.json").string(), "configuration file", 1u << 20); });
    EXPECT_NE(e.find("3 MiB, more than the 1 MiB"), std::string::npos) << e;
    EXPECT_EQ(io::readInputFile((dir / "big.json").string(), "configuration file").size(), 3u << 20);
}

TEST(OutputFile, DevicesFoldersAndMissingFoldersAreRefusedBeforeAnyWork) {
    const fs::path dir = freshFolder("output");
    EXPECT_NE(errorOf([] { io::checkOutputFile("/dev/full", "--json"); }).find("--json /dev/full: it is a device"), std::string::npos);
    EXPECT_NE(errorOf([&] { io::checkOutputFile(dir.string(), "--json"); }).find("it is a folder"), std::string::npos);
    EXPECT_NE(errorOf([&] { io::checkOutputFile((dir / "nodir" / "c.json").string(), "--json"); }).find("does not exist"),
              std::string::npos);
    EXPECT_NE(errorOf([] { io::checkOutputFile("", "--json"); }).find("an empty path"), std::string::npos);
    EXPECT_NO_THROW(io::checkOutputFile((dir / "c.json").string(), "--json"));
    EXPECT_EQ(entriesIn(dir), 0) << "the check leaves nothing behind";
    EXPECT_FALSE(fs::exists(dir / "c.json"));
}

TEST(OutputFolder, AnotherRunIsReplacedOnlyWhenAskedAndASweepNever) {
    const fs::path dir = freshFolder("folder");
    EXPECT_EQ(io::inspectFolder((dir / "new").string()).kind, io::FolderKind::Missing);
    EXPECT_EQ(io::inspectFolder(dir.string()).kind, io::FolderKind::Empty);
    io::prepareOutputFolder((dir / "new").string(), false);   // created
    EXPECT_TRUE(fs::is_directory(dir / "new"));

    const fs::path run = dir / "run";
    fs::create_directories(run / "frames_100kPa");
    io::writeFileAtomically(run / "summary.json", R"({"name": "paper", "tests": [{"sigma3_kPa": 100}, {"sigma3_kPa": 200}, {"sigma3_kPa": 100}]})");
    io::writeFileAtomically(run / "test_100kPa.csv", "eps_a_pct\n");
    io::writeFileAtomically(run / "notes.txt", "mine\n");
    const io::FolderContents found = io::inspectFolder(run.string());
    EXPECT_EQ(found.kind, io::FolderKind::Run);
    EXPECT_EQ(found.description, "a run of 'paper' (100, 200 kPa)");
    const std::string e = errorOf([&] { io::prepareOutputFolder(run.string(), false); });
    EXPECT_NE(e.find("--out " + run.string() + ": the folder already holds a run of 'paper'"), std::string::npos) << e;
    EXPECT_NE(e.find("--force"), std::string::npos) << e;
    EXPECT_EQ(contentOf(run / "test_100kPa.csv"), "eps_a_pct\n") << "a refusal must not touch the earlier run";

    io::prepareOutputFolder(run.string(), true);
    EXPECT_FALSE(fs::exists(run / "summary.json"));
    EXPECT_FALSE(fs::exists(run / "test_100kPa.csv"));
    EXPECT_FALSE(fs::exists(run / "frames_100kPa"));
    EXPECT_EQ(contentOf(run / "notes.txt"), "mine\n") << "--force removes the run's files only";
    EXPECT_EQ(io::inspectFolder(run.string()).kind, io::FolderKind::Other);
    EXPECT_NE(errorOf([&] { io::prepareOutputFolder(run.string(), false); }).find("1 other entry (notes.txt)"), std::string::npos);

    // A folder of the user's own files: --force writes beside them and removes none, not even
    // names that look like a run's (plots/, test_notes.txt, config.json without a summary).
    const fs::path mine = dir / "mine";
    fs::create_directories(mine / "plots");
    for (const char* f : {"plots/fig1.png", "test_notes.txt", "config.json", "results.csv", "cases.csv"}) io::writeFileAtomically(mine / f, "x");
    EXPECT_EQ(io::inspectFolder(mine.string()).kind, io::FolderKind::Other) << "results.csv and cases.csv alone are not a sweep";
    io::prepareOutputFolder(mine.string(), true);
    for (const char* f : {"plots/fig1.png", "test_notes.txt", "config.json", "results.csv", "cases.csv"})
        EXPECT_TRUE(fs::exists(mine / f)) << f << " was removed";

    const fs::path sweep = dir / "sweep";
    fs::create_directories(sweep / "cases");
    io::writeFileAtomically(sweep / "sweep.json", "{}");
    EXPECT_EQ(io::inspectFolder(sweep.string()).kind, io::FolderKind::Sweep);
    EXPECT_NE(errorOf([&] { io::prepareOutputFolder(sweep.string(), true); }).find("holds a sweep"), std::string::npos);
    EXPECT_TRUE(fs::exists(sweep / "sweep.json"));

    io::markIncomplete(run.string(), "the run of 'paper'");
    EXPECT_EQ(io::inspectFolder(run.string()).kind, io::FolderKind::IncompleteRun);
    EXPECT_EQ(contentOf(run / io::kIncompleteMarker).rfind("The run of 'paper' started writing", 0), 0u);
    io::markComplete(run.string());
    EXPECT_FALSE(fs::exists(run / io::kIncompleteMarker));
}

TEST(StrictJson, ADuplicateKeyADottedKeyAndDeepNestingAreRefusedWithTheLine) {
    auto configError = [](const std::string& text) { return errorOf([&] { io::parseConfig(text, "c.json"); }); };
    std::string e = configError("{\n  \"material\": {\n    \"friction\": 0.3,\n    \"friction\": 0.5\n  }\n}");
    EXPECT_NE(e.find("c.json:4: \"friction\" appears twice"), std::string::npos) << e;
    // The same key in two objects is two fields, not a duplicate.
    EXPECT_EQ(configError(R"({"material": {"friction": 0.3}, "boundary": {"platen_friction": 0.0}})"), "");
    e = configError("{\n  \"material.friction\": 9.5\n}");
    EXPECT_NE(e.find("c.json:2: \"material.friction\": a key with a dot in it"), std::string::npos) << e;
    std::string deep = "{\"name\": \"x\", \"_comment\": ";
    for (std::size_t k = 0; k < io::kMaxJsonDepth; ++k) deep += "[";
    for (std::size_t k = 0; k < io::kMaxJsonDepth; ++k) deep += "]";
    e = configError(deep + "}");
    EXPECT_NE(e.find("nested deeper than 64 levels"), std::string::npos) << e;
    // A quote or a bracket inside a string is text, not structure.
    EXPECT_EQ(configError(R"({"name": "a \"quoted\" {[ name", "_comment": "friction: x"})"), "");
}

TEST(StrictMeasurements, TwoSigma3LinesATwiceColumnAndAnImpossibleValueAreRefused) {
    const fs::path dir = freshFolder("measured");
    auto readError = [&](const std::string& name, const std::string& text) {
        io::writeFileAtomically(dir / name, text);
        return errorOf([&] { io::readMeasuredCsv((dir / name).string()); });
    };
    const std::string rows = "0,0,0\n1,50,0.1\n2,80,0.1\n3,90,0\n";
    EXPECT_EQ(readError("good.csv", "# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n" + rows), "");
    std::string e = readError("two.csv", "# sigma3_kPa: 100\n# sigma3_kPa: 10\neps_a_pct,q_kPa,eps_v_pct\n" + rows);
    EXPECT_NE(e.find("two.csv:2: '# sigma3_kPa:' again (first on line 1)"), std::string::npos) << e;
    e = readError("cols.csv", "# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct,q_kPa\n0,0,0,0\n");
    EXPECT_NE(e.find("cols.csv:2: column 'q_kPa' appears twice"), std::string::npos) << e;
    e = readError("huge.csv", "# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,1e300,0\n2,80,0\n");
    EXPECT_NE(e.find("huge.csv:4: column q_kPa: 1e+300 is outside"), std::string::npos) << e;
    e = readError("e0.csv", "# sigma3_kPa: 100\n# e0: -1\neps_a_pct,q_kPa,eps_v_pct\n" + rows);
    EXPECT_NE(e.find("e0.csv:2: column e0"), std::string::npos) << e;
}

TEST(StoredResults, ACaseWithADamagedFileIsNotStored) {
    const fs::path dir = freshFolder("stored");
    const nlohmann::json packed = {{"hash", "0123456789abcdef"}, {"index", 0}, {"label", "base"}, {"ok", true}, {"error", ""},
                                   {"files", {{"summary.json", "{\"tests\": []}\n"}, {"test_100kPa.csv", "eps_a_pct\n0\n1\n"}}}};
    io::storeSweepCase(dir.string(), packed);
    ASSERT_FALSE(io::storedSweepCase(dir.string(), "0123456789abcdef").is_null());
    const fs::path csv = dir / "cases" / "0123456789abcdef" / "test_100kPa.csv";
    fs::resize_file(csv, 12);   // truncated
    EXPECT_TRUE(io::storedSweepCase(dir.string(), "0123456789abcdef").is_null());
    io::storeSweepCase(dir.string(), packed);
    ASSERT_FALSE(io::storedSweepCase(dir.string(), "0123456789abcdef").is_null());
    fs::remove(csv);
    EXPECT_TRUE(io::storedSweepCase(dir.string(), "0123456789abcdef").is_null());
}

TEST(BoundedWork, TheProductOfTheSweepAxesIsCappedBeforeExpansion) {
    const fs::path dir = freshFolder("bounded");
    io::writeFileAtomically(dir / "base.json", "{\"name\": \"b\"}\n");
    io::writeFileAtomically(dir / "s.json", R"({"name": "s", "base": "base.json", "vary": [
  {"param": "material.friction", "range": [0.1, 0.9, 100000]},
  {"param": "material.shear_modulus_Pa", "log_range": [1e8, 1e10, 100000]}]})");
    const std::string e = errorOf([&] { io::loadSweep((dir / "s.json").string()); });
    EXPECT_NE(e.find("1e+10 cases (the product of the axes: 100000 material.friction x 100000 material.shear_modulus_Pa)"),
              std::string::npos) << e;
}
