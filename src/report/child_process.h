#pragma once
// A child process (gnuplot) run to its end while the parent stays in charge of it: SIGINT,
// SIGTERM and SIGHUP sent to the parent are forwarded to the child, which is reaped (killed if it
// does not end within a grace time), and the parent then stops with InterruptedBySignal, its
// temporary files removed on the way out.

#include <stdexcept>
#include <string>
#include <vector>

namespace hydroservo {

/// The run was stopped by a signal forwarded to its child; main() re-raises `signal` once every
/// destructor has cleaned up, so the exit status is the signal's.
class InterruptedBySignal : public std::runtime_error {
 public:
  explicit InterruptedBySignal(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// A forwarded signal that leaves the child running is followed by SIGKILL after this long: a
/// gnuplot deadlocked on its interrupt held its output file open.
inline constexpr double kChildGraceS = 2.0;

/// Runs argv[0] (looked up on PATH) with stdout and stderr on `output_fd`; its wait status.
/// @throws std::runtime_error when it cannot start (naming the program and the system's
///         reason); InterruptedBySignal after forwarding a signal and reaping the child.
int RunChild(const std::vector<std::string>& argv, int output_fd);

}  // namespace hydroservo
