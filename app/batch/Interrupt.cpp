#include "Interrupt.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <mutex>

namespace loopscope::app {
namespace {
core::CancelToken* g_token = nullptr;
extern "C" void onSignal(int sig) {
  if (g_token) g_token->cancel();
  // The work stops at its next check (under a second on most stages; building one search tree
  // over 10^7 points takes seconds). A second signal ends the process at once.
  static const char kNote[] = "\ninterrupted: stopping at the next check (again to stop at once)\n";
  const ssize_t ignored = ::write(STDERR_FILENO, kNote, sizeof(kNote) - 1);
  (void)ignored;
  std::signal(sig, SIG_DFL);
}
}  // namespace

core::CancelToken installInterruptHandler() {
  static core::CancelToken token;
  g_token = &token;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  return token;
}

core::ProgressFn terminalProgress(const std::string& label) {
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto start = std::chrono::steady_clock::now();
  auto lastPrint = std::make_shared<double>(-1.0);
  auto lastPrintTime = std::make_shared<double>(0.0);
  auto mutex = std::make_shared<std::mutex>();
  return [=](double fraction, const std::string& message) {
    std::lock_guard<std::mutex> lock(*mutex);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // On a terminal, redraw often; in a log (Slurm, nohup), print every 5 % or every minute,
    // whichever comes first, and on completion.
    if (!tty && fraction < 1.0 && fraction - *lastPrint < 0.05 && elapsed - *lastPrintTime < 60.0) return;
    *lastPrint = fraction;
    *lastPrintTime = elapsed;
    const double eta = fraction > 0.02 ? elapsed * (1.0 - fraction) / fraction : -1.0;
    char line[256];
    if (eta >= 0) {
      std::snprintf(line, sizeof(line), "%s %5.1f%%  %6.1fs elapsed, ~%5.0fs left  %s", label.c_str(), 100.0 * fraction,
                    elapsed, eta, message.c_str());
    } else {
      std::snprintf(line, sizeof(line), "%s %5.1f%%  %6.1fs elapsed  %s", label.c_str(), 100.0 * fraction, elapsed,
                    message.c_str());
    }
    if (tty)
      std::fprintf(stderr, "\r%-110s", line);
    else
      std::fprintf(stderr, "%s\n", line);
    if (tty && fraction >= 1.0) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

}  // namespace loopscope::app
