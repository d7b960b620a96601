#pragma once
// Output folders that keep earlier results apart. A run (or a measurement set) goes into an
// empty folder; a folder holding another run, a measurement set or other files is refused
// unless the user asks to replace it (`--force`, which removes the earlier triaxlab files
// only), and a sweep folder is never taken for a run. While a run is writing, the folder holds
// an INCOMPLETE marker that says so; it is removed when the run has written everything.
#include <string>

namespace triaxlab::io {

enum class FolderKind {
    Missing,          ///< does not exist yet
    Empty,
    Run,              ///< summary.json of `run` (or the GUI's saved run)
    IncompleteRun,    ///< an INCOMPLETE marker: a run that was interrupted or is running
    Sweep,            ///< sweep.json or cases/ of `sweep`
    MeasurementSet,   ///< test CSVs without a summary (`synth`)
    Other,            ///< files that are none of these
};

struct FolderContents {
    FolderKind kind = FolderKind::Missing;
    std::string description;   ///< for messages: "a run of 'hai-duong-paper' (100, 200, 400 kPa)"
};

/// What `dir` holds (never throws; an unreadable folder is Other).
FolderContents inspectFolder(const std::string& dir);

/// Makes `dir` ready for a run's or a measurement set's files before any work starts: creates
/// it, checks that it takes files, refuses (ConfigError naming `option`) a folder that is not
/// empty unless `replace`, and a sweep folder always. With `replace`, the earlier run's files
/// are removed first: test_<s3>kPa[_seed<k>].csv / .pvd / _particles.vtp / _walls.vtp /
/// _membrane.vtp / _series/ / _frames/, frames_<s3>kPa/ and, in a run's folder, summary.json,
/// config.json, plots/ and INCOMPLETE; a folder of other files gets the run beside them.
void prepareOutputFolder(const std::string& dir, bool replace, const char* option = "--out");

/// The INCOMPLETE marker: written when a run starts writing into `dir`, removed by
/// markComplete once everything is written.
void markIncomplete(const std::string& dir, const std::string& what);
void markComplete(const std::string& dir);

/// The marker's file name.
inline constexpr const char* kIncompleteMarker = "INCOMPLETE";

}  // namespace triaxlab::io
