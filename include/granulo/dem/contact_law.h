#ifndef GRANULO_DEM_CONTACT_LAW_H
#define GRANULO_DEM_CONTACT_LAW_H

#include <granulo/dem/vec3.h>

#include <cmath>

namespace granulo::dem
{
  /// Which contact law the force kernel is instantiated with. The law is a
  /// template parameter of the kernel (no virtual call per contact); this
  /// enum is the small runtime switch in front of it.
  enum class ContactModel
  {
    /// Thesis Eq. 3.1: linear spring-dashpot, damping from a restitution
    /// coefficient, no tensile normal force, history rotated rigidly.
    thesis,
    /// LAMMPS pair gran/hooke/history, term for term (damping rates scaled
    /// by the effective mass, tension allowed, history projected), so that
    /// the chute benchmark runs the identical model.
    lammps_hooke_history
  };

  struct ContactParameters
  {
    ContactModel model                = ContactModel::thesis;
    double       normal_stiffness     = 1e5;              // N/m
    double       tangential_stiffness = 2.0 / 7.0 * 1e5;  // N/m
    double       friction             = 0.5;              // mu_p
    /// thesis: normal restitution coefficient in (0,1].
    double restitution = 0.7;
    /// thesis: gamma_t = ratio * gamma_n.
    double tangential_damping_ratio = 0.5;
    /// lammps: gamma_n, gamma_t in 1/time (multiplied by m_eff).
    double normal_damping_rate     = 0;
    double tangential_damping_rate = 0;
  };

  /// Normal damping coefficient (kg/s) of the linear spring-dashpot that
  /// gives restitution e for effective mass m_eff: the classical
  /// gamma_n = 2 sqrt(m_eff k_n) (-ln e) / sqrt(pi^2 + ln^2 e).
  inline double damping_for_restitution(double e, double k_n, double m_eff)
  {
    const double l = std::log(e);
    return 2.0 * std::sqrt(m_eff * k_n) * (-l) / std::sqrt(M_PI * M_PI + l * l);
  }

  /// Duration (s) of a binary collision of two spheres of mass @p m each
  /// (effective mass m/2) under the linear spring-dashpot of @p p; 0 when
  /// the contact is overdamped.
  inline double binary_contact_time(const ContactParameters &p, double m)
  {
    const double m_eff = 0.5 * m;
    const double k     = p.normal_stiffness;
    const double gamma = p.model == ContactModel::thesis ?
                           damping_for_restitution(p.restitution, k, m_eff) :
                           m_eff * p.normal_damping_rate;
    const double w2 = k / m_eff - (gamma / (2 * m_eff)) * (gamma / (2 * m_eff));
    return w2 > 0 ? M_PI / std::sqrt(w2) : 0;
  }

  /// Thesis Eq. 3.1.
  class ThesisSpringDashpot
  {
  public:
    static constexpr bool allows_tension     = false;
    static constexpr bool rotates_history    = true;

    explicit ThesisSpringDashpot(const ContactParameters &p)
      : kn(p.normal_stiffness)
      , kt(p.tangential_stiffness)
      , mu(p.friction)
      // gamma_n ~ sqrt(m_eff): keep the prefactor, one sqrt per contact.
      , gn_per_sqrt_mass(damping_for_restitution(p.restitution, kn, 1.0))
      , gt_per_gn(p.tangential_damping_ratio)
    {}

    void damping(double m_eff, double &gn, double &gt) const
    {
      gn = gn_per_sqrt_mass * std::sqrt(m_eff);
      gt = gt_per_gn * gn;
    }

    double kn, kt, mu;

  private:
    double gn_per_sqrt_mass, gt_per_gn;
  };

  /// LAMMPS gran/hooke/history.
  class LammpsHookeHistory
  {
  public:
    static constexpr bool allows_tension  = true;
    static constexpr bool rotates_history = false;

    explicit LammpsHookeHistory(const ContactParameters &p)
      : kn(p.normal_stiffness)
      , kt(p.tangential_stiffness)
      , mu(p.friction)
      , gamma_n(p.normal_damping_rate)
      , gamma_t(p.tangential_damping_rate)
    {}

    void damping(double m_eff, double &gn, double &gt) const
    {
      gn = m_eff * gamma_n;
      gt = m_eff * gamma_t;
    }

    double kn, kt, mu;

  private:
    double gamma_n, gamma_t;
  };

  /// Per-component select, written so that it if-converts into a blend in
  /// vectorised loops.
  [[gnu::always_inline]] inline Vec3 select(bool c, const Vec3 &a, const Vec3 &b)
  {
    return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
  }

  /// Force of one contact. @p d = x_i - x_j (partner image included),
  /// @p rsq = |d|^2 < (r_i + r_j)^2, @p vr = v_i - v_j, @p shear the
  /// tangential spring (history) of the pair, updated in place. Returns the
  /// force on i in @p f and the torque term @p tor: torque_i -= r_i tor,
  /// torque_j -= r_j tor, force_j -= f.
  ///
  /// Branch free (the conditional parts are computed and selected), so
  /// that the force kernel can evaluate contacts in SIMD lanes
  /// (`#pragma omp simd`); every selected value is the same IEEE operation
  /// sequence as the branchy form, so results do not depend on the lane.
  template <class Law>
  [[gnu::always_inline]] inline void contact_force(const Law &law, const Vec3 &d, double rsq,
                            double ri, double rj, const Vec3 &vr,
                            const Vec3 &wi, const Vec3 &wj, double m_eff,
                            double dt, Vec3 &shear, Vec3 &f, Vec3 &tor)
  {
    const double r      = std::sqrt(rsq);
    const double rinv   = 1.0 / r;
    const double rsqinv = rinv * rinv;

    const double vnnr = dot(vr, d);
    const Vec3   vt   = vr - d * (vnnr * rsqinv);
    const Vec3   wr   = (ri * wi + rj * wj) * rinv;
    // Relative tangential velocity of the contact points.
    const Vec3 vtr = vt + cross(d, wr);

    double gn, gt;
    law.damping(m_eff, gn, gt);
    // Normal force divided by r: spring on the overlap, dashpot on vn.
    double ccel = law.kn * (ri + rj - r) * rinv - gn * vnnr * rsqinv;
    if constexpr (!Law::allows_tension)
      ccel = ccel < 0 ? 0.0 : ccel;

    if constexpr (Law::rotates_history)
      {
        // Rigid rotation of the spring into the current tangent plane (it
        // keeps its length), then the increment of this step.
        const double old_sq    = norm_square(shear);
        const Vec3   projected = shear - d * (dot(shear, d) * rsqinv);
        const double new_sq    = norm_square(projected);
        const Vec3   rescaled  = projected * std::sqrt(old_sq / new_sq);
        shear = select(old_sq > 0, select(new_sq > 0, rescaled, projected), shear);
        shear += vtr * dt;
      }
    else
      {
        // LAMMPS: increment, then drop the normal component.
        shear += vtr * dt;
        shear -= d * (dot(shear, d) * rsqinv);
      }

    const Vec3   fs   = -(law.kt * shear + gt * vtr);
    const double fs2  = norm_square(fs);
    const double fmax = law.mu * std::abs(ccel * r);
    // Coulomb: the spring is shortened so that spring plus dashpot equal
    // the sliding force (without a spring, the tangential force vanishes).
    const bool   sliding = fs2 > fmax * fmax;
    const bool   spring  = (norm_square(shear) != 0) & (law.kt > 0);
    const double ratio   = fmax / std::sqrt(fs2);
    const Vec3   damp    = vtr * (gt / law.kt);
    const Vec3   capped  = ratio * (shear + damp) - damp;
    shear = select(sliding & spring, capped, shear);
    const Vec3 fs_capped = select(spring, fs * ratio, Vec3());
    const Vec3 fs_final  = select(sliding, fs_capped, fs);

    f   = d * ccel + fs_final;
    tor = rinv * cross(d, fs_final);
  }
} // namespace granulo::dem

#endif
