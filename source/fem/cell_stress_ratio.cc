#include <granulo/fem/cell_stress_ratio.h>

#include <cmath>

namespace granulo::fem
{
  CellStressRatio::CellStressRatio(const double width)
    : variance_scale(width * width / 12.)
  {}

  void CellStressRatio::reinit(const std::vector<double>              &mu,
                               const std::vector<double>              &h,
                               const std::vector<double>              &JxW,
                               const std::vector<std::vector<double>> *dmu,
                               const std::vector<std::vector<double>> *shape_h)
  {
    const unsigned int n_q = mu.size();
    mu_c                   = mu;
    c                      = 1.;
    mean_mu                = 0.;
    if (dmu)
      dmu_c = *dmu;
    if (variance_scale == 0.)
      return;

    double W = 0., mean_h = 0.;
    for (unsigned int q = 0; q < n_q; ++q)
      {
        W += JxW[q];
        mean_mu += JxW[q] * mu[q];
        mean_h += JxW[q] * h[q];
      }
    mean_mu /= W;
    mean_h /= W;
    double V = 0.;
    for (unsigned int q = 0; q < n_q; ++q)
      V += JxW[q] * (h[q] - mean_h) * (h[q] - mean_h);
    V /= W;
    const double ratio = V / variance_scale;
    c                  = 1. / (1. + ratio * ratio);
    const double dc_dV = -2. * ratio / variance_scale * c * c;
    for (unsigned int q = 0; q < n_q; ++q)
      mu_c[q] = c * mu[q] + (1. - c) * mean_mu;

    if (!dmu)
      return;
    const unsigned int n_j = (*dmu)[0].size();
    mean_derivative.assign(n_j, 0.);
    variance_derivative.assign(n_j, 0.);
    for (unsigned int q = 0; q < n_q; ++q)
      for (unsigned int j = 0; j < n_j; ++j)
        {
          mean_derivative[j] += JxW[q] * (*dmu)[q][j];
          // the term of d mean_h / d u_j vanishes: sum (h - mean_h) = 0
          variance_derivative[j] +=
            2. * JxW[q] * (h[q] - mean_h) * (*shape_h)[j][q];
        }
    for (unsigned int j = 0; j < n_j; ++j)
      {
        mean_derivative[j] /= W;
        variance_derivative[j] /= W;
      }
    for (unsigned int q = 0; q < n_q; ++q)
      for (unsigned int j = 0; j < n_j; ++j)
        dmu_c[q][j] = c * (*dmu)[q][j] + (1. - c) * mean_derivative[j] +
                      (mu[q] - mean_mu) * dc_dV * variance_derivative[j];
  }
} // namespace granulo::fem
