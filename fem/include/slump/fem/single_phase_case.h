#pragma once

// The single-phase flows of slump-fem ("Problem = single phase"): a box
// mesh with boundary conditions by id, one material model (Newtonian, a
// viscosity expression, or the mu(I) law), an initial state and optionally
// an exact solution given as expressions, a steady solve or time stepping,
// and optionally a sequence of globally refined meshes (a convergence
// study). The verification runs of parameter_files/fem_*.prm are this case:
// Poiseuille, a manufactured solution, Bingham, Bagnold flows on an
// incline (22, 25 deg, 3-D, with a yield stress, below the friction angle).
//
// Outputs besides the driver's: profile.csv (the final solution along a
// line, with the exact one), convergence.csv (errors per refinement cycle)
// and the errors in summary.json.

#include <deal.II/base/convergence_table.h>
#include <deal.II/base/parsed_function.h>

#include <slump/common/run_io.h>
#include <slump/fem/continuum_case.h>
#include <slump/fem/geometry.h>
#include <slump/fem/output.h>

namespace slump::fem
{
  template <int dim> class SinglePhaseCase : public ContinuumCase<dim>
  {
  public:
    SinglePhaseCase();

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm) override;

    void create_coarse_mesh(
      dealii::parallel::distributed::Triangulation<dim> &tria) override;
    double                    estimated_cells() const override;
    std::string               resolution_entries() const override;
    const MaterialModel<dim> &material_model() const override
    {
      return *material;
    }
    void         set_initial_state(unsigned int cycle) override;
    unsigned int n_cycles() const override
    {
      return refinement_cycles;
    }
    void end_cycle(unsigned int cycle) override;
    void finish() override;
    bool stable() const override;
    void fill_summary(slump::Summary &summary) const override;

  private:
    GeometryParameters                     geometry;
    std::unique_ptr<MaterialModel<dim>>    material;
    ProfileParameters                      profile;
    unsigned int                           refinement_cycles   = 1;
    double                                 stability_threshold = 1e-2;
    dealii::Functions::ParsedFunction<dim> initial_velocity, initial_pressure;
    bool                                   have_exact = false;
    dealii::Functions::ParsedFunction<dim> exact_velocity, exact_pressure;

    dealii::ConvergenceTable table;
    slump::CsvWriter         convergence;
    ErrorNorms               errors;
    double                   final_max_velocity = 0.;
  };
} // namespace slump::fem
