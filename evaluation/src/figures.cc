#include "obslam/evaluation/figures.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "obslam/core/file_io.h"

namespace obslam::evaluation {

namespace {
// Quotes for /bin/sh.
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

Status DrawFigures(const std::string& dir, const std::string& final_dir, std::string* note) {
  const std::string script = dir + "/plot_figures.py";
  if (Status s = WriteFileAtomically(script, PlotScript()); !s.ok()) return s;
  // Debian's python3-matplotlib installs for the system interpreter, which a
  // python3 earlier on PATH (pyenv, a virtualenv) may not see.
  std::string python;
  for (const char* candidate : {"/usr/bin/python3", "python3"}) {
    if (Shell(Quoted(candidate) + " -c 'import matplotlib' >/dev/null 2>&1") == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) {
    *note = "figures skipped: python3 with matplotlib is not installed (apt-get install python3-matplotlib), "
            "then run: python3 " + final_dir + "/plot_figures.py " + final_dir;
    return Status::Ok();
  }
  const std::string log = dir + "/figures.log";
  if (Shell(Quoted(python) + " " + Quoted(script) + " " + Quoted(dir) + " >" + Quoted(log) + " 2>&1") != 0) {
    return Status::Error("plot_figures.py failed:\n" + ReadText(log));
  }
  std::filesystem::remove(log);
  *note = "figures in " + final_dir + "/figures/ (redraw: " + python + " " + final_dir + "/plot_figures.py " + final_dir + ")";
  return Status::Ok();
}

}  // namespace obslam::evaluation
