#pragma once
//! Interruption: one stop flag for the whole process, set by SIGINT and SIGTERM alike.
//! Long work (the simulator's and the adaptive integrator's time loops, the tuning
//! objective, the benchmark driver, identification's Ceres fits) polls stop_requested()
//! and ends early; the CLI then
//! exits with status 130 (or keeps what it may keep: tune's best gains, bench's partial
//! table marked incomplete). A second signal while no output is being committed ends the
//! process at once (status 128 + signal); while outputs are committed (SignalGuard) both
//! signals are held back until the files are in place, so no temporary file is left.

#include <stdexcept>
#include <string>

namespace robotune {

//! True once SIGINT or SIGTERM has arrived (or request_stop was called).
bool stop_requested() noexcept;
//! The signal that set the flag (SIGINT, SIGTERM), 0 when set by request_stop or not set.
int stop_signal() noexcept;
void request_stop() noexcept;
void clear_stop() noexcept;

//! Installs the SIGINT and SIGTERM handlers (idempotent); call before any long work.
void install_stop_handlers();

//! Name of a signal for messages: "SIGINT", "SIGTERM", or "a stop request".
std::string stop_signal_name();

//! Thrown where work cannot go on after a stop request; the CLI maps it to status 130.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& message) : std::runtime_error(message) {}
};

//! Throws Interrupted("<what> interrupted by SIGINT") when a stop was requested.
void throw_if_stop_requested(const std::string& what);

//! Holds SIGINT and SIGTERM back (sigprocmask) for its lifetime; they are delivered when
//! it ends. Used around the commit of output files.
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  unsigned long long saved_[16];  // a sigset_t, kept opaque here
};

}  // namespace robotune
