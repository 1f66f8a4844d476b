// The folder a run writes into, and files written complete or not at all.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

namespace cocoa
{
  /// A file that appears under its final name only when complete: write to
  /// temp(), then commit() renames it. Destroying an uncommitted AtomicFile
  /// removes the temporary, so an interrupted run never leaves a truncated
  /// result under a valid name.
  class AtomicFile
  {
  public:
    explicit AtomicFile(const std::string &final_path);
    ~AtomicFile();
    AtomicFile(const AtomicFile &) = delete;
    AtomicFile &
    operator=(const AtomicFile &) = delete;

    const std::string &
    temp() const
    {
      return temp_path;
    }
    const std::string &
    path() const
    {
      return final_path;
    }
    void
    commit();

  private:
    std::string final_path;
    std::string temp_path;
    bool        committed = false;
  };

  /// Write @p content to @p path atomically (temporary name, then rename).
  void
  write_file_atomically(const std::string &path, const std::string &content);

  /// Read a whole text file; throws InputError naming it if it cannot.
  std::string
  read_text_file(const std::string &path);

  /// The output directory of one stage's run.
  ///
  /// At construction (collective over @p comm) it creates the folder and
  /// checks the stage's manifest `<stage>.run.json`: if the folder holds
  /// results of this stage made with different parameters, the run stops with
  /// an InputError unless @p overwrite is set, in which case the files listed
  /// in the old manifest are removed first. Results of the same parameters
  /// are simply replaced. The parameters in use are written to
  /// `<stage>.parameters.prm` next to the results. The parameter hash is
  /// taken over @p identity if given (the parameters without the folders
  /// and thread counts: common/run_identity.h), else over the parameters.
  class OutputDirectory
  {
  public:
    OutputDirectory(const std::string &directory,
                    const std::string &stage,
                    const std::string &parameters_text,
                    MPI_Comm           comm,
                    bool               overwrite = false,
                    const std::string &identity  = "");
    /// Gives the provenance of later files back to the enclosing run (a DEM
    /// box's folder inside the dem stage's).
    ~OutputDirectory();
    OutputDirectory(const OutputDirectory &) = delete;
    OutputDirectory &
    operator=(const OutputDirectory &) = delete;

    /// Full path of output file @p name, recorded in the manifest.
    std::string
    file(const std::string &name);

    /// Full path of a file in the folder that is not listed as an output.
    std::string
    path(const std::string &name) const;

    const std::string &
    directory() const
    {
      return dir;
    }
    const std::string &
    parameter_hash() const
    {
      return hash;
    }

    /// Mark the run complete (rank 0 rewrites the manifest).
    void
    finish();

    /// True if this folder holds a complete run of @p stage whose parameter
    /// hash is @p hash (used by the pipeline to skip up-to-date stages).
    static bool
    is_complete(const std::string &directory,
                const std::string &stage,
                const std::string &hash);

  private:
    void
    write_manifest(const std::string &status) const;

    std::string              dir;
    std::string              stage;
    std::string              hash;
    MPI_Comm                 comm;
    std::vector<std::string> outputs;
    std::string              enclosing_hash; ///< provenance before this run
  };
} // namespace cocoa
