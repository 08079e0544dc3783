#include "gnuplot_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gnuplot-iostream.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <sstream>
#include <thread>

#include "locus/core/error.hpp"

extern char** environ;

namespace locus::plots::detail {
namespace {

/// A pipe whose two ends close themselves.
struct Pipe {
  int read_end = -1;
  int write_end = -1;
  Pipe() {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) {
      throw NumericalError(std::string("cannot create a pipe to gnuplot: ") + std::strerror(errno));
    }
    read_end = fds[0];
    write_end = fds[1];
  }
  ~Pipe() {
    CloseRead();
    CloseWrite();
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  void CloseRead() {
    if (read_end >= 0) close(read_end);
    read_end = -1;
  }
  void CloseWrite() {
    if (write_end >= 0) close(write_end);
    write_end = -1;
  }
};

/// Reads the child's stdout and stderr into strings until both reach end of file, or, once
/// `child_exited` is set, until nothing more is immediately available (a persistent window
/// helper started by gnuplot may keep the pipes open long after gnuplot itself has exited).
void Collect(int out_fd, int err_fd, std::string* out, std::string* err,
             const std::atomic<bool>* child_exited) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {out, err};
  char buffer[65536];
  for (;;) {
    const bool exited = child_exited->load();
    int open_count = 0;
    for (const auto& f : fds) open_count += f.fd >= 0 ? 1 : 0;
    if (open_count == 0) return;
    const int ready = poll(fds, 2, exited ? 0 : 100);
    if (ready < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (ready == 0) {
      if (exited) return;
      continue;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
        fds[i].fd = -1;  // end of file (the Pipe closes the descriptor)
      }
    }
  }
}

/// Blocks SIGPIPE in the calling thread for its lifetime and discards a SIGPIPE raised
/// meanwhile by a write to a pipe whose reader has gone (unless one was already pending).
class SigpipeGuard {
 public:
  SigpipeGuard() {
    sigemptyset(&pipe_set_);
    sigaddset(&pipe_set_, SIGPIPE);
    sigset_t pending;
    sigemptyset(&pending);
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &pipe_set_, &old_mask_);
  }
  ~SigpipeGuard() {
    if (!was_pending_) {
      sigset_t pending;
      sigemptyset(&pending);
      sigpending(&pending);
      if (sigismember(&pending, SIGPIPE) == 1) {
        const timespec zero{0, 0};
        while (sigtimedwait(&pipe_set_, nullptr, &zero) < 0 && errno == EINTR) {
        }
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  }
  SigpipeGuard(const SigpipeGuard&) = delete;
  SigpipeGuard& operator=(const SigpipeGuard&) = delete;

 private:
  sigset_t pipe_set_;
  sigset_t old_mask_;
  bool was_pending_ = false;
};

}  // namespace

GnuplotRun RunGnuplot(const std::string& program, const std::vector<std::string>& arguments,
                      const std::function<void(gnuplotio::Gnuplot&)>& feed, bool capture_output) {
  Pipe in;
  Pipe out;
  Pipe err;

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in.read_end, STDIN_FILENO);
  if (capture_output) {
    posix_spawn_file_actions_adddup2(&actions, out.write_end, STDOUT_FILENO);
  } else {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  }
  posix_spawn_file_actions_adddup2(&actions, err.write_end, STDERR_FILENO);

  std::vector<std::string> args_storage;
  args_storage.reserve(arguments.size() + 1);
  args_storage.push_back(program);
  args_storage.insert(args_storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& a : args_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = -1;
  const int spawn_error =
      posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    throw NumericalError("cannot run gnuplot ('" + program + "'): " + std::strerror(spawn_error) +
                         "; install gnuplot 5 (Debian/Ubuntu: gnuplot-nox) or put it in PATH");
  }
  in.CloseRead();
  out.CloseWrite();
  err.CloseWrite();
  if (!capture_output) out.CloseRead();

  GnuplotRun run;
  std::atomic<bool> child_exited{false};
  // With no captured output, poll() ignores the negative descriptor.
  std::thread collector(Collect, out.read_end, err.read_end, &run.output, &run.errors,
                        &child_exited);
  {
    SigpipeGuard guard;
    FILE* to_gnuplot = fdopen(in.write_end, "w");
    if (to_gnuplot == nullptr) {
      child_exited = true;
      collector.join();
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      throw NumericalError(std::string("cannot open the pipe to gnuplot: ") + std::strerror(errno));
    }
    in.write_end = -1;  // owned by the FILE now; Gnuplot's destructor fcloses it
    {
      Gnuplot gp(to_gnuplot);
      feed(gp);
      gp << std::flush;
      run.input_complete = !gp.fail();
    }
  }

  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  child_exited = true;
  collector.join();
  if (WIFEXITED(status)) {
    run.exit_status = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    run.signal = WTERMSIG(status);
  }
  return run;
}

GnuplotRun RunGnuplotScript(const std::string& program, const std::vector<std::string>& arguments,
                            const std::string& script, bool capture_output) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
  std::string path = dir + "/locus-gnuplot-XXXXXX";
  const int fd = mkstemp(path.data());
  if (fd < 0) {
    throw NumericalError("cannot write gnuplot's script to a temporary file in '" + dir +
                         "': " + std::strerror(errno));
  }
  struct Remove {
    std::string path;
    ~Remove() { unlink(path.c_str()); }
  } remove{path};
  std::size_t done = 0;
  while (done < script.size()) {
    const ssize_t n = write(fd, script.data() + done, script.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      close(fd);
      throw NumericalError("cannot write gnuplot's script to '" + path + "': " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  close(fd);
  // A single-quoted gnuplot string: a quote inside is written twice.
  std::string quoted = "'";
  for (char c : path) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  quoted += "'";
  return RunGnuplot(
      program, arguments, [&](gnuplotio::Gnuplot& gp) { gp << "load " << quoted << "\n"; },
      capture_output);
}

std::string TrimmedMessages(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  }
  const std::size_t first = lines.size() > 20 ? lines.size() - 20 : 0;
  std::string out;
  for (std::size_t i = first; i < lines.size(); ++i) {
    if (!out.empty()) out += "\n";
    out += lines[i];
  }
  return out;
}

std::string FailureText(const GnuplotRun& run) {
  std::string how;
  if (run.signal != 0) {
    how = "gnuplot was killed by signal " + std::to_string(run.signal);
  } else if (run.exit_status != 0) {
    how = "gnuplot exited with status " + std::to_string(run.exit_status);
  } else {
    how = "gnuplot produced no image";
  }
  const std::string message = TrimmedMessages(run.errors);
  return message.empty() ? how : how + ":\n" + message;
}

std::string WindowTerminal(const std::string& program, std::string* notice) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
    *notice = "no display (DISPLAY is not set), so no plot window was opened";
    return "";
  }
  const GnuplotRun query = RunGnuplot(
      program, {"-d"},
      [](gnuplotio::Gnuplot& gp) { gp << "set print '-'\nprint GPVAL_TERMINALS\n"; }, true);
  if (query.exit_status != 0) {
    throw NumericalError("cannot query gnuplot's terminals: " + FailureText(query));
  }
  std::istringstream names(query.output);
  const std::vector<std::string> terminals{std::istream_iterator<std::string>(names), {}};
  for (const char* candidate : {"qt", "wxt", "x11"}) {
    if (std::find(terminals.begin(), terminals.end(), candidate) != terminals.end()) {
      return candidate;
    }
  }
  *notice =
      "this gnuplot has no window terminal (qt, wxt or x11), so no plot window was opened; "
      "install gnuplot-qt or gnuplot-x11 for --show";
  return "";
}

}  // namespace locus::plots::detail
