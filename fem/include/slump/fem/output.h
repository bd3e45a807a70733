#pragma once

// Output of the continuum solver: fields as VTU (one .pvtu per output, a
// .pvd index for ParaView) with velocity, pressure, strain rate
// gamma_dot = sqrt(2 D:D), viscosity, inertial number, phase, density and
// the MPI partition; line profiles sampled from the finite-element solution
// (CSV); and the errors against an exact solution.

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <deal.II/lac/trilinos_vector.h>

#include <slump/fem/navier_stokes.h>

#include <functional>

#include <string>
#include <utility>
#include <vector>

namespace slump::fem
{
  /// Subsection "Output": the line along which the final solution is
  /// sampled into profile.csv (single-phase runs).
  struct ProfileParameters
  {
    std::vector<double> start, end; // empty: no profile
    unsigned int        points = 101;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm, unsigned int dim);
  };

  /// The phase H at points of a cell of the flow's DoFHandler (the
  /// two-phase column's level set); empty: H = 1 everywhere.
  template <int dim>
  using PhaseAtPoints = std::function<
    void(const typename dealii::DoFHandler<dim>::active_cell_iterator &,
         const std::vector<dealii::Point<dim>> &,
         std::vector<double> &)>;

  /// A field of another DoFHandler on the flow's triangulation, written
  /// beside the flow's (the level set).
  template <int dim> struct OutputField
  {
    const dealii::DoFHandler<dim>               *dof_handler;
    const dealii::TrilinosWrappers::MPI::Vector *vector;
    std::string                                  name;
  };

  /// Writes solution_NNNN.pvtu (+ .vtu per rank) and solution.pvd: the
  /// velocity, the pressure, the fields the case adds, and the material's
  /// strain rate gamma_dot = sqrt(2 D:D), viscosity, inertial number, phase
  /// and density, and the MPI partition.
  template <int dim> class FieldWriter
  {
  public:
    explicit FieldWriter(const std::string &directory);
    void write(const NavierStokesSolver<dim>       &solver,
               double                               time,
               const std::vector<OutputField<dim>> &extra,
               const PhaseAtPoints<dim>            &phase);

    /// The times written so far (in the checkpoint of a resumable run).
    const std::vector<double> &times() const
    {
      return written;
    }
    /// Continue the series of a resumed run: the files of these times are
    /// those solution_0000 ... of this directory.
    void set_times(const std::vector<double> &times);

  private:
    std::string                                 directory;
    std::vector<double>                         written;
    std::vector<std::pair<double, std::string>> records;
  };

  /// Values of the solution along a line.
  struct ProfileSample
  {
    std::vector<double> coordinates; // dim
    std::vector<double> velocity;    // dim
    double              pressure        = 0.;
    double              strain_rate     = 0.;
    double              viscosity       = 0.;
    double              inertial_number = 0.;
  };

  /// Sample n points from start to end (equally spaced, inclusive) on all
  /// ranks (the values are exchanged; collective).
  template <int dim>
  std::vector<ProfileSample> sample_line(const NavierStokesSolver<dim> &solver,
                                         const dealii::Point<dim>      &start,
                                         const dealii::Point<dim>      &end,
                                         unsigned int n_points,
                                         double       time);

  /// Write profile samples as CSV (rank 0).
  template <int dim>
  void write_profile(const std::string                &file_name,
                     const std::vector<ProfileSample> &samples,
                     const dealii::Function<dim>      *exact,
                     double                            time);

  struct ErrorNorms
  {
    double velocity_L2 = 0., velocity_H1 = 0., pressure_L2 = 0.;
    double velocity_L2_exact = 0., pressure_L2_exact = 0.; // norms of exact
  };

  /// L2 and H1-seminorm errors of the velocity and the L2 error of the
  /// pressure against exact (dim + 1 components), the pressure compared up
  /// to a constant when the solver's pressure level is not fixed.
  template <int dim>
  ErrorNorms compute_errors(const NavierStokesSolver<dim> &solver,
                            const dealii::Function<dim>   &exact);
} // namespace slump::fem
