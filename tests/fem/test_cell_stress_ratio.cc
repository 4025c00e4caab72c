// The stress ratio of a cell's fluidity source (cell_stress_ratio.h): the
// pointwise mu where ln g varies little across the cell, the cell mean of mu
// where it varies by many e-folds, and a blend in between whose departure
// from the pointwise mu falls as the fourth power of the variation.

#include <granulo/fem/cell_stress_ratio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using granulo::fem::CellStressRatio;

namespace
{
  /// A 1D cell of 5 equal-weight points, ln g falling linearly by @p drop
  /// e-folds and a linear omega: mu(q) = mu_0 exp(drop x_q), the pointwise
  /// stress ratio of a creeping cell (grad omega constant, g = exp(h)).
  struct CreepingCell
  {
    explicit CreepingCell(const double drop)
    {
      for (unsigned int q = 0; q < 5; ++q)
        {
          const double x = (q + 0.5) / 5. - 0.5;
          h.push_back(-drop * x);
          mu.push_back(0.1 * std::exp(drop * x));
          JxW.push_back(0.2);
        }
    }
    std::vector<double> h, mu, JxW;
    double              mean() const
    {
      double m = 0;
      for (const double v : mu)
        m += v / 5.;
      return m;
    }
  };
} // namespace

TEST(CellStressRatio, ZeroWidthIsThePointwiseStressRatio)
{
  const CreepingCell cell(6.);
  CellStressRatio    mu_c(0.);
  mu_c.reinit(cell.mu, cell.h, cell.JxW, nullptr, nullptr);
  for (unsigned int q = 0; q < 5; ++q)
    EXPECT_EQ(mu_c.value(q), cell.mu[q]);
}

TEST(CellStressRatio, UnderResolvedCellSeesItsMeanStressRatio)
{
  // 8 e-folds across the cell, width 1: c = 1 / (1 + (V / V_0)^2) with
  // V = 5.1 (variance of the five h), V_0 = 1/12: c = 2.7e-4
  const CreepingCell cell(8.);
  CellStressRatio    mu_c(1.);
  mu_c.reinit(cell.mu, cell.h, cell.JxW, nullptr, nullptr);
  const double mean = cell.mean();
  // the pointwise mu spans a factor e^6.4 = 600 across the cell ...
  EXPECT_GT(cell.mu[4] / cell.mu[0], 500.);
  // ... the source sees the mean within 0.2 % of the spread
  for (unsigned int q = 0; q < 5; ++q)
    EXPECT_NEAR(mu_c.value(q), mean, 2e-3 * (cell.mu[4] - cell.mu[0]));
}

TEST(CellStressRatio, ResolvedCellDepartsAsTheFourthPowerOfTheVariation)
{
  // halving the drop of ln g across the cell (halving the cell) divides
  // (mu_c - mu) / (mean - mu) = 1 - c ~ (V / V_0)^2 by 16
  double previous = 0.;
  for (const double drop : {0.4, 0.2, 0.1})
    {
      const CreepingCell cell(drop);
      CellStressRatio    mu_c(1.);
      mu_c.reinit(cell.mu, cell.h, cell.JxW, nullptr, nullptr);
      const double weight =
        (mu_c.value(0) - cell.mu[0]) / (cell.mean() - cell.mu[0]);
      EXPECT_GT(weight, 0.);
      EXPECT_LT(weight, 0.1);
      if (previous > 0.)
        {
          EXPECT_NEAR(previous / weight, 16., 0.5);
        }
      previous = weight;
    }
}
