#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/dem/snapshot.h>

#include <fstream>
#include <iomanip>

namespace granulo::dem
{
  void write_vtp(const std::string &file, const Particles &p)
  {
    std::ofstream out(file);
    if (!out)
      throw core::InputError("cannot write " + file);
    out << std::setprecision(9);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\""
        << p.size() << "\" NumberOfVerts=\"" << p.size() << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                       "NumberOfPolys=\"0\">\n<Points>\n<DataArray type=\"Float64\" "
                       "NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto &x : p.position)
      out << x.x << ' ' << x.y << ' ' << x.z << '\n';
    out << "</DataArray>\n</Points>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    auto vectors = [&](const char *name, const std::vector<Vec3> &v) {
      out << "<DataArray type=\"Float64\" Name=\"" << name
          << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (const auto &x : v)
        out << x.x << ' ' << x.y << ' ' << x.z << '\n';
      out << "</DataArray>\n";
    };
    out << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
    for (double r : p.radius)
      out << r << '\n';
    out << "</DataArray>\n";
    vectors("velocity", p.velocity);
    vectors("omega", p.omega);
    out << "<DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
    for (auto i : p.id)
      out << i << '\n';
    out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"type\" format=\"ascii\">\n";
    for (auto t : p.type)
      out << t << '\n';
    out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"wall_group\" format=\"ascii\">\n";
    for (auto g : p.wall_group)
      out << g << '\n';
    out << "</DataArray>\n</PointData>\n";
    // One vertex cell per sphere, so that ParaView draws the points as they
    // are (Point Gaussian with the radius array, or Glyph).
    out << "<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      out << i << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 1; i <= p.size(); ++i)
      out << i << '\n';
    out << "</DataArray>\n</Verts>\n";
    out << "</Piece>\n</PolyData>\n</VTKFile>\n";
    core::close_checked(out, file);
  }

  void write_pvd(const std::string &file,
                 const std::vector<std::pair<double, std::string>> &snapshots)
  {
    std::ofstream out(file);
    if (!out)
      throw core::InputError("cannot write " + file);
    out << std::setprecision(12)
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto &[t, name] : snapshots)
      out << "<DataSet timestep=\"" << t << "\" file=\"" << name << "\"/>\n";
    out << "</Collection>\n</VTKFile>\n";
    core::close_checked(out, file);
  }
} // namespace granulo::dem
