// The Parallel parameters of the distributed 2D solver
// (distributed_problem.cc), in a file of their own so that the parameter
// readers (and their fuzz harnesses) do not need Trilinos.

#include <deal.II/base/parameter_handler.h>

#include <granulo/fem/parallel_parameters.h>

namespace granulo::fem
{
  using namespace dealii;

  void ParallelParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Parallel");
    prm.declare_entry(
      "Distributed mesh", "auto", Patterns::Selection("auto|always"),
      "Dimension = 2: auto solves on a distributed mesh (p4est, Trilinos) "
      "when granulo runs on more than one MPI process (mpirun -np N granulo "
      "solve ...) and with the serial solver (UMFPACK) otherwise; always "
      "uses the distributed solver on one process too. Dimension = 1 is "
      "serial.");
    prm.declare_entry(
      "Linear solver", "direct", Patterns::Selection("direct|gmres"),
      "Distributed mesh: linear solver of every Newton step. direct: "
      "Amesos (Direct solver package); gmres: restarted GMRES with the "
      "Preconditioner, to Linear tolerance (an inexact Newton step). See "
      "the README for their comparison.");
    prm.declare_entry(
      "Direct solver package", "mumps",
      Patterns::Selection("mumps|amesos mumps|klu"),
      "Linear solver = direct: mumps (MUMPS, parallel multifrontal LU, "
      "called directly: its analysis is done once per mesh), amesos mumps "
      "(the same through Trilinos's Amesos_Mumps, which analyses the matrix "
      "again and copies it at every factorisation, and below 10,000 "
      "unknowns factorises on one process: for comparisons) or klu "
      "(Amesos_Klu, serial LU of the gathered matrix).");
    prm.declare_entry("Preconditioner", "amg", Patterns::Selection("amg|ilu"),
                      "Linear solver = gmres: amg (Trilinos ML, one V-cycle, "
                      "non-elliptic settings, a constant mode per "
                      "component) or ilu (Ifpack ILU(1) on each process's "
                      "block).");
    prm.declare_entry("Linear tolerance", "1e-10", Patterns::Double(0., 1.),
                      "Linear solver = gmres: residual reduction of each "
                      "linear solve, relative to the right-hand side [-], "
                      "0 to 1.");
    prm.declare_entry("Maximum linear iterations", "1000",
                      Patterns::Integer(1),
                      "Linear solver = gmres: GMRES iterations per linear "
                      "solve.");
    prm.leave_subsection();
  }

  void ParallelParameters::parse_parameters(ParameterHandler &prm,
                                            const std::string & /*filename*/)
  {
    prm.enter_subsection("Parallel");
    always_distributed = prm.get("Distributed mesh") == "always";
    linear_solver = prm.get("Linear solver") == "gmres" ? LinearSolver::gmres :
                                                          LinearSolver::direct;
    const std::string package = prm.get("Direct solver package");
    direct_package            = package == "klu"          ? "Amesos_Klu" :
                                package == "amesos mumps" ? "Amesos_Mumps" :
                                                            "mumps";
    preconditioner = prm.get("Preconditioner") == "ilu" ? Preconditioner::ilu :
                                                          Preconditioner::amg;
    linear_tolerance      = prm.get_double("Linear tolerance");
    max_linear_iterations = prm.get_integer("Maximum linear iterations");
    prm.leave_subsection();
  }

} // namespace granulo::fem
