// Geometry/Type = mesh file against the built-in scenes: the Gmsh meshes of
// meshes/annulus.geo and meshes/split-bottom.geo, generated with the cell
// counts of the built-in meshes (16 x 8 here, tests/fem/meshes/), give the
// same mesh up to Gmsh's own evaluation of the geometric progression of
// the graded cells (vertices within ~1e-9 relative of GridGenerator's),
// the same walls and the same junction ramps, so the wall torques and the
// top profile must agree to far better than the discretisation error: we
// ask 1e-6 relative (measured: up to a few 1e-8). Also: the extent, H and the
// walls completed from the mesh.

#include <granulo/fem/steady_solver.h>

#include "read_problem_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace granulo::fem;
using granulo::fem::testing::read_prm;

namespace
{
  struct Result
  {
    std::map<std::string, double> torques;
    std::vector<PointValues>      profile;
    unsigned int                  n_dofs;
  };

  Result solve(const ProblemParameters &p)
  {
    SteadySolver<2> solver(p);
    solver.setup();
    const SolveReport report = solver.solve();
    EXPECT_TRUE(report.converged) << report.failure_reason;
    return {solver.wall_loads(), solver.profile(), solver.n_dofs()};
  }

  void expect_same(const Result &built_in, const Result &mesh_file)
  {
    EXPECT_EQ(built_in.n_dofs, mesh_file.n_dofs);
    ASSERT_EQ(built_in.torques.size(), mesh_file.torques.size());
    double largest = 0;
    for (const auto &[wall, torque] : built_in.torques)
      largest = std::max(largest, std::abs(torque));
    double worst = 0;
    for (const auto &[wall, torque] : built_in.torques)
      {
        ASSERT_TRUE(mesh_file.torques.count(wall)) << wall;
        EXPECT_NEAR(mesh_file.torques.at(wall), torque, 1e-6 * largest) << wall;
        worst = std::max(worst, std::abs(mesh_file.torques.at(wall) - torque) / largest);
      }
    ASSERT_EQ(built_in.profile.size(), mesh_file.profile.size());
    double v_max = 0;
    for (const auto &v : built_in.profile)
      v_max = std::max(v_max, std::abs(v.velocity));
    ASSERT_GT(v_max, 0.);
    double worst_v = 0, worst_g = 0;
    for (std::size_t i = 0; i < built_in.profile.size(); ++i)
      {
        const auto &a = built_in.profile[i], &b = mesh_file.profile[i];
        EXPECT_NEAR(b.coordinate, a.coordinate, 1e-8 * a.coordinate);
        EXPECT_NEAR(b.velocity, a.velocity, 1e-6 * v_max) << "r = " << a.coordinate;
        EXPECT_NEAR(b.g, a.g, 1e-6 * a.g) << "r = " << a.coordinate;
        worst_v = std::max(worst_v, std::abs(b.velocity - a.velocity) / v_max);
        worst_g = std::max(worst_g, std::abs(b.g - a.g) / a.g);
      }
    std::cout << "largest relative differences: torques " << worst << ", v_theta " << worst_v
              << ", g " << worst_g << std::endl;
  }

  const std::vector<std::string> coarse = {"Discretization/Number of cells=16",
                                           "Discretization/Number of cells along z=8",
                                           "Mesh refinement/Type=fixed"};
} // namespace

TEST(MeshFile, ExtentAndWallsComeFromTheMesh)
{
  const auto p = read_prm("prm/mesh-file-annulus.prm", {});
  EXPECT_DOUBLE_EQ(p.geometry.inner_radius, 0.06);
  EXPECT_DOUBLE_EQ(p.geometry.outer_radius, 0.12);
  EXPECT_DOUBLE_EQ(p.geometry.height, 0.04);
  ASSERT_EQ(p.mesh_boundaries.walls.size(), 3u);
  EXPECT_EQ(p.mesh_boundaries.walls[0].first, "inner");
  EXPECT_EQ(p.mesh_boundaries.walls[0].second, 1.);
  // meshes/annulus.geo: physical curves inner = 1, outer = 2, bottom = 3, top = 4
  EXPECT_EQ(p.mesh_boundaries.wall_ids, (std::vector<unsigned int>{1, 2, 3}));
  EXPECT_EQ(p.mesh_boundaries.profile_id, 4u);   // the top, the highest face
  EXPECT_EQ(p.mesh_boundaries.reference_id, 2u); // outer: the first wall at rest
  EXPECT_FALSE(p.boundary.top_plate);
}

TEST(MeshFile, AnnulusReproducesTheBuiltInScene)
{
  // free surface under gravity, rough bottom, inner cylinder at 1 rad/s,
  // ramps of 3 d where the bottom meets the cylinders
  auto mesh_overrides = coarse;
  mesh_overrides.push_back("Geometry/Mesh file=tests/fem/meshes/annulus-16x8.msh");
  expect_same(solve(read_prm("prm/annulus-2d.prm", coarse)),
              solve(read_prm("prm/mesh-file-annulus.prm", mesh_overrides)));
}

TEST(MeshFile, AnnulusWithTopPlateReproducesTheBuiltInScene)
{
  // a confining top plate turning at 0.5 rad/s: a fourth wall, no surcharge
  auto built_in = coarse;
  for (const auto &o : {"Boundary conditions/Top surface=plate", "Loading/Confining pressure=1e3",
                        "Boundary conditions/Top plate angular velocity=0.5"})
    built_in.push_back(o);
  auto mesh = coarse;
  for (const auto &o :
       {"Geometry/Mesh file=tests/fem/meshes/annulus-16x8.msh", "Loading/Confining pressure=1e3",
        "Boundary conditions/Mesh file/Walls=inner: 1, outer: 0, bottom: 0, top: 0.5",
        "Boundary conditions/Mesh file/Traction-free boundaries="})
    mesh.push_back(o);
  const auto p = read_prm("prm/mesh-file-annulus.prm", mesh);
  EXPECT_TRUE(p.boundary.top_plate);
  const Result a = solve(read_prm("prm/annulus-2d.prm", built_in));
  EXPECT_EQ(a.torques.size(), 4u);
  expect_same(a, solve(p));
}

TEST(MeshFile, SplitBottomReproducesTheBuiltInScene)
{
  // the ramp at the split is centred on it (disc and ring in line), those
  // at the cylinders lie on the bottom. Grains of 2 mm (ramps of 6 mm):
  // with the example's 0.3 mm neither scene converges yet on 16 x 8 cells
  // (README, Known limits).
  auto built_in = coarse;
  built_in.push_back("Material/Grain diameter=0.002");
  auto mesh = built_in;
  mesh.push_back("Geometry/Mesh file=tests/fem/meshes/split-bottom-16x8.msh");
  const Result a = solve(read_prm("prm/split-bottom.prm", built_in));
  EXPECT_EQ(a.torques.size(), 4u);
  expect_same(a, solve(read_prm("prm/mesh-file-split-bottom.prm", mesh)));
}

TEST(MeshFile, SlopedBottomCellBalancesItsTorques)
{
  // a cell no built-in scene makes: the reactions of the three walls sum to
  // zero at the converged solution (as TwoDimensional.*TorquesBalance)
  const auto p = read_prm("prm/mesh-file-annulus.prm",
                          {"Geometry/Mesh file=tests/fem/meshes/sloped-bottom.msh"});
  EXPECT_DOUBLE_EQ(p.geometry.height, 0.04);
  const Result r = solve(p);
  ASSERT_EQ(r.torques.size(), 3u);
  double sum = 0, largest = 0;
  for (const auto &[wall, torque] : r.torques)
    {
      sum += torque;
      largest = std::max(largest, std::abs(torque));
    }
  EXPECT_GT(r.torques.at("inner"), 0.);
  EXPECT_LT(std::abs(sum), 1e-9 * largest);
  EXPECT_EQ(r.profile.size(), 12u * 2 + 1); // degree 2 along the 12 top faces
}
