// The bake folder's format, in one place: frame files frame_NNNN.<ext>, the
// report volume.csv, the vertex animation texture's files, and how a folder
// is prepared for a bake.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace volskin {

/// The per-frame report inside a bake folder.
constexpr const char* kReportFileName = "volume.csv";

/// The files of a vertex animation texture bake (--format vat).
constexpr const char* kVatPositionsFileName = "positions.exr";
constexpr const char* kVatNormalsFileName = "normals.exr";
constexpr const char* kVatMeshFileName = "mesh.glb";
constexpr const char* kVatDescriptionFileName = "vat.json";

/// "frame_0007.obj" for (7, "obj"): at least four digits.
std::string frame_file_name(size_t k, const char* ext);

/// Removes the frame files first <= k < end of extension `ext` from `dir`,
/// those that exist (a sink's discard_from).
void remove_frame_files(const std::string& dir, const char* ext, size_t first, size_t end);

/// Parses a frame file name of any extension in `extensions` (e.g. ".obj"),
/// setting `k`. False for anything else.
bool parse_frame_file_name(const std::string& name, size_t& k, const std::vector<std::string>& extensions);

/// Frame files of `dir` by frame index. Throws InputError naming both files
/// when two have the same index, and naming the entry when one is not a
/// regular file (or a link to one).
std::map<size_t, std::string> list_frame_files(const std::string& dir, const std::vector<std::string>& extensions);

/// The lock file in a bake folder while a bake writes into it.
constexpr const char* kLockFileName = ".volskin.lock";

/// An exclusive lock on a bake folder for the whole bake: flock() on
/// DIR/.volskin.lock (which holds the owner's pid). On release the file is
/// removed while still locked; a bake that opened it just before checks, once
/// it holds its lock, that the name still refers to the file it locked, and
/// starts over if not, so two bakes can never both hold a lock on the folder.
/// After a crash the kernel drops the lock and the file stays: the next bake
/// takes it over.
class OutputDirLock {
public:
  /// Throws OutputError "DIR: is being written by another volskin (pid N)"
  /// when another process holds the lock, or when the lock file cannot be made.
  explicit OutputDirLock(const std::string& dir);
  ~OutputDirLock();
  OutputDirLock(const OutputDirLock&) = delete;
  OutputDirLock& operator=(const OutputDirLock&) = delete;

  /// From now on, the files that appear in the folder are volskin's: on
  /// release (after a failure or an interrupt too) the folder's record
  /// (kBakeRecordFileName) lists them, with those it listed before that are
  /// still there.
  void track();

private:
  std::string dir_, path_;
  int fd_ = -1;
  bool tracking_ = false;
  std::vector<std::string> before_;  // the folder's files when track() was called
};

/// The record of the files volskin wrote into a bake folder: the only files
/// --force removes.
constexpr const char* kBakeRecordFileName = ".volskin-bake.json";

/// Removes volskin's temporary files in `dir` (".<name>.tmp<pid>": those of
/// an atomic write cut short), not any of `inputs`. Call only holding the
/// folder's lock: no other volskin can be writing them then.
void remove_temporaries(const std::string& dir, const std::vector<std::string>& inputs = {});

/// The file names a folder's record lists (plain names in the folder; empty
/// when there is no record or it cannot be read).
std::vector<std::string> recorded_files(const std::string& dir);

/// Creates `dir` if needed and locks it (OutputDirLock). Then, under the lock:
/// throws OutputError when `dir` is not empty (the lock file aside) unless
/// `force`; with `force`, removes the files an earlier bake wrote (its record
/// lists them: so that a folder never mixes two bakes), except any that is one
/// of `inputs` (compared as files, not names), and volskin's temporaries (no
/// other volskin can be writing them now); nothing else. The lock is held,
/// and the files written tracked (OutputDirLock::track), until the returned
/// object is destroyed.
std::unique_ptr<OutputDirLock> prepare_output_dir(const std::string& dir, bool force,
                                                  const std::vector<std::string>& inputs = {});

}  // namespace volskin
