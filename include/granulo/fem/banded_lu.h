#ifndef GRANULO_FEM_BANDED_LU_H
#define GRANULO_FEM_BANDED_LU_H

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace granulo::fem
{
  /// LU factorisation with partial pivoting of a banded sparse matrix
  /// (LAPACK dgbtrf / dgbtrs). The 1D finite-element systems have a
  /// bandwidth of about two cells' unknowns (~10 for two fields at degree
  /// 4), where this costs O(n bandwidth^2) and avoids the fill-reducing
  /// ordering and symbolic analysis a general sparse LU redoes each time.
  class BandedLU
  {
  public:
    /// Factorise @p A; false if it is singular.
    bool factorize(const dealii::SparseMatrix<double> &A);

    /// x = A^-1 b with the last factorisation.
    void solve(dealii::Vector<double> &x, const dealii::Vector<double> &b) const;

  private:
    int                 n = 0, lower = 0, upper = 0, leading = 1;
    std::vector<double> band, row_scale;
    std::vector<int>    pivots;
  };
} // namespace granulo::fem

#endif
