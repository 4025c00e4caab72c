#ifndef GRANULO_FEM_UMFPACK_SOLVER_H
#define GRANULO_FEM_UMFPACK_SOLVER_H

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace granulo::fem
{
  /// UMFPACK (SuiteSparse) on a deal.II SparseMatrix, called directly
  /// rather than through deal.II's SparseDirectUMFPACK, which redoes the
  /// symbolic analysis (ordering, symbolic factorisation) at every
  /// factorisation and sorts the matrix's entries each time. Here the
  /// analysis is done once per sparsity pattern, with the values of the
  /// first matrix factorised on it (as SparseDirectUMFPACK gives them),
  /// and each factorise() only copies the values (in the sorted order
  /// found then) and factorises numerically. Same calls, arguments and
  /// controls as SparseDirectUMFPACK otherwise (umfpack_dl_*, defaults,
  /// A's rows passed as the columns of A^T and solved with UMFPACK_At).
  class UmfpackSolver
  {
  public:
    UmfpackSolver();
    ~UmfpackSolver();
    UmfpackSolver(const UmfpackSolver &)            = delete;
    UmfpackSolver &operator=(const UmfpackSolver &) = delete;

    /// Forget the analysis (the matrix's sparsity pattern changed).
    void reset();
    /// Numeric factorisation of @p A; the analysis first if there is none
    /// (or reset() was called). False if A is (numerically) singular.
    bool factorise(const dealii::SparseMatrix<double> &A);
    /// x = A^-1 b with the last factorisation.
    void solve(const dealii::Vector<double> &b, dealii::Vector<double> &x) const;

  private:
    void analyse(const dealii::SparseMatrix<double> &A);
    void free_numeric();

    void *symbolic = nullptr;
    void *numeric  = nullptr;
    std::vector<double> control;
    /// A's rows as compressed columns, each row's columns ascending
    std::vector<long> Ap, Ai;
    std::vector<double> Ax;
    /// storage_position[k]: where the k-th sorted entry is stored in A
    /// (the diagonal comes first in a deal.II row)
    std::vector<std::size_t> storage_position;
    /// the column of every stored entry in storage order (the check that
    /// the sparsity pattern is the analysed one)
    std::vector<long> stored_columns;
    std::vector<double> values_in_storage_order;
  };
} // namespace granulo::fem

#endif
