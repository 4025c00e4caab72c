#ifndef GRANULO_FEM_STEADY_SOLVER_H
#define GRANULO_FEM_STEADY_SOLVER_H

#include <deal.II/base/point.h>

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/physics.h>
#include <granulo/fem/problem_parameters.h>
#include <granulo/fem/solve_report.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace granulo::fem
{
  template <int dim>
  class Scene;
  template <int dim>
  class DiscreteProblem;
  class NonlinearProblem;

  /// Steady solver for omega (or v_x) and, in the non-local model, the
  /// logarithm of the fluidity h = ln g: the entry point of `granulo
  /// solve` and of every forward model (fit, compare).
  ///
  /// It puts together the pieces of the continuum layer: the scene
  /// (Geometry/Type: mesh, walls, wall speeds), the physics (weak forms,
  /// r-weight, pressure), the discrete problem (dofs, constraints, linear
  /// solver) and the nonlinear strategies (stress-level shooting in 1D,
  /// Newton with line search, continuation with the fluidity predictor,
  /// Picard), and gives the post-processing (wall loads, profiles, VTU).
  template <int dim>
  class SteadySolver
  {
  public:
    explicit SteadySolver(const ProblemParameters &parameters);
    ~SteadySolver();
    SteadySolver(const SteadySolver &) = delete;
    SteadySolver &operator=(const SteadySolver &) = delete;

    /// Mesh, dofs, constraints and initial guess.
    void setup();
    /// Nonlinear solve with the configured method (and, with Mesh
    /// refinement/Type = adaptive, on the sequence of refined meshes);
    /// returns its report.
    SolveReport solve();

    /// Where resolve() starts.
    enum class Start
    {
      /// setup()'s initial guess and solve()'s strategy: the same solution
      /// as a new solver with these parameters.
      configured,
      /// Warm start: Newton from the current solution (at least one step,
      /// so that a tiny parameter change still moves it), then the
      /// configured start if that does not converge.
      current_solution
    };

    /// Solve again with another rheology (a forward model's next
    /// evaluation: A, nu, mu_s, b, mu_2, I_0), reusing the mesh, dofs,
    /// constraints and sparsity of setup(). The model (local or non-local),
    /// law, grain diameter and density must stay the same.
    /// @p warm_iterations: Newton budget of the warm start.
    SolveReport resolve(const Rheology &rheology,
                        Start           start,
                        unsigned int    warm_iterations = 8);

    /// Residual (with constraints of the Newton update applied) and,
    /// if @p jacobian is true, the exact Jacobian, at the current solution.
    void assemble(bool jacobian);

    /// The residual R(u) without constraints, for finite-difference tests
    /// and reaction (torque) computation.
    dealii::Vector<double> unconstrained_residual() const;
    /// The exact Jacobian without constraints (finite-difference tests).
    void unconstrained_jacobian(dealii::SparseMatrix<double> &J) const;

    /// Torque per unit height exerted by each wall on the material
    /// (axisymmetric: 2 pi sum of wall reactions, N m / m in 1D, N m in 2D),
    /// or wall shear stress (cartesian 1D, Pa); keyed by wall name.
    std::map<std::string, double> wall_loads() const;

    /// Derived fields at a point.
    PointValues point_values(const dealii::Point<dim> &p) const;
    /// At many points (on a distributed mesh much cheaper than one call per
    /// point): empty where a point lies outside the mesh.
    std::vector<std::optional<PointValues>>
    point_values(const std::vector<dealii::Point<dim>> &points) const;

    /// 1D: values at degree+1 equally spaced points in every cell, ordered
    /// along the coordinate. 2D: along the top surface.
    std::vector<PointValues> profile() const;

    /// Names of the walls with their boundary ids.
    std::vector<std::pair<std::string, unsigned int>> walls() const;

    void write_vtu(const std::string &directory) const;

    unsigned int n_dofs() const;
    /// Active cells of the whole mesh (all processes).
    unsigned int n_cells() const;
    /// Whether the mesh is distributed (p4est, Trilinos; Parallel section).
    bool distributed() const { return distributed_problem != nullptr; }
    bool         nonlocal() const
    {
      return params.rheology.model == Rheology::Model::nonlocal;
    }

    dealii::Vector<double>  &solution_vector();
    const ProblemParameters &parameters() const { return params; }

  private:
    /// The configured strategy from the initial guess on the current mesh,
    /// to @p tolerance (the solver's Tolerance if negative).
    SolveReport solve_on_current_mesh(double tolerance = -1.);
    /// Adaptive refinement (2D): solve, refine, carry over, Newton again.
    SolveReport solve_adaptively();

    /// The parameters; the continuation moves A, the regularisation and
    /// the wall-speed factor during solve() and restores them.
    ProblemParameters                     params;
    std::unique_ptr<Scene<dim>>           scene;
    std::unique_ptr<Physics<dim>>         physics;
    /// The serial problem, or (2D, Parallel/Distributed mesh) the
    /// distributed one; exactly one of them is set.
    std::unique_ptr<DiscreteProblem<dim>> problem;
    std::unique_ptr<NonlinearProblem>     distributed_problem;
    /// The one that is set.
    NonlinearProblem &nonlinear_problem();
    void              reset_linear_solves();
  };
} // namespace granulo::fem

#endif
