#ifndef GRANULO_DEM_RUN_H
#define GRANULO_DEM_RUN_H

#include <granulo/core/output_directory.h>
#include <granulo/dem/run_parameters.h>

#include <iosfwd>

namespace granulo::dem
{
  /// Run the DEM scene of @p prm and write its results (profile.csv,
  /// timeseries.csv, summary.json, snapshots) into @p out. Returns false
  /// when the run stopped early at Checkpoint/Stop after step (its
  /// checkpoint is written; @p out must then not be committed).
  bool run_dem(const RunParameters &prm, const core::StagedOutputDirectory &out,
               std::ostream &log);

  /// Checkpoint path used by @p prm.
  std::string checkpoint_path(const RunParameters &prm);

  /// Throws InputError if writing @p prm's checkpoint would replace a file
  /// that is not one of granulo's checkpoints.
  void check_checkpoint_target(const RunParameters &prm);
} // namespace granulo::dem

#endif
