#pragma once

// Measurements of the collapsing column (2-D), all collective over the MPI
// ranks and independent of the partition:
//
// * base front: the last zero of phi(x, 0) (sampled on every base face and
//   located by linear interpolation between the samples, 16 per face);
// * runout x_f: the largest x of the granular phase, the base front or a
//   point of the zero contour above it (an overhanging nose);
// * the runout of the deposit proper: the same over the part of the
//   contour that bounds the largest connected granular region, sampled on
//   a raster (connected_front.h);
// * height: the top of the granular phase on the symmetry plane, the last
//   zero of phi(0, y) (the deposit's highest point for a collapse, H0 for
//   a column that stays);
// * the free surface as a polyline: the zero contour of phi_h (the level
//   set's interface samples) ordered by the polar angle around the corner
//   (0, 0), which runs from the top of the axis to the front for the
//   star-shaped columns and deposits of this problem;
// * the granular max |u| (at the quadrature points where phi < 0);
// * the region that moved: a fixed lattice of points in the initial
//   column [0, R0] x [0, H0] records the largest speed of granular
//   material seen there over the run. The rupture line of the paper's
//   Fig. 4 is the boundary of {max speed >= 1e-2 sqrt(g R0)}: per lattice
//   row y_j the first moving point from the axis, x_b(y_j); a least-squares
//   line x = a + s y through these points (rows with a boundary inside the
//   column) gives the angle alpha = atan(-1/s) with the base;
// * material tracers: the lattice points advected with the flow (explicit
//   Euler with the end-of-step velocity), so that the deformation of the
//   corner above the rupture line can be measured as the residual of the
//   best rigid motion (2-D Procrustes) mapping its initial tracers to the
//   final ones.
//
// Points are located by descending the refinement tree of the box mesh
// (axis-aligned cells, lexicographic children) from the coarse cell found
// by index arithmetic; each point belongs to exactly one active cell
// (half-open cells), evaluated by the rank that owns it.

#include <deal.II/base/point.h>
#include <deal.II/distributed/tria.h>

#include <slump/fem/column_parameters.h>
#include <slump/fem/level_set.h>
#include <slump/fem/navier_stokes.h>
#include <slump/fem/rupture_line.h>

#include <optional>
#include <vector>

namespace slump::fem
{
  struct CornerDeformation
  {
    bool         measurable   = false;
    unsigned int tracers      = 0;
    double       rms_residual = 0.; // of the best rigid motion
    double       rms_size     = 0.; // rms distance to the corner's centroid
    double       rotation_deg = 0.;
    double       translation  = 0.; // |centroid displacement|
  };

  template <int dim> class ColumnMeasurements
  {
  public:
    ColumnMeasurements(
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const ColumnGeometry                                    &geometry,
      const ColumnOutputParameters                            &output,
      const LevelSet<dim>                                     &level_set,
      const NavierStokesSolver<dim>                           &flow,
      double                                                   velocity_scale);

    /// Front position along the base (collective).
    double base_front() const;
    /// Runout: the largest x of the granular phase, on the base or above
    /// it (an overhanging nose during the collapse; the base front for a
    /// deposit), collective.
    double runout() const;
    /// Runout of the deposit proper: as runout(), over the contour points
    /// that bound the largest connected granular region (connected_front.h)
    /// on a raster 16 times finer than the finest cell, so that sub-cell
    /// lenses of grains detached ahead of the toe do not count (collective;
    /// for the end of a run: about 10^5 raster points a level-5 mesh, four
    /// times that per level finer).
    double connected_runout() const;
    /// max over the tracers of their displacement from the initial point.
    double max_tracer_displacement() const;
    /// Top of the granular phase on the symmetry plane (collective).
    double height() const;
    /// Ordered zero contour (collective; the same on every rank).
    std::vector<dealii::Point<dim>> free_surface() const;
    /// max |u| where phi < 0 (collective).
    double granular_max_speed() const;

    /// Record the lattice speeds (while t <= the rupture detection time, if
    /// one is set) and move the tracers by dt with the current velocity
    /// (collective; call once per step, t at the end of the step).
    void update(double t, double dt);

    /// The rupture line of {max speed >= rupture threshold} (over the
    /// detection time).
    RuptureLine rupture_line() const;

    /// One entry of the rupture angle's sensitivity table.
    struct RuptureTableEntry
    {
      double      threshold_factor; // of the rupture threshold
      double      window;           // detection window (0: the whole run)
      RuptureLine line;
    };
    /// The rupture line of {first time the speed reached factor x threshold
    /// <= window} for every pair of Output/Rupture threshold factors and
    /// Output/Rupture detection windows (rank 0's copy is everyone's).
    std::vector<RuptureTableEntry> rupture_table() const;
    /// Deformation of the tracers above the rupture line, farther than
    /// @p margin from it and than @p surface_margin from the initial free
    /// faces.
    CornerDeformation corner_deformation(const RuptureLine &line,
                                         double             margin,
                                         double surface_margin) const;

    /// Lattice (x, y, max speed, moved?) and tracers (x0, y0, x, y), rank 0.
    void write_moving_region(const std::string &file_name) const;

    /// State for checkpoints: max speeds, tracer coordinates, first times.
    std::vector<double> state() const;
    void                set_state(const std::vector<double> &s);

    const std::vector<dealii::Point<dim>> &lattice() const
    {
      return lattice_points;
    }

  private:
    /// The locally owned active cell that contains p, or an invalid
    /// iterator.
    typename dealii::DoFHandler<dim>::active_cell_iterator
    locate(const dealii::Point<dim>      &p,
           const dealii::DoFHandler<dim> &dof_handler) const;

    /// Velocities at points (zero where not owned), summed over ranks.
    std::vector<dealii::Tensor<1, dim>>
    velocities(const std::vector<dealii::Point<dim>> &points,
               std::vector<double>                   *phi) const;

    /// The heights of the lattice rows.
    std::vector<double> row_heights() const;

    /// Last zero of phi along the boundary x_d = 0 in direction 1 - d.
    double last_zero_on_axis(unsigned int along) const;

    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const ColumnGeometry                                     geometry;
    const ColumnOutputParameters                             output;
    const LevelSet<dim>                                     &level_set;
    const NavierStokesSolver<dim>                           &flow;
    const double                                             velocity_scale;

    std::vector<dealii::Point<dim>> lattice_points;
    std::vector<double>             max_speed;
    /// first_time[k * n_factors + m]: the first time the speed at lattice
    /// point k reached rupture_threshold_factors[m] x the threshold (inf:
    /// never).
    std::vector<double>             first_time;
    std::vector<dealii::Point<dim>> tracers;
  };
} // namespace slump::fem
