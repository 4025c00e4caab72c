#include <granulo/core/input_error.h>
#include <granulo/fit/fits.h>

#include <cmath>
#include <iomanip>
#include <iostream>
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
    const std::string err_n = d.velocity_name + "_err";

    // Rows without a position, a speed or (with an error column) its error:
    // granulo dem writes nan for bins without grains and for the bins inside
    // a rough wall's sphere layer, at the ends of its profile.csv. They are
    // left out (and counted) where Fit/Missing values (Compare/... in granulo
    // compare) allows it.
    const auto &x_raw = table.raw_column(d.position_name);
    const auto &v_raw = table.raw_column(d.velocity_name);
    const std::vector<double> *e_raw = table.has(err_n) ? &table.raw_column(err_n) : nullptr;
    const std::size_t          n_rows = table.n_rows();
    auto missing = [&](const std::size_t i) {
      return !std::isfinite(x_raw[i]) || !std::isfinite(v_raw[i]) ||
             (e_raw && !std::isfinite((*e_raw)[i]));
    };
    std::size_t first = 0, last = n_rows; // [first, last): rows after the leading
    while (first < n_rows && missing(first)) // and before the trailing missing rows
      ++first;
    while (last > first && missing(last - 1))
      --last;
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < n_rows; ++i)
      {
        if (!missing(i))
          {
            rows.push_back(i);
            continue;
          }
        const bool at_end = i < first || i >= last;
        if (fit.missing_values == FitParameters::MissingValues::skip ||
            (fit.missing_values == FitParameters::MissingValues::skip_at_ends && at_end))
          {
            ++d.n_missing;
            continue;
          }
        const std::string column = !std::isfinite(x_raw[i]) ? d.position_name :
                                   !std::isfinite(v_raw[i]) ? d.velocity_name : err_n;
        const double      value  = !std::isfinite(x_raw[i]) ? x_raw[i] :
                                   !std::isfinite(v_raw[i]) ? v_raw[i] : (*e_raw)[i];
        std::ostringstream s;
        s << table.where(i) << ": column '" << column << "' is not finite (" << value << ")"
          << (fit.missing_values == FitParameters::MissingValues::refuse ?
                " (" + fit.section + "/Missing values = refuse)" :
                " between rows with values (a hole in the profile; " + fit.section +
                  "/Missing values = skip leaves such rows out)");
        throw core::InputError(s.str());
      }
    if (rows.empty())
      throw core::InputError(fit.data_file + ": no row has a finite " + d.position_name + " and " +
                             d.velocity_name + (e_raw ? " and " + err_n : std::string()));
    for (const std::size_t i : rows)
      {
        d.x.push_back(x_raw[i]);
        d.v.push_back(v_raw[i]);
        d.where.push_back(table.where(i));
      }
    for (std::size_t k = 1; k < rows.size(); ++k)
      if (!(d.x[k] > d.x[k - 1]))
        {
          std::ostringstream s;
          s << std::setprecision(10) << d.where[k] << ": column '" << d.position_name << "': "
            << (d.x[k] == d.x[k - 1] ? "duplicate" : "unsorted") << " position " << d.x[k]
            << " (positions must increase strictly)";
          throw core::InputError(s.str());
        }
    d.err.assign(d.x.size(), 0.);
    if (e_raw)
      {
        bool any_positive = false;
        for (const std::size_t i : rows)
          any_positive = any_positive || (*e_raw)[i] > 0;
        // a DEM run with a single averaging block writes zero errors: no errors
        if (any_positive)
          {
            for (std::size_t k = 0; k < rows.size(); ++k)
              {
                const double e = (*e_raw)[rows[k]];
                if (!(e > 0))
                  throw core::InputError(d.where[k] + ": column '" + err_n +
                                         "' must be positive (" + std::to_string(e) + ")");
                d.err[k] = e;
              }
            d.has_errors = true;
          }
      }
    const std::size_t n = d.x.size();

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
          s << d.where[i] << ": " << d.position_name << " = " << d.x[i]
            << " lies outside the cell [" << lo << ", " << hi << "] of the parameter file";
          throw core::InputError(s.str());
        }

    d.used.assign(n, true);
    const std::string disp = table.first_present({"displacement", "mean_displacement"});
    if (!disp.empty())
      {
        // granulo dem: in mean diameters; a row without a displacement
        // (nan) counts as one whose grains did not move
        const auto &s = table.raw_column(disp);
        for (std::size_t i = 0; i < n; ++i)
          if (!(s[rows[i]] >= fit.minimum_displacement))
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
            s << d.where[i] << ": " << d.velocity_name << " = " << d.v[i]
              << " has the opposite sign of the wall-driven flow (the model's profile "
                 "has one sign; raise "
              << fit.section << "/Velocity floor to leave such points out)";
            throw core::InputError(s.str());
          }
      }
    if (d.n_missing > 0 || d.n_small_displacement > 0)
      {
        std::ostringstream s;
        s << "  " << d.file << ": " << n_rows << " rows; " << d.n_missing << " without a finite "
          << d.position_name << ", " << d.velocity_name << (e_raw ? " or " + err_n : std::string())
          << " left out";
        if (!disp.empty())
          s << ", " << d.n_small_displacement << " that moved less than "
            << fit.minimum_displacement << " d not " << (fit.section == "Fit" ? "fitted" : "scored")
            << " (" << fit.section << "/Minimum displacement)";
        std::cout << s.str() << std::endl;
      }
    return d;
  }
} // namespace granulo::fit
