// The wave stage's checkpoint: the state after a whole step, written by
// every rank to its own HDF5 file (its owned dofs and quadrature points)
// and committed by a small index file rank 0 writes last, which records the
// run's identity, the step, the rank count and each rank file's SHA-256.
// A kill at any moment leaves the previous checkpoint whole: a new
// checkpoint's rank files carry its step in their names, and the older ones
// are removed only after the new index is in place.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

namespace cocoa::wave
{
  /// What one rank saves (all in this rank's layout).
  struct CheckpointState
  {
    unsigned long       step = 0;     ///< steps done
    double              n_dofs = 0;   ///< of the whole mesh (a check)
    std::vector<double> u, v;         ///< locally owned entries
    std::vector<double> inelastic;    ///< ElasticOperator::save_state()
    std::vector<double> receivers;    ///< ReceiverSet::save_state()
    std::vector<double> energy_rows;  ///< energy.csv so far, row-major
    std::vector<double> scalars;      ///< the solver's sums and extremes
    std::vector<double> snapshot_times;
  };

  /// Write the checkpoint of step @p state.step into @p directory
  /// (collective; each rank gives its own state).
  void
  write_checkpoint(const std::string &directory, const std::string &run_hash,
                   const CheckpointState &state, MPI_Comm comm);

  /// Read this rank's part of the checkpoint in @p directory (collective).
  /// Returns false, with the reason in @p why, when there is none of this
  /// run (@p run_hash), or it was written on another number of ranks (the
  /// run then starts from the beginning). A checkpoint whose files are
  /// damaged or missing is an InputError naming the file.
  bool
  read_checkpoint(const std::string &directory, const std::string &run_hash,
                  CheckpointState &state, std::string &why, MPI_Comm comm);

  /// Remove the checkpoint files (rank 0, after the run completed).
  void
  remove_checkpoint(const std::string &directory, MPI_Comm comm);

  /// The index file's path in @p directory.
  std::string
  checkpoint_index(const std::string &directory);
} // namespace cocoa::wave
