// Every entry of `granulo dem`, declared and parsed in one place, with
// granulo's own reader of deal.II-format parameter files (the DEM does not
// load deal.II).

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_handler.h>
#include <granulo/core/parameter_io.h>
#include <granulo/dem/parameters.h>

#include <cmath>
#include <sstream>

namespace granulo::dem
{
  using core::ParameterHandler;
  using core::Patterns::Anything;
  using core::Patterns::Bool;
  using core::Patterns::Double;
  using core::Patterns::FileName;
  using core::Patterns::Integer;
  using core::Patterns::List;
  using core::Patterns::Selection;

  void declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Scene", "simple-shear",
                      Selection("simple-shear|plane-shear-gravity|annular|annular-bottom|lammps-data|lammps-dump"),
                      "simple-shear: Lees-Edwards periodic box at imposed normal stress "
                      "(Loading/Confining pressure) and shear rate or inertial number; "
                      "plane-shear-gravity: rough bottom wall fixed, rough top plate moving "
                      "under a normal load, periodic in x and z; annular: Couette cell, "
                      "rotating rough inner cylinder, periodic in z; annular-bottom: the thesis "
                      "cell as the thesis drives it (Fig. 4.1): rough bottom plate rotating at "
                      "Annular/Bottom angular velocity between stationary rough cylinders, a "
                      "rough top plate (not rotating) at the confining pressure, gravity from "
                      "Loading/Gravity (e.g. 0, 0, -9.81), profiles in (r, z) bins; lammps-data: start from "
                      "a LAMMPS data file (atom_style sphere); lammps-dump: coarse-grain the "
                      "frames of a LAMMPS text dump (no time integration).");

    prm.enter_subsection("Particles");
    prm.declare_entry("Size distribution", "bidisperse", Selection("mono|bidisperse|polydisperse"),
                      "mono: all spheres of Small diameter; bidisperse: Small and Large "
                      "diameter mixed at Large volume fraction; polydisperse: diameters "
                      "uniform between Small and Large diameter.");
    prm.declare_entry("Small diameter", "0.002", Double(0), "d_S in m (thesis Table 3.1: 2 mm).");
    prm.declare_entry("Large diameter", "0.003", Double(0), "d_L in m (thesis Table 3.1: 3 mm).");
    prm.declare_entry("Large volume fraction", "0.5", Double(0, 1),
                      "Fraction of the solid volume in large spheres (bidisperse), in [0,1].");
    prm.declare_entry("Density", "2500", Double(0), "Particle density rho_p in kg/m^3 (thesis: 2500).");
    prm.declare_entry("Number of particles", "2000", Integer(1),
                      "Mobile spheres (simple-shear, plane-shear-gravity, annular, "
                      "annular-bottom; the annular fill height follows from it at solid "
                      "fraction 0.6).");
    prm.declare_entry("Initial solid fraction", "0.3", Double(0.01, 0.4),
                      "Solid fraction of the random initial packing (random sequential "
                      "insertion, in [0.01,0.4]); the servo or plate then compacts it.");
    prm.declare_entry("Random seed", "1", Integer(0), "Seed of the packing generator (integer >= 0).");
    prm.declare_entry("Overlap tolerance", "0.01", Double(0),
                      "Largest initial overlap accepted, in diameters of the smaller sphere "
                      "(checked for every scene; LAMMPS packings may overlap slightly).");
    prm.leave_subsection();

    prm.enter_subsection("Contact");
    prm.declare_entry("Model", "thesis", Selection("thesis|lammps-hooke-history"),
                      "thesis: Eq. 3.1, linear spring-dashpot, damping from the restitution "
                      "coefficient, no tensile force, history rotated into the tangent plane; "
                      "lammps-hooke-history: LAMMPS pair gran/hooke/history term for term "
                      "(damping rates times the effective mass).");
    prm.declare_entry("Normal stiffness", "1e5", Double(0), "k_n in N/m (thesis: 1e5).");
    prm.declare_entry("Tangential stiffness ratio", "0.285714285714286", Double(0),
                      "k_t / k_n (dimensionless, >= 0; conventional 2/7, also the LAMMPS default).");
    prm.declare_entry("Friction coefficient", "0.5", Double(0), "mu_p, Coulomb friction (thesis: 0.5).");
    prm.declare_entry("Restitution coefficient", "0.7", Double(1e-6, 1),
                      "thesis model: normal restitution e in (0,1]; gamma_n = 2 sqrt(m_eff k_n) "
                      "(-ln e)/sqrt(pi^2 + ln^2 e). 0.7 as in Chialvo et al. 2012.");
    prm.declare_entry("Tangential damping ratio", "0.5", Double(0),
                      "thesis model: gamma_t / gamma_n (>= 0; 0.5 as the LAMMPS default).");
    prm.declare_entry("Normal damping rate", "0", Double(0),
                      "lammps model: gamma_n in 1/s (force = m_eff gamma_n v_n).");
    prm.declare_entry("Tangential damping rate", "0", Double(0),
                      "lammps model: gamma_t in 1/s (LAMMPS dampflag 0 means 0).");
    prm.leave_subsection();

    prm.enter_subsection("Integration");
    prm.declare_entry("Time step", "1e-6", Double(0), "Delta t in s (thesis: 1e-6).");
    prm.declare_entry("Minimum steps per contact", "10", Double(1),
                      "Refuse to run when the binary contact time of the two smallest spheres "
                      "is shorter than this many steps (>= 1).");
    prm.declare_entry("Neighbor skin", "0.1", Double(0),
                      "Verlet skin as a fraction of the largest diameter (>= 0); the list is "
                      "rebuilt when a sphere has moved half of it.");
    prm.declare_entry("Number of steps", "100000", Integer(0),
                      "Time steps of the measured run, after the preparation (>= 0).");
    prm.declare_entry("Preparation strain", "1", Double(0),
                      "Length of the preparation stage, as nominal shear strain (imposed shear "
                      "rate times time; annulus Omega R_in / (R_out - R_in), plane shear plate "
                      "velocity / gap; >= 0). The loose initial packing is sheared under its "
                      "stress control (servo or load) for this strain before the Number of steps "
                      "of the measured run start; nothing is averaged during it (the time series "
                      "records it). Scenes without an imposed shear have no preparation.");
    prm.declare_entry("Threads", "0", Integer(0),
                      "OpenMP threads (0: OMP_NUM_THREADS if set, else one per 2,000 particles "
                      "and at most one per core). Results do not "
                      "depend on it.");
    prm.leave_subsection();

    prm.enter_subsection("Loading");
    prm.declare_entry("Confining pressure", "1e4", Double(0),
                      "Target stress in Pa (compression positive): of the simple-shear box "
                      "servo the mean pressure tr(sigma)/3 or sigma_yy (Simple shear/Controlled "
                      "stress); the normal load per area of the plane-shear plate and of the "
                      "annular-bottom top plate; the radial stress on the annular outer wall.");
    prm.declare_entry("Gravity", "0, 0, 0", List(Double(), 3, 3),
                      "Gravity vector g_x, g_y, g_z in m/s^2.");
    prm.leave_subsection();

    prm.enter_subsection("Simple shear");
    prm.declare_entry("Box length x", "8", Double(0), "Flow length L_x in mean diameters.");
    prm.declare_entry("Box length z", "8", Double(0), "Vorticity length L_z in mean diameters.");
    prm.declare_entry("Control", "inertial-number", Selection("inertial-number|shear-rate"),
                      "Impose the inertial number I (shear rate I sqrt(P/rho_p)/d at the "
                      "target pressure) or the shear rate.");
    prm.declare_entry("Shear rate", "50", Double(0), "Imposed shear rate in 1/s (Control = shear-rate).");
    prm.declare_entry("Inertial number", "0.1", Double(0), "Imposed I (Control = inertial-number), > 0.");
    prm.declare_entry("Controlled stress", "mean-pressure", Selection("mean-pressure|normal-stress"),
                      "Stress the box-height servo holds at Loading/Confining pressure: "
                      "mean-pressure: P = tr(sigma)/3, the continuum model's pressure (then the "
                      "measured I is the imposed one); normal-stress: sigma_yy, the normal "
                      "stress on the shear planes. Both contact plus kinetic (velocities "
                      "relative to the imposed shear flow), over the box volume.");
    prm.leave_subsection();

    prm.enter_subsection("Servo");
    prm.declare_entry("Gain", "0.3", Double(0, 1),
                      "Stress servo of the simple-shear box height and of the annular outer "
                      "wall: fraction of the stress error corrected per step for a packing of "
                      "modulus k_n/d (dimensionless, (0,1]). Below half the target it "
                      "compacts at the maximum rate.");
    prm.declare_entry("Maximum strain rate", "1", Double(0),
                      "Bound on the servo dilation rate in units of the shear rate (annular: "
                      "of the inner angular velocity); it sets how gently a loose packing is "
                      "compacted.");
    prm.leave_subsection();

    prm.enter_subsection("Plane shear");
    prm.declare_entry("Box length x", "10", Double(0), "Flow length in mean diameters (periodic).");
    prm.declare_entry("Box length z", "6", Double(0), "Vorticity length in mean diameters (periodic).");
    prm.declare_entry("Plate velocity", "0.1", Double(), "x velocity of the top plate in m/s.");
    prm.leave_subsection();

    prm.enter_subsection("Annular");
    prm.declare_entry("Inner radius", "0.02", Double(0), "Radius of the inner cylinder (sphere centres) in m.");
    prm.declare_entry("Outer radius", "0.035", Double(0), "Radius of the outer cylinder (sphere centres) in m.");
    prm.declare_entry("Inner angular velocity", "5", Double(), "Omega of the inner cylinder in rad/s (annular).");
    prm.declare_entry("Bottom angular velocity", "2", Double(),
                      "Omega of the rough bottom plate in rad/s (annular-bottom; the cylinders "
                      "and the top plate do not rotate).");
    prm.declare_entry("Inner cylinder", "stationary", Selection("stationary|with-bottom"),
                      "annular-bottom: stationary (the thesis cell as Fig. 4.1 draws it), or "
                      "turning with the bottom plate at Bottom angular velocity (then the "
                      "grains at the inner cylinder move at Omega R_in, the start of thesis "
                      "Eq. 4.1).");
    prm.declare_entry("Top plate rings", "1", Integer(1, 64),
                      "annular-bottom: the rough top plate is made of this many concentric "
                      "rings of its rows of spheres (inner to outer), each moving along z on "
                      "its own under Loading/Confining pressure times its share of the "
                      "annulus. 1: one rigid plate, which rests on the grains wedged at its "
                      "edges against the stationary cylinders and can leave the interior "
                      "almost unloaded; with rings, every ring presses with the confining "
                      "pressure.");
    prm.declare_entry("Top ring play", "0.5", Double(0),
                      "annular-bottom with Top plate rings > 1: how far (in small diameters) "
                      "neighbouring rings may move apart along z from where they were built; "
                      "at that play they move together (a perfectly inelastic collision, "
                      "momentum kept). Free rings let grains enter the step between two rings "
                      "and climb onto the lower one, which then sinks under them without "
                      "end (validation/thesis-dem, d_L/d_S = 1.25: a ring 8 mm below its "
                      "neighbours, 124 grains on it); a large value leaves the rings free.");
    prm.declare_entry("Outer wall", "pressure", Selection("pressure|fixed"),
                      "pressure: the outer radius is servoed to Loading/Confining pressure; "
                      "fixed: the servo compacts the loose packing until the wall reaches "
                      "Outer radius, then the wall stays there.");
    prm.leave_subsection();

    prm.enter_subsection("LAMMPS");
    prm.declare_entry("Data file", "", FileName(), "LAMMPS data file (atom_style sphere), Scene = lammps-data.");
    prm.declare_entry("Dump file", "", FileName(),
                      "LAMMPS text dump (id type x y z vx vy vz radius [c_s[1..6] from "
                      "compute stress/atom NULL virial]), Scene = lammps-dump.");
    prm.declare_entry("Contact dump file", "", FileName(),
                      "Optional LAMMPS local dump with the contacts of the frames of Dump file "
                      "(ENTRIES id_I id_J fx fy fz: compute property/local patom1 patom2 and "
                      "compute pair/local fx fy fz); the contact stress then comes from it.");
    prm.declare_entry("Frozen type", "2", Integer(), "Atom type held fixed (a rough wall); -1 for none.");
    prm.declare_entry("Periodic", "true, true, false", List(Bool(), 3, 3),
                      "Periodicity in x, y, z (LAMMPS boundary p p fs is true, true, false).");
    prm.declare_entry("Gradient axis", "z", Selection("x|y|z"), "Axis along which profiles are binned.");
    prm.declare_entry("Flow axis", "x", Selection("x|y|z"), "Direction of the mean flow.");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Directory", "dem-output", Anything(),
                      "Output directory; it appears complete or not at all.");
    prm.declare_entry("Sample interval", "100", Integer(1), "Steps between profile samples (>= 1).");
    prm.declare_entry("Time series interval", "100", Integer(0), "Steps between rows of timeseries.csv (0: none).");
    prm.declare_entry("Snapshot interval", "0", Integer(0), "Steps between VTP particle snapshots (0: none).");
    prm.declare_entry("Number of bins", "10", Integer(1), "Bins of profile.csv along y or r (>= 1).");
    prm.declare_entry("Number of z bins", "1", Integer(1),
                      "annular-bottom: bins along z between the bottom and top plate surfaces "
                      "(>= 1); profile.csv then holds the (r, z) grid, one row per bin with "
                      "columns r and z, ordered by z layer, then r.");
    prm.declare_entry("Number of blocks", "10", Integer(1), "Blocks of the steady window for error bars (>= 1).");
    prm.declare_entry("Window", "steady", Selection("steady|fixed"),
                      "steady: the averaging window starts where phi, P and mu stop drifting "
                      "(see Averaging start); fixed: it is the whole measured run from "
                      "Averaging start on (for transients such as early-time segregation; "
                      "summary.json still reports the drift test of that window).");
    prm.declare_entry("Averaging start", "0.5", Double(0, 1),
                      "Earliest start of the averaging window, as a fraction of the measured run "
                      "(after the preparation), in [0,1]. The window then starts where phi, P "
                      "and mu have stopped drifting (summary.json: window), at the latest at "
                      "three quarters of the sampled part.");
    prm.declare_entry("Progress interval", "10", Double(0), "Seconds of wall time between progress lines (0: none).");
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    prm.declare_entry("File", "", Anything(), "Checkpoint file (empty: Output/Directory + '.checkpoint').");
    prm.declare_entry("Interval", "0", Integer(0), "Steps between checkpoints, written atomically (0: none).");
    prm.declare_entry("Restart", "false", Bool(), "Continue from the checkpoint file.");
    prm.declare_entry("Stop after step", "-1", Integer(-1),
                      "Write a checkpoint and stop at this step without final output "
                      "(for time-limited jobs; -1: run to the end).");
    prm.leave_subsection();
  }

  namespace
  {
    Vec3 vec(const std::string &text)
    {
      std::istringstream in(text);
      Vec3               v;
      char               comma;
      in >> v.x >> comma >> v.y >> comma >> v.z;
      return v;
    }
    int axis(const std::string &a) { return a == "x" ? 0 : (a == "y" ? 1 : 2); }
  } // namespace

  void check_generated_scene(const RunParameters &p)
  {
    if (p.scene == SceneType::lammps_data || p.scene == SceneType::lammps_dump)
      return; // their spheres are checked once read (scene.cc)
    const auto &file = p.prm_file;
    using core::require;
    require(p.sizes == SizeDistribution::mono || p.large_diameter >= p.small_diameter, file,
            "Particles/Large diameter", "must not be smaller than Small diameter");
    // The binary contact of the two smallest spheres must span at least
    // Minimum steps per contact (default 10) time steps. Thesis Table 3.1
    // material (k_n = 1e5 N/m, d = 2 mm, rho = 2500 kg/m^3, e = 0.7):
    // t_c = 2.29e-5 s, so dt <= 2.29e-6 s; the thesis' 1e-6 s gives 23.
    const double m_small = p.density * M_PI / 6 * std::pow(p.small_diameter, 3);
    const double t_c     = binary_contact_time(p.contact, m_small);
    require(t_c > 0, file, "Contact", "overdamped contact: no finite contact time");
    std::ostringstream why;
    why << p.time_step << " s resolves the contact time " << t_c << " s of the smallest spheres with only "
        << t_c / p.time_step << " steps (need at least " << p.min_steps_per_contact
        << ", Integration/Minimum steps per contact; largest step " << t_c / p.min_steps_per_contact
        << " s)";
    require(t_c / p.time_step >= p.min_steps_per_contact, file, "Integration/Time step", why.str());
  }

  RunParameters parse_parameters(ParameterHandler &prm, const std::string &file)
  {
    RunParameters p;
    p.prm_file = file;
    const std::string scene = prm.get("Scene");
    p.scene = scene == "simple-shear" ? SceneType::simple_shear :
              scene == "plane-shear-gravity" ? SceneType::plane_shear_gravity :
              scene == "annular" ? SceneType::annular :
              scene == "annular-bottom" ? SceneType::annular_bottom :
              scene == "lammps-data" ? SceneType::lammps_data : SceneType::lammps_dump;

    prm.enter_subsection("Particles");
    const std::string sizes = prm.get("Size distribution");
    p.sizes = sizes == "mono" ? SizeDistribution::mono :
              sizes == "bidisperse" ? SizeDistribution::bidisperse : SizeDistribution::polydisperse;
    p.small_diameter         = prm.get_double("Small diameter");
    p.large_diameter         = prm.get_double("Large diameter");
    p.large_volume_fraction  = prm.get_double("Large volume fraction");
    p.density                = prm.get_double("Density");
    p.n_particles            = prm.get_integer("Number of particles");
    p.initial_solid_fraction = prm.get_double("Initial solid fraction");
    p.random_seed            = prm.get_integer("Random seed");
    p.overlap_tolerance      = prm.get_double("Overlap tolerance");
    prm.leave_subsection();

    prm.enter_subsection("Contact");
    p.contact.model = prm.get("Model") == "thesis" ? ContactModel::thesis : ContactModel::lammps_hooke_history;
    p.contact.normal_stiffness         = prm.get_double("Normal stiffness");
    p.contact.tangential_stiffness     = prm.get_double("Tangential stiffness ratio") * p.contact.normal_stiffness;
    p.contact.friction                 = prm.get_double("Friction coefficient");
    p.contact.restitution              = prm.get_double("Restitution coefficient");
    p.contact.tangential_damping_ratio = prm.get_double("Tangential damping ratio");
    p.contact.normal_damping_rate      = prm.get_double("Normal damping rate");
    p.contact.tangential_damping_rate  = prm.get_double("Tangential damping rate");
    prm.leave_subsection();

    prm.enter_subsection("Integration");
    p.time_step             = prm.get_double("Time step");
    p.min_steps_per_contact = prm.get_double("Minimum steps per contact");
    p.skin                  = prm.get_double("Neighbor skin");
    p.n_steps               = prm.get_integer("Number of steps");
    p.preparation_strain    = prm.get_double("Preparation strain");
    p.threads               = prm.get_integer("Threads");
    prm.leave_subsection();

    prm.enter_subsection("Loading");
    p.pressure = prm.get_double("Confining pressure");
    p.gravity  = vec(prm.get("Gravity"));
    prm.leave_subsection();

    prm.enter_subsection("Simple shear");
    p.box_x_diameters        = prm.get_double("Box length x");
    p.box_z_diameters        = prm.get_double("Box length z");
    p.impose_inertial_number = prm.get("Control") == "inertial-number";
    p.shear_rate             = prm.get_double("Shear rate");
    p.inertial_number        = prm.get_double("Inertial number");
    p.servo_mean_pressure    = prm.get("Controlled stress") == "mean-pressure";
    prm.leave_subsection();

    prm.enter_subsection("Servo");
    p.servo_gain     = prm.get_double("Gain");
    p.servo_max_rate = prm.get_double("Maximum strain rate");
    prm.leave_subsection();

    prm.enter_subsection("Plane shear");
    p.plane_x_diameters = prm.get_double("Box length x");
    p.plane_z_diameters = prm.get_double("Box length z");
    p.plate_velocity    = prm.get_double("Plate velocity");
    prm.leave_subsection();

    prm.enter_subsection("Annular");
    p.inner_radius           = prm.get_double("Inner radius");
    p.outer_radius           = prm.get_double("Outer radius");
    p.inner_angular_velocity = prm.get_double("Inner angular velocity");
    p.outer_wall_servo       = prm.get("Outer wall") == "pressure";
    p.bottom_angular_velocity = prm.get_double("Bottom angular velocity");
    p.inner_cylinder_with_bottom = prm.get("Inner cylinder") == "with-bottom";
    p.top_plate_rings            = static_cast<unsigned int>(prm.get_integer("Top plate rings"));
    p.top_ring_play              = prm.get_double("Top ring play");
    prm.leave_subsection();

    prm.enter_subsection("LAMMPS");
    p.data_file   = prm.get("Data file");
    p.dump_file   = prm.get("Dump file");
    p.contact_dump_file = prm.get("Contact dump file");
    p.frozen_type = prm.get_integer("Frozen type");
    {
      std::istringstream in(prm.get("Periodic"));
      std::string        item;
      for (int k = 0; k < 3 && std::getline(in, item, ','); ++k)
        p.periodic[k] = item.find("true") != std::string::npos;
    }
    p.gradient_axis = axis(prm.get("Gradient axis"));
    p.flow_axis     = axis(prm.get("Flow axis"));
    prm.leave_subsection();

    prm.enter_subsection("Output");
    p.output_directory     = prm.get("Directory");
    p.sample_interval      = prm.get_integer("Sample interval");
    p.time_series_interval = prm.get_integer("Time series interval");
    p.snapshot_interval    = prm.get_integer("Snapshot interval");
    p.n_bins               = prm.get_integer("Number of bins");
    p.n_z_bins             = prm.get_integer("Number of z bins");
    p.n_blocks             = prm.get_integer("Number of blocks");
    p.averaging_start      = prm.get_double("Averaging start");
    p.steady_window        = prm.get("Window") == "steady";
    p.progress_interval    = prm.get_double("Progress interval");
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    p.checkpoint_file     = prm.get("File");
    p.checkpoint_interval = prm.get_integer("Interval");
    p.restart             = prm.get_bool("Restart");
    p.stop_after_step     = prm.get_integer("Stop after step");
    prm.leave_subsection();

    using core::require;
    require(p.pressure > 0 || p.scene == SceneType::lammps_data || p.scene == SceneType::lammps_dump,
            file, "Loading/Confining pressure", "must be positive");
    require(p.scene != SceneType::lammps_data || !p.data_file.empty(), file, "LAMMPS/Data file",
            "required for Scene = lammps-data");
    require(p.scene != SceneType::lammps_dump || !p.dump_file.empty(), file, "LAMMPS/Dump file",
            "required for Scene = lammps-dump");
    require(p.gradient_axis != p.flow_axis, file, "LAMMPS/Flow axis", "must differ from Gradient axis");
    require((p.scene != SceneType::annular && p.scene != SceneType::annular_bottom) ||
              p.outer_radius > p.inner_radius, file,
            "Annular/Outer radius", "must exceed Inner radius");
    require(p.time_step > 0, file, "Integration/Time step", "must be positive");
    check_generated_scene(p);
    return p;
  }
} // namespace granulo::dem
