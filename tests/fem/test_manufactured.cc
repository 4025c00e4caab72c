// Manufactured solutions for the 2D axisymmetric operators (DESIGN 3.4):
// with omega* = a ln(R_out / r) + b (z / H)^2 and
// h* = ln(a / mu_0) + 0.2 sin(pi z / H) + 0.1 cos(pi (r - R_in) / L), the
// sources f_omega = -(1/r) div(r^3 (P/g) grad omega) and
// f_h = -(1/r) div(r g grad h) + (g - g_loc(mu, P)) / xi^2 (derived by
// hand below, g = exp(h), P lithostatic) are added to the weak forms; the
// L2 errors of the finite-element solution fall as h^(p+1) for degrees
// 1 to 3 (fitted slope within 0.2 of p + 1).

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/vector_tools.h>

#include <granulo/fem/physics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace granulo::fem;
using namespace dealii;

namespace
{
  constexpr double R_in = 0.06, R_out = 0.12, H = 0.03, L = R_out - R_in;
  constexpr double a = 30., b = 0.3, mu_0 = 0.6;

  ProblemParameters parameters()
  {
    ProblemParameters p;
    p.dimension                  = 2;
    p.geometry.inner_radius      = R_in;
    p.geometry.outer_radius      = R_out;
    p.geometry.height            = H;
    p.loading.confining_pressure = 1e3;
    p.loading.gravity            = 9.81;
    p.boundary.top_plate         = true; // no surcharge
    p.rheology.A                 = 25.;  // xi comparable to the cell
    p.rheology.d                 = p.material.grain_diameter;
    p.rheology.rho_s             = p.material.grain_density;
    return p;
  }

  struct Exact
  {
    double omega, omega_r, omega_z, omega_rr, omega_zz;
    double h, h_r, h_z, h_rr, h_zz;
  };

  Exact exact(const Point<2> &x)
  {
    const double r = x[0], z = x[1];
    const double kr = M_PI / L, kz = M_PI / H;
    Exact        e;
    e.omega    = a * std::log(R_out / r) + b * (z / H) * (z / H);
    e.omega_r  = -a / r;
    e.omega_rr = a / (r * r);
    e.omega_z  = 2 * b * z / (H * H);
    e.omega_zz = 2 * b / (H * H);
    e.h = std::log(a / mu_0) + 0.2 * std::sin(kz * z) + 0.1 * std::cos(kr * (r - R_in));
    e.h_r  = -0.1 * kr * std::sin(kr * (r - R_in));
    e.h_rr = -0.1 * kr * kr * std::cos(kr * (r - R_in));
    e.h_z  = 0.2 * kz * std::cos(kz * z);
    e.h_zz = -0.2 * kz * kz * std::sin(kz * z);
    return e;
  }

  class ExactSolution : public Function<2>
  {
  public:
    ExactSolution()
      : Function<2>(2)
    {}
    double value(const Point<2> &x, const unsigned int c) const override
    {
      const auto e = exact(x);
      return c == omega_component ? e.omega : e.h;
    }
  };

  /// The strong-form sources of the manufactured solution.
  class Source : public Function<2>
  {
  public:
    Source(const ProblemParameters &p, const Physics<2> &physics)
      : Function<2>(2), p(p), physics(physics)
    {}
    double value(const Point<2> &x, const unsigned int c) const override
    {
      const auto   e   = exact(x);
      const double r   = x[0];
      const double g   = std::exp(e.h);
      const double P   = physics.pressure(x);
      const double P_z = -p.material.solid_fraction * p.material.grain_density *
                         p.loading.gravity;
      if (c == omega_component)
        {
          // div(r^3 P e^-h grad omega)
          const double div =
            P / g * (3 * r * r * e.omega_r + r * r * r * e.omega_rr -
                     r * r * r * e.h_r * e.omega_r) +
            r * r * r / g * (P_z * e.omega_z + P * e.omega_zz - P * e.h_z * e.omega_z);
          return -div / r;
        }
      // div(r e^h grad h)
      const double div = g * (e.h_r + r * e.h_r * e.h_r + r * e.h_rr) +
                         r * g * (e.h_z * e.h_z + e.h_zz);
      const double mu =
        r * std::sqrt(e.omega_r * e.omega_r + e.omega_z * e.omega_z) / g;
      const auto &rh = p.rheology;
      return -div / r + (g - rh.local_fluidity(mu, P).value) *
                          rh.inverse_xi_squared(mu).value;
    }

  private:
    const ProblemParameters &p;
    const Physics<2>        &physics;
  };

  /// L2 errors of omega and h on a mesh of 2n x n cells of degree p.
  std::pair<double, double> errors(const unsigned int degree, const unsigned int n)
  {
    const auto       p = parameters();
    Physics<2>       physics(p);
    const Source     source(p, physics);
    physics.forcing = &source;
    Triangulation<2> tria;
    GridGenerator::subdivided_hyper_rectangle(tria, {2 * n, n},
                                              Point<2>(R_in, 0.),
                                              Point<2>(R_out, H));
    const FESystem<2> fe(FE_Q<2>(degree), 2);
    DoFHandler<2>     dofs(tria);
    dofs.distribute_dofs(fe);
    AffineConstraints<double> constraints;
    DoFTools::make_zero_boundary_constraints(dofs, constraints);
    constraints.close();
    DynamicSparsityPattern dsp(dofs.n_dofs());
    DoFTools::make_sparsity_pattern(dofs, dsp);
    SparsityPattern sparsity;
    sparsity.copy_from(dsp);
    SparseMatrix<double> J(sparsity);
    Vector<double>       u(dofs.n_dofs()), R(dofs.n_dofs()), delta(dofs.n_dofs());
    const ExactSolution  solution;
    VectorTools::interpolate(dofs, solution, u);
    for (unsigned int it = 0; it < 20; ++it)
      {
        physics.assemble(dofs, fe, u, &constraints, &J, R);
        SparseDirectUMFPACK lu;
        lu.initialize(J);
        lu.vmult(delta, R);
        constraints.distribute(delta);
        u -= delta;
        if (delta.linfty_norm() < 1e-12 * u.linfty_norm())
          break;
      }
    std::pair<double, double> result;
    for (const unsigned int c : {omega_component, h_component})
      {
        Vector<double> cell_errors(tria.n_active_cells());
        const ComponentSelectFunction<2> select(c, 2);
        VectorTools::integrate_difference(dofs, u, solution, cell_errors,
                                          QGauss<2>(degree + 3),
                                          VectorTools::L2_norm, &select);
        (c == omega_component ? result.first : result.second) =
          VectorTools::compute_global_error(tria, cell_errors,
                                            VectorTools::L2_norm);
      }
    return result;
  }

  /// Least-squares slope of ln(error) against ln(cell size).
  double slope(const std::vector<double> &h, const std::vector<double> &e)
  {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = h.size();
    for (std::size_t i = 0; i < h.size(); ++i)
      {
        const double x = std::log(h[i]), y = std::log(e[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
      }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
} // namespace

class ManufacturedSolution : public ::testing::TestWithParam<unsigned int>
{};

TEST_P(ManufacturedSolution, ConvergesAtTheOrderOfTheElement)
{
  const unsigned int  degree = GetParam();
  std::vector<double> h, e_omega, e_h;
  for (const unsigned int n : {2u, 4u, 8u})
    {
      const auto [eo, eh] = errors(degree, n);
      h.push_back(H / n);
      e_omega.push_back(eo);
      e_h.push_back(eh);
    }
  std::cout << "degree " << degree << ": L2 errors omega " << e_omega[0]
            << " " << e_omega[1] << " " << e_omega[2] << " (slope "
            << slope(h, e_omega) << "), h " << e_h[0] << " " << e_h[1] << " "
            << e_h[2] << " (slope " << slope(h, e_h) << ")" << std::endl;
  EXPECT_NEAR(slope(h, e_omega), degree + 1., 0.2)
    << e_omega[0] << " " << e_omega[1] << " " << e_omega[2];
  EXPECT_NEAR(slope(h, e_h), degree + 1., 0.2)
    << e_h[0] << " " << e_h[1] << " " << e_h[2];
}

INSTANTIATE_TEST_SUITE_P(Degrees, ManufacturedSolution,
                         ::testing::Values(1u, 2u, 3u));
