// Determinism across thread counts, bit-identical restart, and bad input
// through the executable.

#include <granulo/core/input_error.h>

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace granulo::dem;

// Pair forces go to a per-pair buffer and every particle sums its pairs in
// list order, so the trajectory does not depend on thread scheduling.
TEST(dem_reliability, OneAndTwoThreadsGiveBitIdenticalResults)
{
  auto one     = test::small_simple_shear("threads-1");
  one.n_steps  = 2000;
  auto two     = one;
  two.threads  = 2;
  two.output_directory = test::scratch("threads-2");
  ASSERT_TRUE(test::run(one));
  ASSERT_TRUE(test::run(two));
  EXPECT_EQ(test::summary(one)["threads"], 1);
  EXPECT_EQ(test::summary(two)["threads"], 2);
  EXPECT_EQ(test::summary(one)["state_hash"], test::summary(two)["state_hash"]);
  EXPECT_EQ(test::read_text(one.output_directory + "/profile.csv"),
            test::read_text(two.output_directory + "/profile.csv"));
  EXPECT_EQ(test::read_text(one.output_directory + "/timeseries.csv"),
            test::read_text(two.output_directory + "/timeseries.csv"));
}

// A run with a preparation stage of 0.05 strain (500 steps), stopped at
// step 2700 (between checkpoints and inside the averaging window) and
// restarted from its checkpoint ends exactly as the uninterrupted run.
TEST(dem_reliability, RestartFromCheckpointIsBitIdentical)
{
  auto whole                = test::small_simple_shear("whole");
  whole.checkpoint_interval = 500;
  whole.preparation_strain  = 0.05;
  ASSERT_TRUE(test::run(whole));

  auto part            = whole;
  part.output_directory = test::scratch("restarted");
  part.checkpoint_file  = test::scratch("restarted.checkpoint");
  part.stop_after_step  = 2700;
  std::filesystem::remove_all(part.output_directory);
  std::filesystem::remove(part.checkpoint_file);
  ASSERT_FALSE(test::run(part));
  EXPECT_FALSE(std::filesystem::exists(part.output_directory)); // nothing half-written
  part.stop_after_step = -1;
  part.restart         = true;
  ASSERT_TRUE(test::run(part));

  EXPECT_EQ(test::summary(whole)["state_hash"], test::summary(part)["state_hash"]);
  EXPECT_EQ(test::read_text(whole.output_directory + "/profile.csv"),
            test::read_text(part.output_directory + "/profile.csv"));
  EXPECT_EQ(test::read_text(whole.output_directory + "/timeseries.csv"),
            test::read_text(part.output_directory + "/timeseries.csv"));
}

namespace
{
  struct Outcome
  {
    int         status;
    std::string message;
  };

  /// Run `granulo dem` on @p prm_text with @p extra arguments.
  Outcome granulo_dem(const std::string &name, const std::string &prm_text,
                      const std::string &extra = "")
  {
    const std::string prm = test::scratch(name + ".prm");
    const std::string err = test::scratch(name + ".stderr");
    std::ofstream(prm) << prm_text;
    const std::string cmd = std::string(GRANULO_EXECUTABLE) + " dem " + prm + " " + extra +
                            " > /dev/null 2> " + err;
    const int status = std::system(cmd.c_str());
    return {status, test::read_text(err)};
  }

  std::string with_output(const std::string &dir, const std::string &body)
  {
    return body + "subsection Output\n  set Directory = " + dir +
           "\n  set Progress interval = 0\nend\nsubsection Integration\n  set Number of steps = 10\n"
           "  set Threads = 1\nend\n";
  }

  void expect_refused(const std::string &name, const std::string &body, const std::string &needle,
                      const std::string &extra = "")
  {
    const std::string dir = test::scratch(name + "-out");
    std::filesystem::remove_all(dir);
    const auto r = granulo_dem(name, with_output(dir, body), extra);
    EXPECT_NE(r.status, 0) << name;
    EXPECT_NE(r.message.find(needle), std::string::npos) << name << ": " << r.message;
    // One line, starting with the program name.
    EXPECT_EQ(r.message.rfind("granulo: error: ", 0), 0u) << r.message;
    EXPECT_EQ(r.message.find('\n'), r.message.size() - 1) << r.message;
    EXPECT_FALSE(std::filesystem::exists(dir)) << name;
  }
} // namespace

TEST(dem_reliability, BadInputEndsWithOneLineErrorAndNoOutput)
{
  expect_refused("unknown-entry", "subsection Contact\n  set Stiffnes = 3\nend\n", "Stiffnes");
  expect_refused("unknown-override", "", "Frobnicate", "--set Contact/Frobnicate=1");
  expect_refused("large-step", "subsection Contact\nend\n", "Integration/Time step",
                 "--set Integration/Time\\ step=1e-5");
  expect_refused("small-box", "subsection Simple shear\n  set Box length x = 1.5\nend\n",
                 "smaller than two diameters");
  expect_refused("missing-lammps",
                 "set Scene = lammps-data\nsubsection LAMMPS\n  set Data file = /nonexistent.data\nend\n",
                 "/nonexistent.data: cannot open");
  expect_refused("overlap",
                 "set Scene = lammps-data\nsubsection LAMMPS\n  set Data file = " +
                   std::string(GRANULO_DEM_TEST_DATA) +
                   "/overlapping.data\n  set Periodic = false, false, false\nend\n"
                   "subsection Integration\n  set Time step = 1e-7\nend\n",
                 "overlap by");
}

// A checkpoint of an older layout (layout 1: the simulation's magic right
// after the run magic, no layout word) is refused with a message that says
// so, not read as garbage.
TEST(dem_reliability, CheckpointOfAnOlderLayoutIsRefused)
{
  auto prm            = test::small_simple_shear("old-layout");
  prm.restart         = true;
  const std::uint64_t words[2] = {0x4e55524d454447ull, 0x314b434d454447ull};
  std::ofstream(prm.checkpoint_file, std::ios::binary)
    .write(reinterpret_cast<const char *>(words), sizeof(words));
  try
    {
      test::run(prm);
      FAIL() << "old checkpoint accepted";
    }
  catch (const granulo::core::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("checkpoint layout 1"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("without Checkpoint/Restart"), std::string::npos)
        << e.what();
    }
}
