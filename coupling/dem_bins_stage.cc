#include "coupling/dem_bins_stage.h"

#include "common/error.h"
#include "common/hash.h"
#include "common/hdf5_file.h"
#include "common/interrupt.h"
#include "common/output_directory.h"
#include "common/progress.h"
#include "coupling/box_placement.h"
#include "coupling/collective_error.h"
#include "coupling/dem_members.h"
#include "coupling/floor_stage.h"
#include "coupling/parameter_tools.h"
#include "common/run_identity.h"
#include "dem/stage.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <streambuf>
#include <thread>

namespace cocoa::coupling
{
  namespace
  {
    const std::string C = "Coupling/DEM/";

    struct Settings
    {
      std::string floor_bins;
      double      flight_time = 0.5;
      bool        terminal    = false;
      int         seeds       = 1; ///< boxes per bin (coupling/dem_members.h)
    };

    void
    declare(ParameterHandler &prm)
    {
      using namespace Patterns;
      dem::make_stage().declare(prm);
      cocoa::declare(prm, C + "Floor bins", "results/floor/floor_bins.csv", Anything(), "path",
                     "floor_bins.csv of the floor stage (the pipeline sets it); its tables "
                     "lie next to it.");
      cocoa::declare(prm, C + "Flight time", "0.5", Double(0), "s",
                     "Each box runs this long after its floor table ends, so that the grains "
                     "it launched rise above the launch height (grains slower than about "
                     "launch height / flight time are not counted as lofted).");
      cocoa::declare(prm, C + "Output", "log files", Selection("log files|terminal"), "-",
                     "Where each box's own messages go: its folder's dem.log (the terminal "
                     "gets one line per box and the progress of long boxes), or all to the "
                     "terminal.");
      declare_seeds_per_bin(prm);
    }

    Settings
    parse(const Parameters &p)
    {
      Settings s;
      s.floor_bins  = p.get(C + "Floor bins");
      s.flight_time = p.positive(C + "Flight time");
      s.terminal    = p.get(C + "Output") == "terminal";
      s.seeds       = seeds_per_bin(p);
      return s;
    }

    /// The DEM entries of the pipeline's file, checked with the sin^2 driver
    /// (the tables do not exist before the floor stage has run).
    void
    check_base(const Parameters &p, const System &sys)
    {
      ParameterHandler h;
      declare_common(h, "results/dem");
      dem::make_stage().declare(h);
      copy_values(p.handler(), h);
      set_entry(h, "DEM/Floor/Driver", "sin2 pulse");
      dem::make_stage().check(Parameters(h, p.origin()), sys);
    }

    /// Everything a box writes to std::cout goes to its log file; lines of
    /// progress printed more than a few seconds after the box started are
    /// also shown on the terminal, prefixed.
    class BoxLog : public std::streambuf
    {
    public:
      BoxLog(const std::string &path, std::string prefix)
        : file(path)
        , terminal(std::cout.rdbuf())
        , prefix(std::move(prefix))
        , start(std::chrono::steady_clock::now())
      {
        std::cout.rdbuf(this);
      }
      ~BoxLog() override
      {
        if (!line.empty())
          emit();
        std::cout.rdbuf(terminal);
      }

    protected:
      int
      overflow(int c) override
      {
        if (c == traits_type::eof())
          return 0;
        line += char(c);
        if (c == '\n')
          emit();
        return c;
      }
      int
      sync() override
      {
        file.flush();
        return terminal->pubsync();
      }

    private:
      void
      emit()
      {
        file << line << std::flush;
        const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (t > 5 && line.find(" wall ") != std::string::npos)
          {
            const std::string out = prefix + line;
            terminal->sputn(out.data(), out.size());
            terminal->pubsync();
          }
        line.clear();
      }
      std::ofstream                         file;
      std::streambuf *                      terminal;
      std::string                           prefix, line;
      std::chrono::steady_clock::time_point start;
    };

    /// The node name of every rank of @p comm (collective).
    std::vector<std::string>
    host_names(MPI_Comm comm)
    {
      char name[MPI_MAX_PROCESSOR_NAME] = {};
      int  n                            = 0;
      MPI_Get_processor_name(name, &n);
      int size = 1;
      MPI_Comm_size(comm, &size);
      std::vector<char> all(std::size_t(size) * MPI_MAX_PROCESSOR_NAME);
      MPI_Allgather(name, MPI_MAX_PROCESSOR_NAME, MPI_CHAR, all.data(), MPI_MAX_PROCESSOR_NAME,
                    MPI_CHAR, comm);
      std::vector<std::string> hosts;
      for (int r = 0; r < size; ++r)
        hosts.emplace_back(all.data() + std::size_t(r) * MPI_MAX_PROCESSOR_NAME);
      return hosts;
    }

    std::string
    rank_list(const std::vector<int> &ranks)
    {
      std::string s;
      for (std::size_t i = 0; i < ranks.size() && i < 8; ++i)
        s += (i ? ", " : "") + std::to_string(ranks[i]);
      return s + (ranks.size() > 8 ? ", ..." : "");
    }

    std::size_t
    distinct(std::vector<std::string> v)
    {
      std::sort(v.begin(), v.end());
      return std::size_t(std::unique(v.begin(), v.end()) - v.begin());
    }

    /// One box: member @c member of the ensemble of bin @c bin.
    struct Job
    {
      FloorBin    bin;
      std::string table, dir, name; ///< name: the box's folder name
      double      end_time = 0;
      int         member   = 0;
      long        seed     = 0; ///< DEM/Packing/Seed of the box
    };

    void
    run(RunContext &ctx)
    {
      const Parameters &p = ctx.parameters;
      const Settings    s = parse(p);
      int rank = 0, size = 1;
      MPI_Comm_rank(ctx.comm, &rank);
      MPI_Comm_size(ctx.comm, &size);
      const auto  bins  = read_floor_bins(s.floor_bins);
      const auto  table_dir = std::filesystem::path(s.floor_bins).parent_path();
      const double launch0    = p.get_double("DEM/Output/Launch height");
      const double ballistic0 = p.get_double("DEM/Output/Ballistic height");
      const long       seed0      = p.get_integer("DEM/Packing/Seed");
      std::vector<Job> jobs;
      for (const auto &b : bins)
        if (b.run_dem)
          for (int k = 0; k < s.seeds; ++k)
            {
              Job j;
              j.bin      = b;
              j.table    = (table_dir / (b.name() + ".csv")).string();
              j.name     = member_folder(b.name(), k);
              j.dir      = ctx.output.directory() + "/" + j.name;
              j.end_time = b.delay + (b.window_end - b.window_start) + s.flight_time;
              j.member   = k;
              j.seed     = member_seed(seed0, k);
              jobs.push_back(j);
            }
      // The box leaders spread over the nodes; threads per box from
      // DEM/Threads, OMP_NUM_THREADS, SLURM_CPUS_PER_TASK or the node's
      // cores shared by its leaders (coupling/box_placement.h).
      const std::vector<std::string> hosts = host_names(ctx.comm);
      const BoxPlacement place  = place_boxes(hosts, int(jobs.size()));
      const int          groups = place.groups;
      const int          group  = place.group[rank];
      const char *       omp = std::getenv("OMP_NUM_THREADS"), *slurm = std::getenv("SLURM_CPUS_PER_TASK");
      const long threads = box_threads(p.get_integer("DEM/Threads"), omp ? omp : "", slurm ? slurm : "",
                                       std::thread::hardware_concurrency(),
                                       leaders_on_node(place, hosts, rank));
      MPI_Comm comm;
      // The leader first: rank 0 of the group's communicator runs its boxes.
      MPI_Comm_split(ctx.comm, group, place.leader[group] == rank ? 0 : rank + 1, &comm);
      int grank = 0;
      MPI_Comm_rank(comm, &grank);
      // Longest boxes first, each to the group with the least work so far.
      std::vector<std::size_t> order(jobs.size());
      for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
      std::stable_sort(order.begin(), order.end(),
                       [&](auto a, auto b) { return jobs[a].end_time > jobs[b].end_time; });
      std::vector<double> load(groups, 0.0);
      std::vector<int>    owner(jobs.size(), 0);
      for (std::size_t i : order)
        {
          const int g = int(std::min_element(load.begin(), load.end()) - load.begin());
          owner[i]    = g;
          load[g] += jobs[i].end_time;
        }
      if (ctx.verbose)
        std::cout << "dem: " << jobs.size() << " boxes (" << jobs.size() / s.seeds << " bins x "
                  << s.seeds << " packing seed(s); " << bins.size() - jobs.size() / s.seeds
                  << " bins skipped by the floor stage) on " << groups << " group(s) of ranks "
                  << "led by ranks " << rank_list(place.leader) << " on " << distinct(hosts)
                  << " node(s), " << threads
                  << " thread(s) per box on rank 0's node; each box runs its floor table plus "
                  << s.flight_time << " s" << std::endl;

      std::vector<double> wall(jobs.size(), 0.0), skipped(jobs.size(), 0.0);
      int         kind = no_failure;
      std::string message;
      // A signal stops each group's box cleanly after a step (its
      // checkpoint written) and every rank here, none at once.
      const InterruptPolling polling;
      for (std::size_t i : order)
        {
          if (owner[i] != group || kind != no_failure)
            continue;
          const Job &j = jobs[i];
          try
            {
              throw_if_interrupted("the dem stage, before the box " + j.name);
              ParameterHandler h;
              declare_common(h, j.dir);
              dem::make_stage().declare(h);
              copy_values(p.handler(), h);
              // The dip of the floor below its start leaves the bed hanging;
              // the launch and ballistic heights are measured from the
              // moving floor, so they are raised by the dip.
              const double dip = -j.bin.lowest_displacement;
              set_entry(h, "Output directory", j.dir);
              set_entry(h, "DEM/Floor/Driver", "table");
              set_entry(h, "DEM/Floor/Table file", j.table);
              set_entry(h, "DEM/Gravity", "0, 0, " + number_text(-j.bin.gravity));
              set_entry(h, "DEM/Time/End time", number_text(j.end_time));
              set_entry(h, "DEM/Output/Launch height", number_text(launch0 + dip));
              set_entry(h, "DEM/Output/Ballistic height", number_text(ballistic0 + dip));
              set_entry(h, "DEM/Packing/File", j.dir + "/packing.h5");
              set_entry(h, "DEM/Threads", std::to_string(threads));
              if (j.member > 0) // (member 0 keeps the file's seed: the box of one member)
                set_entry(h, "DEM/Packing/Seed", std::to_string(j.seed));
              const std::string text =
                parameters_as_text(h) + "# input " + j.table + " " + hash_file(j.table) + "\n";
              // A box's identity: its physics, not its folder, its table's
              // path or its thread count (a job resubmitted elsewhere, on
              // another node shape, reuses finished boxes and checkpoints).
              const std::string identity = run_identity(
                text, {{j.dir, "<box>"}, {table_dir.string(), "<floor>"}});
              const std::string hash = hash_string("dem\n" + identity);
              const bool        root = grank == 0;
              if (OutputDirectory::is_complete(j.dir, "dem", hash))
                {
                  skipped[i] = 1;
                  if (root)
                    std::cout << "cocoa: dem " << j.name << " is up to date, skipped" << std::endl;
                  continue;
                }
              const auto t0 = std::chrono::steady_clock::now();
              if (root)
                {
                  char buf[300];
                  std::snprintf(buf, sizeof buf,
                                "cocoa: dem %s starts (rank %d): floor table %.3f s, peak "
                                "%.3g m/s, g = %.4g m/s^2, %.3g s simulated, packing seed %ld\n",
                                j.name.c_str(), rank, j.bin.window_end - j.bin.window_start,
                                j.bin.peak_velocity, j.bin.gravity, j.end_time, j.seed);
                  std::cout << buf << std::flush;
                }
              const Parameters bp(h, p.origin());
              const Stage      box = dem::make_stage();
              box.check(bp, ctx.system);
              OutputDirectory out(j.dir, "dem", text, comm, true, identity);
              {
                std::unique_ptr<BoxLog> capture;
                if (root && !s.terminal)
                  capture = std::make_unique<BoxLog>(out.path("dem.log"), "  " + j.name + ": ");
                RunContext bc{comm, bp, ctx.system, out, root};
                box.run(bc);
              }
              out.finish();
              wall[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
              if (root)
                {
                  const H5Reader l(out.path("launches.h5"));
                  char           buf[300];
                  std::snprintf(buf, sizeof buf,
                                "cocoa: dem %s done in %s: %.0f of %.0f grains launched\n",
                                j.name.c_str(), Progress::format_duration(wall[i]).c_str(),
                                l.number_attribute("n_launched"), l.number_attribute("n_grains"));
                  std::cout << buf << std::flush;
                }
            }
          catch (const std::exception &e)
            {
              // (any exception: one leaving this loop on some ranks only
              // would leave the others waiting below)
              kind = failure_kind(e), message = e.what();
              // Each stopped box says where it stopped (the stage's message
              // is the first rank's only: another box may have been making
              // its packing, which has no checkpoint).
              if (grank == 0 && dynamic_cast<const Interrupted *>(&e))
                std::cout << "cocoa: dem " << jobs[i].name << ": " << e.what() << std::endl;
            }
        }
      MPI_Comm_free(&comm);
      // Any group's failure stops every rank, with the first failing rank's message.
      throw_first_failure(kind, message, ctx.comm);
      std::vector<double> wall_all(jobs.size()), skipped_all(jobs.size());
      MPI_Reduce(wall.data(), wall_all.data(), int(jobs.size()), MPI_DOUBLE, MPI_SUM, 0, ctx.comm);
      MPI_Reduce(skipped.data(), skipped_all.data(), int(jobs.size()), MPI_DOUBLE, MPI_SUM, 0,
                 ctx.comm);
      if (ctx.verbose)
        {
          std::ofstream f; // written atomically below
          std::string   csv =
            "theta_deg,member,packing_seed,end_time_s,wall_time_s,up_to_date,group\n";
          double        sum = 0;
          for (std::size_t i = 0; i < jobs.size(); ++i)
            {
              char buf[200];
              std::snprintf(buf, sizeof buf, "%.10g,%d,%ld,%.10g,%.10g,%d,%d\n",
                            jobs[i].bin.theta_deg, jobs[i].member, jobs[i].seed, jobs[i].end_time,
                            wall_all[i], int(skipped_all[i]), owner[i]);
              csv += buf;
              sum += wall_all[i];
            }
          write_file_atomically(ctx.output.file("dem_boxes.csv"), csv);
          std::cout << "dem: " << jobs.size() << " boxes, " << Progress::format_duration(sum)
                    << " of box wall time in all groups" << std::endl;
        }
    }
  } // namespace

  Stage
  make_dem_bins_stage()
  {
    Stage s;
    s.name        = "dem";
    s.purpose     = "one DEM box per shaken theta bin, driven by its floor table";
    s.parallelism = "boxes of different bins concurrently on groups of ranks; each box "
                    "thread-parallel (DEM/Threads; 0: the node's cores / its ranks).";
    s.declare     = declare;
    s.check_parameters = [](const Parameters &p, const System &sys) {
      parse(p);
      check_base(p, sys);
    };
    s.check = [](const Parameters &p, const System &sys) {
      const Settings st = parse(p);
      check_base(p, sys);
      if (!std::filesystem::exists(st.floor_bins))
        throw p.error(C + "Floor bins", "no such file; run the floor stage first.");
    };
    s.run = run;
    return s;
  }
} // namespace cocoa::coupling
