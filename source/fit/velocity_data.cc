#include <granulo/core/input_error.h>
#include <granulo/fit/fits.h>

#include <cmath>
#include <sstream>

namespace granulo::fit
{
  VelocityData read_velocity_profile(const FitParameters          &fit,
                                     const fem::ProblemParameters &scene)
  {
    using fem::CoordinateSystem;
    const bool axisymmetric = scene.coordinate_system == CoordinateSystem::axisymmetric;
    const DataTable table   = DataTable::read_csv(fit.data_file);
    VelocityData    d;
    d.file          = fit.data_file;
    d.position_name = axisymmetric ? "r" : "y";
    d.velocity_name = axisymmetric ? "v_theta" : "v_x";
    require_increasing(table, d.position_name);
    d.x                     = table.column(d.position_name);
    d.v                     = table.column(d.velocity_name);
    const std::string err_n = d.velocity_name + "_err";
    d.err.assign(d.x.size(), 0.);
    if (table.has(err_n))
      {
        const auto &e = table.column(err_n);
        bool        any_positive = false;
        for (const double v : e)
          any_positive = any_positive || v > 0;
        // a DEM run with a single averaging block writes zero errors: no errors
        if (any_positive)
          {
            for (std::size_t i = 0; i < e.size(); ++i)
              if (!(e[i] > 0))
                throw core::InputError(table.where(i) + ": column '" + err_n +
                                       "' must be positive (" + std::to_string(e[i]) + ")");
            d.err        = e;
            d.has_errors = true;
          }
      }
    const std::size_t n = d.x.size();
    for (std::size_t i = 0; i < n; ++i)
      d.where.push_back(table.where(i));

    // inside the cell
    const auto  &g      = scene.geometry;
    const bool   planar = g.type == fem::GeometryParameters::Type::plane_shear;
    const double lo     = planar ? 0. : g.inner_radius;
    const double hi     = planar ? g.height : g.outer_radius;
    const double slack  = 1e-9 * (hi - lo);
    for (std::size_t i = 0; i < n; ++i)
      if (d.x[i] < lo - slack || d.x[i] > hi + slack)
        {
          std::ostringstream s;
          s << table.where(i) << ": " << d.position_name << " = " << d.x[i]
            << " lies outside the cell [" << lo << ", " << hi << "] of the parameter file";
          throw core::InputError(s.str());
        }

    d.used.assign(n, true);
    const std::string disp = table.first_present({"displacement", "mean_displacement"});
    if (!disp.empty())
      {
        const auto &s = table.column(disp);
        for (std::size_t i = 0; i < n; ++i)
          if (s[i] < fit.minimum_displacement) // granulo dem: in mean diameters
            {
              d.used[i] = false;
              ++d.n_small_displacement;
            }
      }
    std::size_t imax = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(d.v[i]) > std::abs(d.v[imax]))
        imax = i;
    d.v_max = std::abs(d.v[imax]);
    if (n == 0 || d.v_max == 0)
      throw core::InputError(fit.data_file + ": column '" + d.velocity_name +
                             "' has no non-zero speed");
    d.sign = d.v[imax] > 0 ? 1. : -1.;
    for (std::size_t i = 0; i < n; ++i)
      {
        if (std::abs(d.v[i]) <= fit.velocity_floor * d.v_max)
          {
            if (d.used[i])
              ++d.n_below_floor;
            d.used[i] = false;
            continue;
          }
        if (d.v[i] * d.sign < 0)
          {
            std::ostringstream s;
            s << table.where(i) << ": " << d.velocity_name << " = " << d.v[i]
              << " has the opposite sign of the wall-driven flow (the model's profile "
                 "has one sign; raise Fit/Velocity floor to leave such points out)";
            throw core::InputError(s.str());
          }
      }
    return d;
  }
} // namespace granulo::fit
