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
    double bin_volume = 0;   // summed over samples
    double solid_volume = 0;
    double mass = 0;
    double momentum[3] = {0, 0, 0};
    double mvv[3][3] = {};   // sum m v_a v_b
    double contact[3][3] = {}; // sum f_a d_b of contacts in the bin

    void add(const BinSums &o);
  };

  /// Sample the current state into @p n_bins bins between @p lo and @p hi.
  /// Spheres count in the bin of their centre (mobile spheres only), a
  /// contact in the bin of its contact point; the contact stress is the
  /// volume average sum f (x) d / V of the bin (Christoffersen et al.
  /// 1981), the kinetic stress comes from the velocity fluctuations.
  std::vector<BinSums> sample_bins(const Scene &scene, unsigned int n_bins,
                                   double lo, double hi);

  /// Per-bin quantities of a set of sums (one block or the whole window).
  ///
  /// Stresses are positive in compression (sigma = -(Cauchy stress)), in
  /// the local basis (flow, gradient, neutral) = (x, y, z) of a slab or
  /// (theta, r, z) of the annulus. The definitions are the continuum
  /// model's (DESIGN section 2):
  /// - P = tr(sigma)/3, the mean pressure (contact + kinetic);
  /// - tau = |sigma_flow,gradient| (|sigma_xy|, |sigma_r theta|), the shear
  ///   stress of the flow, and mu = tau / P;
  /// - I = |gamma_dot| d_mean / sqrt(P / rho_p), g = |gamma_dot| / mu;
  /// - further: mu_normal = tau / sigma_gradient,gradient (the ratio to the
  ///   normal stress on the shear planes), tau_bar = sqrt(sigma':sigma'/2)
  ///   with sigma' the deviator, N_1 = sigma_flow - sigma_gradient and
  ///   N_2 = sigma_gradient - sigma_neutral (normal-stress differences,
  ///   compression positive).
  struct BinValues
  {
    double coordinate, phi, velocity[3], fluctuation[3], stress[3][3];
    double P, mu, gamma_dot, I, g;
    double tau, tau_bar, mu_normal, N_1, N_2;
  };

  /// The stress invariants of BinValues from a (symmetrised) stress
  /// tensor, compression positive, in the local basis.
  struct StressMeasures
  {
    double P, tau, mu, tau_bar, mu_normal, N_1, N_2;
  };
  StressMeasures stress_measures(const double stress[3][3]);
  std::vector<BinValues> evaluate_bins(const std::vector<BinSums> &sums,
                                       const ProfileGeometry     &geometry,
                                       double mean_diameter, double density);

  /// Whole-domain values of a sample of several bins: volume fraction and
  /// stresses over the summed volume, the kinetic stress from the velocity
  /// fluctuations about each bin's mean (so that the mean shear flow across
  /// the domain does not count as a kinetic stress). Only phi and the
  /// stress entries are set; velocities and rates are NaN.
  BinValues whole_domain(const std::vector<BinSums> &sums);

  /// Sums of the steady window, split into blocks for error bars.
  class ProfileAccumulator
  {
  public:
    ProfileAccumulator() = default;
    ProfileAccumulator(unsigned int n_bins, unsigned int n_blocks);

    void add(unsigned int block, const std::vector<BinSums> &sample);
    bool empty() const;

    /// profile.csv: coordinate then each quantity with its block error.
    void write_csv(const std::string &file, const ProfileGeometry &geometry,
                   double mean_diameter, double density) const;

    void write(std::ostream &out) const;
    void read(std::istream &in);

    unsigned int n_bins = 0, n_blocks = 0;
    std::vector<BinSums> sums; // n_blocks x n_bins

  };

  /// Mean and standard error of the mean over blocks.
  struct MeanError
  {
    double mean = 0, error = 0;
  };
  MeanError block_mean(const std::vector<double> &values, unsigned int n_blocks);
} // namespace granulo::dem

#endif
