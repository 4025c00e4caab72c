#ifndef GRANULO_DEM_RUN_PARAMETERS_H
#define GRANULO_DEM_RUN_PARAMETERS_H

#include <granulo/dem/contact_law.h>
#include <granulo/dem/vec3.h>

#include <array>
#include <cstdint>
#include <string>

namespace granulo::dem
{
  enum class SceneType
  {
    simple_shear,
    plane_shear_gravity,
    annular,
    annular_bottom,
    lammps_data,
    lammps_dump
  };

  enum class SizeDistribution
  {
    mono,
    bidisperse,
    polydisperse
  };

  /// Everything a DEM run reads, as plain values. parameters.cc fills it
  /// from the ParameterHandler (and documents every entry); tests build it
  /// directly.
  struct RunParameters
  {
    std::string prm_file = "<test>";
    SceneType   scene    = SceneType::simple_shear;

    // Particles
    SizeDistribution sizes                 = SizeDistribution::bidisperse;
    double           small_diameter        = 0.002;
    double           large_diameter        = 0.003;
    double           large_volume_fraction = 0.5;
    double           density               = 2500;
    unsigned int     n_particles           = 2000;
    double           initial_solid_fraction = 0.3;
    unsigned int     random_seed           = 1;
    double           overlap_tolerance     = 0.01;

    // Contact and integration
    ContactParameters contact;
    double            time_step               = 1e-6;
    double            min_steps_per_contact   = 10;
    double            skin                    = 0.1; // of the largest diameter
    std::uint64_t     n_steps                 = 100000;
    /// Nominal shear strain of the preparation stage before the n_steps.
    double            preparation_strain      = 1;
    unsigned int      threads                 = 0;

    // Loading
    Vec3   gravity;
    double pressure = 1e4;

    // Simple shear (Lees–Edwards)
    double box_x_diameters = 8, box_z_diameters = 8;
    bool   impose_inertial_number = true;
    double shear_rate             = 50;
    double inertial_number        = 0.1;
    /// The box servo holds the mean pressure tr(sigma)/3 (true) or sigma_yy.
    bool   servo_mean_pressure    = true;
    double servo_gain             = 0.3;
    double servo_max_rate         = 1.0; // in shear rates

    // Plane shear between rough walls
    double plane_x_diameters = 10, plane_z_diameters = 6, plane_gap_diameters = 15;
    double plate_velocity = 0.1;

    // Annular shear cell
    double inner_radius = 0.02, outer_radius = 0.035, cell_height = 0.012;
    double inner_angular_velocity = 5;
    bool   outer_wall_servo = false;
    /// annular-bottom: angular velocity of the rough bottom plate.
    double bottom_angular_velocity = 2;
    /// annular-bottom: the inner cylinder turns with the bottom plate.
    bool   inner_cylinder_with_bottom = false;
    /// annular-bottom: the top plate is this many concentric rings, each
    /// carrying the confining pressure over its own share of the annulus
    /// (1: one rigid plate).
    unsigned int top_plate_rings = 1;
    /// annular-bottom: how far neighbouring rings may move apart along z
    /// (small diameters) before they move together.
    double top_ring_play = 0.5;

    // LAMMPS interoperability
    std::string         data_file, dump_file, contact_dump_file;
    int                 frozen_type = 2;
    std::array<bool, 3> periodic{{true, true, false}};
    int                 gradient_axis = 2, flow_axis = 0;

    // Output
    std::string   output_directory = "dem-output";
    unsigned int  sample_interval = 100, time_series_interval = 100;
    unsigned int  snapshot_interval = 0;
    unsigned int  n_bins = 10, n_blocks = 10;
    /// annular-bottom: bins along z (the profile is an (r, z) grid).
    unsigned int  n_z_bins = 1;
    double        averaging_start = 0.5;
    /// Choose the window start by the steadiness test (else: the whole
    /// sampled part from averaging_start, e.g. for early-time transients).
    bool          steady_window = true;
    double        progress_interval = 10; // seconds of wall time

    // Checkpoints
    std::string   checkpoint_file;
    std::uint64_t checkpoint_interval = 0;
    bool          restart             = false;
    std::int64_t  stop_after_step     = -1;
  };
} // namespace granulo::dem

#endif
