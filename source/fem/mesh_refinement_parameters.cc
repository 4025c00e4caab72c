// The Mesh refinement parameters of mesh_refinement.cc, in a file of their
// own so that the parameter readers (and their fuzz harnesses) do not need
// the estimator.

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/parameter_io.h>
#include <granulo/fem/mesh_refinement.h>

namespace granulo::fem
{
  using namespace dealii;

  void MeshRefinementParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh refinement");
    prm.declare_entry(
      "Type", "fixed", Patterns::Selection("fixed|adaptive"),
      "fixed: solve on the mesh of the Discretization section. adaptive "
      "(Dimension = 2): solve there, then repeat Refinement cycles times: "
      "refine the cells of largest error indicator (Kelly's estimate of "
      "omega relative to the wall speed and of ln g), carry the solution "
      "over to the new mesh and converge Newton again from it. The mesh of "
      "the Discretization section is then the coarse starting mesh.");
    prm.declare_entry("Refinement cycles", "4", Patterns::Integer(0, 30),
                      "adaptive: number of refine-and-solve cycles after the "
                      "solve on the starting mesh, 0 to 30 (fewer if the "
                      "cell budget stops the refinement).");
    prm.declare_entry("Refinement fraction", "0.3", Patterns::Double(0., 1.),
                      "adaptive: fraction of the active cells, those of "
                      "largest indicator, refined in each cycle, 0 to 1.");
    prm.declare_entry("Coarsening fraction", "0.02", Patterns::Double(0., 1.),
                      "adaptive: fraction of the active cells, those of "
                      "smallest indicator, coarsened in each cycle (never "
                      "below the starting mesh), 0 to 1; with the "
                      "refinement fraction at most 1.");
    prm.declare_entry("Maximum number of cells", "20000", Patterns::Integer(1),
                      "adaptive: cell budget; the fractions are reduced so "
                      "that a cycle does not take the mesh above it (mesh "
                      "smoothing can exceed it by a few cells) [cells].");
    prm.declare_entry("Fluidity weight", "1", Patterns::Double(0.),
                      "adaptive: weight w of the ln g indicator against the "
                      "omega indicator (omega relative to the wall-speed "
                      "scale) in eta^2 = eta_omega^2 + w^2 eta_lng^2, >= 0 "
                      "[-]; 0 refines on omega alone.");
    prm.declare_entry("Intermediate tolerance", "1e-2", Patterns::Double(0., 1.),
                      "adaptive: Newton tolerance (the measure of Nonlinear "
                      "solver/Tolerance) of every mesh but the last, 0 to 1 "
                      "[-]; their solutions only choose the cells to refine "
                      "and start the next mesh, so converging them to round-"
                      "off costs iterations that change nothing (split-"
                      "bottom example at 1e-2: same meshes, torques to 15 "
                      "digits, 17 Newton iterations against 24 at 0; at "
                      "5e-2, which prm/split-bottom.prm sets, 15: a cell "
                      "whose indicator ties with the marking threshold can "
                      "change sides, torques to 2e-6). 0: the solver's "
                      "Tolerance on every mesh.");
    prm.leave_subsection();
  }

  void MeshRefinementParameters::parse_parameters(ParameterHandler  &prm,
                                                  const std::string &filename)
  {
    prm.enter_subsection("Mesh refinement");
    type = prm.get("Type") == "adaptive" ? Type::adaptive : Type::fixed;
    cycles              = prm.get_integer("Refinement cycles");
    refinement_fraction = prm.get_double("Refinement fraction");
    coarsening_fraction = prm.get_double("Coarsening fraction");
    max_cells           = prm.get_integer("Maximum number of cells");
    fluidity_weight     = prm.get_double("Fluidity weight");
    intermediate_tolerance = prm.get_double("Intermediate tolerance");
    prm.leave_subsection();
    core::require(refinement_fraction + coarsening_fraction <= 1., filename,
                  "Mesh refinement/Coarsening fraction",
                  "Refinement fraction + Coarsening fraction must be <= 1");
  }

} // namespace granulo::fem
