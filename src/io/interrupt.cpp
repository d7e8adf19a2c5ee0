#include "robotune/io/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <pthread.h>
#include <cstring>
#include <unistd.h>

namespace robotune {
namespace {

std::atomic<int> g_signal{0};      // the first signal (or -1 for request_stop)
std::atomic<bool> g_stop{false};
std::atomic<int> g_committing{0};  // > 0 inside a SignalGuard (any thread may get the signal)
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "the stop flag is written from a signal handler");

extern "C" void on_stop_signal(int signo) {
  if (g_stop.exchange(true) && g_committing.load() == 0) {
    // A second signal: the user insists. Outputs are committed under a SignalGuard, so
    // this cannot land in the middle of a commit; staged files are removed by the next run.
    ::_exit(128 + signo);
  }
  g_signal.store(signo);
}

}  // namespace

bool stop_requested() noexcept { return g_stop.load(); }
int stop_signal() noexcept { return g_signal.load() > 0 ? g_signal.load() : 0; }
void request_stop() noexcept {
  g_signal.store(-1);
  g_stop.store(true);
}
void clear_stop() noexcept {
  g_stop.store(false);
  g_signal.store(0);
}

void install_stop_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string stop_signal_name() {
  switch (stop_signal()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a stop request";
  }
}

void throw_if_stop_requested(const std::string& what) {
  if (stop_requested()) throw Interrupted(what + " interrupted by " + stop_signal_name());
}

SignalGuard::SignalGuard() {
  static_assert(sizeof(sigset_t) <= sizeof(saved_), "sigset_t does not fit");
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  g_committing.fetch_add(1);
  pthread_sigmask(SIG_BLOCK, &block, reinterpret_cast<sigset_t*>(saved_));
}

SignalGuard::~SignalGuard() {
  g_committing.fetch_sub(1);
  pthread_sigmask(SIG_SETMASK, reinterpret_cast<const sigset_t*>(saved_), nullptr);
}

}  // namespace robotune
