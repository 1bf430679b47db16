// Files and folders a run leaves behind, written so that nothing is lost or half
// written: every file atomically (a temporary file in the same folder, then rename), so a
// reader never sees half a file; an output folder staged beside its final place and moved
// in whole; the temporaries of a run that died swept by their exact names.
#pragma once
#include <string>
#include <vector>

namespace pinpoint {

// Writes `content` to `path` through `path.tmp.<pid>` + rename; throws InputError naming
// the path when the folder cannot be written.
void write_file_atomic(const std::string& path, const std::string& content);
// Creates the folder (and parents) and checks it is writable; touches nothing in it.
void ensure_writable_dir(const std::string& dir);
// Removes from `dir` the temporaries `NAME.tmp.<pid>` that runs which died left, for
// the exact NAMEs given (the files the caller writes there) and only those: a user's
// `notes.tmp.123` is never touched.
void remove_stale_temp_files(const std::string& dir, const std::vector<std::string>& names);
// The file an atomic write's temporary stands for: NAME for "NAME.tmp.<digits>", else "".
std::string temp_file_target(const std::string& name);
// `name` ends with ".tmp.<pid>" of a process that is no longer running: an atomic
// write's temporary that its writer left when it died.
bool is_stale_temp(const std::string& name);
// Both.
void prepare_output_dir(const std::string& dir, const std::vector<std::string>& names);

// The output folder of an eval or hil run, written whole or not at all: the run writes
// into path(), a staging folder beside the final one (".NAME.tmp.<pid>"), and commit()
// moves it into place, replacing an earlier run's folder as a whole (so none of its
// files, e.g. trajectories/, survive next to the new results). Without commit() (an
// error, a refusal) the staging folder is removed and an earlier run stays untouched; a
// kill leaves it behind, and the next run into the same folder removes it. A folder
// that holds anything but a pinpoint run's results (hidden files, a user's notes in a
// sub-folder, a symbolic link) is refused (InputError) and left as it is.
class StagedOutputDir {
 public:
  explicit StagedOutputDir(const std::string& dir);
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;
  const std::string& path() const { return staging_; }
  void commit();

 private:
  std::string final_, final_path_, staging_, old_;
  bool committed_ = false;
};

}  // namespace pinpoint
