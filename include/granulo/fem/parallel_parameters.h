#ifndef GRANULO_FEM_PARALLEL_PARAMETERS_H
#define GRANULO_FEM_PARALLEL_PARAMETERS_H

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::fem
{
  /// Subsection "Parallel": the distributed solver of Dimension = 2 (a
  /// p4est mesh, Trilinos matrices and vectors), used when granulo-fem runs
  /// on more than one MPI process (mpirun -np N granulo solve ...) or when
  /// asked for on one. Declared and parsed in distributed_problem.cc.
  struct ParallelParameters
  {
    /// Distributed mesh: with more than one MPI process (auto), or always.
    bool always_distributed = false;
    enum class LinearSolver
    {
      direct,
      gmres
    };
    LinearSolver linear_solver = LinearSolver::direct;
    /// "mumps" (MumpsSolver) or an Amesos solver: "Amesos_Mumps",
    /// "Amesos_Klu"
    std::string  direct_package = "mumps";
    enum class Preconditioner
    {
      amg,
      ilu
    };
    Preconditioner preconditioner      = Preconditioner::amg;
    double         linear_tolerance    = 1e-10;
    unsigned int   max_linear_iterations = 1000;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };
} // namespace granulo::fem

#endif
