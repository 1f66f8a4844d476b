// The command line shared by every cocoa executable.
//
//   cocoa-<stage> FILE.prm [--set "Section/Sub/Name=value"]... [--overwrite]
//   cocoa-<stage> --validate FILE.prm [--set ...]
//   cocoa-<stage> --print-parameters
//   cocoa-<stage> --help
//   cocoa-<stage> --version
//
// Parameters are read and checked completely before any work is done.
#pragma once

#include "common/output_directory.h"
#include "common/parameters.h"
#include "common/system.h"

#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

namespace cocoa
{
  /// What a stage's run() receives.
  struct RunContext
  {
    MPI_Comm          comm;
    const Parameters &parameters;
    const System     &system;
    OutputDirectory  &output;
    bool              verbose; ///< true on rank 0
  };

  /// A stage executable: how to declare, check and run it.
  struct Stage
  {
    std::string name;        ///< "wave": the executable is cocoa-wave
    std::string purpose;     ///< one line for --help
    std::string parallelism; ///< how it uses MPI ranks and threads
    /// Declare the stage's own sections (System and Output directory are
    /// declared for every stage).
    std::function<void(ParameterHandler &)> declare;
    /// Parse and check everything the run needs; throw InputError on bad
    /// input. Called before any output is written.
    std::function<void(const Parameters &, const System &)> check;
    /// Optional: the checks of check() that do not need the stage's input
    /// files. The pipeline calls it before any work, when the stages
    /// upstream have not written those files yet (empty: check() is used).
    std::function<void(const Parameters &, const System &)> check_parameters;
    /// Do the work.
    std::function<void(RunContext &)> run;
    /// Whether the stage writes results (false for tools like --summary).
    bool writes_output = true;
  };

  /// Sets the checks of @p s from one reader, @p read(p, system, inputs),
  /// that parses and checks the stage's entries and, if @p inputs, its
  /// input files: check() with them, check_parameters() without.
  template <class Read>
  void
  check_by(Stage &s, Read read)
  {
    s.check = [read](const Parameters &p, const System &system) {
      read(p, system, true);
    };
    s.check_parameters = [read](const Parameters &p, const System &system) {
      read(p, system, false);
    };
  }

  /// Declare the entries every executable has (System, Output directory).
  void
  declare_common(ParameterHandler &prm, const std::string &default_output);

  /// Parsed command line.
  struct CommandLine
  {
    enum class Mode
    {
      run,
      validate,
      print_parameters,
      help,
      summary,
      version
    } mode = Mode::help;
    std::string              file;
    std::vector<std::string> overrides;
    bool                     overwrite = false;
    std::vector<std::string> extra; ///< further options for the executable

    /// Throws InputError on an unknown option. Options in @p accepted_extra
    /// (e.g. "--from") take a value and are passed through in extra as
    /// "--from=value".
    static CommandLine
    parse(int argc, char **argv, const std::vector<std::string> &accepted_extra = {});
  };

  /// What every executable does first, after MPI_Init: check the CPU
  /// (common/cpu_check.h), export the data directory and install the
  /// signal handlers (common/interrupt.h).
  void
  start_program();

  /// The modes that only print (--help, --version, --print-parameters):
  /// print what @p cl asks for on rank 0 (@p root) and return true; false
  /// for the other modes. @p help prints the help text, @p program names
  /// the executable in the version line.
  bool
  print_information(const CommandLine &cl, const ParameterHandler &prm, const std::string &program,
                    const std::function<void()> &help, bool root);

  /// Run a stage executable; returns the process exit code (0 success,
  /// 2 bad input, 3 run failure).
  int
  run_stage(int argc, char **argv, const Stage &stage);

  /// Print an error message from rank 0 in a uniform style.
  void
  report_error(const std::string &program, const std::string &kind, const std::string &message,
               MPI_Comm comm);
} // namespace cocoa
