#pragma once
//! Input files, all read through one gate: the path must name a regular file (a folder,
//! a FIFO or a device is refused at once, without blocking), no larger than a stated
//! limit; errors name the file, its size and the limit.

#include <cstdint>
#include <string>

namespace robotune {

//! Size limits of the inputs [bytes].
inline constexpr std::uintmax_t kMaxYamlFileBytes = 16u << 20;   //!< problem, model, gains files
inline constexpr std::uintmax_t kMaxDataFileBytes = 2048u << 20;  //!< data logs (see kMaxLogRows)

//! Checks that `path` is a regular file of at most `limit` bytes; returns its size.
//! `what` names it in messages ("problem file", "data file").
std::uintmax_t check_input_file(const std::string& path, const std::string& what,
                                std::uintmax_t limit);

//! The whole content of `path` after check_input_file (read with the limit enforced also
//! when the file grows while it is read).
std::string read_input_file(const std::string& path, const std::string& what,
                            std::uintmax_t limit = kMaxYamlFileBytes);

//! Whether `path` names a file (by device and inode) that this process opened as an input
//! through check_input_file or read_input_file. The output folder never removes one as a
//! stale output (identify --data out/data.csv --out out reads what the previous identify
//! wrote there).
bool is_input_file(const std::string& path);

}  // namespace robotune
