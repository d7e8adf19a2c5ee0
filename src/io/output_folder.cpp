#include "robotune/io/output_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sys/file.h>
#include <unistd.h>

#include "robotune/error.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/io/interrupt.hpp"

namespace fs = std::filesystem;

namespace robotune {
namespace {

const char* kStagingPrefix = ".robotune-staging.";
const char* kLockName = ".robotune.lock";

std::string manifest_name(const std::string& command) { return ".robotune-" + command + ".files"; }

// Gnuplot scripts name their data and output files by path: rewrite the staging folder
// to the final one so that a script can be run again where it ends up.
void rewrite_paths(const fs::path& file, const std::string& from, const std::string& to) {
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::string out;
  std::size_t pos = 0, hit;
  bool changed = false;
  while ((hit = text.find(from, pos)) != std::string::npos) {
    out.append(text, pos, hit - pos);
    out += to;
    pos = hit + from.size();
    changed = true;
  }
  if (!changed) return;
  out.append(text, pos, std::string::npos);
  std::ofstream o(file, std::ios::binary | std::ios::trunc);
  o << out;
  if (!o) throw Error(file.string() + ": cannot rewrite the staged script");
}

}  // namespace

OutputFolder::OutputFolder(std::string dir, std::string command)
    : dir_(dir.empty() ? std::string(".") : std::move(dir)), command_(std::move(command)) {
  std::error_code ec;
  created_ = !fs::exists(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) throw Error(dir_ + ": cannot create the output folder: " + ec.message());
  if (!fs::is_directory(dir_)) throw Error(dir_ + ": exists and is not a folder (--out must be a folder)");
  const std::string lock = (fs::path(dir_) / kLockName).string();
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw Error(dir_ + ": the output folder is not writable: " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw Error(dir_ + ": another robotune run is writing to this folder (it holds " + lock +
                "); wait for it to finish or choose another --out");
  }
  remove_stale_leftovers();
  staging_ = (fs::path(dir_) / (kStagingPrefix + std::to_string(::getpid()))).string();
  fs::create_directories(staging_, ec);
  if (ec) {
    ::close(lock_fd_);
    throw Error(dir_ + ": the output folder is not writable: " + ec.message());
  }
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  if (created_ && !committed_) {  // a failed first run leaves no folder behind
    fs::remove((fs::path(dir_) / kLockName), ec);
    fs::remove(dir_, ec);  // only if empty
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

void OutputFolder::remove_stale_leftovers() {
  // We hold the lock: no other run is writing here, so every staging folder and every
  // temporary file of the atomic writers is a leftover of a killed run.
  static const std::regex tmp_file(R"(.*\.tmp\.[0-9]+$)");
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (fs::recursive_directory_iterator it(dir_, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->is_directory(ec) && name.rfind(kStagingPrefix, 0) == 0) {
      doomed.push_back(it->path());
      it.disable_recursion_pending();
    } else if (it->is_regular_file(ec) && std::regex_match(name, tmp_file)) {
      doomed.push_back(it->path());
    }
    // The folder and its direct subfolders (data/, bench_data/) hold what we write.
    if (it.depth() >= 1) it.disable_recursion_pending();
  }
  for (const fs::path& p : doomed) fs::remove_all(p, ec);
}

std::string OutputFolder::stage(const std::string& name) const {
  const fs::path p = fs::path(staging_) / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw Error(p.parent_path().string() + ": cannot create the folder: " + ec.message());
  return p.string();
}

std::string OutputFolder::final_path(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

std::string OutputFolder::published(const std::string& staged_path) const {
  if (staged_path.compare(0, staging_.size(), staging_) != 0) return staged_path;
  std::string rest = staged_path.substr(staging_.size());
  while (!rest.empty() && rest.front() == '/') rest.erase(0, 1);
  return final_path(rest);
}

void OutputFolder::commit(bool keep_if_interrupted) {
  if (committed_) return;
  if (!keep_if_interrupted) throw_if_stop_requested("robotune " + command_ + " (nothing was written)");
  SignalGuard hold;  // a signal now waits until the files are in place
  std::error_code ec;
  std::vector<std::string> staged;
  for (fs::recursive_directory_iterator it(staging_, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file()) {
      const std::string rel = fs::relative(it->path(), staging_).string();
      if (std::regex_match(it->path().filename().string(), std::regex(R"(.*\.tmp(\.[0-9]+)?$)")))
        continue;
      staged.push_back(rel);
    }
  if (ec) throw Error(staging_ + ": cannot list the staged outputs: " + ec.message());
  std::sort(staged.begin(), staged.end());
  const std::string from = staging_, to = dir_;
  for (const std::string& rel : staged)
    if (rel.size() > 3 && rel.compare(rel.size() - 3, 3, ".gp") == 0)
      rewrite_paths(fs::path(staging_) / rel, from + "/", to + "/");
  // Files of the previous run of this command that this run did not write: stale.
  const fs::path manifest = fs::path(dir_) / manifest_name(command_);
  std::set<std::string> previous;
  {
    std::ifstream in(manifest);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) previous.insert(line);
  }
  for (const std::string& rel : staged) {
    const fs::path target = fs::path(dir_) / rel;
    fs::create_directories(target.parent_path(), ec);
    fs::rename(fs::path(staging_) / rel, target, ec);
    if (ec) throw Error(target.string() + ": cannot move the output into place: " + ec.message());
    previous.erase(rel);
  }
  for (const std::string& rel : previous) {
    if (rel.find("..") != std::string::npos || fs::path(rel).is_absolute()) continue;
    const fs::path stale = fs::path(dir_) / rel;
    if (is_input_file(stale.string())) continue;  // this run read it: the user's now
    fs::remove(stale, ec);
  }
  {
    const std::string tmp = manifest.string() + ".tmp";
    std::ofstream out(tmp, std::ios::trunc);
    for (const std::string& rel : staged) out << rel << "\n";
    out.close();
    if (!out) throw Error(manifest.string() + ": cannot write the list of outputs");
    fs::rename(tmp, manifest, ec);
  }
  fs::remove_all(staging_, ec);
  staging_.clear();
  files_ = staged;
  committed_ = true;
}

}  // namespace robotune
