#include "coupling/pipeline.h"

#include "common/application.h"
#include "common/cpu_check.h"
#include "common/data_directory.h"
#include "common/error.h"
#include "common/file_integrity.h"
#include "common/hash.h"
#include "common/interrupt.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/progress.h"
#include "common/provenance.h"
#include "common/version.h"
#include "coupling/aggregate_source.h"
#include "coupling/collective_error.h"
#include "coupling/dem_bins_stage.h"
#include "coupling/dem_members.h"
#include "coupling/ejecta_stage.h"
#include "coupling/floor_stage.h"
#include "coupling/parameter_tools.h"
#include "coupling/pipeline_steps.h"
#include "coupling/pipeline_timing.h"
#include "coupling/report_stage.h"
#include "common/run_identity.h"
#include "coupling/run_summary.h"
#include "dispersion/dispersion_stage.h"
#include "photometry/photometry_stage.h"
#include "wave/stage.h"

#include <deal.II/base/mpi.h>


#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace cocoa::coupling
{
  namespace
  {
    void
    declare_pipeline(ParameterHandler &prm)
    {
      declare_common(prm, "results/dimorphos");
      for (const auto &step : steps())
        step.make().declare(prm);
      cocoa::declare(prm, "Pipeline/Layer from the ejecta", "true", Patterns::Bool(), "-",
                     "Fill the photometry's layer model (PHYSICS.md section 6) with the "
                     "lofted regolith: Photometry/Layer/Total mass = the mass lofted over the "
                     "impacted hemisphere (the layer's area), its size law, radii (the "
                     "smallest from cohesion) and density from Coupling/Ejecta and "
                     "Coupling/Regolith, overriding the Photometry/Layer entries.");
    }

    void
    print_help()
    {
      std::cout
        << "cocoa: the impact-to-light-curve pipeline for Dimorphos\n\n"
        << "Usage:\n"
        << "  cocoa FILE.prm [--set \"Section/Sub/Name=value\"]... [--from STAGE] [--only STAGE]\n"
        << "  cocoa --summary FILE.prm   print the system and projectile table,\n"
        << "                             write system.json in the output directory\n"
        << "  cocoa --validate FILE.prm\n"
        << "  cocoa --print-parameters\n"
        << "  cocoa --help\n"
        << "  cocoa --version            the version and the git revision it was built from\n\n"
        << "Each stage runs in its own folder under 'Output directory' and records a\n"
        << "hash of its inputs (its parameters and the contents of the files of earlier\n"
        << "stages it reads); a rerun skips stages that are up to date and reruns those\n"
        << "whose inputs changed. --from STAGE reruns STAGE and every later one; --only\n"
        << "STAGE runs just STAGE (the earlier stages must be complete and up to date).\n"
        << "An interrupted run resumes: finished stages and DEM boxes are skipped, a DEM\n"
        << "box continues from its last checkpoint.\n\n"
        << "Parallelism: the wave stage over all ranks (p4est); DEM boxes of different\n"
        << "bins concurrently on groups of ranks, each box thread-parallel; the\n"
        << "dispersion over particles on all ranks; the rest on rank 0.\n\nStages:";
      for (const auto &s : steps())
        std::cout << " " << s.name;
      std::cout << "\n";
    }

    /// The parameters of one step: its stage's sections and the common ones,
    /// with the pipeline's values, the output folder and its inputs set.
    void
    step_parameters(const Step &step, const Stage &stage, const ParameterHandler &prm,
                    const Parameters &p, const std::string &dir, ParameterHandler &sp,
                    bool ready)
    {
      declare_common(sp, dir + "/" + step.name);
      stage.declare(sp);
      copy_values(prm, sp);
      sp.set("Output directory", dir + "/" + step.name);
      if (step.connect)
        step.connect(sp, p, dir, ready);
    }

    /// Run a stage; a failure on any rank stops every rank with that rank's
    /// message (the serial stages work on rank 0 only while the others wait
    /// here, so an error there must not leave them waiting in a collective).
    void
    run_on_all_ranks(const Stage &stage, RunContext &ctx)
    {
      int         kind = no_failure;
      std::string message;
      try
        {
          stage.run(ctx);
        }
      catch (const std::exception &e)
        {
          kind = failure_kind(e), message = e.what();
        }
      throw_first_failure(kind, message, ctx.comm);
    }

    /// Collective: if any rank has received a signal (one that came while
    /// a stage polled for it, after its last check), stop every rank.
    void
    stop_if_interrupted(MPI_Comm comm, const std::string &where)
    {
      int mine = interrupt_signal(), any = 0;
      MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm);
      if (any)
        throw Interrupted("interrupted by signal " + std::to_string(any) + ": " + where);
    }

  } // namespace

  int
  pipeline_main(int argc, char **argv)
  {
    // DEM threads that wait passively leave the core to other work.
    setenv("OMP_WAIT_POLICY", "passive", 0);
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    check_cpu();
    export_data_directory();
    install_interrupt_handlers();
    MPI_Comm   comm = MPI_COMM_WORLD;
    const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    try
      {
        const CommandLine cl = CommandLine::parse(argc, argv, {"--from", "--only"});
        ParameterHandler  prm;
        declare_pipeline(prm);
        if (cl.mode == CommandLine::Mode::help)
          {
            if (root)
              print_help();
            return 0;
          }
        if (cl.mode == CommandLine::Mode::print_parameters)
          {
            if (root)
              prm.print_parameters(std::cout, ParameterHandler::PRM);
            return 0;
          }
        if (cl.mode == CommandLine::Mode::version)
          {
            if (root)
              std::cout << version_line("cocoa") << std::endl;
            return 0;
          }
        if (cl.file.empty())
          throw InputError("No parameter file given (see --help).");
        std::string from, only;
        for (const auto &e : cl.extra)
          {
            const auto v = e.substr(e.find('=') + 1);
            (e.rfind("--from", 0) == 0 ? from : only) = v;
          }
        const auto all = steps();
        for (const auto &name : {from, only})
          if (!name.empty())
            {
              bool known = false;
              for (const auto &s : all)
                known = known || s.name == name;
              if (!known)
                throw InputError("Unknown stage '" + name + "' (see --help).");
            }
        ParameterSource source;
        source.read(prm, cl.file, cl.overrides);
        const Parameters  p(prm, source);
        const System      system = System::from_parameters(p);
        const std::string dir    = p.get("Output directory");
        // Files written before the first stage (system.json) carry the hash
        // of the pipeline's parameters; each stage's OutputDirectory sets its own.
        set_parameters_hash(hash_string("cocoa\n" + parameters_as_text(prm)));
        // Every stage's parameters are checked before any work, with the
        // inputs the pipeline will give it (the files of earlier stages are
        // checked when the stage starts).
        for (const auto &step : all)
          {
            const Stage      stage = step.make();
            ParameterHandler sp;
            step_parameters(step, stage, prm, p, dir, sp, false);
            const Parameters sparams(sp, source);
            (stage.check_parameters ? stage.check_parameters : stage.check)(sparams, system);
          }
        if (p.get_double("DEM/Grains/Density") != p.get_double("Coupling/Regolith/Grain density"))
          throw p.error("DEM/Grains/Density",
                        "the DEM boxes stand for the regolith: their grain density must be "
                        "'Coupling/Regolith/Grain density' (" +
                          p.get("Coupling/Regolith/Grain density") + " kg/m^3).");
        if (cl.mode == CommandLine::Mode::validate)
          {
            if (root)
              std::cout << cl.file << ": valid parameters for cocoa" << std::endl;
            return 0;
          }
        if (root)
          {
            std::cout << system.summary_table() << std::flush;
            std::error_code ec;
            fs::create_directories(dir, ec);
            if (ec)
              throw InputError("Cannot create the output directory '" + dir +
                               "': " + ec.message());
            write_file_atomically(dir + "/system.json", system.summary_json());
          }
        if (cl.mode == CommandLine::Mode::summary)
          {
            if (root)
              std::cout << "wrote " << dir << "/system.json" << std::endl;
            return 0;
          }

        const auto        start       = std::chrono::steady_clock::now();
        const std::string interrupted = dir + "/interrupted.json";
        if (root && fs::exists(interrupted))
          std::cout << "cocoa: the last run was interrupted (" << interrupted
                    << "): " << read_text_file(interrupted) << std::flush;
        bool rerun_rest = false, past_only = false;
        for (const auto &step : all)
          {
            if (past_only)
              break; // --only: the later stages are left as they are
            const std::string sdir = dir + "/" + step.name;
            if (step.needed && !step.needed(p))
              {
                if (step.name == only)
                  throw InputError("--only " + only + ": the stage '" + only +
                                   "' is not part of this run (Coupling/Floor/Source = aggregate: "
                                   "the floor motion comes from the aggregate run).");
                if (step.name == from)
                  rerun_rest = true;
                if (root)
                  std::cout << "cocoa: stage " << step.name
                            << " is not run: Coupling/Floor/Source = aggregate (the floor "
                               "motion comes from "
                            << p.get("Coupling/Floor/Aggregate/Run") << ")" << std::endl;
                continue;
              }
            if (root) // what a signal records (common/interrupt.h)
              set_interrupt_record(interrupted,
                                   JsonObject().add("stage", step.name).add("folder", sdir),
                                   "the stage " + step.name +
                                     " ended at once, no checkpoint written (the same command "
                                     "runs it again, from its last checkpoint if it has one), recorded in " +
                                     interrupted);
            stop_if_interrupted(comm, "the pipeline, before the stage " + step.name);
            const Stage      stage = step.make();
            ParameterHandler sp;
            step_parameters(step, stage, prm, p, dir, sp, true);
            std::string text = parameters_as_text(sp);
            if (step.inputs)
              {
                // Rank 0 hashes the input files; every rank needs the text,
                // and stops with rank 0 if an input is damaged (it waited in
                // the broadcast below while rank 0 had stopped: a hang). An
                // input its stage recorded is checked against that record
                // first, so that the message names the file and the stage.
                std::string inputs, message;
                int         kind = no_failure;
                if (root)
                  try
                    {
                      for (const auto &f : step.inputs(dir, p))
                        {
                          if (fs::exists(f))
                            verify_file(f);
                          inputs += "# input " + f + " " +
                                    (fs::exists(f) ? content_hash(f) : std::string("missing")) +
                                    "\n";
                        }
                    }
                  catch (const std::exception &e)
                    {
                      kind = failure_kind(e), message = e.what();
                    }
                throw_first_failure(kind, message, comm);
                int n = int(inputs.size());
                MPI_Bcast(&n, 1, MPI_INT, 0, comm);
                inputs.resize(n);
                MPI_Bcast(inputs.data(), n, MPI_CHAR, 0, comm);
                text += inputs;
              }
            // The same physics in another folder or on other threads is the
            // same run (a resubmitted job reuses it).
            const std::string identity = run_identity(text, {{dir, "<output>"}});
            const std::string hash     = hash_string(step.name + "\n" + identity);
            if (!only.empty() && step.name != only)
              {
                if (!OutputDirectory::is_complete(sdir, step.name, hash))
                  throw InputError("--only " + only + ": the earlier stage '" + step.name +
                                   "' is not complete and up to date; run without --only.");
                continue;
              }
            if (!only.empty())
              {
                past_only  = true;
                rerun_rest = true; // --only STAGE runs it even if it is up to date
              }
            if (step.name == from)
              rerun_rest = true;
            if (!rerun_rest && OutputDirectory::is_complete(sdir, step.name, hash))
              {
                if (root)
                  std::cout << "cocoa: stage " << step.name << " is up to date (" << sdir
                            << "), skipped" << std::endl;
                continue;
              }
            if (!from.empty())
              rerun_rest = true; // --from: every later stage reruns
            if (root)
              std::cout << "cocoa: stage " << step.name << " starts (" << sdir << ")"
                        << std::endl;
            const auto       t0 = std::chrono::steady_clock::now();
            const Parameters sparams(sp, source);
            stage.check(sparams, system); // now with its input files
            OutputDirectory out(sdir, step.name, text, comm, true, identity);
            if (root)
              write_file_atomically(out.file("system.json"), system.summary_json());
            RunContext ctx{comm, sparams, system, out, root};
            run_on_all_ranks(stage, ctx);
            out.finish();
            const double seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (root)
              {
                record_time(dir, step.name, seconds);
                std::cout << "cocoa: stage " << step.name << " done in "
                          << Progress::format_duration(seconds) << std::endl;
              }
          }

        clear_interrupt_record();
        if (root)
          {
            std::error_code ec;
            fs::remove(interrupted, ec); // every stage this run reached is complete
            const std::string summary = dir + "/report/summary.json";
            std::cout << "cocoa: summary of " << dir << "\n";
            if (fs::exists(summary))
              std::cout << summary_text(summary);
            if (fs::exists(dir + "/report/index.html"))
              std::cout << "  report                           " << dir << "/report/index.html\n";
            // The last run of each stage (skipped stages keep their time).
            if (fs::exists(dir + "/pipeline_timing.csv"))
              std::cout << "  stage wall times (last run)      " << stage_times(dir) << "\n";
            std::cout << "cocoa: finished in "
                      << Progress::format_duration(
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                             .count())
                      << std::endl;
          }
        return 0;
      }
    catch (const InputError &e)
      {
        report_error("cocoa", "error", e.what(), comm);
        return 2;
      }
    catch (const RunError &e)
      {
        // (a stage's Interrupted reaches here as a RunError of every rank)
        if (dynamic_cast<const Interrupted *>(&e) || interrupt_signal())
          {
            const int signal = interrupt_signal() ? interrupt_signal() : SIGTERM;
            if (root)
              write_interrupt_record(signal);
            report_error("cocoa", "interrupted", e.what(), comm);
            return interrupt_exit_code(signal);
          }
        report_error("cocoa", "run failed", e.what(), comm);
        return 3;
      }
    catch (const std::exception &e)
      {
        std::cerr << "cocoa: internal error: " << e.what() << std::endl;
        if (dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
          MPI_Abort(comm, 4);
        return 4;
      }
  }
} // namespace cocoa::coupling
