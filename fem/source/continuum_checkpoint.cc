#include <deal.II/base/mpi.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/affine_constraints.h>

#include <slump/common/errors.h>
#include <slump/common/summary_json.h>
#include <slump/fem/continuum_checkpoint.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
    const char         *magic   = "SLUMPFEM";
    const std::uint32_t version = 1;

    // The slot checkpoint/last names ("a" or "b"), or "" when there is no
    // complete checkpoint.
    std::string read_last(const std::string &directory)
    {
      std::ifstream f(directory + "/last");
      std::string   slot;
      if (f >> slot && (slot == "a" || slot == "b")
          && std::filesystem::is_directory(directory + "/" + slot))
        return slot;
      return "";
    }

    std::string file_contents(const std::string &path)
    {
      std::ifstream      f(path, std::ios::binary);
      std::ostringstream s;
      s << f.rdbuf();
      return s.str();
    }

    // "NAME SIZE CRC" for every file of the slot but its record.
    std::string list_files(const std::string &slot)
    {
      std::ostringstream list;
      for (const auto &entry : std::filesystem::directory_iterator(slot))
      {
        const std::string name = entry.path().filename().string();
        if (name.rfind("state.bin", 0) == 0 || !entry.is_regular_file())
          continue;
        const std::string bytes = file_contents(entry.path().string());
        list << name << " " << bytes.size() << " "
             << slump::CheckpointRecord::checksum(bytes) << "\n";
      }
      return list.str();
    }

    // The first file of the list whose size or checksum differs, or "".
    std::string damaged_file(const std::string &slot, const std::string &list)
    {
      std::istringstream in(list);
      std::string        name;
      std::size_t        size = 0;
      std::uint32_t      crc  = 0;
      while (in >> name >> size >> crc)
      {
        const std::string path = slot + "/" + name;
        if (!std::filesystem::exists(path))
          return path + " is missing";
        const std::string bytes = file_contents(path);
        if (bytes.size() != size)
          return path + " is truncated or was replaced: "
                 + std::to_string(bytes.size()) + " bytes, the record says "
                 + std::to_string(size);
        if (slump::CheckpointRecord::checksum(bytes) != crc)
          return path + " is corrupt: its data do not match their checksum";
      }
      return "";
    }
  } // namespace

  void CheckpointParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    prm.declare_entry("Interval",
                      "0",
                      Patterns::Integer(0),
                      "Write a checkpoint (mesh by p4est, every solution and "
                      "history vector, the time-step state, the input's "
                      "fingerprint) every N steps into OUTPUT/checkpoint "
                      "(two alternating slots, the last complete one named "
                      "in checkpoint/last). 0: only on SIGINT/SIGTERM.");
    prm.declare_entry("Resume",
                      "true",
                      Patterns::Bool(),
                      "Resume from the last checkpoint of the output "
                      "directory when there is one (it must have been "
                      "written with the same parameters, see Allow changed "
                      "entries). false: start afresh.");
    slump::ResumePolicy::declare_parameters(prm);
    prm.leave_subsection();
  }

  void CheckpointParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    interval = prm.get_integer("Interval");
    resume   = prm.get_bool("Resume");
    policy.parse_parameters(prm);
    prm.leave_subsection();
  }

  void RunState::save(slump::CheckpointRecord &r) const
  {
    r.set("time", time);
    r.set("previous time step", dt_old);
    r.set("step", step);
    r.set("nonlinear iterations", nonlinear_iterations);
    r.set("linear iterations", linear_iterations);
    r.set("largest number of cells", max_cells);
    r.set("steps not converged", steps_not_converged);
    r.set("assembly time", assembly_time);
    r.set("solve time", solve_time);
    r.set("final residual", final_residual);
    r.set("next field time", next_field_time);
    r.set("field times", field_times);
    r.set("wall time", wall_time);
  }

  void RunState::load(const slump::CheckpointRecord &r)
  {
    time                 = r.real("time");
    dt_old               = r.real("previous time step");
    step                 = r.count("step");
    nonlinear_iterations = r.count("nonlinear iterations");
    linear_iterations    = r.count("linear iterations");
    max_cells            = r.count("largest number of cells");
    steps_not_converged  = r.count("steps not converged");
    assembly_time        = r.real("assembly time");
    solve_time           = r.real("solve time");
    final_residual       = r.real("final residual");
    next_field_time      = r.real("next field time");
    field_times          = r.reals("field times");
    wall_time            = r.real("wall time");
  }

  template <int dim>
  ContinuumCheckpoint<dim>::ContinuumCheckpoint(
    const std::string &output_directory)
      : directory(output_directory + "/checkpoint")
  {
  }

  template <int dim> bool ContinuumCheckpoint<dim>::exists(MPI_Comm comm) const
  {
    int found = 0;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      found = read_last(directory).empty() ? 0 : 1;
    return Utilities::MPI::broadcast(comm, found, 0) == 1;
  }

  template <int dim>
  void ContinuumCheckpoint<dim>::write(
    const parallel::distributed::Triangulation<dim> &tria,
    NavierStokesSolver<dim>                         &flow,
    const ContinuumCase<dim>                        &problem_case,
    const RunState                                  &state,
    const slump::Fingerprint                        &fingerprint) const
  {
    MPI_Comm    comm = tria.get_communicator();
    const bool  root = Utilities::MPI::this_mpi_process(comm) == 0;
    std::string slot;
    if (root)
    {
      slot = read_last(directory) == "a" ? "b" : "a";
      std::filesystem::create_directories(directory + "/" + slot);
    }
    slot                   = Utilities::MPI::broadcast(comm, slot, 0);
    const std::string base = directory + "/" + slot;

    parallel::distributed::SolutionTransfer<dim, VectorType> flow_transfer(
      flow.get_dof_handler());
    std::vector<const VectorType *> flow_vectors;
    for (auto *v : flow.history_vectors())
      flow_vectors.push_back(v);
    flow_transfer.prepare_for_serialization(flow_vectors);
    // The case's fields after the flow's vectors (read() follows this
    // order).
    problem_case.prepare_fields_for_serialization();
    tria.save(base + "/mesh");
    MPI_Barrier(comm);

    if (root)
    {
      slump::CheckpointRecord record(magic, version);
      record.fingerprint = fingerprint;
      state.save(record);
      problem_case.save_state(record);
      record.set_bytes("files", list_files(base));
      record.write(base + "/state.bin");
      slump::write_file_atomically(directory + "/last", slot + "\n");
    }
    MPI_Barrier(comm);
  }

  template <int dim>
  slump::CheckpointRecord
  ContinuumCheckpoint<dim>::read_record(MPI_Comm comm, std::string &slot) const
  {
    std::string bytes, error;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
    {
      slot                   = read_last(directory);
      const std::string base = directory + "/" + slot;
      try
      {
        if (!std::filesystem::exists(base + "/state.bin"))
          throw slump::BadInput(
            "checkpoint '" + base
            + "' has no state.bin (written by an older slump-fem?)");
        bytes             = file_contents(base + "/state.bin");
        const auto record = slump::CheckpointRecord::from_bytes(
          bytes, base + "/state.bin", magic, version);
        error = damaged_file(base, record.bytes("files"));
        if (!error.empty())
          error = "checkpoint '" + base + "': " + error;
      }
      catch (const slump::BadInput &e)
      {
        error = e.what();
      }
    }
    error = Utilities::MPI::broadcast(comm, error, 0);
    if (!error.empty())
      throw slump::BadInput(error + "; delete '" + directory
                            + "' (or set Checkpoint/Resume = false) to "
                              "start afresh");
    slot  = Utilities::MPI::broadcast(comm, slot, 0);
    bytes = Utilities::MPI::broadcast(comm, bytes, 0);
    return slump::CheckpointRecord::from_bytes(
      bytes, directory + "/" + slot + "/state.bin", magic, version);
  }

  template <int dim>
  slump::CheckpointRecord ContinuumCheckpoint<dim>::read(
    parallel::distributed::Triangulation<dim> &tria,
    NavierStokesSolver<dim>                   &flow,
    ContinuumCase<dim>                        &problem_case,
    RunState                                  &state,
    const slump::Fingerprint                  &fingerprint,
    const slump::ResumePolicy                 &policy) const
  {
    MPI_Comm                      comm = tria.get_communicator();
    std::string                   slot;
    const slump::CheckpointRecord record = read_record(comm, slot);
    policy.check(record.fingerprint,
                 fingerprint,
                 "Checkpoint: '" + directory + "' was written",
                 "Delete it (or set Checkpoint/Resume = false) to start "
                 "afresh, or list the entries that may change in "
                 "Checkpoint/Allow changed entries.");
    state.load(record);

    tria.load(directory + "/" + slot + "/mesh");
    flow.setup_dofs(state.time);
    // Same order as in write(): the flow's vectors, then the case's.
    parallel::distributed::SolutionTransfer<dim, VectorType> transfer(
      flow.get_dof_handler());
    auto                      ghosted = flow.history_vectors();
    std::vector<VectorType>   owned(ghosted.size());
    std::vector<VectorType *> pointers;
    for (unsigned int i = 0; i < ghosted.size(); ++i)
    {
      std::vector<IndexSet> partitioning;
      for (unsigned int b = 0; b < ghosted[i]->n_blocks(); ++b)
        partitioning.push_back(ghosted[i]->block(b).locally_owned_elements());
      owned[i].reinit(partitioning, comm);
      pointers.push_back(&owned[i]);
    }
    transfer.deserialize(pointers);
    AffineConstraints<double> hanging;
    hanging.reinit(
      DoFTools::extract_locally_relevant_dofs(flow.get_dof_handler()));
    DoFTools::make_hanging_node_constraints(flow.get_dof_handler(), hanging);
    hanging.close();
    for (unsigned int i = 0; i < ghosted.size(); ++i)
    {
      hanging.distribute(owned[i]);
      *ghosted[i] = owned[i];
    }
    problem_case.deserialize_fields();
    return record;
  }

  template <int dim> void ContinuumCheckpoint<dim>::retire(MPI_Comm comm) const
  {
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    std::error_code ignored;
    std::filesystem::remove(directory + "/last", ignored);
  }

  template class ContinuumCheckpoint<2>;
  template class ContinuumCheckpoint<3>;
} // namespace slump::fem
