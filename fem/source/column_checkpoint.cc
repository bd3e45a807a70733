#include <deal.II/base/mpi.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/affine_constraints.h>

#include <slump/common/application.h>
#include <slump/common/summary_json.h>
#include <slump/fem/column_checkpoint.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  ColumnCheckpoint<dim>::ColumnCheckpoint(const std::string &output_directory)
      : directory(output_directory + "/checkpoint")
  {
  }

  namespace
  {
    std::string read_last(const std::string &directory)
    {
      std::ifstream f(directory + "/last");
      std::string   slot;
      if (f >> slot && (slot == "a" || slot == "b")
          && std::filesystem::exists(directory + "/" + slot + "/state.txt"))
        return slot;
      return "";
    }
  } // namespace

  template <int dim> bool ColumnCheckpoint<dim>::exists(MPI_Comm comm) const
  {
    int found = 0;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      found = read_last(directory).empty() ? 0 : 1;
    return Utilities::MPI::broadcast(comm, found, 0) == 1;
  }

  template <int dim>
  void ColumnCheckpoint<dim>::write(
    const parallel::distributed::Triangulation<dim> &tria,
    NavierStokesSolver<dim>                         &flow,
    const LevelSet<dim>                             &level_set,
    const CheckpointData                            &data) const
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
    const std::string base = directory + "/" + slot + "/";

    parallel::distributed::SolutionTransfer<dim, VectorType> flow_transfer(
      flow.get_dof_handler());
    std::vector<const VectorType *> flow_vectors;
    for (auto *v : flow.history_vectors())
      flow_vectors.push_back(v);
    flow_transfer.prepare_for_serialization(flow_vectors);
    // phi^n and phi^{n-1}, after the flow's vectors (read() follows this
    // order), and the level set's BDF time state in the text.
    level_set.prepare_for_serialization();
    tria.save(base + "mesh");

    if (root)
    {
      CheckpointData all = data;
      const auto     ls  = level_set.get_time_state();
      all["level_set_time_state"].assign(ls.begin(), ls.end());
      std::ostringstream s;
      s << std::setprecision(17);
      for (const auto &[key, values] : all)
      {
        s << key << " " << values.size();
        for (const double v : values)
          s << " " << v;
        s << "\n";
      }
      slump::write_file_atomically(base + "state.txt", s.str());
      slump::write_file_atomically(directory + "/last", slot + "\n");
    }
    MPI_Barrier(comm);
  }

  template <int dim>
  CheckpointData
  ColumnCheckpoint<dim>::read(parallel::distributed::Triangulation<dim> &tria,
                              NavierStokesSolver<dim>                   &flow,
                              LevelSet<dim> &level_set) const
  {
    MPI_Comm    comm = tria.get_communicator();
    std::string slot;
    std::string text;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
    {
      slot = read_last(directory);
      std::ifstream      f(directory + "/" + slot + "/state.txt");
      std::ostringstream s;
      s << f.rdbuf();
      text = s.str();
    }
    slot = Utilities::MPI::broadcast(comm, slot, 0);
    text = Utilities::MPI::broadcast(comm, text, 0);
    if (slot.empty())
      throw slump::RunFailure("checkpoint: no complete checkpoint in "
                              + directory);
    CheckpointData     data;
    std::istringstream in(text);
    std::string        key;
    std::size_t        n = 0;
    while (in >> key >> n)
    {
      std::vector<double> values(n);
      for (auto &v : values)
        in >> v;
      data[key] = values;
    }
    if (data.count("time") == 0 || data.count("level_set_time_state") == 0
        || data.at("level_set_time_state").size() != 4)
      throw slump::RunFailure("checkpoint: " + directory + "/" + slot
                              + "/state.txt is incomplete or was written by "
                                "an older slump-fem (no level-set time "
                                "state); delete the checkpoint directory to "
                                "start afresh");

    tria.load(directory + "/" + slot + "/mesh");
    flow.setup_dofs(data.at("time").at(0));

    // Same order as in write(): the flow's vectors, then the level set.
    {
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
    }
    level_set.deserialize();
    const auto &ls = data.at("level_set_time_state");
    level_set.set_time_state({{ls[0], ls[1], ls[2], ls[3]}});
    return data;
  }

  template class ColumnCheckpoint<2>;
} // namespace slump::fem
