#include "report/child_process.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <thread>

#include <fmt/format.h>

extern char** environ;

namespace hydroservo {
namespace {

constexpr std::array<int, 3> kForwarded{SIGINT, SIGTERM, SIGHUP};

// The one piece of process-wide state: a signal handler can reach nothing else. Set by the
// handler, read by RunChild's wait loop, which may run on another thread than the handler.
volatile std::sig_atomic_t received_signal = 0;

extern "C" void RecordSignal(int signal) { received_signal = signal; }

// The handlers installed for one child's run, the previous ones restored after.
class SignalCapture {
 public:
  SignalCapture() {
    received_signal = 0;
    struct sigaction action {};
    action.sa_handler = RecordSignal;
    sigemptyset(&action.sa_mask);
    for (std::size_t i = 0; i < kForwarded.size(); ++i) {
      sigaction(kForwarded[i], nullptr, &previous_[i]);
      // An ignored signal stays ignored (nohup, a script's background job and SIGINT).
      if (previous_[i].sa_handler != SIG_IGN) sigaction(kForwarded[i], &action, nullptr);
    }
  }
  ~SignalCapture() {
    for (std::size_t i = 0; i < kForwarded.size(); ++i)
      sigaction(kForwarded[i], &previous_[i], nullptr);
  }
  SignalCapture(const SignalCapture&) = delete;
  SignalCapture& operator=(const SignalCapture&) = delete;

 private:
  std::array<struct sigaction, kForwarded.size()> previous_{};
};

}  // namespace

InterruptedBySignal::InterruptedBySignal(int signal)
    : std::runtime_error(fmt::format("interrupted by signal {} ({})", signal, strsignal(signal))),
      signal_(signal) {}

int RunChild(const std::vector<std::string>& argv, int output_fd) {
  std::vector<std::string> args = argv;
  std::vector<char*> pointers;
  for (std::string& a : args) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, output_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, output_fd, STDERR_FILENO);
  // Installed before the spawn, so no signal falls between; exec gives the child the default
  // action of each caught signal and keeps an ignored one ignored.
  const SignalCapture capture;
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, pointers[0], &actions, nullptr, pointers.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw std::runtime_error(
        fmt::format("cannot run {} ({})", argv.front(), std::strerror(spawned)));
  using Clock = std::chrono::steady_clock;
  int forwarded = 0;
  Clock::time_point kill_at{};
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR)
      throw std::runtime_error(
          fmt::format("lost the {} process ({})", argv.front(), std::strerror(errno)));
    if (const int s = received_signal; s != 0 && forwarded == 0) {
      forwarded = s;
      kill(pid, s);
      kill_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(kChildGraceS));
    }
    if (forwarded != 0 && Clock::now() >= kill_at) kill(pid, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (const int s = received_signal; s != 0) throw InterruptedBySignal(s);
  return status;
}

}  // namespace hydroservo
