#ifndef GRANULO_FEM_FLUIDITY_FLOOR_H
#define GRANULO_FEM_FLUIDITY_FLOOR_H

namespace granulo::fem
{
  /// Fluidity floor [1/s] of the 1D non-local problem: the source of the
  /// fluidity equation is g_loc(mu, P) + fluidity_floor (Physics::assemble),
  /// so that g >= about 1e-30 1/s (a time scale of 1e30 s) where the
  /// creeping tail would fall further.
  ///
  /// Without it, a deep tail (a gap of thousands of cooperativity lengths:
  /// R_out = 10 R_in at A = 0.05 gives ln g = -3135 at R_out) leaves the
  /// range of doubles (1/g^2 in the Jacobian overflows below g = 1e-154,
  /// 1/g below 1e-308, g is 0 below 1e-324), and before that the tail
  /// decays by 8 e-foldings or more per cell of a mesh made for the band,
  /// where the FE omega cannot follow g and mu = s |grad omega| / g
  /// becomes noise (above mu_s: a spurious source). The shooting's fluidity
  /// solve then failed and the continuation stalled (issue 8, exit 3). With
  /// the floor the tail stops where g reaches 1e-30 1/s, where the cells are
  /// still small, and is flat (benign) beyond.
  ///
  /// The fluidity equation is linear in g, so the floor raises g by at most
  /// 1e-30 1/s and omega by at most 1e-30 mu ln(R_out / R_in) rad/s (plane
  /// shear: 1e-30 mu H m/s): for wall speeds above 1e-20 rad/s this is
  /// below 1e-10 of the speed, and below 1e-20 of it wherever
  /// |v| >= 1e-10 v_wall (the reference comparison's floor). Where g_loc
  /// and g are above 1e-14 1/s it is below their round-off.
  constexpr double fluidity_floor = 1e-30;
} // namespace granulo::fem

#endif
