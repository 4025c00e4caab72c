#include <granulo/fem/banded_lu.h>

#include <algorithm>
#include <cmath>

extern "C"
{
  void dgbtrf_(const int *m, const int *n, const int *kl, const int *ku,
               double *ab, const int *ldab, int *ipiv, int *info);
  void dgbtrs_(const char *trans, const int *n, const int *kl, const int *ku,
               const int *nrhs, const double *ab, const int *ldab,
               const int *ipiv, double *b, const int *ldb, int *info);
}

namespace granulo::fem
{
  bool BandedLU::factorize(const dealii::SparseMatrix<double> &A)
  {
    n     = static_cast<int>(A.m());
    lower = 0;
    upper = 0;
    for (int i = 0; i < n; ++i)
      for (auto entry = A.begin(i); entry != A.end(i); ++entry)
        {
          const int j = static_cast<int>(entry->column());
          lower       = std::max(lower, i - j);
          upper       = std::max(upper, j - i);
        }
    // LAPACK band storage with room for the fill of partial pivoting:
    // A(i, j) at row lower + upper + i - j of column j.
    leading = 2 * lower + upper + 1;
    band.assign(static_cast<std::size_t>(leading) * n, 0.);
    pivots.resize(n);
    // Each row scaled by its largest entry (as UMFPACK does): the rows of
    // the momentum equation scale with 1/g, which can span hundreds of
    // decades along a creeping tail, and unscaled partial pivoting loses
    // the small rows.
    row_scale.assign(n, 1.);
    for (int i = 0; i < n; ++i)
      {
        double largest = 0;
        for (auto entry = A.begin(i); entry != A.end(i); ++entry)
          largest = std::max(largest, std::abs(entry->value()));
        if (largest > 0)
          row_scale[i] = 1. / largest;
        for (auto entry = A.begin(i); entry != A.end(i); ++entry)
          {
            const int j = static_cast<int>(entry->column());
            band[static_cast<std::size_t>(j) * leading + lower + upper + i -
                 j] = row_scale[i] * entry->value();
          }
      }
    int info = 0;
    dgbtrf_(&n, &n, &lower, &upper, band.data(), &leading, pivots.data(),
            &info);
    return info == 0;
  }

  void BandedLU::solve(dealii::Vector<double>       &x,
                       const dealii::Vector<double> &b) const
  {
    x = b;
    for (int i = 0; i < n; ++i)
      x[i] *= row_scale[i];
    const int one = 1;
    int       info = 0;
    dgbtrs_("N", &n, &lower, &upper, &one, band.data(), &leading,
            pivots.data(), x.data(), &n, &info);
  }
} // namespace granulo::fem
