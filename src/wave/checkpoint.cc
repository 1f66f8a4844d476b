#include "wave/checkpoint.h"

#include "common/error.h"
#include "common/file_integrity.h"
#include "common/hdf5_file.h"
#include "common/output_directory.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <regex>

namespace cocoa::wave
{
  namespace fs = std::filesystem;

  namespace
  {
    const std::string index_name = "wave_checkpoint.h5";

    int
    rank_of(MPI_Comm comm)
    {
      int r = 0;
      MPI_Comm_rank(comm, &r);
      return r;
    }

    int
    size_of(MPI_Comm comm)
    {
      int n = 1;
      MPI_Comm_size(comm, &n);
      return n;
    }

    std::string
    rank_file(const std::string &dir, unsigned long step, int rank)
    {
      char name[96];
      std::snprintf(name, sizeof name, "wave_checkpoint.step%lu.rank%d.h5", step, rank);
      return (fs::path(dir) / name).string();
    }

    /// The message of the lowest rank that has one, thrown on every rank as
    /// an InputError (collective).
    void
    throw_collective(const std::string &mine, MPI_Comm comm)
    {
      const int n = size_of(comm);
      int       first = mine.empty() ? n : rank_of(comm), lowest = n;
      MPI_Allreduce(&first, &lowest, 1, MPI_INT, MPI_MIN, comm);
      if (lowest == n)
        return;
      int len = int(mine.size());
      MPI_Bcast(&len, 1, MPI_INT, lowest, comm);
      std::string msg = mine;
      msg.resize(len);
      MPI_Bcast(msg.data(), len, MPI_CHAR, lowest, comm);
      throw InputError(msg);
    }

    using Checksum = std::array<char, 80>;

    /// 2: cells keyed by cell id, receivers by id (any rank count reads
    /// it); 1 (no attribute): rank-ordered arrays of the same partition.
    constexpr int checkpoint_format = 2;

    /// One rank file of step @p step, checked against its recorded checksum.
    CheckpointState
    read_rank_file(const std::string &dir, const std::string &path, const std::string &sum,
                   unsigned long step, int rank, double n_dofs)
    {
      if (!fs::exists(path))
        throw InputError("it is missing");
      const std::string c = file_checksum(path);
      if (c != sum)
        throw InputError("its checksum " + c + " differs from the one recorded in " +
                         checkpoint_index(dir) + ", " + sum +
                         ": it was changed or damaged after it was written");
      const H5Reader h5(path);
      if ((unsigned long)h5.number_attribute("step") != step ||
          int(h5.number_attribute("rank")) != rank)
        throw InputError("it holds another step or rank than its name says");
      CheckpointState s;
      s.step   = step;
      s.n_dofs = n_dofs;
      try
        {
          s.dofs = CellRecords::from_doubles(h5.read("dof_keys", 1).data,
                                             h5.read("dof_values", 1).data,
                                             std::size_t(h5.number_attribute("dof_width")),
                                             "its dof values");
          s.inelastic = CellRecords::from_doubles(
            h5.read("inelastic_keys", 1).data, h5.read("inelastic_values", 1).data,
            std::size_t(h5.number_attribute("inelastic_width")), "its quadrature-point state");
        }
      catch (const std::runtime_error &e)
        {
          throw InputError(e.what());
        }
      s.inelastic_sums  = h5.read("inelastic_sums", 1).data;
      s.inelastic_steps = (unsigned long)h5.number_attribute("inelastic_steps");
      s.receivers       = h5.read("receivers", 1).data;
      s.receiver_ids    = h5.read("receiver_ids", 1).data;
      s.section_ids     = h5.read("section_ids", 1).data;
      s.energy_rows     = h5.read("energy_rows", 1).data;
      s.scalars         = h5.read("scalars", 1).data;
      s.snapshot_times  = h5.read("snapshot_times", 1).data;
      return s;
    }
  } // namespace

  std::string
  checkpoint_index(const std::string &directory)
  {
    return (fs::path(directory) / index_name).string();
  }

  void
  write_checkpoint(const std::string &dir, const std::string &run_hash,
                   const CheckpointState &s, MPI_Comm comm)
  {
    const int rank = rank_of(comm), size = size_of(comm);
    const std::string mine = rank_file(dir, s.step, rank);
    std::string       error;
    Checksum          sum{};
    try
      {
        AtomicFile file(mine);
        {
          H5Writer h5(file.temp());
          h5.attribute("run_hash", run_hash);
          h5.attribute("step", double(s.step));
          h5.attribute("rank", double(rank));
          h5.attribute("n_ranks", double(size));
          h5.attribute("dof_width", double(s.dofs.width));
          h5.write("dof_keys", s.dofs.keys_as_doubles(), "-");
          h5.write("dof_values", s.dofs.values, "m, m/s");
          h5.write("inelastic_sums", s.inelastic_sums, "J");
          h5.attribute("inelastic_steps", double(s.inelastic_steps));
          h5.attribute("inelastic_width", double(s.inelastic.width));
          h5.write("inelastic_keys", s.inelastic.keys_as_doubles(), "-");
          h5.write("inelastic_values", s.inelastic.values, "-");
          h5.write("receivers", s.receivers, "-");
          h5.write("receiver_ids", s.receiver_ids, "-");
          h5.write("section_ids", s.section_ids, "-");
          h5.write("energy_rows", s.energy_rows, "-");
          h5.write("scalars", s.scalars, "-");
          h5.write("snapshot_times", s.snapshot_times, "s");
          h5.close();
        }
        file.commit();
        const std::string c = file_checksum(mine);
        std::snprintf(sum.data(), sum.size(), "%s", c.c_str());
      }
    catch (const std::exception &e)
      {
        error = "Writing the wave checkpoint '" + mine + "' failed: " + e.what();
      }
    throw_collective(error, comm);
    std::vector<Checksum> sums(rank == 0 ? size : 0);
    MPI_Gather(sum.data(), int(sum.size()), MPI_CHAR, rank == 0 ? sums.data() : nullptr,
               int(sum.size()), MPI_CHAR, 0, comm);
    if (rank == 0)
      try
        {
          AtomicFile index(checkpoint_index(dir));
          {
            H5Writer h5(index.temp());
            h5.attribute("run_hash", run_hash);
            h5.attribute("step", double(s.step));
            h5.attribute("n_ranks", double(size));
            h5.attribute("n_dofs", s.n_dofs);
            h5.attribute("format", double(checkpoint_format));
            for (int r = 0; r < size; ++r)
              h5.attribute("sha256_rank" + std::to_string(r), std::string(sums[r].data()));
            h5.close();
          }
          index.commit();
          // The new index is in place: the older rank files can go.
          const std::regex pattern("wave_checkpoint\\.step([0-9]+)\\.rank[0-9]+\\.h5");
          std::smatch      m;
          for (const auto &e : fs::directory_iterator(dir))
            {
              const std::string name = e.path().filename().string();
              if (std::regex_match(name, m, pattern) && std::stoul(m[1].str()) != s.step)
                fs::remove(e.path());
            }
        }
      catch (const std::exception &e)
        {
          error = "Writing the wave checkpoint's index '" + checkpoint_index(dir) +
                  "' failed: " + e.what();
        }
    throw_collective(error, comm);
  }

  bool
  read_checkpoint(const std::string &dir, const std::string &run_hash,
                  std::vector<CheckpointState> &parts, bool &same_partition, std::string &why,
                  MPI_Comm comm)
  {
    const int rank = rank_of(comm), size = size_of(comm);
    // Rank 0 reads the index: status 0 none, 1 this run's.
    double      head[4] = {0, 0, 0, 0}; // status, step, n_ranks, n_dofs
    std::string error;
    std::vector<Checksum> sums;
    if (rank == 0 && fs::exists(checkpoint_index(dir)))
      try
        {
          const H5Reader h5(checkpoint_index(dir));
          if (h5.has_attribute("run_hash") && h5.string_attribute("run_hash") == run_hash)
            {
              if (!h5.has_attribute("format") ||
                  int(h5.number_attribute("format")) != checkpoint_format)
                throw InputError("it was written by another version of cocoa (checkpoint "
                                 "format " +
                                 std::string(h5.has_attribute("format") ? "other" : "1") +
                                 ", this one reads " + std::to_string(checkpoint_format) +
                                 ").");
              head[0] = 1;
              head[1] = h5.number_attribute("step");
              head[2] = h5.number_attribute("n_ranks");
              head[3] = h5.number_attribute("n_dofs");
              sums.resize(std::size_t(head[2]));
              for (std::size_t r = 0; r < sums.size(); ++r)
                std::snprintf(sums[r].data(), sums[r].size(), "%s",
                              h5.string_attribute("sha256_rank" + std::to_string(r)).c_str());
            }
        }
      catch (const std::exception &e)
        {
          error = "The wave checkpoint's index '" + checkpoint_index(dir) +
                  "' cannot be read: " + e.what() +
                  " Remove it (and the wave_checkpoint.step*.h5 files next to it) to start "
                  "the wave stage from the beginning.";
        }
    throw_collective(error, comm);
    MPI_Bcast(head, 4, MPI_DOUBLE, 0, comm);
    if (head[0] == 0)
      {
        why = "no checkpoint of this run in " + dir;
        return false;
      }
    const int n_old = int(head[2]);
    sums.resize(n_old);
    MPI_Bcast(sums.data(), int(sums.size() * sizeof(Checksum)), MPI_CHAR, 0, comm);
    const unsigned long step = (unsigned long)head[1];
    same_partition           = n_old == size;
    std::vector<int> wanted;
    if (same_partition)
      wanted = {rank};
    else
      for (int r = 0; r < n_old; ++r)
        wanted.push_back(r);
    parts.clear();
    for (const int r : wanted)
      {
        const std::string path = rank_file(dir, step, r);
        try
          {
            if (error.empty())
              parts.push_back(read_rank_file(dir, path, sums[r].data(), step, r, head[3]));
          }
        catch (const std::exception &e)
          {
            error = "The wave checkpoint file '" + path + "' (rank " + std::to_string(r) +
                    " of " + std::to_string(n_old) + ", step " + std::to_string(step) +
                    ") cannot be used: " + e.what() + ". Remove " + checkpoint_index(dir) +
                    " and the wave_checkpoint.step*.h5 files to start the wave stage from "
                    "the beginning.";
          }
      }
    throw_collective(error, comm);
    why = same_partition ? "" :
                           "the checkpoint was written on " + std::to_string(n_old) +
                             " ranks and this run has " + std::to_string(size);
    return true;
  }

  void
  remove_checkpoint(const std::string &dir, MPI_Comm comm)
  {
    MPI_Barrier(comm);
    if (rank_of(comm) == 0)
      {
        std::error_code ec;
        fs::remove(checkpoint_index(dir), ec);
        const std::regex pattern("wave_checkpoint\\.step[0-9]+\\.rank[0-9]+\\.h5");
        for (const auto &e : fs::directory_iterator(dir, ec))
          if (std::regex_match(e.path().filename().string(), pattern))
            fs::remove(e.path(), ec);
      }
    MPI_Barrier(comm);
  }
} // namespace cocoa::wave
