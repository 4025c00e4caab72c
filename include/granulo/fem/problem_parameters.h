#ifndef GRANULO_FEM_PROBLEM_PARAMETERS_H
#define GRANULO_FEM_PROBLEM_PARAMETERS_H

#include <granulo/fem/mesh_file.h>
#include <granulo/fem/mesh_refinement.h>
#include <granulo/fem/parallel_parameters.h>
#include <granulo/fem/rheology.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::fem
{
  enum class CoordinateSystem
  {
    axisymmetric,
    cartesian
  };

  /// Subsection "Geometry". Boundary ids: 1D annulus 0 = inner wall,
  /// 1 = outer wall; 1D plane shear 0 = bottom, 1 = top; 2D annulus
  /// 0 = inner, 1 = outer, 2 = bottom, 3 = top; 2D split bottom the same
  /// with 2 = inner bottom disc (r < R_s), 4 = outer bottom ring.
  struct GeometryParameters
  {
    enum class Type
    {
      annulus,
      split_bottom,
      plane_shear,
      mesh_file
    };
    Type        type         = Type::annulus;
    double      inner_radius = 0.06;
    double      outer_radius = 0.12;
    double      height       = 0.04;
    double      split_radius = 0.085;
    std::string mesh_file;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };

  /// Subsection "Material".
  struct MaterialParameters
  {
    double grain_diameter = 2e-3;
    double grain_density  = 2450.;
    double solid_fraction = 0.62;

    /// For deal.II's or granulo's own parameter reader
    /// (material_parameters.templates.h).
    template <typename Handler>
    static void declare_parameters(Handler &prm);
    template <typename Handler>
    void parse_parameters(Handler &prm, const std::string &filename);
  };

  /// Subsection "Loading": P = max(P_top + phi rho_s g (H - y), P_floor)
  /// in planar and 2D scenes with gravity, P = P_conf in 1D radial scenes;
  /// P_top = P_conf, plus the surcharge on a free surface (2D) under
  /// gravity.
  struct LoadingParameters
  {
    double confining_pressure = 1e4;
    double gravity            = 0.;
    double pressure_floor     = 0.;
    /// Free-surface surcharge in units of phi rho_s g d.
    double surcharge          = 0.1;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };

  /// Subsection "Boundary conditions".
  struct BoundaryParameters
  {
    double inner_wall_angular_velocity = 1.;
    double outer_wall_angular_velocity = 0.;
    double bottom_wall_velocity        = 0.;
    double top_wall_velocity           = 1e-3;
    enum class FluidityCondition
    {
      zero_flux,
      prescribed
    };
    FluidityCondition fluidity_condition = FluidityCondition::zero_flux;
    double            wall_fluidity      = 1.;
    /// 2D: rough (no-slip) bottom or a traction-free one.
    bool   rough_bottom = true;
    /// 2D: confining top plate (rough) or free surface.
    bool   top_plate = false;
    double bottom_angular_velocity     = 0.;
    double outer_ring_angular_velocity = 0.;
    double top_plate_angular_velocity  = 0.;
    /// Width of the smooth ramp between walls of different speed [grain
    /// diameters].
    double junction_ramp_width = 3.;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };

  /// Subsection "Discretization".
  struct DiscretizationParameters
  {
    unsigned int degree          = 3;
    unsigned int n_cells         = 120;
    unsigned int n_cells_along_z = 8;
    double       mesh_grading    = 1.;
    double       mesh_grading_z  = 1.;
    /// Test functions of the fluidity equation: psi (linear in g) or
    /// psi / g (its Riccati form in ln g); automatic: psi in 1D, psi / g in
    /// 2D.
    enum class FluidityTestFunction
    {
      automatic,
      psi,
      psi_over_g
    };
    FluidityTestFunction fluidity_test_function =
      FluidityTestFunction::automatic;
    /// 2D, non-local: the change of ln g across a cell [e-folds] above
    /// which the fluidity source sees the cell's mean stress ratio
    /// (cell_stress_ratio.h); 0: the pointwise one.
    double cell_stress_ratio_width = 1.;
    bool logarithmic_fluidity_rows(const unsigned int dim) const
    {
      return fluidity_test_function == FluidityTestFunction::psi_over_g ||
             (fluidity_test_function == FluidityTestFunction::automatic &&
              dim == 2);
    }

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };

  /// Subsection "Nonlinear solver".
  struct NonlinearSolverParameters
  {
    enum class Method
    {
      newton,
      picard
    };
    Method       method         = Method::newton;
    double       tolerance      = 1e-12;
    unsigned int max_iterations = 1000;
    bool         line_search    = true;
    bool         verbose        = true;
    /// 1D non-local model: start from the stress-level shooting state.
    bool         shooting       = true;
    /// 2D non-local model: Newton at the requested A and wall speeds from
    /// the local-rheology start first (continuation::solve_nonlocal).
    bool         local_start    = true;
    /// Non-local Newton: omega re-solved at each line-search trial;
    /// automatic: in 2D only.
    enum class Switch
    {
      automatic,
      on,
      off
    };
    Switch omega_solve_in_line_search = Switch::automatic;
    bool   solves_omega_in_line_search(const unsigned int dim) const
    {
      return omega_solve_in_line_search == Switch::on ||
             (omega_solve_in_line_search == Switch::automatic && dim == 2);
    }

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };

  /// Every parameter of `granulo solve`.
  struct ProblemParameters
  {
    unsigned int              dimension         = 1;
    CoordinateSystem          coordinate_system = CoordinateSystem::axisymmetric;
    GeometryParameters        geometry;
    MaterialParameters        material;
    LoadingParameters         loading;
    BoundaryParameters        boundary;
    Rheology                  rheology;
    DiscretizationParameters  discretization;
    MeshRefinementParameters  mesh_refinement;
    NonlinearSolverParameters solver;
    /// Geometry/Type = mesh file: the condition of each tag of the mesh.
    MeshFileParameters        mesh_boundaries;
    ParallelParameters        parallel;
    std::string               output_directory = "output";
    /// Output/3D view: also write the 2D axisymmetric solution revolved
    /// about the axis (solution_3d.vtu).
    bool                      output_3d_view = false;

    static void declare_parameters(dealii::ParameterHandler &prm);
    /// Parse and check consistency; throws core::InputError naming
    /// @p filename and the entry at fault.
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };
} // namespace granulo::fem

#endif
