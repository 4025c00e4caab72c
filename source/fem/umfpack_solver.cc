#include <deal.II/base/exceptions.h>

#include <granulo/fem/timing.h>
#include <granulo/fem/umfpack_solver.h>

#include <umfpack.h>

#include <algorithm>
#include <numeric>
#include <string>

namespace granulo::fem
{
  using namespace dealii;

  UmfpackSolver::UmfpackSolver()
    : control(UMFPACK_CONTROL)
  {
    umfpack_dl_defaults(control.data());
  }

  UmfpackSolver::~UmfpackSolver()
  {
    reset();
  }

  void UmfpackSolver::free_numeric()
  {
    if (numeric)
      umfpack_dl_free_numeric(&numeric);
    numeric = nullptr;
  }

  void UmfpackSolver::reset()
  {
    free_numeric();
    if (symbolic)
      umfpack_dl_free_symbolic(&symbolic);
    symbolic = nullptr;
    Ap.clear();
    Ai.clear();
    Ax.clear();
    storage_position.clear();
    stored_columns.clear();
  }

  void UmfpackSolver::analyse(const SparseMatrix<double> &A)
  {
    const timing::Scope scope("linear solve/analysis");
    reset();
    AssertThrow(A.m() == A.n(), ExcMessage("UmfpackSolver: A is not square"));
    const std::size_t N   = A.m();
    const std::size_t nnz = A.n_nonzero_elements();
    Ap.assign(N + 1, 0);
    Ai.resize(nnz);
    Ax.resize(nnz);
    storage_position.resize(nnz);
    stored_columns.resize(nnz);
    std::size_t k = 0;
    for (std::size_t row = 0; row < N; ++row)
      {
        const std::size_t begin = k;
        for (auto p = A.begin(row); p != A.end(row); ++p, ++k)
          stored_columns[k] = static_cast<long>(p->column());
        Ap[row + 1] = static_cast<long>(k);
        // each row's entries by ascending column
        std::iota(storage_position.begin() + begin,
                  storage_position.begin() + k, begin);
        std::sort(storage_position.begin() + begin,
                  storage_position.begin() + k,
                  [&](const std::size_t a, const std::size_t b) {
                    return stored_columns[a] < stored_columns[b];
                  });
      }
    AssertThrow(k == nnz, ExcMessage("UmfpackSolver: entry count"));
    for (std::size_t j = 0; j < nnz; ++j)
      Ai[j] = stored_columns[storage_position[j]];
    // the symbolic analysis sees the values of this first matrix, as
    // SparseDirectUMFPACK's does
    std::size_t s = 0;
    for (std::size_t row = 0; row < N; ++row)
      for (auto p = A.begin(row); p != A.end(row); ++p, ++s)
        Ax[s] = p->value(); // storage order first
    std::vector<double> sorted(nnz);
    for (std::size_t j = 0; j < nnz; ++j)
      sorted[j] = Ax[storage_position[j]];
    Ax.swap(sorted);
    const long n      = static_cast<long>(N);
    const int  status = umfpack_dl_symbolic(n, n, Ap.data(), Ai.data(),
                                            Ax.data(), &symbolic,
                                            control.data(), nullptr);
    if (status != UMFPACK_OK)
      {
        symbolic = nullptr;
        reset();
      }
  }

  bool UmfpackSolver::factorise(const SparseMatrix<double> &A)
  {
    if (!symbolic)
      {
        analyse(A);
        if (!symbolic)
          return false;
      }
    const timing::Scope scope("linear solve/factorisation");
    const std::size_t   N   = A.m();
    const std::size_t   nnz = stored_columns.size();
    AssertThrow(N + 1 == Ap.size() && A.n_nonzero_elements() == nnz,
                ExcMessage("UmfpackSolver: the sparsity pattern changed"));
    // the values in storage order, the columns checked against the analysis
    std::vector<double> &stored = values_in_storage_order;
    stored.resize(nnz);
    std::size_t k = 0;
    for (std::size_t row = 0; row < N; ++row)
      for (auto p = A.begin(row); p != A.end(row); ++p, ++k)
        {
          AssertThrow(static_cast<long>(p->column()) == stored_columns[k],
                      ExcMessage("UmfpackSolver: the sparsity pattern changed"));
          stored[k] = p->value();
        }
    for (std::size_t j = 0; j < nnz; ++j)
      Ax[j] = stored[storage_position[j]];
    free_numeric();
    const int status = umfpack_dl_numeric(Ap.data(), Ai.data(), Ax.data(),
                                          symbolic, &numeric, control.data(),
                                          nullptr);
    if (status != UMFPACK_OK) // also UMFPACK_WARNING_singular_matrix
      {
        free_numeric();
        return false;
      }
    return true;
  }

  void UmfpackSolver::solve(const Vector<double> &b, Vector<double> &x) const
  {
    const timing::Scope scope("linear solve/solve");
    AssertThrow(numeric, ExcMessage("UmfpackSolver: no factorisation"));
    x.reinit(b.size(), /*omit_zeroing_entries=*/true);
    const int status =
      umfpack_dl_solve(UMFPACK_At, Ap.data(), Ai.data(), Ax.data(), x.begin(),
                       b.begin(), numeric, control.data(), nullptr);
    AssertThrow(status == UMFPACK_OK,
                ExcMessage("umfpack_dl_solve failed: status " +
                           std::to_string(status)));
  }
} // namespace granulo::fem
