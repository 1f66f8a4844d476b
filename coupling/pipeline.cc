#include "coupling/pipeline.h"

#include "common/application.h"
#include "common/error.h"
#include "common/file_integrity.h"
#include "common/hash.h"
#include "common/interrupt.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/progress.h"
#include "common/provenance.h"
#include "common/run_identity.h"
#include "common/version.h"
#include "coupling/collective_error.h"
#include "coupling/parameter_tools.h"
#include "coupling/pipeline_steps.h"
#include "coupling/pipeline_timing.h"
#include "coupling/run_summary.h"

#include <deal.II/base/mpi.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>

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
                    const Parameters &p, const std::string &dir, ParameterHandler &sp, bool ready)
    {
      declare_common(sp, dir + "/" + step.name);
      stage.declare(sp);
      copy_values(prm, sp);
      sp.set("Output directory", dir + "/" + step.name);
      if (step.connect)
        step.connect(sp, p, dir, ready);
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

    /// The stages that --from and --only name ("" if not given).
    struct StageSelection
    {
      std::string from, only;
    };

    StageSelection
    stage_selection(const CommandLine &cl, const std::vector<Step> &all)
    {
      StageSelection sel;
      for (const auto &e : cl.extra)
        {
          const auto v                                      = e.substr(e.find('=') + 1);
          (e.rfind("--from", 0) == 0 ? sel.from : sel.only) = v;
        }
      for (const auto &name : {sel.from, sel.only})
        if (!name.empty())
          {
            bool known = false;
            for (const auto &s : all)
              known = known || s.name == name;
            if (!known)
              throw InputError("Unknown stage '" + name + "' (see --help).");
          }
      return sel;
    }

    /// What every step of a run shares.
    struct PipelineRun
    {
      MPI_Comm                comm;
      bool                    root;
      const ParameterHandler &prm;
      const ParameterSource  &source;
      const Parameters       &p;
      const System           &system;
      std::string             dir; ///< the output directory
      StageSelection          sel;
      std::vector<Step>       all;
    };

    /// Every stage's parameters are checked before any work, with the
    /// inputs the pipeline will give it (the files of earlier stages are
    /// checked when the stage starts), and the DEM's grains are the
    /// regolith's.
    void
    check_before_any_work(const PipelineRun &r)
    {
      for (const auto &step : r.all)
        {
          const Stage      stage = step.make();
          ParameterHandler sp;
          step_parameters(step, stage, r.prm, r.p, r.dir, sp, false);
          const Parameters sparams(sp, r.source);
          (stage.check_parameters ? stage.check_parameters : stage.check)(sparams, r.system);
        }
      const Parameters &p = r.p;
      if (p.get_double("DEM/Grains/Density") != p.get_double("Coupling/Regolith/Grain density"))
        throw p.error("DEM/Grains/Density",
                      "the DEM boxes stand for the regolith: their grain density must be "
                      "'Coupling/Regolith/Grain density' (" +
                        p.get("Coupling/Regolith/Grain density") + " kg/m^3).");
    }

    /// The system's table on the terminal and system.json in the output
    /// directory (rank 0).
    void
    write_system(const PipelineRun &r)
    {
      if (!r.root)
        return;
      std::cout << r.system.summary_table() << std::flush;
      std::error_code ec;
      fs::create_directories(r.dir, ec);
      if (ec)
        throw InputError("Cannot create the output directory '" + r.dir + "': " + ec.message());
      write_file_atomically(r.dir + "/system.json", r.system.summary_json());
    }

    /// The hashes of the files @p step reads, as lines of its parameter
    /// text. Rank 0 hashes the input files; every rank needs the text,
    /// and stops with rank 0 if an input is damaged (it waited in the
    /// broadcast below while rank 0 had stopped: a hang). An input its
    /// stage recorded is checked against that record first, so that the
    /// message names the file and the stage.
    std::string
    input_hashes(const Step &step, const PipelineRun &r)
    {
      std::string inputs;
      if (!step.inputs)
        return inputs;
      run_collectively(r.comm, [&] {
        if (r.root)
          for (const auto &f : step.inputs(r.dir, r.p))
            {
              if (fs::exists(f))
                verify_file(f);
              inputs += "# input " + f + " " +
                        (fs::exists(f) ? content_hash(f) : std::string("missing")) + "\n";
            }
      });
      int n = int(inputs.size());
      MPI_Bcast(&n, 1, MPI_INT, 0, r.comm);
      inputs.resize(n);
      MPI_Bcast(inputs.data(), n, MPI_CHAR, 0, r.comm);
      return inputs;
    }

    /// Where the loop over the steps stands.
    struct LoopState
    {
      bool rerun_rest = false; ///< --from (or --only) reached: rerun what follows
      bool past_only  = false; ///< --only STAGE run: the later stages are left
    };

    /// A step this run does not need (Coupling/Floor/Source = aggregate).
    void
    pass_over(const Step &step, const PipelineRun &r, LoopState &st)
    {
      if (step.name == r.sel.only)
        throw InputError("--only " + r.sel.only + ": the stage '" + r.sel.only +
                         "' is not part of this run (Coupling/Floor/Source = aggregate: "
                         "the floor motion comes from the aggregate run).");
      if (step.name == r.sel.from)
        st.rerun_rest = true;
      if (r.root)
        std::cout << "cocoa: stage " << step.name
                  << " is not run: Coupling/Floor/Source = aggregate (the floor "
                     "motion comes from "
                  << r.p.get("Coupling/Floor/Aggregate/Run") << ")" << std::endl;
    }

    /// Whether the needed step @p step, of input hash @p hash, runs now
    /// (--from, --only, or not up to date); false: it is left as it is.
    bool
    must_run(const Step &step, const std::string &hash, const PipelineRun &r, LoopState &st)
    {
      const std::string  sdir = r.dir + "/" + step.name;
      const std::string &only = r.sel.only;
      if (!only.empty() && step.name != only)
        {
          if (!OutputDirectory::is_complete(sdir, step.name, hash))
            throw InputError("--only " + only + ": the earlier stage '" + step.name +
                             "' is not complete and up to date; run without --only.");
          return false;
        }
      if (!only.empty())
        {
          st.past_only  = true;
          st.rerun_rest = true; // --only STAGE runs it even if it is up to date
        }
      if (step.name == r.sel.from)
        st.rerun_rest = true;
      if (!st.rerun_rest && OutputDirectory::is_complete(sdir, step.name, hash))
        {
          if (r.root)
            std::cout << "cocoa: stage " << step.name << " is up to date (" << sdir << "), skipped"
                      << std::endl;
          return false;
        }
      if (!r.sel.from.empty())
        st.rerun_rest = true; // --from: every later stage reruns
      return true;
    }

    /// What a signal records while @p step runs (common/interrupt.h), and a
    /// stop here if one has come.
    void
    prepare_interrupt(const Step &step, const PipelineRun &r, const std::string &interrupted)
    {
      if (r.root)
        set_interrupt_record(
          interrupted, JsonObject().add("stage", step.name).add("folder", r.dir + "/" + step.name),
          "the stage " + step.name +
            " ended at once, no checkpoint written (the same command "
            "runs it again, from its last checkpoint if it has one), "
            "recorded in " +
            interrupted);
      stop_if_interrupted(r.comm, "the pipeline, before the stage " + step.name);
    }

    /// Run @p stage in its folder, with its parameters @p sp whose text
    /// (input hashes included) is @p text.
    void
    run_step(const Step &step, const Stage &stage, const ParameterHandler &sp,
             const std::string &text, const std::string &identity, const PipelineRun &r)
    {
      const std::string sdir = r.dir + "/" + step.name;
      if (r.root)
        std::cout << "cocoa: stage " << step.name << " starts (" << sdir << ")" << std::endl;
      const auto       t0 = std::chrono::steady_clock::now();
      const Parameters sparams(sp, r.source);
      stage.check(sparams, r.system); // now with its input files
      OutputDirectory out(sdir, step.name, text, r.comm, true, identity);
      if (r.root)
        write_file_atomically(out.file("system.json"), r.system.summary_json());
      RunContext ctx{r.comm, sparams, r.system, out, r.root};
      // A failure on any rank stops every rank with that rank's message
      // (the serial stages work on rank 0 only while the others wait
      // here, so an error there must not leave them waiting in a collective).
      run_collectively(r.comm, [&] { stage.run(ctx); });
      out.finish();
      const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r.root)
        {
          record_time(r.dir, step.name, seconds);
          std::cout << "cocoa: stage " << step.name << " done in "
                    << Progress::format_duration(seconds) << std::endl;
        }
    }

    /// Run the steps in order: each needed one that is not up to date (or
    /// that --from or --only name), with its inputs' hashes.
    void
    run_steps(const PipelineRun &r, const std::string &interrupted)
    {
      LoopState st;
      for (const auto &step : r.all)
        {
          if (st.past_only)
            break; // --only: the later stages are left as they are
          if (step.needed && !step.needed(r.p))
            {
              pass_over(step, r, st);
              continue;
            }
          prepare_interrupt(step, r, interrupted);
          const Stage      stage = step.make();
          ParameterHandler sp;
          step_parameters(step, stage, r.prm, r.p, r.dir, sp, true);
          const std::string text = parameters_as_text(sp) + input_hashes(step, r);
          // The same physics in another folder or on other threads is the
          // same run (a resubmitted job reuses it).
          const std::string identity = run_identity(text, {{r.dir, "<output>"}});
          const std::string hash     = hash_string(step.name + "\n" + identity);
          if (must_run(step, hash, r, st))
            run_step(step, stage, sp, text, identity, r);
        }
    }

    /// The run's results and times on the terminal (rank 0).
    void
    print_summary(const std::string &dir, double seconds)
    {
      const std::string summary = dir + "/report/summary.json";
      std::cout << "cocoa: summary of " << dir << "\n";
      if (fs::exists(summary))
        std::cout << summary_text(summary);
      if (fs::exists(dir + "/report/index.html"))
        std::cout << "  report                           " << dir << "/report/index.html\n";
      // The last run of each stage (skipped stages keep their time).
      if (fs::exists(dir + "/pipeline_timing.csv"))
        std::cout << "  stage wall times (last run)      " << stage_times(dir) << "\n";
      std::cout << "cocoa: finished in " << Progress::format_duration(seconds) << std::endl;
    }

    /// Read and check the parameters, then run (the modes other than
    /// --help, --version and --print-parameters).
    int
    run_pipeline(const CommandLine &cl, ParameterHandler &prm, MPI_Comm comm, bool root)
    {
      if (cl.file.empty())
        throw InputError("No parameter file given (see --help).");
      const auto           all = steps();
      const StageSelection sel = stage_selection(cl, all);
      ParameterSource      source;
      source.read(prm, cl.file, cl.overrides);
      const Parameters  p(prm, source);
      const System      system = System::from_parameters(p);
      const PipelineRun r{comm, root, prm, source, p, system, p.get("Output directory"), sel, all};
      // Files written before the first stage (system.json) carry the hash
      // of the pipeline's parameters; each stage's OutputDirectory sets its own.
      set_parameters_hash(hash_string("cocoa\n" + parameters_as_text(prm)));
      check_before_any_work(r);
      if (cl.mode == CommandLine::Mode::validate)
        {
          if (root)
            std::cout << cl.file << ": valid parameters for cocoa" << std::endl;
          return 0;
        }
      write_system(r);
      if (cl.mode == CommandLine::Mode::summary)
        {
          if (root)
            std::cout << "wrote " << r.dir << "/system.json" << std::endl;
          return 0;
        }
      const auto        start       = std::chrono::steady_clock::now();
      const std::string interrupted = r.dir + "/interrupted.json";
      if (root && fs::exists(interrupted))
        std::cout << "cocoa: the last run was interrupted (" << interrupted
                  << "): " << read_text_file(interrupted) << std::flush;
      run_steps(r, interrupted);
      clear_interrupt_record();
      if (root)
        {
          std::error_code ec;
          fs::remove(interrupted, ec); // every stage this run reached is complete
          print_summary(
            r.dir, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        }
      return 0;
    }
  } // namespace

  int
  pipeline_main(int argc, char **argv)
  {
    // DEM threads that wait passively leave the core to other work.
    setenv("OMP_WAIT_POLICY", "passive", 0);
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    start_program();
    MPI_Comm   comm = MPI_COMM_WORLD;
    const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    try
      {
        const CommandLine cl = CommandLine::parse(argc, argv, {"--from", "--only"});
        ParameterHandler  prm;
        declare_pipeline(prm);
        if (print_information(cl, prm, "cocoa", print_help, root))
          return 0;
        return run_pipeline(cl, prm, comm, root);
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
