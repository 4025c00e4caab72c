#ifndef GRANULO_FEM_MUMPS_SOLVER_H
#define GRANULO_FEM_MUMPS_SOLVER_H

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <mpi.h>

#include <memory>
#include <vector>

namespace granulo::fem
{
  /// MUMPS (the parallel sparse direct solver, Debian's libmumps) on a
  /// Trilinos matrix distributed by rows, called directly rather than
  /// through Amesos: Amesos_Mumps redoes the analysis (ordering, symbolic
  /// factorisation) at every factorisation and copies the whole matrix into
  /// a new Epetra matrix four times per solve; it also factorises on one
  /// process below 10,000 rows. Here the analysis is done once per
  /// sparsity pattern (analyse()), and each factorise() hands the values
  /// of the process's own rows to MUMPS as they are (distributed assembled
  /// input, ICNTL(18) = 3). All members are collective.
  class MumpsSolver
  {
  public:
    explicit MumpsSolver(MPI_Comm communicator);
    ~MumpsSolver();
    MumpsSolver(const MumpsSolver &)            = delete;
    MumpsSolver &operator=(const MumpsSolver &) = delete;

    /// Forget the analysis (the matrix's sparsity pattern changed).
    void reset();
    /// Numeric factorisation of @p A; the analysis first if there is none
    /// (or reset() was called). False if A is numerically singular.
    bool factorise(const dealii::TrilinosWrappers::SparseMatrix &A);
    /// x = A^-1 b with the last factorisation.
    void solve(const dealii::TrilinosWrappers::MPI::Vector &b,
               dealii::TrilinosWrappers::MPI::Vector       &x);

  private:
    struct Instance;
    void analyse(const dealii::TrilinosWrappers::SparseMatrix &A);

    MPI_Comm                  communicator;
    std::unique_ptr<Instance> mumps;
    bool                      analysed = false;
    std::vector<int>          rows, columns; // 1-based global indices
    std::vector<double>       values;
    /// owned rows of every process (for the centralised right-hand side)
    std::vector<int> counts, offsets;
    std::vector<double> rhs; // all rows, on process 0
  };
} // namespace granulo::fem

#endif
