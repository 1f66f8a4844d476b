// The wave stage's checkpoint: the state after a whole step, written by
// every rank to its own HDF5 file (its cells' dof values and quadrature-point
// state, keyed by cell id; its receivers' histories, keyed by receiver id)
// and committed by a small index file rank 0 writes last, which records the
// run's identity, the step, the rank count, each rank file's SHA-256, and
// what a run on another number of ranks needs to pick the files it reads:
// each rank file's range of cells (its first and last cell id in the order
// of CellId::operator<: within one coarse cell the order of p4est's
// space-filling curve, along which p4est cuts the partition; across coarse
// cells CellId orders by deal.II's coarse-cell index while p4est may order
// its trees otherwise, so a range can span other ranks' cells: a rank then
// reads a file more than it needs, never misses a cell, since every cell
// it owns lies in its old file's range and in its own), its receivers' and
// cross-section points' ids and its quadrature-point energy sums.
// A kill at any moment leaves the previous checkpoint whole: a new
// checkpoint's rank files carry its step in their names, and the older ones
// are removed only after the new index is in place.
#pragma once

#include "wave/cell_records.h"

#include <deal.II/grid/tria.h>

#include <mpi.h>

#include <string>
#include <vector>

namespace cocoa::wave
{
  class ReceiverSet;

  /// What one rank saves. What lives on cells is keyed by cell id and the
  /// receivers by their global ids, so that a run on another number of
  /// ranks (another partition) finds its own part in every rank's file.
  struct CheckpointState
  {
    unsigned long       step   = 0; ///< steps done
    double              n_dofs = 0; ///< of the whole mesh (a check)
    CellRecords         dofs;       ///< per owned cell: u, then v, at its dofs
    std::vector<double> inelastic_sums;      ///< ElasticOperator::save_state()
    unsigned long       inelastic_steps = 0; ///< ... its steps
    CellRecords         inelastic;           ///< ... its cells' state
    std::vector<double> receivers;           ///< ReceiverSet::save_state()
    std::vector<double> receiver_ids, section_ids; ///< ReceiverSet::local_ids()
    std::vector<double> energy_rows;   ///< energy.csv so far, row-major
    std::vector<double> scalars;       ///< the solver's sums and extremes
    std::vector<double> snapshot_times;
  };

  /// Write the checkpoint of step @p state.step into @p directory
  /// (collective; each rank gives its own state).
  void
  write_checkpoint(const std::string &directory, const std::string &run_hash,
                   const CheckpointState &state, MPI_Comm comm);

  /// What a rank of a run needs from a checkpoint written on another number
  /// of ranks: its owned cells' range and its points' ids.
  struct CheckpointNeeds
  {
    bool                has_cells = false; ///< owns a cell
    CellKey             first{}, last{};   ///< its owned cells' lowest and highest id
    std::vector<double> receiver_ids, section_ids; ///< ReceiverSet::local_ids()
  };

  /// This rank's needs on @p tria, with its receivers (if any).
  CheckpointNeeds
  checkpoint_needs(const dealii::Triangulation<3> &tria, const ReceiverSet *receivers);

  /// Read the checkpoint in @p directory (collective). On the number of
  /// ranks that wrote it each rank reads its own file: @p parts has one
  /// entry and @p same_partition is true. On another number, each rank
  /// reads the files whose cell range overlaps its own (@p needs) or that
  /// hold one of its receivers or cross-section points (@p parts in the
  /// writers' rank order; at least one file), and picks its cells and
  /// receivers from them; the parts' inelastic_sums then add up, on rank 0,
  /// to the old ranks' total (recorded in the index) and to zero on the
  /// other ranks, and @p why says how many files each rank reads ("rank 1
  /// reads 2 of 3 files"). Returns false, with the reason in @p why, when
  /// there is no checkpoint of this run (@p run_hash). A checkpoint whose
  /// files are damaged or missing, or of an older format, is an InputError
  /// naming the file.
  bool
  read_checkpoint(const std::string &directory, const std::string &run_hash,
                  const CheckpointNeeds &needs, std::vector<CheckpointState> &parts,
                  bool &same_partition, std::string &why, MPI_Comm comm);

  /// Remove the checkpoint files (rank 0, after the run completed).
  void
  remove_checkpoint(const std::string &directory, MPI_Comm comm);

  /// The index file's path in @p directory.
  std::string
  checkpoint_index(const std::string &directory);
} // namespace cocoa::wave
