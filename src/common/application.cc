#include "common/application.h"

#include "common/cpu_check.h"
#include "common/data_directory.h"
#include "common/error.h"
#include "common/interrupt.h"
#include "common/run_identity.h"
#include "common/version.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <iostream>
#include <sstream>

namespace cocoa
{
  void
  declare_common(ParameterHandler &prm, const std::string &default_output)
  {
    System::declare(prm);
    cocoa::declare(prm, "Output directory", default_output, Patterns::Anything(), "path",
                   "Folder for every file this run writes (created if "
                   "needed). Nothing is written outside it.");
  }

  CommandLine
  CommandLine::parse(int argc, char **argv, const std::vector<std::string> &accepted_extra)
  {
    CommandLine c;
    c.mode         = Mode::run;
    bool have_mode = false;
    auto set_mode  = [&](Mode m, const std::string &opt) {
      if (have_mode)
        throw InputError("Option " + opt + " cannot be combined with another mode option.");
      c.mode    = m;
      have_mode = true;
    };
    for (int i = 1; i < argc; ++i)
      {
        const std::string a     = argv[i];
        auto              value = [&](const std::string &opt) -> std::string {
          if (i + 1 >= argc)
            throw InputError("Option " + opt + " needs a value.");
          return argv[++i];
        };
        if (a == "--help" || a == "-h")
          set_mode(Mode::help, a);
        else if (a == "--version")
          set_mode(Mode::version, a);
        else if (a == "--print-parameters")
          set_mode(Mode::print_parameters, a);
        else if (a == "--validate")
          {
            set_mode(Mode::validate, a);
            if (i + 1 < argc && argv[i + 1][0] != '-')
              c.file = argv[++i];
          }
        else if (a == "--summary")
          {
            set_mode(Mode::summary, a);
            if (i + 1 < argc && argv[i + 1][0] != '-')
              c.file = argv[++i];
          }
        else if (a == "--set")
          c.overrides.push_back(value(a));
        else if (a.rfind("--set=", 0) == 0)
          c.overrides.push_back(a.substr(6));
        else if (a == "--overwrite")
          c.overwrite = true;
        else if (!a.empty() && a[0] == '-')
          {
            bool ok = false;
            for (const auto &e : accepted_extra)
              if (a == e)
                {
                  c.extra.push_back(a + "=" + value(a));
                  ok = true;
                }
            if (!ok)
              throw InputError("Unknown option '" + a + "' (see --help).");
          }
        else if (c.file.empty())
          c.file = a;
        else
          throw InputError("More than one parameter file given ('" + c.file + "' and '" + a +
                           "').");
      }
    if (argc <= 1)
      c.mode = Mode::help;
    if ((c.mode == Mode::run || c.mode == Mode::validate) && c.file.empty())
      throw InputError("No parameter file given. Usage: " + std::string(argv[0]) +
                       " FILE.prm (see --help).");
    return c;
  }

  void
  report_error(const std::string &program, const std::string &kind, const std::string &message,
               MPI_Comm comm)
  {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0)
      std::cerr << program << ": " << kind << ": " << message << std::endl;
  }

  namespace
  {
    void
    print_help(const Stage &stage)
    {
      const std::string exe = "cocoa-" + stage.name;
      std::cout
        << exe << ": " << stage.purpose << "\n\n"
        << "Usage:\n"
        << "  " << exe << " FILE.prm [--set \"Section/Sub/Name=value\"]... [--overwrite]\n"
        << "  " << exe << " --validate FILE.prm [--set ...]\n"
        << "  " << exe << " --print-parameters\n"
        << "  " << exe << " --help\n"
        << "  " << exe << " --version\n\n"
        << "Options:\n"
        << "  --set \"A/B/Name=value\"  override an entry after the file is read\n"
        << "                          (repeatable; applied in order)\n"
        << "  --validate FILE.prm     read and check the file, do nothing else\n"
        << "  --print-parameters      every entry with its default, pattern,\n"
        << "                          unit and documentation\n"
        << "  --overwrite             replace results of a different earlier run\n"
        << "                          in the output directory\n"
        << "  --version               the version and the git revision it was built from\n\n"
        << "Parallelism: " << stage.parallelism << "\n";
    }
  } // namespace

  void
  start_program()
  {
    check_cpu();
    export_data_directory();
    install_interrupt_handlers();
  }

  bool
  print_information(const CommandLine &cl, const ParameterHandler &prm, const std::string &program,
                    const std::function<void()> &help, bool root)
  {
    using Mode = CommandLine::Mode;
    if (cl.mode != Mode::help && cl.mode != Mode::version && cl.mode != Mode::print_parameters)
      return false;
    if (!root)
      return true;
    if (cl.mode == Mode::help)
      help();
    else if (cl.mode == Mode::version)
      std::cout << version_line(program) << std::endl;
    else
      prm.print_parameters(std::cout, ParameterHandler::PRM);
    return true;
  }

  namespace
  {
    /// run_stage after the modes that only print: read and check the
    /// parameters, then run the stage (unless --validate).
    int
    check_and_run(const CommandLine &cl, ParameterHandler &prm, const Stage &stage, MPI_Comm comm,
                  bool root)
    {
      const std::string program = "cocoa-" + stage.name;
      if (cl.mode == CommandLine::Mode::summary)
        throw InputError("--summary is an option of the pipeline driver "
                         "'cocoa', not of " +
                         program + ".");
      ParameterSource source;
      source.read(prm, cl.file, cl.overrides);
      const Parameters p(prm, source);
      const System     system = System::from_parameters(p);
      stage.check(p, system);
      if (cl.mode == CommandLine::Mode::validate)
        {
          if (root)
            std::cout << cl.file << ": valid parameters for " << program << std::endl;
          return 0;
        }
      // The run's identity: its physics, not its folder, its checkpoint
      // interval or thread count (common/run_identity.h), so that a rerun
      // with another checkpoint interval resumes and reuses the results.
      const std::string text = parameters_as_text(prm);
      OutputDirectory   out(p.get("Output directory"), stage.name, text, comm, cl.overwrite,
                            run_identity(text, {{p.get("Output directory"), "<output>"}}));
      if (root)
        {
          std::cout << program << " " << cl.file << "\n" << system.summary_table() << std::flush;
          write_file_atomically(out.file("system.json"), system.summary_json());
        }
      RunContext ctx{comm, p, system, out, root};
      stage.run(ctx);
      out.finish();
      return 0;
    }
  } // namespace

  int
  run_stage(int argc, char **argv, const Stage &stage)
  {
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    start_program();
    MPI_Comm          comm    = MPI_COMM_WORLD;
    const bool        root    = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const std::string program = "cocoa-" + stage.name;
    try
      {
        const CommandLine cl = CommandLine::parse(argc, argv);
        ParameterHandler  prm;
        declare_common(prm, "results/" + stage.name);
        stage.declare(prm);
        if (print_information(
              cl, prm, program, [&] { print_help(stage); }, root))
          return 0;
        return check_and_run(cl, prm, stage, comm, root);
      }
    catch (const InputError &e)
      {
        report_error(program, "error", e.what(), comm);
        return 2;
      }
    catch (const RunError &e)
      {
        if (const int signal = interrupt_signal())
          {
            report_error(program, "interrupted", e.what(), comm);
            return interrupt_exit_code(signal);
          }
        report_error(program, "run failed", e.what(), comm);
        return 3;
      }
    catch (const std::exception &e)
      {
        std::cerr << program << " (rank " << dealii::Utilities::MPI::this_mpi_process(comm)
                  << "): internal error: " << e.what() << std::endl;
        if (dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
          MPI_Abort(comm, 4);
        return 4;
      }
  }
} // namespace cocoa
