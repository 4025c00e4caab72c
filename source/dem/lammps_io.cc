// Readers for LAMMPS data files (atom_style sphere) and text dumps.

#include <granulo/core/input_error.h>
#include <granulo/dem/lammps_io.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace granulo::dem
{
  namespace
  {
    [[noreturn]] void fail(const std::string &file, long line, const std::string &what)
    {
      throw core::InputError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) +
                             ": " + what);
    }

    std::string strip_comment(const std::string &s)
    {
      const auto k = s.find('#');
      return k == std::string::npos ? s : s.substr(0, k);
    }

    /// A column that holds an integer (id, type) as a double: refuse what
    /// does not convert exactly (a cast out of range is undefined).
    template <class Int>
    bool integral_value(const double v, Int &out)
    {
      if (!(v >= static_cast<double>(std::numeric_limits<Int>::min()) &&
            v <= static_cast<double>(std::numeric_limits<Int>::max()) * 0.5) ||
          v != std::floor(v))
        return false;
      out = static_cast<Int>(v);
      return true;
    }

    bool blank(const std::string &s)
    {
      return s.find_first_not_of(" \t\r") == std::string::npos;
    }

    /// Line-by-line reader of LAMMPS dump files (per-atom or local): every
    /// error names the file and line.
    class DumpLines
    {
    public:
      DumpLines(std::istream &in, const std::string &file)
        : file(file), in(in)
      {}

      /// Skip blank lines up to the next 'ITEM: TIMESTEP'; false at the end.
      bool next_frame()
      {
        while (std::getline(in, line))
          {
            ++n_line;
            if (blank(line))
              continue;
            if (line.rfind("ITEM: TIMESTEP", 0) != 0)
              error("expected 'ITEM: TIMESTEP'");
            return true;
          }
        return false;
      }

      std::string next(const char *what)
      {
        if (!std::getline(in, line))
          error(std::string("file ends before ") + what);
        ++n_line;
        return line;
      }

      /// The next line as one integer (a timestep or a count).
      long long next_integer(const char *what)
      {
        const std::string l = next(what);
        std::istringstream ls(l);
        long long          v = 0;
        std::string        rest;
        if (!(ls >> v) || (ls >> rest))
          error(std::string("expected an integer: ") + what);
        return v;
      }

      /// The next line, which must start with @p item.
      std::string expect(const std::string &item, const std::string &message)
      {
        const std::string l = next(item.c_str());
        if (l.rfind(item, 0) != 0)
          error(message);
        return l;
      }

      [[noreturn]] void error(const std::string &what) const
      {
        fail(file, n_line, what);
      }

    private:
      const std::string file;
      std::istream     &in;
      std::string       line;
      long              n_line = 0;
    };
  } // namespace

  void read_lammps_data(const std::string &file, Particles &p, Box &box, int frozen_type)
  {
    std::ifstream in(file);
    if (!in)
      fail(file, 0, "cannot open LAMMPS data file");
    read_lammps_data(in, file, p, box, frozen_type);
  }

  void read_lammps_data(std::istream &in, const std::string &file, Particles &p, Box &box,
                        int frozen_type)
  {
    std::string line;
    long        n_line = 0;
    long long   n_atoms = -1;
    std::getline(in, line); // title
    ++n_line;
    std::map<long long, std::size_t> index_of_id;
    while (std::getline(in, line))
      {
        ++n_line;
        const std::string s = strip_comment(line);
        if (blank(s))
          continue;
        std::istringstream ls(s);
        if (s.find("atoms") != std::string::npos && s.find("types") == std::string::npos)
          {
            if (!(ls >> n_atoms))
              fail(file, n_line, "expected 'N atoms'");
          }
        else if (s.find("xlo") != std::string::npos || s.find("ylo") != std::string::npos ||
                 s.find("zlo") != std::string::npos)
          {
            double a, b;
            if (!(ls >> a >> b))
              fail(file, n_line, "expected 'lo hi' bounds");
            const int k = s.find("xlo") != std::string::npos ? 0 : (s.find("ylo") != std::string::npos ? 1 : 2);
            box.lo[k]     = a;
            box.length[k] = b - a;
          }
        else if (s.find("xy") != std::string::npos && s.find("xz") != std::string::npos)
          fail(file, n_line, "triclinic boxes are not supported");
        else if (s.find("Atoms") != std::string::npos)
          {
            if (n_atoms < 0)
              fail(file, n_line, "Atoms section before the atom count");
            if (s.find('#') == std::string::npos && line.find('#') != std::string::npos &&
                line.find("sphere") == std::string::npos)
              fail(file, n_line, "Atoms section is not atom_style sphere");
            long long read = 0;
            while (read < n_atoms && std::getline(in, line))
              {
                ++n_line;
                if (blank(line))
                  continue;
                std::istringstream as(line);
                long long          id;
                int                type;
                double             d, rho, x, y, z;
                if (!(as >> id >> type >> d >> rho >> x >> y >> z))
                  fail(file, n_line, "expected 'id type diameter density x y z' (atom_style sphere)");
                if (!(d > 0) || !(rho > 0))
                  fail(file, n_line, "diameter and density must be positive");
                if (index_of_id.count(id))
                  fail(file, n_line, "atom id " + std::to_string(id) + " appears twice");
                const int group = type == frozen_type ? 0 : free_particle;
                p.add({x, y, z}, d, rho, type, group);
                p.id.back()     = id;
                index_of_id[id] = p.size() - 1;
                ++read;
              }
            if (read != n_atoms)
              fail(file, n_line, "file ends inside the Atoms section");
          }
        else if (s.find("Velocities") != std::string::npos)
          {
            long long read = 0;
            while (read < n_atoms && std::getline(in, line))
              {
                ++n_line;
                if (blank(line))
                  continue;
                std::istringstream vs(line);
                long long          id;
                Vec3               v, w;
                if (!(vs >> id >> v.x >> v.y >> v.z >> w.x >> w.y >> w.z))
                  fail(file, n_line, "expected 'id vx vy vz wx wy wz'");
                const auto it = index_of_id.find(id);
                if (it == index_of_id.end())
                  fail(file, n_line, "velocity of unknown atom " + std::to_string(id));
                if (p.is_free(it->second))
                  {
                    p.velocity[it->second] = v;
                    p.omega[it->second]    = w;
                  }
                ++read;
              }
          }
        else if (s.find("atom types") != std::string::npos || s.find("Masses") != std::string::npos)
          continue;
        else if (std::isalpha(static_cast<unsigned char>(s[s.find_first_not_of(" \t")])))
          {
            // Sections granulo does not need (Bonds, ...): skip their body.
            continue;
          }
      }
    if (n_atoms < 0 || static_cast<long long>(p.size()) != n_atoms)
      fail(file, 0, "no Atoms section with the declared number of atoms");
    for (int k = 0; k < 3; ++k)
      if (!(box.length[k] > 0))
        fail(file, 0, std::string("missing or empty box bounds along ") + "xyz"[k]);
  }

  std::vector<DumpFrame> read_lammps_dump(const std::string &file, double density, int frozen_type)
  {
    std::ifstream in(file);
    if (!in)
      fail(file, 0, "cannot open LAMMPS dump file");
    return read_lammps_dump(in, file, density, frozen_type);
  }

  std::vector<DumpFrame> read_lammps_dump(std::istream &in, const std::string &file, double density,
                                          int frozen_type)
  {
    DumpLines              lines(in, file);
    std::vector<DumpFrame> frames;
    while (lines.next_frame())
      {
        DumpFrame f;
        f.timestep = lines.next_integer("the timestep");
        lines.expect("ITEM: NUMBER OF ATOMS", "expected 'ITEM: NUMBER OF ATOMS'");
        const long long   n      = lines.next_integer("the number of atoms");
        if (n < 0)
          lines.error("negative number of atoms");
        const std::string bounds = lines.expect("ITEM: BOX BOUNDS", "expected 'ITEM: BOX BOUNDS'");
        {
          std::istringstream bs(bounds.substr(16));
          std::string        flag;
          for (int k = 0; k < 3; ++k)
            {
              if (bs >> flag)
                f.box.periodic[k] = flag == "pp";
              std::istringstream ls(lines.next("box bounds"));
              double             a, b;
              if (!(ls >> a >> b))
                lines.error("expected 'lo hi'");
              if (!(b > a))
                lines.error("empty box: hi must exceed lo");
              f.box.lo[k]     = a;
              f.box.length[k] = b - a;
            }
        }
        const std::string atoms = lines.expect("ITEM: ATOMS", "expected 'ITEM: ATOMS'");
        std::istringstream       hs(atoms.substr(11));
        std::vector<std::string> cols;
        for (std::string c; hs >> c;)
          cols.push_back(c);
        auto col = [&](std::initializer_list<const char *> names) {
          for (const char *nm : names)
            for (std::size_t k = 0; k < cols.size(); ++k)
              if (cols[k] == nm)
                return static_cast<int>(k);
          return -1;
        };
        const int c_id = col({"id"}), c_type = col({"type"});
        const int c_x = col({"x", "xu"}), c_y = col({"y", "yu"}), c_z = col({"z", "zu"});
        const int c_vx = col({"vx"}), c_vy = col({"vy"}), c_vz = col({"vz"});
        const int c_r = col({"radius"}), c_d = col({"diameter"});
        const int c_wx = col({"omegax"}), c_wy = col({"omegay"}), c_wz = col({"omegaz"});
        int       c_s = -1;
        for (std::size_t k = 0; k < cols.size(); ++k)
          if (cols[k].rfind("c_", 0) == 0 && cols[k].size() > 3 &&
              cols[k].compare(cols[k].size() - 3, 3, "[1]") == 0 && k + 5 < cols.size())
            c_s = static_cast<int>(k);
        if (c_id < 0 || c_type < 0 || c_x < 0 || c_y < 0 || c_z < 0 || c_vx < 0 || c_vy < 0 ||
            c_vz < 0 || (c_r < 0 && c_d < 0))
          lines.error("dump needs columns id type x y z vx vy vz radius (or diameter)");
        std::vector<double> v(cols.size());
        for (long long a = 0; a < n; ++a)
          {
            std::istringstream ls(lines.next("the atoms"));
            for (auto &x : v)
              if (!(ls >> x))
                lines.error("expected " + std::to_string(cols.size()) + " columns");
            const double d    = c_r >= 0 ? 2 * v[c_r] : v[c_d];
            int          type = 0;
            std::int64_t id   = 0;
            if (!integral_value(v[c_type], type) || !integral_value(v[c_id], id))
              lines.error("id and type must be integers");
            if (!(d > 0) || !std::isfinite(d))
              lines.error("radius (or diameter) must be positive");
            const int group = type == frozen_type ? 0 : free_particle;
            f.particles.add({v[c_x], v[c_y], v[c_z]}, d, density, type, group,
                            {v[c_vx], v[c_vy], v[c_vz]});
            f.particles.id.back() = id;
            if (c_wx >= 0 && c_wy >= 0 && c_wz >= 0)
              f.particles.omega.back() = {v[c_wx], v[c_wy], v[c_wz]};
            if (c_s >= 0)
              f.atom_stress.push_back({{v[c_s], v[c_s + 1], v[c_s + 2], v[c_s + 3], v[c_s + 4], v[c_s + 5]}});
          }
        frames.push_back(std::move(f));
      }
    if (frames.empty())
      fail(file, 0, "no frames in LAMMPS dump");
    return frames;
  }
  std::vector<ContactFrame> read_lammps_contact_dump(const std::string &file)
  {
    std::ifstream in(file);
    if (!in)
      fail(file, 0, "cannot open LAMMPS contact dump file");
    return read_lammps_contact_dump(in, file);
  }

  std::vector<ContactFrame> read_lammps_contact_dump(std::istream &in, const std::string &file)
  {
    DumpLines                 lines(in, file);
    std::vector<ContactFrame> frames;
    while (lines.next_frame())
      {
        ContactFrame f;
        f.timestep = lines.next_integer("the timestep");
        lines.expect("ITEM: NUMBER OF ENTRIES",
                     "expected 'ITEM: NUMBER OF ENTRIES' (a dump local file)");
        const long long n = lines.next_integer("the number of entries");
        if (n < 0)
          lines.error("negative number of entries");
        lines.expect("ITEM: BOX BOUNDS", "expected 'ITEM: BOX BOUNDS'");
        for (int k = 0; k < 3; ++k)
          lines.next("box bounds");
        lines.expect("ITEM: ENTRIES", "expected 'ITEM: ENTRIES'");
        for (long long a = 0; a < n; ++a)
          {
            std::istringstream ls(lines.next("the entries"));
            double             i, j;
            DumpContact        c;
            if (!(ls >> i >> j >> c.force_on_i.x >> c.force_on_i.y >> c.force_on_i.z))
              lines.error("expected 'id_I id_J fx fy fz'");
            if (!integral_value(i, c.id_i) || !integral_value(j, c.id_j))
              lines.error("atom ids must be integers");
            f.contacts.push_back(c);
          }
        frames.push_back(std::move(f));
      }
    return frames;
  }
} // namespace granulo::dem
