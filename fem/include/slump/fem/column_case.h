#pragma once

// The two-phase granular column collapse of the paper's Section II
// ("Problem = column collapse", 2-D): a column of height H0 and half width
// R0 against the symmetry plane x = 0 in a box of air, the granular phase
// following the regularised cohesive mu(I) law (TwoPhaseMaterial with the
// phase H_eps(phi) of a level set at the quadrature points).
//
// What the case adds to a step of the driver (continuum_problem.h):
//   - the level set: phi^{n+1} from the SUPG BDF2 transport with u^{n+1}
//     (the flow saw the interface of phi^n: it is lagged by one step),
//     every N steps its geometric reinitialisation;
//   - the measurements (runout, height, area, free surface, rupture line,
//     corner deformation; column_measurements.h) and the stability verdict
//     with its early stop (column_stability_monitor.h);
//   - every M steps the mesh adapted to the interface (the whole granular
//     phase and a band at the finest level, the air coarse), the level set
//     transferred with the flow's vectors.
// Outputs besides the driver's: initial_surface.csv, free_surface.csv,
// moving_region.csv, the level set and the phase in the fields, the
// column's figures in summary.json, final_shape.png (Output/Write PNG).
//
// Units: the paper's Table I (rho = g = 1); the velocity scale sqrt(g R0)
// and the time scale sqrt(R0 / g) are used for the thresholds.

#include <slump/common/mu_i_rheology.h>
#include <slump/fem/column_fields.h>
#include <slump/fem/column_measurements.h>
#include <slump/fem/column_parameters.h>
#include <slump/fem/column_stability_monitor.h>
#include <slump/fem/column_two_phase_material.h>
#include <slump/fem/continuum_case.h>
#include <slump/fem/interface_refinement.h>
#include <slump/fem/level_set.h>

#include <memory>

namespace slump::fem
{
  template <int dim> class ColumnCase : public ContinuumCase<dim>
  {
  public:
    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm) override;
    std::vector<std::string> entries_outside_fingerprint() const override;

    void create_coarse_mesh(
      dealii::parallel::distributed::Triangulation<dim> &tria) override;
    double                    estimated_cells() const override;
    std::string               resolution_entries() const override;
    const MaterialModel<dim> &material_model() const override
    {
      return *material;
    }
    void attach_fields() override;
    void set_initial_state(unsigned int cycle) override;
    void start_measurements() override;

    void advance_fields(double dt) override;
    void end_time_step() override;

    std::vector<std::string>   series_columns() const override;
    std::vector<double>        measure() override;
    std::string                progress_note() const override;
    std::optional<std::string> stop_reason() const override;
    double                     maximum_time_step(double cap) const override;

    unsigned int adaptation_interval() const override
    {
      return refinement.interval;
    }
    bool mark_cells_for_adaptation() override;
    void prepare_fields_for_mesh_change() override;
    void finish_fields_after_mesh_change() override;

    std::vector<OutputField<dim>> output_fields() const override;
    PhaseAtPoints<dim>            phase_at_points() const override;

    void prepare_fields_for_serialization() const override;
    void deserialize_fields() override;
    void save_state(slump::CheckpointRecord &record) const override;
    void load_state(const slump::CheckpointRecord &record) override;

    void        finish() override;
    bool        stable() const override;
    void        fill_summary(slump::Summary &summary) const override;
    void        after_summary() const override;
    std::string result_line() const override;

  private:
    /// |g|, the velocity scale sqrt(g R0) and the time scale sqrt(R0 / g).
    double gravity = 1., U = 1., T = 1.;

    ColumnGeometry                geometry;
    slump::MuIRheology            law;
    LevelSetParameters            level_set_parameters;
    InterfaceRefinementParameters refinement;
    StabilityParameters           stability;
    ColumnOutputParameters        output;
    /// "Level set/Reinitialization interval", applied by the case on the
    /// driver's step count, so that a resumed run reinitialises at the same
    /// steps as an uninterrupted one.
    unsigned int reinitialization_interval = 10;

    std::unique_ptr<TwoPhaseMaterial<dim>>   material;
    std::unique_ptr<LevelSet<dim>>           level_set;
    std::unique_ptr<LevelSetPhase<dim>>      phase;
    std::unique_ptr<TransportVelocity<dim>>  transport;
    std::unique_ptr<ColumnMeasurements<dim>> measurements;
    std::unique_ptr<StabilityMonitor>        monitor;

    double       area_initial         = 0.;
    unsigned int level_set_iterations = 0;
    // The last measurements.
    double runout = 0., base_front = 0., height = 0., area = 0.;
    double granular_speed = 0.;
    // The final ones.
    RuptureLine line;
    /// The rupture angle for each threshold and detection window.
    std::vector<typename ColumnMeasurements<dim>::RuptureTableEntry>
                      rupture_table;
    CornerDeformation corner;
    double            finest_cell = 0.;
    /// The runout of the deposit proper (without detached lenses).
    double runout_connected = 0.;
  };
} // namespace slump::fem
