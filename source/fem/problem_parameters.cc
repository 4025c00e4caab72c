#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/core/dealii_patterns_of.h>
#include <granulo/fem/material_parameters.templates.h>
#include <granulo/fem/problem_parameters.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace granulo::fem
{
  using core::require;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::FileName;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  namespace
  {
    std::string fmt(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }

    /// Fewer grains than this across the gap (or the height) draw a warning:
    /// a continuum description needs several grains across, and the NGF
    /// parameters were calibrated on cells of tens of grains.
    constexpr double min_grains_across = 10;

    /// Above this inertial number the flow leaves the dense regime in which
    /// the mu(I) laws and the linear phi(I) were calibrated (phi reaches
    /// phi_min at I = 1): a warning.
    constexpr double dense_flow_inertial_number = 1;

    /// Inputs that are valid one by one but not together: the grain size
    /// against the cell, and the wall speeds against the range of the law.
    void check_consistency(const ProblemParameters &p, const std::string &filename)
    {
      using Type        = GeometryParameters::Type;
      const auto  &g    = p.geometry;
      const double d    = p.material.grain_diameter;
      const bool radial = g.type == Type::annulus || g.type == Type::split_bottom;
      if (g.type == Type::mesh_file)
        return; // the extent is known only once the mesh is read
      struct Extent
      {
        const char *entry, *name;
        double      length;
      };
      std::vector<Extent> extents;
      if (radial)
        extents.push_back({"Geometry/Outer radius", "gap R_out - R_in", g.outer_radius - g.inner_radius});
      if (!radial || p.dimension == 2)
        extents.push_back({"Geometry/Height", "height", g.height});
      for (const auto &e : extents)
        {
          require(d < e.length, filename, "Material/Grain diameter",
                  "d = " + fmt(d) + " m does not fit in the " + e.name + " (" + fmt(e.length) +
                    " m, " + e.entry + ")");
          if (e.length < min_grains_across * d)
            core::warn(filename, "Material/Grain diameter",
                       "the " + std::string(e.name) + " is only " + fmt(e.length / d) +
                         " grains across (fewer than " + fmt(min_grains_across) +
                         "): a continuum model means little at that scale");
        }
      if (g.type == Type::split_bottom)
        require(g.split_radius - g.inner_radius >= d && g.outer_radius - g.split_radius >= d,
                filename, "Geometry/Split radius",
                "must lie at least one grain diameter inside the cell");

      // A lower bound on the largest inertial number in the cell: the
      // largest shear rate is at least the mean one, |Delta v| / gap (the
      // annulus: r |d omega/dr| >= R_in |d omega/dr|), and the pressure is
      // at most P_conf + phi rho_s g H.
      const auto  &bc = p.boundary;
      const double mean_shear_rate =
        radial ? g.inner_radius *
                   std::abs(bc.inner_wall_angular_velocity - bc.outer_wall_angular_velocity) /
                   (g.outer_radius - g.inner_radius) :
                 std::abs(bc.top_wall_velocity - bc.bottom_wall_velocity) / g.height;
      const double P_max = std::max(p.loading.confining_pressure +
                                      p.material.solid_fraction * p.material.grain_density *
                                        p.loading.gravity * g.height,
                                    p.loading.pressure_floor);
      const double I_lower =
        mean_shear_rate * d / std::sqrt(P_max / p.material.grain_density);
      const char *speed_entry =
        radial ? "Boundary conditions/Inner wall angular velocity" : "Boundary conditions/Top wall velocity";
      const auto &rh = p.rheology;
      if (rh.law == Rheology::Law::jop && rh.jop_cap > 0)
        {
          // Jop: I(mu) = I_0 (mu - mu_s) / (mu_2 - mu) has no solution at
          // mu >= mu_2, and the solver represents it up to the cap.
          const double I_cap = rh.I_0 * (1 - rh.jop_cap) / rh.jop_cap;
          require(I_lower < I_cap, filename, speed_entry,
                  "the wall speeds shear the cell at a mean inertial number of at least " +
                    fmt(I_lower) + ", which the Jop law reaches only at mu >= mu_2 - " +
                    fmt(rh.jop_cap) + " (mu_2 - mu_s) (I = " + fmt(I_cap) +
                    "): no steady solution");
        }
      if (I_lower > dense_flow_inertial_number)
        core::warn(filename, speed_entry,
                   "the mean inertial number across the cell is at least " + fmt(I_lower) +
                     ", above " + fmt(dense_flow_inertial_number) +
                     ": outside the dense-flow range in which mu(I) and phi(I) are calibrated");
    }
  } // namespace

  void GeometryParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Geometry");
    prm.declare_entry("Type", "annulus",
                      Selection("annulus|split bottom|plane shear|mesh file"),
                      "annulus: cell between inner and outer cylinders "
                      "(1D: R_in <= r <= R_out; 2D: meridional plane with "
                      "bottom and top). plane shear: layer 0 <= y <= Height "
                      "between a bottom wall and a top plate. split bottom "
                      "and mesh file: 2D only.");
    prm.declare_entry("Inner radius", "0.06", Double(0.),
                      "Inner cylinder radius R_in [m], >= 0.");
    prm.declare_entry("Outer radius", "0.12", Double(0.),
                      "Outer cylinder radius R_out [m], > R_in.");
    prm.declare_entry("Height", "0.04", Double(0.),
                      "Fill height or layer thickness H [m], > 0.");
    prm.declare_entry("Split radius", "0.085", Double(0.),
                      "Split-bottom cells: radius R_s of the split [m], "
                      "R_in < R_s < R_out.");
    prm.declare_entry("Mesh file", "", FileName(),
                      "Gmsh .msh file for Type = mesh file.");
    prm.leave_subsection();
  }

  void GeometryParameters::parse_parameters(dealii::ParameterHandler &prm,
                                            const std::string &filename)
  {
    prm.enter_subsection("Geometry");
    const std::string t = prm.get("Type");
    type = t == "annulus"      ? Type::annulus :
           t == "split bottom" ? Type::split_bottom :
           t == "plane shear"  ? Type::plane_shear :
                                 Type::mesh_file;
    inner_radius = prm.get_double("Inner radius");
    outer_radius = prm.get_double("Outer radius");
    height       = prm.get_double("Height");
    split_radius = prm.get_double("Split radius");
    mesh_file    = prm.get("Mesh file");
    prm.leave_subsection();

    if (type == Type::annulus || type == Type::split_bottom)
      require(outer_radius > inner_radius, filename, "Geometry/Outer radius",
              "must be larger than Inner radius (" +
                std::to_string(inner_radius) + " m)");
    if (type == Type::split_bottom)
      require(split_radius > inner_radius && split_radius < outer_radius,
              filename, "Geometry/Split radius",
              "must lie between Inner radius and Outer radius");
    if (type == Type::plane_shear)
      require(height > 0, filename, "Geometry/Height", "must be > 0");
    if (type == Type::mesh_file)
      require(std::filesystem::is_regular_file(mesh_file), filename,
              "Geometry/Mesh file", "cannot read '" + mesh_file + "'");
  }

  template void MaterialParameters::declare_parameters(dealii::ParameterHandler &);
  template void MaterialParameters::parse_parameters(dealii::ParameterHandler &,
                                                     const std::string &);

  void LoadingParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Loading");
    prm.declare_entry("Confining pressure", "1e4", Double(0.),
                      "Pressure P_conf [Pa]: uniform in radial 1D scenes, "
                      "applied at the top (plate or free-surface surcharge) "
                      "in scenes with gravity.");
    prm.declare_entry("Gravity", "0", Double(0.),
                      "Gravitational acceleration g [m/s^2], acting along -y "
                      "(planar) or -z (2D axisymmetric). Ignored by 1D radial "
                      "scenes.");
    prm.declare_entry("Pressure floor", "0", Double(0.),
                      "Lower bound on P [Pa] (for free surfaces without "
                      "surcharge).");
    prm.declare_entry("Free surface surcharge", "0.1", Double(0.),
                      "2D with gravity and a free top surface: pressure "
                      "added at the top, in units of phi rho_s g d [-] "
                      "(0.1 is customary), so that P > 0 at the surface. "
                      "Stated in summary.json.");
    prm.leave_subsection();
  }

  void LoadingParameters::parse_parameters(dealii::ParameterHandler &prm,
                                           const std::string & /*filename*/)
  {
    prm.enter_subsection("Loading");
    confining_pressure = prm.get_double("Confining pressure");
    gravity            = prm.get_double("Gravity");
    pressure_floor     = prm.get_double("Pressure floor");
    surcharge          = prm.get_double("Free surface surcharge");
    prm.leave_subsection();
  }

  void BoundaryParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    prm.declare_entry("Inner wall angular velocity", "1", Double(),
                      "Angular velocity of the rough inner cylinder [rad/s].");
    prm.declare_entry("Outer wall angular velocity", "0", Double(),
                      "Angular velocity of the rough outer cylinder [rad/s].");
    prm.declare_entry("Bottom wall velocity", "0", Double(),
                      "Plane shear: velocity v_x of the rough bottom wall "
                      "[m/s].");
    prm.declare_entry("Top wall velocity", "1e-3", Double(),
                      "Plane shear: velocity v_x of the rough top plate [m/s].");
    prm.declare_entry("Fluidity boundary condition", "zero flux",
                      Selection("zero flux|prescribed"),
                      "zero flux: n.grad g = 0 on every wall (default). "
                      "prescribed: g = Wall fluidity on the walls where the "
                      "velocity is prescribed.");
    prm.declare_entry("Wall fluidity", "1", Double(),
                      "Prescribed wall fluidity g_w [1/s], > 0.");
    prm.declare_entry("Bottom", "rough", Selection("rough|free"),
                      "2D: rough (no-slip) bottom, or a traction-free "
                      "bottom with zero fluidity flux.");
    prm.declare_entry("Top surface", "free", Selection("free|plate"),
                      "2D: free (traction-free) surface, or a rough "
                      "confining plate under Loading/Confining pressure.");
    prm.declare_entry("Bottom angular velocity", "0", Double(),
                      "2D: angular velocity of the rough bottom [rad/s]; "
                      "split bottom: of the inner disc r < R_s.");
    prm.declare_entry("Outer bottom ring angular velocity", "0", Double(),
                      "2D split bottom: angular velocity of the outer "
                      "bottom ring r > R_s [rad/s].");
    prm.declare_entry("Top plate angular velocity", "0", Double(),
                      "2D, Top surface = plate: angular velocity of the "
                      "top plate [rad/s].");
    prm.declare_entry("Junction ramp width", "3", Double(0.),
                      "2D: where two walls of different speeds meet (the "
                      "split of a split-bottom cell; a rotating bottom or "
                      "top plate at a cylinder), the speed of the bottom "
                      "(top) changes from one to the other along a smooth "
                      "ramp 3x^2 - 2x^3 of this width [grain diameters], "
                      "centred on the split and ending at the cylinders; "
                      "this removes the stress singularity of a "
                      "discontinuous wall speed. 0: a jump.");
    prm.leave_subsection();
  }

  void BoundaryParameters::parse_parameters(dealii::ParameterHandler &prm,
                                            const std::string &filename)
  {
    prm.enter_subsection("Boundary conditions");
    inner_wall_angular_velocity = prm.get_double("Inner wall angular velocity");
    outer_wall_angular_velocity = prm.get_double("Outer wall angular velocity");
    bottom_wall_velocity        = prm.get_double("Bottom wall velocity");
    top_wall_velocity           = prm.get_double("Top wall velocity");
    fluidity_condition = prm.get("Fluidity boundary condition") == "prescribed" ?
                           FluidityCondition::prescribed :
                           FluidityCondition::zero_flux;
    wall_fluidity = prm.get_double("Wall fluidity");
    rough_bottom  = prm.get("Bottom") == "rough";
    top_plate     = prm.get("Top surface") == "plate";
    bottom_angular_velocity     = prm.get_double("Bottom angular velocity");
    outer_ring_angular_velocity =
      prm.get_double("Outer bottom ring angular velocity");
    top_plate_angular_velocity  = prm.get_double("Top plate angular velocity");
    junction_ramp_width         = prm.get_double("Junction ramp width");
    prm.leave_subsection();
    require(fluidity_condition == FluidityCondition::zero_flux ||
              wall_fluidity > 0,
            filename, "Boundary conditions/Wall fluidity", "must be > 0");
  }

  void
  DiscretizationParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Discretization");
    prm.declare_entry("Degree", "3", Integer(1, 6),
                      "Polynomial degree of the Lagrange elements for omega "
                      "(or v_x) and log g, 1 to 6.");
    prm.declare_entry("Number of cells", "120", Integer(1),
                      "Cells across the gap (1D) or along r / x (2D).");
    prm.declare_entry("Number of cells along z", "8", Integer(1),
                      "2D only: cells along the height.");
    prm.declare_entry("Mesh grading", "1", Double(1., 1e6),
                      "Ratio of the largest to the smallest cell across the "
                      "gap (>= 1); cells grow geometrically from the inner "
                      "(annulus) or bottom (plane shear) wall, where the "
                      "shear band lies; split bottom: from the split radius "
                      "towards both cylinders (the ratio on each side). "
                      "1: uniform.");
    prm.declare_entry("Mesh grading along z", "1", Double(1., 1e6),
                      "2D: ratio of the largest to the smallest cell along "
                      "z (>= 1); cells grow from the bottom. 1: uniform.");
    prm.declare_entry(
      "Fluidity test function", "automatic",
      Selection("automatic|psi|psi/g"),
      "Non-local model: how the fluidity equation div grad g = (g - g_loc) "
      "/ xi^2 is tested. psi: with the shape functions (Galerkin in g, "
      "linear in g). psi/g: with psi / g, which makes it the Riccati equation "
      "grad^2 h + |grad h|^2 = (1 - g_loc / g) / xi^2 in h = ln g; its "
      "Newton step can lower a creeping tail by many e-folds at once, where "
      "the linear form's step in h is at least -1 (one e-fold per "
      "iteration). Both converge to the same solution under refinement; "
      "on a given mesh they differ by the discretisation error. automatic: "
      "psi in 1D (the validated 1D default), psi/g in 2D.");
    prm.declare_entry(
      "Cell stress ratio width", "1", Double(0.),
      "2D, non-local model [e-folds of g across a cell]: in a cell across "
      "which ln g changes by more than about this (a creeping or rigidly "
      "turning zone whose cells are wider than the cooperativity length), "
      "g_loc(mu) and xi(mu) take the cell's mean of mu = r |grad omega| / g "
      "instead of mu at each point. There g varies by many e-folds while "
      "grad omega cannot follow it, so the pointwise mu swings about the "
      "cell's true stress ratio (its mean) and, at small A, above mu_s: a "
      "spurious source of fluidity that stalls Newton. The blend, c mu + "
      "(1 - c) mean(mu) with c = 1 / (1 + (12 V / w^2)^2), V the variance of "
      "ln g over the cell, is smooth and vanishes as the fourth power of the "
      "cell size, so the order of convergence is kept. 0: mu at each point "
      "(the scheme before 2026-12-25). 1D ignores it.");
    prm.leave_subsection();
  }

  void DiscretizationParameters::parse_parameters(
    dealii::ParameterHandler &prm,
    const std::string & /*filename*/)
  {
    prm.enter_subsection("Discretization");
    degree          = prm.get_integer("Degree");
    n_cells         = prm.get_integer("Number of cells");
    n_cells_along_z = prm.get_integer("Number of cells along z");
    mesh_grading    = prm.get_double("Mesh grading");
    mesh_grading_z  = prm.get_double("Mesh grading along z");
    cell_stress_ratio_width = prm.get_double("Cell stress ratio width");
    {
      const std::string t = prm.get("Fluidity test function");
      fluidity_test_function =
        t == "psi"   ? FluidityTestFunction::psi :
        t == "psi/g" ? FluidityTestFunction::psi_over_g :
                       FluidityTestFunction::automatic;
    }
    prm.leave_subsection();
  }

  void
  NonlinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Nonlinear solver");
    prm.declare_entry("Method", "newton", Selection("newton|picard"),
                      "newton: monolithic Newton in (omega, log g) with the "
                      "exact Jacobian and a backtracking line search. "
                      "picard: alternate an omega solve at fixed g and a "
                      "g step at fixed omega (baseline).");
    prm.declare_entry("Tolerance", "1e-12", Double(0.),
                      "Stop when the scaled residual (largest relative "
                      "Jacobi-scaled correction over all unknowns) is below "
                      "this [-].");
    prm.declare_entry("Maximum iterations", "1000", Integer(1),
                      "Nonlinear iterations before the solve is declared "
                      "not converged, all continuation stages together "
                      "(Picard counts sweeps). 1000: the 2D split-bottom "
                      "example at A = 0.05 takes 430 (the default was 200 "
                      "until 2026-12-25).");
    prm.declare_entry("Line search", "true", Bool(),
                      "Backtracking (Armijo) line search on the scaled "
                      "residual.");
    prm.declare_entry(
      "Omega solve in line search", "automatic", Selection("automatic|true|false"),
      "Non-local Newton: at every trial step of the line search, replace "
      "omega by the solution of the omega equation at the trial fluidity "
      "(linear in omega at fixed g: one more linear solve per trial), so "
      "that the merit judges the fluidity step, not the error of the "
      "linearised omega where ln g changes by many e-folds. automatic: "
      "true in 2D, false in 1D.");
    prm.declare_entry("Verbose", "true", Bool(),
                      "Print the residual of every iteration.");
    prm.declare_entry(
      "Stress level shooting", "true", Bool(),
      "1D non-local model with zero-flux fluidity walls: start from the "
      "statically determinate stress (mu = mu_w x known shape), with the "
      "fluidity that solves the fluidity equation for it and the wall stress "
      "ratio mu_w found by a secant iteration on the wall speed (typically "
      "3-5 speed evaluations, 6-10 linear solves). If it fails, or is off, "
      "Newton uses continuation in A and in the wall speed from the uniform "
      "initial guess. Applies to both methods.");
    prm.declare_entry(
      "Local start", "true", Bool(),
      "2D non-local model, Newton: where the continuation would raise the "
      "wall speeds (slow walls: the initial guess's mean inertial number "
      "below 1e-3), first run Newton at the requested A and speeds from ln "
      "g of the local rheology at the shear rate of the Newtonian omega "
      "(floored 3 e-folds below the uniform ln g), if that start's scaled "
      "residual is at most 4; if Newton stalls from it, the continuation "
      "from the uniform initial guess (the iterations spent count). false: "
      "the continuation only.");
    prm.leave_subsection();
  }

  void NonlinearSolverParameters::parse_parameters(
    dealii::ParameterHandler &prm,
    const std::string & /*filename*/)
  {
    prm.enter_subsection("Nonlinear solver");
    method = prm.get("Method") == "picard" ? Method::picard : Method::newton;
    tolerance      = prm.get_double("Tolerance");
    max_iterations = prm.get_integer("Maximum iterations");
    line_search    = prm.get_bool("Line search");
    verbose        = prm.get_bool("Verbose");
    shooting       = prm.get_bool("Stress level shooting");
    local_start    = prm.get_bool("Local start");
    {
      const std::string t = prm.get("Omega solve in line search");
      omega_solve_in_line_search = t == "true"  ? Switch::on :
                                   t == "false" ? Switch::off :
                                                  Switch::automatic;
    }
    prm.leave_subsection();
  }

  void ProblemParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Dimension", "1", Integer(1, 2),
                      "1: radial (annulus) or vertical (plane shear) profile. "
                      "2: meridional (r,z) plane or (x,y) plane.");
    prm.declare_entry("Coordinate system", "axisymmetric",
                      Selection("axisymmetric|cartesian"),
                      "axisymmetric: unknown omega = v_theta/r, dV = r dr dz. "
                      "cartesian: unknown v_x, dV = dx dy.");
    GeometryParameters::declare_parameters(prm);
    MaterialParameters::declare_parameters(prm);
    LoadingParameters::declare_parameters(prm);
    BoundaryParameters::declare_parameters(prm);
    Rheology::declare_parameters(prm);
    DiscretizationParameters::declare_parameters(prm);
    MeshRefinementParameters::declare_parameters(prm);
    NonlinearSolverParameters::declare_parameters(prm);
    MeshFileParameters::declare_parameters(prm);
    ParallelParameters::declare_parameters(prm);
    prm.enter_subsection("Output");
    prm.declare_entry("Directory", "output", dealii::Patterns::DirectoryName(),
                      "Directory for parameters.prm, profile.csv, "
                      "summary.json (and solution.pvd in 2D). It appears only "
                      "when the solve succeeds; an older one is replaced.");
    prm.declare_entry(
      "3D view", "false", dealii::Patterns::Bool(),
      "Dimension = 2, axisymmetric, one process: also write "
      "solution_3d.vtu and solution_3d.pvd, the (r, z) fields revolved "
      "about the axis (deal.II's DataOutRotation, 32 patches per turn: "
      "28 times the points of solution.vtu at degree 2; the cell's axis "
      "is the file's x axis), to view the whole "
      "cell in 3D (ParaView: Clip or Slice it). Not written, with a "
      "warning, on a distributed mesh (Parallel section).");
    prm.leave_subsection();
  }

  void ProblemParameters::parse_parameters(dealii::ParameterHandler &prm,
                                           const std::string &filename)
  try
  {
    dimension = prm.get_integer("Dimension");
    coordinate_system = prm.get("Coordinate system") == "cartesian" ?
                          CoordinateSystem::cartesian :
                          CoordinateSystem::axisymmetric;
    geometry.parse_parameters(prm, filename);
    material.parse_parameters(prm, filename);
    loading.parse_parameters(prm, filename);
    boundary.parse_parameters(prm, filename);
    rheology.parse_parameters(prm, filename);
    discretization.parse_parameters(prm, filename);
    mesh_refinement.parse_parameters(prm, filename);
    solver.parse_parameters(prm, filename);
    mesh_boundaries.parse_parameters(prm, filename);
    parallel.parse_parameters(prm, filename);
    prm.enter_subsection("Output");
    output_directory = prm.get("Directory");
    output_3d_view   = prm.get_bool("3D view");
    prm.leave_subsection();

    rheology.d     = material.grain_diameter;
    rheology.rho_s = material.grain_density;

    using Type = GeometryParameters::Type;
    if (geometry.type == Type::annulus || geometry.type == Type::split_bottom)
      require(coordinate_system == CoordinateSystem::axisymmetric, filename,
              "Coordinate system",
              "Geometry/Type = annulus or split bottom needs axisymmetric");
    if (geometry.type == Type::plane_shear)
      require(coordinate_system == CoordinateSystem::cartesian, filename,
              "Coordinate system", "Geometry/Type = plane shear needs cartesian");
    require(dimension == 2 || geometry.type == Type::annulus ||
              geometry.type == Type::plane_shear,
            filename, "Geometry/Type",
            "split bottom and mesh file need Dimension = 2");
    require(dimension == 1 || geometry.type != Type::plane_shear, filename,
            "Geometry/Type", "plane shear needs Dimension = 1");
    if (geometry.type == Type::mesh_file)
      {
        require(coordinate_system == CoordinateSystem::axisymmetric, filename,
                "Coordinate system", "Geometry/Type = mesh file needs axisymmetric");
        // the extent and the walls come from the mesh
        complete_from_mesh_file(*this, filename);
      }
    require(dimension == 2 || !mesh_refinement.adaptive(), filename,
            "Mesh refinement/Type", "adaptive refinement needs Dimension = 2");
    if (dimension == 2)
      require(geometry.height > 0, filename, "Geometry/Height",
              "the fill height must be > 0");
    const bool surcharged = dimension == 2 && !boundary.top_plate &&
                            loading.gravity > 0 && loading.surcharge > 0;
    const double P_min =
      std::max(loading.confining_pressure, loading.pressure_floor);
    require(P_min > 0 || surcharged, filename, "Loading/Confining pressure",
            "the pressure must be positive everywhere: set Confining pressure "
            "or Pressure floor > 0 (or, with gravity and a free surface, "
            "Free surface surcharge > 0)");
    check_consistency(*this, filename);
  }
  catch (const dealii::ExceptionBase &e)
  {
    // A value its pattern accepted but deal.II's reader refuses (a
    // Double entry "5.2" followed by vertical tabs; found by
    // fuzz_set_override): one line instead of deal.II's banner.
    std::ostringstream s;
    e.print_info(s);
    throw core::InputError(filename + ": a value could not be read: " + core::one_line(s.str()));
  }
} // namespace granulo::fem
