#pragma once

// The cases of slump-dem, chosen by the entry "Case": 'rain box' (disks
// rain into a box and settle) and 'column' (the discrete column experiment
// of the paper's Section III, column_experiment.h). Each runs through the
// shared Runner and writes its summary.json through the run's context.

#include <deal.II/base/parameter_handler.h>

#include <slump/common/fingerprint.h>
#include <slump/common/resources.h>
#include <slump/common/run_context.h>

#include <slump/dem/run_parameters.h>

#include <ostream>

namespace slump::dem
{
  /// Every entry slump-dem reads: the run's (run_parameters.h), the
  /// column's (column_experiment.h) and "Checkpoint/Allow changed entries".
  void declare_parameters(dealii::ParameterHandler &prm);

  /// The input a checkpoint belongs to: every entry but the output, the
  /// checkpoint and the plot entries, the preparation file and the thread
  /// count (the same result bit for bit).
  slump::Fingerprint fingerprint(const dealii::ParameterHandler &prm);

  /// Check the case's own entries (the column's, before anything is
  /// written) and estimate the grains and the memory of the run.
  slump::ResourceEstimate check_case(dealii::ParameterHandler &prm,
                                     const RunParameters      &parameters);

  /// Run the case of @p parameters (read from @p prm); returns the exit
  /// code (0, or slump::exit_interrupted after SIGINT/SIGTERM). Throws
  /// slump::BadInput naming the entry on bad input.
  int run_case(dealii::ParameterHandler &prm,
               const RunParameters      &parameters,
               const slump::RunContext  &context,
               std::ostream             &log);

  /// The two cases.
  int run_rain_box(const RunParameters       &parameters,
                   const slump::ResumePolicy &policy,
                   const slump::RunContext   &context,
                   std::ostream              &log);
  int run_column(dealii::ParameterHandler  &prm,
                 const RunParameters       &parameters,
                 const slump::ResumePolicy &policy,
                 const slump::RunContext   &context,
                 std::ostream              &log);
} // namespace slump::dem
