#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <granulo/fem/mumps_solver.h>
#include <granulo/fem/timing.h>

#include <Epetra_CrsMatrix.h>
#include <dmumps_c.h>

#include <string>

namespace granulo::fem
{
  using namespace dealii;

  struct MumpsSolver::Instance
  {
    DMUMPS_STRUC_C id{};
    bool           initialised = false;
  };

  namespace
  {
    // MUMPS's 1-based control and information arrays
    int &icntl(DMUMPS_STRUC_C &id, const int i) { return id.icntl[i - 1]; }
    int  infog(const DMUMPS_STRUC_C &id, const int i) { return id.infog[i - 1]; }

    void run(DMUMPS_STRUC_C &id, const int job)
    {
      id.job = job;
      dmumps_c(&id);
    }

    /// f(local row, local column index, value) for every stored entry of
    /// the process's own rows, in storage order (the order MUMPS is given
    /// the indices in at the analysis and the values at each factorisation)
    template <typename F>
    void for_each_own_entry(const Epetra_CrsMatrix &M, const F &f)
    {
      for (int i = 0; i < M.NumMyRows(); ++i)
        {
          int     n       = 0;
          int    *indices = nullptr;
          double *v       = nullptr;
          M.ExtractMyRowView(i, n, v, indices);
          for (int k = 0; k < n; ++k)
            f(i, indices[k], v[k]);
        }
    }
  } // namespace

  MumpsSolver::MumpsSolver(const MPI_Comm communicator)
    : communicator(communicator)
    , mumps(std::make_unique<Instance>())
  {}

  MumpsSolver::~MumpsSolver()
  {
    reset();
  }

  void MumpsSolver::reset()
  {
    if (mumps->initialised)
      run(mumps->id, -2); // free MUMPS's data
    mumps->initialised = false;
    analysed           = false;
  }

  void MumpsSolver::analyse(const TrilinosWrappers::SparseMatrix &A)
  {
    const timing::Scope scope("linear solve/analysis");
    reset();
    auto &id        = mumps->id;
    id              = DMUMPS_STRUC_C{};
    id.comm_fortran = static_cast<MUMPS_INT>(MPI_Comm_c2f(communicator));
    id.par          = 1; // the host works too
    id.sym          = 0; // unsymmetric
    run(id, -1);
    mumps->initialised = true;
    // silent; the settings of Amesos_Mumps (which this replaces) otherwise
    for (const int i : {1, 2, 3})
      icntl(id, i) = -1;
    icntl(id, 4)  = 0;
    icntl(id, 5)  = 0;  // assembled matrix
    icntl(id, 6)  = 7;  // column permutation: automatic
    // ordering: automatic, which picks PORD here (Debian's MUMPS has no
    // METIS or SCOTCH ordering); AMD (0) analyses 5x faster but its factors
    // take 1.35x the flops at 37,128 unknowns (split-bottom example)
    icntl(id, 7)  = 7;
    icntl(id, 8)  = 7;  // scaling: automatic
    icntl(id, 10) = 0;  // no iterative refinement
    icntl(id, 14) = 20; // workspace: +20 % of the estimate
    icntl(id, 18) = 3;  // distributed input: each process its own rows

    const Epetra_CrsMatrix &M = A.trilinos_matrix();
    rows.clear();
    columns.clear();
    for_each_own_entry(M, [&](const int i, const int j, double) {
      rows.push_back(static_cast<int>(M.RowMap().GID64(i) + 1));
      columns.push_back(static_cast<int>(M.ColMap().GID64(j) + 1));
    });
    values.resize(rows.size());
    id.n       = static_cast<MUMPS_INT>(M.NumGlobalRows64());
    id.nnz_loc = static_cast<int64_t>(rows.size());
    id.irn_loc = rows.data();
    id.jcn_loc = columns.data();
    run(id, 1);
    AssertThrow(infog(id, 1) >= 0,
                ExcMessage("MUMPS analysis failed: INFOG(1) = " +
                           std::to_string(infog(id, 1))));

    // the centralised right-hand side: every process's rows in order
    const int n_owned = M.NumMyRows();
    const int n_processes =
      static_cast<int>(Utilities::MPI::n_mpi_processes(communicator));
    counts.assign(n_processes, 0);
    MPI_Allgather(&n_owned, 1, MPI_INT, counts.data(), 1, MPI_INT, communicator);
    offsets.assign(n_processes, 0);
    for (int p = 1; p < n_processes; ++p)
      offsets[p] = offsets[p - 1] + counts[p - 1];
    // the processes' rows follow each other in the order of the processes
    const int me = static_cast<int>(Utilities::MPI::this_mpi_process(communicator));
    AssertThrow(n_owned == 0 || M.RowMap().GID64(0) == offsets[me],
                ExcMessage("MumpsSolver: the rows of the processes are not "
                           "numbered in their order"));
    analysed = true;
  }

  bool MumpsSolver::factorise(const TrilinosWrappers::SparseMatrix &A)
  {
    if (!analysed)
      analyse(A);
    const timing::Scope     scope("linear solve/factorisation");
    const Epetra_CrsMatrix &M     = A.trilinos_matrix();
    std::size_t             count = 0;
    for_each_own_entry(M, [&](int, int, const double v) {
      if (count < values.size())
        values[count] = v;
      ++count;
    });
    AssertThrow(count == values.size(),
                ExcMessage("MumpsSolver: the sparsity pattern changed"));
    auto &id  = mumps->id;
    id.a_loc  = values.data();
    // a workspace estimate too small (INFOG(1) = -8, -9): more, and again
    for (int attempt = 0; attempt < 4; ++attempt)
      {
        run(id, 2);
        if (infog(id, 1) != -8 && infog(id, 1) != -9)
          break;
        icntl(id, 14) *= 2;
      }
    // numerically singular (-10) or any other failure: no factorisation
    return infog(id, 1) >= 0;
  }

  void MumpsSolver::solve(const TrilinosWrappers::MPI::Vector &b,
                          TrilinosWrappers::MPI::Vector       &x)
  {
    const timing::Scope scope("linear solve/solve");
    auto               &id      = mumps->id;
    const bool          host    = Utilities::MPI::this_mpi_process(communicator) == 0;
    const int           n_owned = static_cast<int>(b.locally_owned_size());
    if (host)
      rhs.resize(id.n);
    MPI_Gatherv(b.begin(), n_owned, MPI_DOUBLE, rhs.data(), counts.data(),
                offsets.data(), MPI_DOUBLE, 0, communicator);
    id.rhs  = host ? rhs.data() : nullptr;
    id.nrhs = 1;
    id.lrhs = id.n;
    icntl(id, 20) = 0; // dense right-hand side on the host
    icntl(id, 21) = 0; // solution on the host (in rhs)
    run(id, 3);
    AssertThrow(infog(id, 1) >= 0,
                ExcMessage("MUMPS solve failed: INFOG(1) = " +
                           std::to_string(infog(id, 1))));
    MPI_Scatterv(rhs.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 x.begin(), n_owned, MPI_DOUBLE, 0, communicator);
  }
} // namespace granulo::fem
