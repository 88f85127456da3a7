// Drawing a figure with gnuplot: a private temporary directory for the data files and scripts
// (removed with the object), gnuplot run on a script file without a shell, and the PNG written
// beside its target and renamed into place, so that a failed or killed gnuplot never leaves a
// half-drawn figure under the final name.
//
//   GnuplotWorkspace ws;                                   // /tmp/vodoe-report-XXXXXX
//   std::string dat = ws.WriteFile("allan_x.dat", rows);
//   std::string script = "set terminal pngcairo size 900,600\nset output " +
//                        GnuplotString(PartialPath(png)) + "\nplot " + GnuplotString(dat) + " using 1:2\n";
//   GnuplotRun run = RunGnuplot("gnuplot", ws, "allan", script, png);
//   if (!run.ok) std::cerr << run.error;                  // "gnuplot 'gnuplot' was not found …"
//
// The script must write its output to PartialPath(png) and end with `unset output` (RunGnuplot
// appends it) so that gnuplot has closed the file before it is renamed.
#pragma once

#include <filesystem>
#include <string>

namespace vodoe::results {

// A fresh directory under the system temporary directory, removed (with its contents) by the
// destructor. Throws std::runtime_error naming the directory when it cannot be created.
class GnuplotWorkspace {
 public:
  GnuplotWorkspace();
  ~GnuplotWorkspace();
  GnuplotWorkspace(const GnuplotWorkspace&) = delete;
  GnuplotWorkspace& operator=(const GnuplotWorkspace&) = delete;

  // Writes `text` to DIR/name and returns its path. Throws std::runtime_error naming the file.
  std::string WriteFile(const std::string& name, const std::string& text) const;
  const std::filesystem::path& Dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

struct GnuplotRun {
  bool ok = false;
  std::string error;  // one sentence: not found, exit status with gnuplot's first error line, no output
  // The image could not be written where it belongs (an incomplete PNG, or gnuplot failed on a
  // file system with no space left): not gnuplot's fault, and fatal for a report that must not
  // replace an earlier one with less.
  bool write_failed = false;
  bool timed_out = false;  // gnuplot did not finish within the timeout and was killed
};

// How long one gnuplot run may take before it is killed: 120 s, or the whole seconds in the
// environment variable VODOE_GNUPLOT_TIMEOUT (for slow machines, and for tests). A figure that
// takes longer is a hung gnuplot (a wrapper waiting for input, a network file system), not work.
double GnuplotTimeoutSeconds();

// Runs `gnuplot` (a name looked up on PATH, or a path) on `script` (saved as DIR/name.gp, its
// messages in DIR/name.log) in its own process group, then checks that PartialPath(png) is a
// complete PNG and renames it to `png`. A run longer than GnuplotTimeoutSeconds() is killed (the
// whole group) and reported naming the figure. Never throws for a gnuplot that is missing, fails
// or hangs: the reason is returned, and the earlier `png`, if any, is left as it was.
GnuplotRun RunGnuplot(const std::string& gnuplot, const GnuplotWorkspace& workspace, const std::string& name,
                      const std::string& script, const std::string& png);

// Where the script must write `png`: png + ".partial".
std::string PartialPath(const std::string& png);

// `text` as a double-quoted gnuplot string: backslash and double quote escaped, a newline as \n
// (which gnuplot turns back into a line break), so any file name or label is safe in a script.
std::string GnuplotString(const std::string& text);

// `v` as a number of a gnuplot data file (%.10g); "NaN" for a value that is not finite, which
// gnuplot skips.
std::string GnuplotNumber(double v);

}  // namespace vodoe::results
