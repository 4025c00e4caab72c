#ifndef GRANULO_FEM_CELL_STRESS_RATIO_H
#define GRANULO_FEM_CELL_STRESS_RATIO_H

#include <vector>

namespace granulo::fem
{
  /// The stress ratio that the fluidity source (g_loc(mu), 1/xi^2(mu)) of a
  /// cell sees, from the pointwise mu(q) = s |grad omega| / g(q).
  ///
  /// Why: in a zone that creeps (or turns rigidly with a wall) g decays
  /// with the cooperativity length xi, so a cell several xi wide holds a g
  /// that varies by many e-folds, while grad omega (a polynomial) cannot
  /// follow it. The Galerkin omega equation still gets the cell's flux
  /// right on average (in 1D with linear omega: the mean of the pointwise
  /// viscosity times the constant omega'), so the cell MEAN of mu(q) is the
  /// stress ratio of the cell, while mu(q) itself swings about it by the
  /// variation of g (measured on the split-bottom cell at A = 0.37 on 1 mm
  /// cells: mu = 0.03 .. 0.36 within a millimetre of a region turning
  /// rigidly with the outer ring, against mu_s = 0.38); as A falls the
  /// swing crosses mu_s and the spurious source stalls Newton. So
  ///   mu_c(q) = c mu(q) + (1 - c) mean_K(mu),   c = 1 / (1 + (V / V_0)^2),
  /// V the variance of h = ln g over the cell's quadrature points, V_0 =
  /// w^2 / 12 for a width w in e-folds (the variance of an h that changes
  /// linearly by w across the cell). In a resolved cell V ~ (h_K |grad
  /// h|)^2 and 1 - c = O(h_K^4), so the order of convergence is kept for
  /// degrees up to 3; w = 0 switches it off (mu_c = mu).
  class CellStressRatio
  {
  public:
    /// @p width: w in e-folds (0: off).
    explicit CellStressRatio(double width);

    /// @p mu: mu(q) at the cell's quadrature points; @p h: ln g there;
    /// @p JxW: the quadrature weights; @p dmu (optional): dmu[q][j] =
    /// d mu(q) / d u_j over the cell's dofs, @p shape_h: shape_h[j][q] the
    /// value at q of the j-th shape function if it is an h one, else 0.
    void reinit(const std::vector<double>              &mu,
                const std::vector<double>              &h,
                const std::vector<double>              &JxW,
                const std::vector<std::vector<double>> *dmu,
                const std::vector<std::vector<double>> *shape_h);

    double value(const unsigned int q) const { return mu_c[q]; }
    /// mu_c at any point of the cell whose pointwise stress ratio is @p mu
    /// (output points): c mu + (1 - c) mean_K(mu), with the c and the mean
    /// of the last reinit; equal to value(q) at its quadrature points.
    double at(const double mu) const { return c * mu + (1. - c) * mean_mu; }
    /// d mu_c(q) / d u_j (after reinit with @p dmu).
    double derivative(const unsigned int q, const unsigned int j) const
    {
      return dmu_c[q][j];
    }
    bool active() const { return variance_scale > 0.; }

  private:
    double                           variance_scale;
    double                           c = 1., mean_mu = 0.;
    std::vector<double>              mu_c;
    std::vector<std::vector<double>> dmu_c;
    std::vector<double>              mean_derivative, variance_derivative;
  };
} // namespace granulo::fem

#endif
