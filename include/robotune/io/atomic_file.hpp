#pragma once
//! Output files written atomically: the content goes to a temporary file beside the
//! target, which is renamed over it only once complete, so that an interrupted or failed
//! run never leaves a truncated file.

#include <functional>
#include <ostream>
#include <string>

namespace robotune {

//! Writes `path` through `writer`; throws robotune::Error (and leaves no file) on failure.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer);

//! Creates directory `dir` (and its parents) if it does not exist.
void ensure_directory(const std::string& dir);

//! `dir/name`.
std::string join_path(const std::string& dir, const std::string& name);

}  // namespace robotune
