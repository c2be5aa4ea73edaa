#include "eval/gnuplot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace reckon {
namespace {

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

// gnuplot draws each image under this temporary name; RunGnuplot renames it once the image is complete, so a
// failed or killed gnuplot never leaves a half-drawn figure under the final name.
std::string PartialImage(const std::string& image) { return image + ".tmp." + std::to_string(getpid()); }

// Runs gnuplot on `script` inside `dir`; fills ok/message; images must then exist and be non-empty.
void RunGnuplot(const std::string& dir, const std::string& script, const FigureOptions& options,
                FigureSummary* summary) {
  const std::string log = script + ".log";
  const std::string command = "cd " + ShellQuote(dir) + " && " + ShellQuote(options.gnuplot) + " " +
                              ShellQuote(script) + " > " + ShellQuote(log) + " 2>&1";
  const int status = std::system(command.c_str());
  const std::filesystem::path log_path = std::filesystem::path(dir) / log;
  std::string output;
  {
    std::ifstream in(log_path);
    std::stringstream ss;
    ss << in.rdbuf();
    output = ss.str();
  }
  std::error_code ec;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    for (const std::string& image : summary->images) std::filesystem::remove(PartialImage(image), ec);
    summary->ok = false;
    summary->message = "gnuplot (" + options.gnuplot + ") failed on " + (std::filesystem::path(dir) / script).string() +
                       (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? ": program not found (install gnuplot)"
                                                                        : "") +
                       (output.empty() ? "" : ": " + output);
    return;
  }
  std::filesystem::remove(log_path, ec);  // an empty log of a good run is noise in the output folder
  for (const std::string& image : summary->images) {
    const std::string partial = PartialImage(image);
    if (!std::filesystem::exists(partial) || std::filesystem::file_size(partial) == 0) {
      for (const std::string& other : summary->images) std::filesystem::remove(PartialImage(other), ec);
      summary->ok = false;
      summary->message = "gnuplot ran but did not write " + image + (output.empty() ? "" : ": " + output);
      return;
    }
  }
  for (const std::string& image : summary->images) std::filesystem::rename(PartialImage(image), image);
  summary->ok = true;
}

}  // namespace reckon
