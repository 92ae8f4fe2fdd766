// The qlcc command: dispatch to a subcommand (command.h), and the outer
// guard that turns any escaped failure into a message and an exit code
// instead of a crash.
#include <malloc.h>

#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "compiler/cli/command.h"
#include "compiler/cli/signal_cleanup.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/numerical_libraries.h"
#include "compiler/report/svg_plot.h"
#include "compiler/spec/spec_field_reader.h"

namespace qlcc::cli {
namespace {

std::string MainHelp() {
  std::string text =
      "usage: qlcc COMMAND [ARGS...]\n"
      "       qlcc --help | --version\n"
      "\n"
      "qlcc compiles a control spec (JSON: plant, actuator saturation, reference,\n"
      "performance specs) into a controller, by quasilinear control.\n"
      "\n"
      "commands:\n";
  for (const Command& c : Commands()) text += fmt::format("  {:<10}{}\n", c.name, c.summary);
  text +=
      "\n"
      "`qlcc COMMAND --help` describes one command. Diagnostics go to stderr as\n"
      "FILE: /json/pointer: error: message. Exit status: 0 success, 1 valid spec\n"
      "but infeasible, 2 invalid input or usage, 3 internal error.\n"
      "\n"
      "example:\n"
      "  qlcc check examples/maglev/maglev.json\n"
      "\n"
      "The spec language: dsl-spec/README.md.\n";
  return text;
}

std::vector<std::string> CommandNames() {
  std::vector<std::string> names;
  for (const Command& c : Commands()) names.push_back(c.name);
  return names;
}

int Dispatch(const std::vector<std::string>& args, CommandIo& io) {
  if (args.empty()) {
    io.err << "qlcc: error: no command given\n"
           << "qlcc: note: usage: qlcc COMMAND [ARGS...]; see qlcc --help\n";
    return kExitInvalid;
  }
  const std::string& first = args[0];
  if (first == "--help" || first == "-h" || first == "help") {
    if (first == "help" && args.size() > 1) {
      if (const Command* c = FindCommand(args[1])) {
        io.out << c->help;
        return kExitOk;
      }
    }
    io.out << MainHelp();
    return kExitOk;
  }
  if (first == "--version" || first == "-V") {
    io.out << "qlcc " << QLCC_VERSION << "\n";
    // The numerical libraries as loaded: the build pins the reference
    // BLAS/LAPACK, and this shows which files the process actually uses.
    for (const qlcc::lti::NumericalLibrary& l : qlcc::lti::NumericalLibraries())
      io.out << fmt::format("  {:<8} {:<16} {}\n", l.name, l.version.empty() ? "-" : l.version,
                            l.path.empty() ? "(not loaded)" : l.path);
    return kExitOk;
  }
  const Command* command = FindCommand(first);
  if (command == nullptr) {
    const std::string close = ClosestMatch(first, CommandNames());
    io.err << fmt::format("qlcc: error: unknown {} '{}'\n", !first.empty() && first[0] == '-' ? "option" : "command",
                          TerminalText(first));
    io.err << (close.empty() ? fmt::format("qlcc: note: commands: {}; see qlcc --help\n",
                                           QuotedList(CommandNames()))
                             : fmt::format("qlcc: note: did you mean '{}'?\n", close));
    return kExitInvalid;
  }
  std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const std::string& a : rest) {
    if (a == "--help" || a == "-h") {
      io.out << command->help;
      return kExitOk;
    }
  }
  return command->run(rest, io);
}

// A verification run allocates its trajectories (several MB for a fast
// sample rate) and frees them; by default glibc returns such blocks to the
// kernel at once and the next run faults the pages in again: those page
// faults would be most of a compile's system time. Blocks up to 256 MiB come
// from the heap instead, and up to 1 GiB of free heap is kept for reuse.
void KeepFreedMemoryForReuse() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace
}  // namespace qlcc::cli

int main(int argc, char** argv) {
  using namespace qlcc::cli;
  InstallSignalCleanup();  // first: before any thread exists
  KeepFreedMemoryForReuse();
  std::vector<std::string> args(argv + 1, argv + argc);
  CommandIo io{std::cout, std::cerr};
  int code = kExitInternal;
  try {
    code = Dispatch(args, io);
  } catch (const qlcc::NumericalError& e) {
    std::cerr << "qlcc: error: " << qlcc::TerminalText(e.what()) << "\n";
    if (!e.hint().empty()) std::cerr << "qlcc: note: " << e.hint() << "\n";
    code = kExitInfeasible;
  } catch (const qlcc::report::PlotDeviceError& e) {
    std::cerr << "qlcc: error: " << e.what() << "\n"
              << "qlcc: note: the report's plots need PLplot's svg driver; nothing was written\n";
    code = kExitInternal;
  } catch (const std::bad_alloc&) {
    // The machine's limit, not a bug: nothing was written (the output is
    // replaced only by a complete new one).
    std::cerr << "qlcc: internal error: out of memory (std::bad_alloc)\n"
              << "qlcc: note: nothing was written; run with more memory\n";
    code = kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "qlcc: internal error: " << e.what() << "\n"
              << "qlcc: note: this is a bug in qlcc, not in the spec; please report it with the spec\n";
    code = kExitInternal;
  } catch (...) {
    std::cerr << "qlcc: internal error: unknown exception\n"
              << "qlcc: note: this is a bug in qlcc, not in the spec; please report it with the spec\n";
    code = kExitInternal;
  }
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "qlcc: error: cannot write the output\n";
    if (code == kExitOk) code = kExitInvalid;
  }
  return code;
}
