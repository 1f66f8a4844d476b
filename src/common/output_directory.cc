#include "common/output_directory.h"

#include "common/error.h"
#include "common/file_integrity.h"
#include "common/hash.h"
#include "common/interrupt.h"
#include "common/json.h"
#include "common/provenance.h"

#include <nlohmann/json.hpp>

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace cocoa
{
  namespace
  {
    int
    rank_of(MPI_Comm comm)
    {
      int r = 0;
      MPI_Comm_rank(comm, &r);
      return r;
    }

    /// Broadcast an error message from rank 0 and throw it on every rank.
    void
    throw_if_error(const std::string &local_message, MPI_Comm comm)
    {
      int n = static_cast<int>(local_message.size());
      MPI_Bcast(&n, 1, MPI_INT, 0, comm);
      if (n == 0)
        return;
      std::string msg = local_message;
      msg.resize(n);
      MPI_Bcast(msg.data(), n, MPI_CHAR, 0, comm);
      throw InputError(msg);
    }

    /// This host's name (the temporaries' names carry it).
    std::string
    host_name()
    {
      char name[256] = {0};
      if (::gethostname(name, sizeof name - 1) != 0 || name[0] == 0)
        return "localhost";
      return name;
    }

    /// True if process @p pid no longer runs: there is none of that number,
    /// or it is a zombie (killed but not yet reaped by its parent, which
    /// kill(pid, 0) still finds: an MPI rank killed with its mpirun stays one
    /// for about a second, and its half-written temporary must not pass for
    /// a live writer's).
    bool
    process_gone(long pid)
    {
      if (::kill(pid_t(pid), 0) == -1 && errno == ESRCH)
        return true;
      std::ifstream     stat("/proc/" + std::to_string(pid) + "/stat");
      const std::string text((std::istreambuf_iterator<char>(stat)),
                             std::istreambuf_iterator<char>());
      const auto        close = text.rfind(')'); // "pid (name) state ..."
      if (close == std::string::npos || close + 2 >= text.size())
        return false;
      return text[close + 2] == 'Z' || text[close + 2] == 'X';
    }

    /// The temporaries NAME.tmp-HOST-PID (AtomicFile) under @p dir whose
    /// process is gone: what a kill -9 or a node failure left (no handler
    /// ran). Those of a live process, and other hosts', are kept.
    void
    remove_stale_temporaries(const std::string &dir)
    {
      // NAME.tmp-HOST-PID (this code's), or NAME.tmp-PID (earlier runs',
      // taken as this host's). Only this host's temporaries of processes
      // that no longer run are removed: on a shared file system another
      // node's process (a requeued job's old allocation still draining)
      // may be writing its own.
      static const std::regex with_host(".+\\.tmp-(.+)-([0-9]{1,9})");
      static const std::regex without_host(".+\\.tmp-([0-9]{1,9})");
      const std::string       host = host_name();
      std::error_code         ec;
      std::vector<fs::path>   stale;
      for (fs::recursive_directory_iterator it(
             dir, fs::directory_options::skip_permission_denied, ec),
           end;
           !ec && it != end;
           it.increment(ec))
        {
          std::smatch       m;
          const std::string name = it->path().filename().string();
          long              pid  = 0;
          if (std::regex_match(name, m, without_host))
            pid = std::stol(m[1].str());
          else if (std::regex_match(name, m, with_host) && m[1].str() == host)
            pid = std::stol(m[2].str());
          if (pid <= 0 || !it->is_regular_file(ec))
            continue;
          if (pid != long(::getpid()) && process_gone(pid))
            stale.push_back(it->path());
        }
      for (const auto &p : stale)
        fs::remove(p, ec);
    }
  } // namespace

  AtomicFile::AtomicFile(const std::string &final_path)
    : final_path(final_path)
    , temp_path(final_path + ".tmp-" + host_name() + "-" + std::to_string(::getpid()))
  {
    register_temporary(temp_path); // removed if a signal ends the run
  }

  AtomicFile::~AtomicFile()
  {
    if (!committed)
      {
        std::error_code ec;
        fs::remove(temp_path, ec);
      }
    unregister_temporary(temp_path);
  }

  void
  AtomicFile::commit()
  {
    std::error_code ec;
    fs::rename(temp_path, final_path, ec);
    if (ec)
      throw RunError("Cannot rename '" + temp_path + "' to '" + final_path +
                     "': " + ec.message());
    committed = true;
  }

  void
  write_file_atomically(const std::string &path, const std::string &content)
  {
    AtomicFile f(path);
    {
      std::ofstream out(f.temp(), std::ios::binary);
      if (!out)
        throw RunError("Cannot write '" + f.temp() +
                       "': check that the output directory is writable.");
      out << content;
      out.flush();
      if (!out)
        throw RunError("Writing '" + f.temp() + "' failed (disk full?).");
    }
    f.commit();
  }

  std::string
  read_text_file(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw InputError("Cannot open '" + path + "'.");
    return std::string((std::istreambuf_iterator<char>(in)),
                       std::istreambuf_iterator<char>());
  }

  OutputDirectory::OutputDirectory(const std::string &directory,
                                   const std::string &stage,
                                   const std::string &parameters_text,
                                   MPI_Comm           comm,
                                   bool               overwrite,
                                   const std::string &identity)
    : dir(directory)
    , stage(stage)
    , hash(hash_string(stage + "\n" + (identity.empty() ? parameters_text : identity)))
    , comm(comm)
    , enclosing_hash(provenance_now().parameters_hash)
  {
    set_parameters_hash(hash); // the provenance of every file this run writes
    std::string message;
    if (rank_of(comm) == 0)
      {
        try
          {
            std::error_code ec;
            fs::create_directories(dir, ec);
            if (ec || !fs::is_directory(dir))
              throw InputError("Cannot create the output directory '" + dir +
                               "' (" + ec.message() +
                               "): set 'Output directory' to a writable path.");
            remove_stale_temporaries(dir);
            const std::string manifest = path(stage + ".run.json");
            if (fs::exists(manifest))
              {
                const auto old = read_json(manifest);
                const std::string old_hash = old.value("parameter_hash", std::string());
                std::vector<std::string> old_files;
                if (old.contains("outputs") && old["outputs"].is_array())
                  for (const auto &name : old["outputs"])
                    if (name.is_string())
                      old_files.push_back(name.get<std::string>());
                if (old_hash == hash)
                  outputs = old_files; // a repeat of the same run
                else if (!overwrite)
                  throw InputError(
                    "The output directory '" + dir +
                    "' holds results of another cocoa-" + stage +
                    " run, made with different parameters (see " +
                    path(stage + ".parameters.prm") +
                    "). Choose another 'Output directory', or rerun "
                    "with --overwrite to remove the old results first.");
                else // remove the files the old run listed, nothing else
                  for (const auto &name : old_files)
                    fs::remove(path(name), ec);
              }
            write_manifest("running");
            write_file_atomically(path(stage + ".parameters.prm"),
                                  parameters_text);
          }
        catch (const std::exception &e)
          {
            message = e.what();
          }
      }
    throw_if_error(message, comm);
  }

  OutputDirectory::~OutputDirectory()
  {
    set_parameters_hash(enclosing_hash);
  }

  std::string
  OutputDirectory::path(const std::string &name) const
  {
    return (fs::path(dir) / name).string();
  }

  std::string
  OutputDirectory::file(const std::string &name)
  {
    bool known = false;
    for (const auto &o : outputs)
      known = known || (o == name);
    if (!known)
      outputs.push_back(name);
    return path(name);
  }

  void
  OutputDirectory::write_manifest(const std::string &status) const
  {
    JsonObject j;
    j.add("stage", stage)
      .add("parameter_hash", hash)
      .add("status", status)
      .add("written", utc_now())
      .add("outputs", outputs);
    // A complete run records the checksum of each of its files, of their
    // final bytes (provenance included; readers check them:
    // common/file_integrity.h); a running one records none.
    JsonObject sums;
    if (status == "complete")
      for (const auto &name : outputs)
        if (fs::exists(path(name)))
          sums.add(name, file_checksum(path(name)));
    j.add("checksums", sums);
    write_file_atomically(path(stage + ".run.json"), j.str());
  }

  void
  OutputDirectory::finish()
  {
    if (rank_of(comm) == 0)
      write_manifest("complete");
    MPI_Barrier(comm);
  }

  bool
  OutputDirectory::is_complete(const std::string &directory,
                               const std::string &stage,
                               const std::string &hash)
  {
    const std::string manifest =
      (fs::path(directory) / (stage + ".run.json")).string();
    if (!fs::exists(manifest))
      return false;
    try
      {
        std::string h, s;
        for (const auto &[k, v] : read_flat_json(manifest))
          {
            if (k == "parameter_hash")
              h = v;
            if (k == "status")
              s = v;
          }
        return h == hash && s == "complete";
      }
    catch (const InputError &)
      {
        return false;
      }
  }
} // namespace cocoa
