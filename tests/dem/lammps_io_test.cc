// LAMMPS data and dump readers, and coarse-graining of a dump.

#include <granulo/core/input_error.h>
#include <granulo/dem/lammps_io.h>

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace granulo::dem;

TEST(dem_lammps_io, ReadsSphereDataFileWithVelocities)
{
  Particles p;
  Box       box;
  read_lammps_data(std::string(GRANULO_DEM_TEST_DATA) + "/four_spheres.data", p, box, 2);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_DOUBLE_EQ(box.length.x, 0.02);
  EXPECT_EQ(p.id[1], 2);
  EXPECT_DOUBLE_EQ(p.radius[1], 0.0015);
  // LAMMPS: mass = density * 4/3 pi r^3.
  EXPECT_NEAR(p.mass[1], 2500 * 4.0 / 3.0 * M_PI * std::pow(0.0015, 3), 1e-18);
  EXPECT_DOUBLE_EQ(p.velocity[1].y, 0.2);
  EXPECT_DOUBLE_EQ(p.omega[0].z, 1.0);
  // The frozen type is a wall: no velocity, infinite mass for contacts.
  EXPECT_FALSE(p.is_free(2));
  EXPECT_EQ(p.inv_mass[2], 0.0);
  EXPECT_EQ(norm(p.velocity[2]), 0.0);
}

TEST(dem_lammps_io, UnreadableDataFileIsAnInputErrorNamingTheLine)
{
  Particles p;
  Box       box;
  EXPECT_THROW(read_lammps_data("/nonexistent/file.data", p, box, 2), granulo::core::InputError);
  const std::string bad = test::scratch("bad.data");
  std::ofstream(bad) << "title\n\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n1 1 oops\n";
  try
    {
      read_lammps_data(bad, p, box, 2);
      FAIL();
    }
  catch (const granulo::core::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("bad.data:10"), std::string::npos) << e.what();
    }
}

namespace
{
  /// Volume of the lower bin (z in [0, 5 mm], 10 x 10 mm) open to the
  /// grains: the frozen sphere 3 (centre z = 0.5 mm, radius 1 mm) fills the
  /// slice u = z - 0.5 mm in [-0.5, 1] mm of it, i.e.
  /// pi [a^2 (u + a) - (u^3 + a^3)/3] from u = -0.5 to 1 (a = 1 mm)
  /// = pi (4/3 - 5/24) mm^3 = 1.125 pi mm^3.
  const double lower_bin_volume = 0.01 * 0.01 * 0.005 - 1.125 * M_PI * 1e-9;

  /// Coarse-graining of the two-frame test dump: 2 bins along z, flow
  /// along x, 2 averaging blocks.
  RunParameters two_frame_dump(const std::string &scratch_name)
  {
    RunParameters prm;
    prm.scene            = SceneType::lammps_dump;
    prm.dump_file        = std::string(GRANULO_DEM_TEST_DATA) + "/two_frames.dump";
    prm.gradient_axis    = 2;
    prm.flow_axis        = 0;
    prm.n_bins           = 2;
    prm.n_blocks         = 2;
    prm.output_directory = test::scratch(scratch_name);
    return prm;
  }
} // namespace

// Two frames with known velocities: the binned mean velocity is the average
// over frames of the spheres in each bin (frozen type excluded).
TEST(dem_lammps_io, DumpIsCoarseGrainedFrameByFrame)
{
  RunParameters prm = two_frame_dump("dump-cg");
  ASSERT_TRUE(test::run(prm));
  const auto v   = test::csv_column(prm.output_directory + "/profile.csv", "v_x");
  const auto phi = test::csv_column(prm.output_directory + "/profile.csv", "phi");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0], 0.1, 1e-12);
  EXPECT_NEAR(v[1], 0.4, 1e-12);
  EXPECT_NEAR(phi[0], 4.0 / 3.0 * M_PI * 1e-9 / lower_bin_volume, 1e-9);
}

// Contacts from a LAMMPS local dump: sphere 1 (z = 2 mm) pushed down by 1 N
// from sphere 2 (z = 7 mm); the contact point (z = 4.5 mm) is in the lower
// bin, whose stress is f (x) d / V_bin: s_zz = 1 N * 5 mm / V_bin, 1e4 Pa
// for the whole bin (0.01 x 0.01 x 0.005 m^3), here over the volume left by
// the frozen sphere (the lone mobile sphere there has no fluctuation). In
// the second frame d_x = -2 mm, so f_z d_x / V = 4000 Pa for the whole bin,
// averaged over the two frames and symmetrised: s_xz = 1000 Pa.
TEST(dem_lammps_io, ContactDumpGivesContactStress)
{
  RunParameters prm     = two_frame_dump("dump-contacts");
  prm.contact_dump_file = std::string(GRANULO_DEM_TEST_DATA) + "/two_frames_contacts.dump";
  ASSERT_TRUE(test::run(prm));
  const auto szz = test::csv_column(prm.output_directory + "/profile.csv", "s_zz");
  const auto sxz = test::csv_column(prm.output_directory + "/profile.csv", "s_xz");
  ASSERT_EQ(szz.size(), 2u);
  EXPECT_NEAR(szz[0], 1.0 * 0.005 / lower_bin_volume, 1e-5);
  EXPECT_NEAR(sxz[0], 1000.0 * 5e-7 / lower_bin_volume, 1e-6);
  EXPECT_EQ(test::summary(prm)["contact_stress"], "contacts of the local dump");
}
