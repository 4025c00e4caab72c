#ifndef GRANULO_FEM_MESH_REFINEMENT_H
#define GRANULO_FEM_MESH_REFINEMENT_H

#include <string>

namespace dealii
{
  class ParameterHandler;
  template <typename number>
  class Vector;
} // namespace dealii

namespace granulo::fem
{
  template <int dim>
  class DiscreteProblem;
  template <int dim>
  class DistributedProblem;

  /// Subsection "Mesh refinement": the mesh of Discretization as it is
  /// (fixed), or adaptive refinement from it (2D): after each converged
  /// solve, the cells with the largest error indicator are refined, those
  /// with the smallest coarsened, the solution is carried over to the new
  /// mesh and Newton starts from it.
  struct MeshRefinementParameters
  {
    enum class Type
    {
      fixed,
      adaptive
    };
    Type         type                = Type::fixed;
    unsigned int cycles              = 4;
    double       refinement_fraction = 0.3;
    double       coarsening_fraction = 0.02;
    unsigned int max_cells           = 20000;
    double       fluidity_weight     = 1.;
    /// Tolerance of every mesh but the last (0: the solver's Tolerance).
    double       intermediate_tolerance = 1e-2;

    bool adaptive() const { return type == Type::adaptive; }

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };

  namespace mesh_refinement
  {
    /// Error indicator of every active cell: Kelly's estimate (the jump of
    /// the normal derivative across the faces) of omega, relative to the
    /// wall-speed scale, and of h = ln g (already relative), combined as
    ///   eta_K^2 = (eta_omega,K / Omega_scale)^2 + (w eta_h,K)^2,
    /// w = Fluidity weight. The first finds the shear bands, the second the
    /// fluidity boundary layers and the edges of the creeping zones.
    template <int dim>
    dealii::Vector<float>
    error_indicator(const DiscreteProblem<dim>     &problem,
                    const MeshRefinementParameters &parameters);

    /// Mark by the indicator (fixed fractions of the cells, within the cell
    /// budget), refine, and carry the solution over to the new mesh.
    /// Returns false if no cell was marked (nothing changed).
    template <int dim>
    bool refine(DiscreteProblem<dim>           &problem,
                const MeshRefinementParameters &parameters);

    /// The same on a distributed mesh (the indicator of the locally owned
    /// cells, the fractions and the budget taken over all processes).
    template <int dim>
    bool refine(DistributedProblem<dim>        &problem,
                const MeshRefinementParameters &parameters);
  } // namespace mesh_refinement
} // namespace granulo::fem

#endif
