// Running gnuplot as a child process and talking to it through gnuplot-iostream (private).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace gnuplotio {
class Gnuplot;  // gnuplot-iostream
}

namespace locus::plots::detail {

struct GnuplotRun {
  int exit_status = -1;        ///< the exit status, or -1 when gnuplot was killed by a signal
  int signal = 0;              ///< the signal that ended it, or 0
  std::string output;          ///< its standard output (the image)
  std::string errors;          ///< its standard error
  bool input_complete = true;  ///< false when gnuplot stopped reading before the end
};

/// Starts `program` with `arguments` (posix_spawnp, so a bare name is looked up in PATH), hands
/// its standard input to `feed` as a gnuplot-iostream Gnuplot stream, closes it, collects its
/// standard output (when capture_output; else it goes to /dev/null) and standard error in
/// threads (so neither pipe can fill and stall gnuplot), and waits for it to exit. SIGPIPE is
/// blocked in the calling thread while feeding, so a gnuplot that exits early cannot kill the
/// caller. Throws NumericalError when the program cannot be started (naming it and the reason).
GnuplotRun RunGnuplot(const std::string& program, const std::vector<std::string>& arguments,
                      const std::function<void(gnuplotio::Gnuplot&)>& feed, bool capture_output);

/// RunGnuplot for a whole script: `script` is written to a temporary file (in $TMPDIR, else
/// /tmp) and gnuplot is sent one `load` of it, because gnuplot reads commands from a pipe one
/// byte at a time (100,000 data rows: 14.5 s through a pipe, 0.36 s loaded from a file). The
/// file is removed once gnuplot has exited. Throws NumericalError when it cannot be written.
GnuplotRun RunGnuplotScript(const std::string& program, const std::vector<std::string>& arguments,
                            const std::string& script, bool capture_output);

/// gnuplot's messages without blank lines, the last 20 lines (the ones that matter).
std::string TrimmedMessages(const std::string& text);

/// How a run failed: "gnuplot was killed by signal N", "gnuplot exited with status N" or
/// "gnuplot produced no image", then its trimmed standard error after a colon and a newline.
std::string FailureText(const GnuplotRun& run);

/// The terminal for a plot window: the first of qt, wxt and x11 that `program` has. Empty, with
/// *notice saying why, when there is no display (DISPLAY and WAYLAND_DISPLAY unset) or no window
/// terminal. Throws NumericalError when gnuplot cannot be asked for its terminals.
std::string WindowTerminal(const std::string& program, std::string* notice);

}  // namespace locus::plots::detail
