// Steady Lees–Edwards simple shear at imposed pressure and inertial number:
// linear velocity profile, and mu, phi against published values.

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace granulo::dem;

namespace
{
  /// One run shared by the tests of this suite: 600 mono spheres (d = 2 mm,
  /// mu_p = 0.5, e = 0.7, k_n = 1e5 N/m, P = 10 kPa so k_n/(P d) = 5000),
  /// I = 0.1, 6 strain units, averaged over the last 4.
  class dem_simple_shear : public ::testing::Test
  {
  protected:
    static void SetUpTestSuite()
    {
      prm                 = test::small_simple_shear("simple-shear");
      prm.n_particles     = 600;
      prm.n_steps         = 60000;
      prm.averaging_start = 1.0 / 3.0;
      prm.n_bins          = 8;
      ASSERT_TRUE(test::run(prm));
    }
    static RunParameters prm;
  };
  RunParameters dem_simple_shear::prm;
} // namespace

// The mean flow of a homogeneous shear is v_x = gamma_dot y: a straight
// line with the imposed slope gamma_dot = I sqrt(P/rho_p)/d.
TEST_F(dem_simple_shear, SteadyVelocityProfileIsLinear)
{
  const std::string file = prm.output_directory + "/profile.csv";
  const auto        y    = test::csv_column(file, "y");
  const auto        v    = test::csv_column(file, "v_x");
  ASSERT_EQ(y.size(), 8u);
  double my = 0, mv = 0;
  for (std::size_t k = 0; k < y.size(); ++k)
    {
      my += y[k] / y.size();
      mv += v[k] / y.size();
    }
  double syy = 0, syv = 0, svv = 0;
  for (std::size_t k = 0; k < y.size(); ++k)
    {
      syy += (y[k] - my) * (y[k] - my);
      syv += (y[k] - my) * (v[k] - mv);
      svv += (v[k] - mv) * (v[k] - mv);
    }
  const double slope     = syv / syy;
  const double r_squared = syv * syv / (syy * svv);
  const double imposed   = prm.inertial_number * std::sqrt(prm.pressure / prm.density) / prm.small_diameter;
  EXPECT_NEAR(slope, imposed, 0.1 * imposed);
  EXPECT_GT(r_squared, 0.98);
}

// Published reference: mu(I) = mu_s + (mu_2 - mu_s)/(I_0/I + 1) and
// phi(I) = phi_max - (phi_max - phi_min) I with the glass-bead literature
// values of thesis Table 2.1 (Jop, Forterre & Pouliquen, Nature 441, 2006:
// mu_s = 0.38, mu_2 = 0.64, I_0 = 0.28, phi_max = 0.595, phi_min = 0.557),
// i.e. mu(0.1) = 0.448 and phi(0.1) = 0.591; DEM simple shear of frictional
// spheres (da Cruz et al. 2005, MiDi 2004, Chialvo et al. 2012) shows the
// same trends. Tolerance: +-0.06 on mu (parameter uncertainties of the fit
// and a 600-sphere box sheared over 4 strain units) and +-0.03 on phi
// (dependence on restitution and stiffness, k_n/(P d) = 5000 here). The
// servo must also hold the target pressure and the imposed I.
TEST_F(dem_simple_shear, FrictionAndSolidFractionMatchPublishedRange)
{
  const auto   s   = test::summary(prm);
  const double mu  = s["steady"]["mu"]["mean"];
  const double phi = s["steady"]["phi"]["mean"];
  const double P   = s["steady"]["P"]["mean"];
  const double I   = s["steady"]["I"]["mean"];
  const double I_ref   = 0.1;
  const double mu_ref  = 0.38 + (0.64 - 0.38) / (0.28 / I_ref + 1);
  const double phi_ref = 0.595 - (0.595 - 0.557) * I_ref;
  EXPECT_NEAR(mu, mu_ref, 0.06);
  EXPECT_NEAR(phi, phi_ref, 0.03);
  EXPECT_NEAR(P, prm.pressure, 0.05 * prm.pressure);
  EXPECT_NEAR(I, 0.1, 0.01);
  EXPECT_LT(double(s["steady"]["mu"]["error"]), 0.03);
}
