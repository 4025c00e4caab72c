// Rheology functions against their definitions (DESIGN section 2) and
// their derivatives against central finite differences.

#include <granulo/fem/rheology.h>

#include <gtest/gtest.h>

#include <cmath>

using granulo::fem::Rheology;

namespace
{
  Rheology glass_beads(Rheology::Law law)
  {
    Rheology r;
    r.law = law;
    return r;
  }

  template <typename F>
  double central_difference(F f, double x, double h = 1e-7)
  {
    return (f(x + h) - f(x - h)) / (2 * h);
  }
} // namespace

TEST(Rheology, InverseOfJopLawRecoversI)
{
  const Rheology r = glass_beads(Rheology::Law::jop);
  for (const double I : {1e-6, 1e-3, 0.05, 0.3, 2.0})
    EXPECT_NEAR(r.inertial_number(r.mu_of_I(I)).value / I, 1., 1e-9);
  // published closed form I(mu) = I_0 (mu - mu_s)/(mu_2 - mu)
  EXPECT_NEAR(r.inertial_number(0.5).value,
              0.279 * (0.5 - 0.3819) / (0.6435 - 0.5), 1e-14);
}

TEST(Rheology, InverseOfLinearLawRecoversI)
{
  const Rheology r = glass_beads(Rheology::Law::linear);
  for (const double I : {1e-6, 1e-3, 0.05, 0.3, 2.0})
    EXPECT_NEAR(r.inertial_number(r.mu_of_I(I)).value / I, 1., 1e-9);
  EXPECT_NEAR(r.mu_of_I(0.1), 0.3819 + 0.09377, 1e-15);
}

TEST(Rheology, LocalFluidityVanishesBelowYieldAndIsContinuousAcrossIt)
{
  for (const auto law : {Rheology::Law::jop, Rheology::Law::linear})
    {
      const Rheology r = glass_beads(law);
      EXPECT_EQ(r.local_fluidity(0.2, 1e4).value, 0.);
      EXPECT_EQ(r.local_fluidity(r.mu_s, 1e4).value, 0.);
      EXPECT_LT(r.local_fluidity(r.mu_s + 1e-12, 1e4).value, 1e-8);
      // g_loc = sqrt(P/(rho d^2)) I / mu
      const double mu = 0.45, P = 1e4;
      EXPECT_NEAR(r.local_fluidity(mu, P).value,
                  std::sqrt(P / 2450.) / 2e-3 *
                    r.inertial_number(mu).value / mu,
                  1e-10);
    }
}

TEST(Rheology, DerivativesMatchFiniteDifferences)
{
  for (const auto law : {Rheology::Law::jop, Rheology::Law::linear})
    {
      const Rheology r = glass_beads(law);
      for (const double mu : {0.1, 0.35, 0.40, 0.5, 0.6})
        {
          const auto gl = r.local_fluidity(mu, 1e4);
          EXPECT_NEAR(gl.derivative,
                      central_difference(
                        [&](double m) { return r.local_fluidity(m, 1e4).value; },
                        mu),
                      1e-5 * (std::abs(gl.derivative) + 1));
          const auto k = r.inverse_xi_squared(mu);
          EXPECT_NEAR(k.derivative,
                      central_difference(
                        [&](double m) { return r.inverse_xi_squared(m).value; },
                        mu),
                      1e-5 * (std::abs(k.derivative) + 1));
        }
      for (const double gd : {1e-3, 1., 50.})
        {
          const auto eta = r.local_viscosity(gd, 1e4);
          EXPECT_NEAR(eta.derivative,
                      central_difference(
                        [&](double x) { return r.local_viscosity(x, 1e4).value; },
                        gd, 1e-6 * gd),
                      1e-5 * std::abs(eta.derivative));
        }
    }
}

TEST(Rheology, InverseXiSquaredIsRegularAtYield)
{
  const Rheology r = glass_beads(Rheology::Law::linear);
  const double   Ad = 0.48 * 2e-3;
  // 1/xi^2 = |mu - mu_s| / (A d)^2 for nu = 1/2, finite and ~0 at mu_s
  EXPECT_NEAR(r.inverse_xi_squared(0.5).value, (0.5 - 0.3819) / (Ad * Ad),
              1e-9 * (0.5 - 0.3819) / (Ad * Ad));
  EXPECT_NEAR(r.inverse_xi_squared(0.2).value, (0.3819 - 0.2) / (Ad * Ad),
              1e-9 * (0.3819 - 0.2) / (Ad * Ad));
  EXPECT_LT(r.inverse_xi_squared(r.mu_s).value, 1e-8 / (Ad * Ad));
  EXPECT_TRUE(std::isfinite(r.inverse_xi_squared(r.mu_s).derivative));
}

TEST(Rheology, JopCapKeepsIFiniteBeyondMu2)
{
  const Rheology r = glass_beads(Rheology::Law::jop);
  EXPECT_TRUE(std::isfinite(r.inertial_number(r.mu_2).value));
  EXPECT_TRUE(std::isfinite(r.inertial_number(r.mu_2 + 0.1).value));
  EXPECT_GT(r.inertial_number(r.mu_2 + 0.1).value,
            r.inertial_number(r.mu_2).value);
}

TEST(Rheology, LocalViscosityGivesMuOfIWellAboveRegularisation)
{
  const Rheology r  = glass_beads(Rheology::Law::linear);
  const double   P  = 1e4;
  const double   gd = 10.; // I ~ 1e-2 >> I_reg
  const double   I  = gd * 2e-3 / std::sqrt(P / 2450.);
  EXPECT_NEAR(r.local_viscosity(gd, P).value * gd / P, r.mu_of_I(I), 1e-9);
}
