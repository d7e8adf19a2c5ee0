#pragma once
//! Output folders as transactions. A command opens its --out folder before any long work:
//! the folder is created and proved writable, an exclusive lock refuses a concurrent run
//! into it, and every file goes first into a hidden staging folder inside it. commit()
//! moves all staged files into place (with SIGINT/SIGTERM held back), removes the files
//! the previous run of the same command wrote and this one did not (its manifest
//! `.robotune-<command>.files` lists them) except those it read as inputs (is_input_file:
//! identify --data out/data.csv --out out), and records the new list. A run that fails or
//! is interrupted before commit() leaves the previous outputs untouched: the destructor
//! removes the staging folder. Staging folders and `*.tmp.<pid>` files left by a killed
//! run are removed when the folder is next opened.

#include <string>
#include <vector>

namespace robotune {

class OutputFolder {
 public:
  //! Opens `dir` for `command` ("tune", "simulate", …); throws robotune::Error when the
  //! folder cannot be created or written, or another run holds its lock.
  OutputFolder(std::string dir, std::string command);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  //! Where to write `name` (a path relative to the folder, e.g. "data/x.dat") now:
  //! inside the staging folder; its parent folders are created.
  std::string stage(const std::string& name) const;
  //! The staging folder, for writers that take a folder (figures).
  const std::string& staging_dir() const { return staging_; }
  //! Where `name` will be after commit(): dir/name.
  std::string final_path(const std::string& name) const;
  //! A path inside the staging folder mapped to its place after commit() (other paths
  //! are returned unchanged).
  std::string published(const std::string& staged_path) const;
  const std::string& dir() const { return dir_; }

  //! Moves every staged file into place. Unless `keep_if_interrupted`, a stop request
  //! (SIGINT/SIGTERM) that arrived before the commit throws Interrupted instead, and the
  //! previous outputs stay.
  void commit(bool keep_if_interrupted = false);
  bool committed() const { return committed_; }
  //! The files moved into place by commit(), relative to the folder.
  const std::vector<std::string>& files() const { return files_; }

 private:
  void remove_stale_leftovers();

  std::string dir_, command_, staging_;
  int lock_fd_ = -1;
  bool committed_ = false;
  bool created_ = false;  //!< the folder did not exist before this run
  std::vector<std::string> files_;
};

}  // namespace robotune
