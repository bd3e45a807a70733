#include <slump/dem/vtu_output.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace slump::dem
{
  namespace
  {
    std::string numbered(const std::string &stem, std::size_t k)
    {
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), "%s_%05zu.vtu", stem.c_str(), k);
      return buffer;
    }

    template <typename T>
    void data_array(std::ostream         &out,
                    const std::string    &name,
                    int                   components,
                    const std::vector<T> &values,
                    const char           *type = "Float64")
    {
      out << "        <DataArray type=\"" << type << "\" Name=\"" << name
          << "\" NumberOfComponents=\"" << components
          << "\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < values.size(); ++k)
        out << values[k] << ((k + 1) % 9 ? ' ' : '\n');
      out << "\n        </DataArray>\n";
    }

    void write_file(const std::string &path, const std::string &text)
    {
      std::ofstream f(path);
      f << text;
      if (!f)
        throw std::runtime_error("cannot write " + path);
    }

    // Points (3-D), and cells of one type with `per_cell` points each.
    void grid(std::ostream              &out,
              const std::vector<double> &points,
              int                        per_cell,
              int                        vtk_type,
              std::size_t                n_cells)
    {
      out << "      <Points>\n";
      data_array(out, "Points", 3, points);
      out << "      </Points>\n      <Cells>\n";
      std::vector<long> conn(n_cells * per_cell), offsets(n_cells),
        types(n_cells, vtk_type);
      for (std::size_t c = 0; c < n_cells; ++c)
      {
        for (int v = 0; v < per_cell; ++v)
          conn[c * per_cell + v] = long(c * per_cell + v);
        offsets[c] = long((c + 1) * per_cell);
      }
      data_array(out, "connectivity", 1, conn, "Int64");
      data_array(out, "offsets", 1, offsets, "Int64");
      data_array(out, "types", 1, types, "UInt8");
      out << "      </Cells>\n";
    }

    const char *header = "<?xml version=\"1.0\"?>\n"
                         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                         "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                         "  <UnstructuredGrid>\n";
    const char *footer = "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  } // namespace

  VtuOutput::VtuOutput(std::string dir)
      : directory(std::move(dir))
  {
  }

  void VtuOutput::write(const Simulation &sim)
  {
    const std::size_t k = written.size();
    const Disks      &d = sim.system().disks;
    const std::size_t n = d.size();
    {
      std::ostringstream out;
      out << std::setprecision(9) << header << "    <Piece NumberOfPoints=\""
          << n << "\" NumberOfCells=\"" << n << "\">\n";
      std::vector<double> points(3 * n), velocity(3 * n), net(3 * n);
      for (std::size_t p = 0; p < n; ++p)
      {
        points[3 * p]       = d.x[p];
        points[3 * p + 1]   = d.y[p];
        points[3 * p + 2]   = 0.;
        velocity[3 * p]     = d.vx[p];
        velocity[3 * p + 1] = d.vy[p];
        velocity[3 * p + 2] = 0.;
        net[3 * p]          = d.x[p] - d.x0[p];
        net[3 * p + 1]      = d.y[p] - d.y0[p];
        net[3 * p + 2]      = 0.;
      }
      const std::vector<unsigned> cohesive = sim.tensile_contacts_per_disk();
      const std::vector<unsigned> loaded   = sim.loaded_contacts_per_disk();
      out << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
      data_array(out, "radius", 1, d.radius);
      data_array(out, "velocity", 3, velocity);
      data_array(out, "angular_velocity", 1, d.omega);
      data_array(out, "rotation", 1, d.rotation);
      data_array(out, "cumulative_displacement", 1, d.displacement);
      data_array(out, "displacement", 3, net);
      data_array(out, "cohesive_contacts", 1, cohesive, "UInt32");
      data_array(out, "coordination", 1, loaded, "UInt32");
      out << "      </PointData>\n";
      grid(out, points, 1, 1 /* VTK_VERTEX */, n);
      out << footer;
      write_file(directory + "/" + numbered("particles", k), out.str());
    }
    {
      const auto         forces = sim.contact_forces();
      const std::size_t  m      = forces.size();
      std::ostringstream out;
      out << std::setprecision(9) << header << "    <Piece NumberOfPoints=\""
          << 2 * m << "\" NumberOfCells=\"" << m << "\">\n";
      std::vector<double> points(6 * m), fn(m), ft(m), normal(3 * m);
      std::vector<int>    cohesive(m);
      for (std::size_t c = 0; c < m; ++c)
      {
        const auto &f     = forces[c];
        points[6 * c]     = d.x[f.disk];
        points[6 * c + 1] = d.y[f.disk];
        points[6 * c + 2] = 0.;
        points[6 * c + 3] = f.other >= 0 ? d.x[f.other] : f.cx;
        points[6 * c + 4] = f.other >= 0 ? d.y[f.other] : f.cy;
        points[6 * c + 5] = 0.;
        fn[c]             = f.normal_force;
        ft[c]             = f.tangential_force;
        normal[3 * c]     = f.nx;
        normal[3 * c + 1] = f.ny;
        normal[3 * c + 2] = 0.;
        cohesive[c]       = f.cohesive;
      }
      out << "      <CellData Scalars=\"normal_force\">\n";
      data_array(out, "normal_force", 1, fn);
      data_array(out, "tangential_force", 1, ft);
      data_array(out, "normal", 3, normal);
      data_array(out, "cohesive", 1, cohesive, "Int32");
      out << "      </CellData>\n";
      grid(out, points, 2, 3 /* VTK_LINE */, m);
      out << footer;
      write_file(directory + "/" + numbered("contacts", k), out.str());
    }
    written.push_back(sim.time());
    write_pvd("particles");
    write_pvd("contacts");
  }

  void VtuOutput::continue_series(const std::vector<double> &times)
  {
    written.clear();
    for (std::size_t k = 0; k < times.size(); ++k)
    {
      if (!std::ifstream(directory + "/" + numbered("particles", k))
          || !std::ifstream(directory + "/" + numbered("contacts", k)))
        break;
      written.push_back(times[k]);
    }
  }

  void VtuOutput::write_pvd(const std::string &stem) const
  {
    std::ostringstream out;
    out << std::setprecision(12)
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
           "version=\"0.1\">\n  <Collection>\n";
    for (std::size_t k = 0; k < written.size(); ++k)
      out << "    <DataSet timestep=\"" << written[k]
          << "\" group=\"\" part=\"0\" file=\"" << numbered(stem, k)
          << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    write_file(directory + "/" + stem + ".pvd", out.str());
  }
} // namespace slump::dem
