#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/banded_lu.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using granulo::fem::BandedLU;

namespace
{
  // A non-symmetric matrix with lower bandwidth 3 and upper bandwidth 5
  // whose even rows are scaled up to 1e100 and odd rows down to 1e-100
  // along the matrix, as the interleaved momentum (~1/g) and fluidity (~g)
  // rows of a creeping tail are. (That the row scaling is needed in the
  // solver shows in HardCases wide-gap and, which fail without it.)
  struct BandedProblem
  {
    dealii::SparsityPattern      pattern;
    dealii::SparseMatrix<double> A;
    dealii::Vector<double>       x, b;

    explicit BandedProblem(const unsigned int n)
    {
      dealii::DynamicSparsityPattern dsp(n);
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = (i >= 3 ? i - 3 : 0); j <= std::min(n - 1, i + 5); ++j)
          dsp.add(i, j);
      pattern.copy_from(dsp);
      A.reinit(pattern);
      std::mt19937                           random(7);
      std::uniform_real_distribution<double> uniform(-1., 1.);
      for (unsigned int i = 0; i < n; ++i)
        {
          const double scale =
            std::pow(10., (i % 2 == 0 ? 100. : -100.) * i / (n - 1));
          for (auto entry = A.begin(i); entry != A.end(i); ++entry)
            entry->value() =
              scale * (uniform(random) + (entry->column() == i ? 4. : 0.));
        }
      x.reinit(n);
      for (unsigned int i = 0; i < n; ++i)
        x[i] = std::exp(-0.1 * i) * (1. + 0.5 * uniform(random));
      b.reinit(n);
      A.vmult(b, x);
    }
  };
} // namespace

TEST(BandedLU, SolvesBadlyScaledBandedSystems)
{
  const BandedProblem p(200);
  BandedLU            lu;
  ASSERT_TRUE(lu.factorize(p.A));
  dealii::Vector<double> x(p.b.size());
  lu.solve(x, p.b);
  for (unsigned int i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i] / p.x[i], 1., 1e-10) << "row " << i;

  // the same answer as UMFPACK
  dealii::SparseDirectUMFPACK umfpack;
  umfpack.initialize(p.A);
  dealii::Vector<double> y(p.b.size());
  umfpack.vmult(y, p.b);
  for (unsigned int i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i] / y[i], 1., 1e-10) << "row " << i;
}

TEST(BandedLU, ReportsASingularMatrix)
{
  BandedProblem p(30);
  for (auto entry = p.A.begin(10); entry != p.A.end(10); ++entry)
    entry->value() = 0.;
  BandedLU lu;
  EXPECT_FALSE(lu.factorize(p.A));
}
