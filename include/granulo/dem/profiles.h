#ifndef GRANULO_DEM_PROFILES_H
#define GRANULO_DEM_PROFILES_H

#include <granulo/dem/scene.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace granulo::dem
{
  /// Raw sums of one bin in one sample. Vectors and tensors are in the
  /// local basis (flow, gradient, neutral) of the profile geometry.
  struct BinSums
  {
    double samples = 0;
    double lo = 0, hi = 0;   // bin bounds, summed over samples
    double z_lo = 0, z_hi = 0; // bounds along z of a 2D (r, z) grid, summed
    double bin_volume = 0;   // summed over samples, wall spheres' volume off
    double solid_volume = 0;
    double mass = 0;
    double momentum[3] = {0, 0, 0};
    double mvv[3][3] = {};   // sum m v_a v_b
    // Moments of the centres' offsets delta from the bin centre along the
    // bin coordinates (0: gradient; 1: the second coordinate of a 2D grid,
    // zero in 1D): sum m delta_c, sum m delta_c delta_e, sum m v_a delta_c.
    // The kinetic stress is taken about the mean flow fitted linearly in
    // delta over the bin (see kinetic_stress()).
    double m_delta[2] = {0, 0};
    double m_delta2[2][2] = {};
    double mv_delta[3][2] = {};
    double contact[3][3] = {}; // sum f_a d_b of contacts in the bin
    // The large species (radius above Scene::large_radius).
    double solid_volume_large = 0;
    double mass_large         = 0;
    double momentum_large[3]  = {0, 0, 0};

    void add(const BinSums &o);
  };

  /// Sample the current state into @p n_bins bins between @p lo and @p hi
  /// along the gradient; with geometry.n_z_bins > 1 (cylindrical only)
  /// into an (r, z) grid of n_bins x n_z_bins bins, along z between
  /// profile_z_bounds(), bin k = k_z * n_bins + k_r. A sphere's volume is
  /// then split with the product of its fractions in the r and z slices
  /// (exact marginals, the corners approximate).
  /// Mass, momentum and kinetic stress count in the bin of a sphere's
  /// centre (mobile spheres only), a contact in the bin of its contact
  /// point; the solid volume of a sphere is split among the bins it
  /// overlaps (sliced by the bin faces), and the volume of glued wall
  /// spheres inside a bin is taken off the bin's volume (so phi and the
  /// stresses near a rough wall refer to the space the grains can use). The
  /// contact stress is the volume average sum f (x) d / V of the bin
  /// (Christoffersen et al. 1981), the kinetic stress comes from the
  /// velocity fluctuations.
  std::vector<BinSums> sample_bins(const Scene &scene, unsigned int n_bins,
                                   double lo, double hi);

  /// Kinetic stress sum m u (x) u of a bin (not divided by its volume),
  /// u = v - (V + G delta) the velocity about the bin's mean flow, V the
  /// mass-weighted mean velocity and G the gradient of the least-squares
  /// linear fit of v in the offset delta of the centres within the bin:
  /// sum m v v - M V V - C D^-1 C^T with C = sum m (v - V)(delta - mean)
  /// and D = sum m (delta - mean)(delta - mean). This is the continuum's
  /// kinetic stress (momentum flux about the local mean velocity field,
  /// DESIGN section 4): about the bin's mean velocity alone, the mean shear
  /// across a bin of width h would count as rho_p phi gamma_dot^2 h^2 / 12
  /// of sigma_flow,flow (P higher by rho_p phi gamma_dot^2 h^2 / 36).
  void kinetic_stress(const BinSums &sums, double kinetic[3][3]);

  /// What one wall group feels and how the grains next to it move, summed
  /// over samples. Forces are those of the grains on the wall's spheres;
  /// "grains next to the wall" are the mobile spheres touching one of them.
  struct WallSums
  {
    double samples = 0;
    double surface = 0;       // radius (annulus) or height of the wall surface facing the grains
    double area = 0;          // its area
    double arm = 0;           // lever arm of its shear stress about the axis (annulus; plates: 2/3 (b^3 - a^3)/(b^2 - a^2))
    double normal_force = 0;  // along the wall normal pointing away from the grains
    double flow_force = 0;    // along the flow (plane walls)
    double torque = 0;        // about the cell axis (annulus), N m
    double grains = 0;        // number of grains touching
    double grain_mass = 0;
    double grain_momentum = 0; // sum m v_flow of the grains touching
    double wall_momentum = 0;  // sum m v_wall,flow at those grains

    void add(const WallSums &o);
  };

  /// Sample the wall groups of @p scene (empty without a neighbour list).
  std::vector<WallSums> sample_walls(const Scene &scene);

  /// Per-bin quantities of a set of sums (one block or the whole window).
  ///
  /// Stresses are positive in compression (sigma = -(Cauchy stress)), in
  /// the local basis (flow, gradient, neutral) = (x, y, z) of a slab or
  /// (theta, r, z) of the annulus. The definitions are the continuum
  /// model's (DESIGN section 2):
  /// - P = tr(sigma)/3, the mean pressure (contact + kinetic);
  /// - tau = |sigma_flow,gradient| (|sigma_xy|, |sigma_r theta|), the shear
  ///   stress of the flow, and mu = tau / P; on an (r, z) grid
  ///   tau = |sigma_theta| = sqrt(sigma_r theta^2 + sigma_z theta^2) and
  ///   gamma_dot = r |grad omega| (DESIGN section 2), both >= 0;
  /// - I = |gamma_dot| d_mean / sqrt(P / rho_p), g = |gamma_dot| / mu;
  /// - further: mu_normal = tau / sigma_gradient,gradient (the ratio to the
  ///   normal stress on the shear planes), tau_bar = sqrt(sigma':sigma'/2)
  ///   with sigma' the deviator, N_1 = sigma_flow - sigma_gradient and
  ///   N_2 = sigma_gradient - sigma_neutral (normal-stress differences,
  ///   compression positive).
  struct BinValues
  {
    double coordinate, z, phi, velocity[3], fluctuation[3], stress[3][3];
    double P, mu, gamma_dot, I, g;
    double tau, tau_bar, mu_normal, N_1, N_2;
    /// Bidisperse: volume fraction of the large species phi_L, its share of
    /// the solid c_L = phi_L / phi, and each species' mean velocity along
    /// the gradient relative to the mixture's (mass-weighted), the
    /// segregation velocities w_L, w_S (NaN where a species is absent).
    double phi_large, c_large, w_large, w_small;
  };

  /// The stress invariants of BinValues from a (symmetrised) stress
  /// tensor, compression positive, in the local basis.
  struct StressMeasures
  {
    double P, tau, mu, tau_bar, mu_normal, N_1, N_2;
  };
  StressMeasures stress_measures(const double stress[3][3], bool two_dimensional = false);
  std::vector<BinValues> evaluate_bins(const std::vector<BinSums> &sums,
                                       const ProfileGeometry     &geometry,
                                       double mean_diameter, double density);

  /// Whole-domain values of a sample of several bins: volume fraction and
  /// stresses over the summed volume, the kinetic stress about each bin's
  /// mean flow (kinetic_stress(), so that the mean shear flow across the
  /// domain does not count as a kinetic stress). Only phi and the
  /// stress entries are set; velocities and rates are NaN.
  BinValues whole_domain(const std::vector<BinSums> &sums);

  /// Linear trend of a sequence of block means (block index as abscissa):
  /// `drift` is the change of the fitted line from the first to the last
  /// block, `error` its standard error from the scatter of the block means
  /// about the line. Steady: |drift| <= 2 error (needs 3 blocks or more).
  struct Trend
  {
    double mean = 0, drift = 0, error = 0;
    bool   steady = true;
  };
  Trend linear_trend(const std::vector<double> &block_means);

  /// Sums of the sampled part of a run in consecutive segments of equal
  /// numbers of samples; the averaging window is a tail of segments
  /// [first, n_segments), cut into n_blocks blocks of consecutive segments
  /// for the error bars.
  class ProfileAccumulator
  {
  public:
    ProfileAccumulator() = default;
    ProfileAccumulator(unsigned int n_bins, unsigned int n_blocks, unsigned int n_segments);

    void add(unsigned int segment, const std::vector<BinSums> &sample);
    void add_walls(unsigned int segment, const std::vector<WallSums> &sample);
    bool empty() const;

    /// Wall sums of the blocks of the window from segment @p first.
    std::vector<std::vector<WallSums>> window_wall_blocks(unsigned int first) const;

    /// The blocks of the window from segment @p first (those with samples).
    std::vector<std::vector<BinSums>> window_blocks(unsigned int first) const;

    /// profile.csv of the window from segment @p first: coordinate then
    /// each quantity with its block error. @p window_duration (s) gives
    /// each bin's mean displacement along the flow over the window.
    void write_csv(const std::string &file, const ProfileGeometry &geometry,
                   double mean_diameter, double density, unsigned int first,
                   double window_duration) const;

    void write(std::ostream &out) const;
    void read(std::istream &in);

    unsigned int n_bins = 0, n_blocks = 0, n_segments = 0, n_walls = 0;
    std::vector<BinSums>  sums;  // n_segments x n_bins
    std::vector<WallSums> walls; // n_segments x n_walls
  };

  /// The steadiness test of the averaging window: the earliest tail of
  /// segments, from a start among [0, n_segments - min_segments], whose
  /// block means of the whole-domain phi, P and mu all show no linear
  /// trend beyond their errors (Trend::steady). If none passes, the
  /// shortest window, marked not steady.
  struct WindowChoice
  {
    unsigned int first  = 0;
    bool         tested = false; // fewer than 3 blocks: no test possible
    bool         steady = true;
    Trend        phi, P, mu;
  };
  WindowChoice choose_steady_window(const ProfileAccumulator &profile, unsigned int min_segments);

  /// Mean and standard error of the mean over blocks.
  struct MeanError
  {
    double mean = 0, error = 0;
  };
  MeanError block_mean(const std::vector<double> &values, unsigned int n_blocks);
} // namespace granulo::dem

#endif
