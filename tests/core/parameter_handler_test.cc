// granulo's own reader of deal.II-format parameter files: the format,
// the one-line messages, overrides and input-file paths.

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_handler.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using granulo::core::InputError;
using granulo::core::ParameterHandler;
namespace Patterns = granulo::core::Patterns;

namespace
{
  void declare(ParameterHandler &prm)
  {
    prm.declare_entry("Scene", "simple-shear", Patterns::Selection("simple-shear|annular"), "scene");
    prm.enter_subsection("Particles");
    prm.declare_entry("Density", "2500", Patterns::Double(0), "kg/m^3");
    prm.declare_entry("Large volume fraction", "0.5", Patterns::Double(0, 1), "in [0,1]");
    prm.declare_entry("Number of particles", "2000", Patterns::Integer(1), "count");
    prm.leave_subsection();
    prm.enter_subsection("Loading");
    prm.declare_entry("Gravity", "0, 0, 0", Patterns::List(Patterns::Double(), 3, 3), "m/s^2");
    prm.enter_subsection("Inner");
    prm.declare_entry("Flag", "false", Patterns::Bool(), "flag");
    prm.leave_subsection();
    prm.leave_subsection();
    prm.enter_subsection("LAMMPS");
    prm.declare_entry("Data file", "", Patterns::FileName(), "input");
    prm.declare_entry("Label", "", Patterns::Anything(), "text");
    prm.leave_subsection();
  }

  /// Read @p text as the file "test.prm" in folder "cases"; returns the
  /// message of the InputError, or "" if none was thrown.
  std::string read(ParameterHandler &prm, const std::string &text)
  {
    std::istringstream in(text);
    try
      {
        prm.parse_input(in, "cases/test.prm", "cases");
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  std::string get(ParameterHandler &prm, const std::string &section, const std::string &name)
  {
    if (!section.empty())
      prm.enter_subsection(section);
    const std::string v = prm.get(name);
    if (!section.empty())
      prm.leave_subsection();
    return v;
  }
} // namespace

TEST(core_parameter_handler, ReadsTheDealIIFormat)
{
  ParameterHandler prm;
  declare(prm);
  EXPECT_EQ(read(prm, "# a comment\n"
                      "set Scene = annular   # trailing comment\n"
                      "subsection Particles\n"
                      "\tset Density    =   1200\n"
                      "  SET Number of particles = 12\n"
                      "end\n"
                      "subsection Loading\n"
                      "  set Gravity = 0, \\\n"
                      "                -9.81, 0\n"
                      "  subsection Inner\n"
                      "    set Flag = true\n"
                      "  end\n"
                      "END\n"),
            "");
  EXPECT_EQ(prm.get("Scene"), "annular");
  prm.enter_subsection("Particles");
  EXPECT_DOUBLE_EQ(prm.get_double("Density"), 1200);
  EXPECT_EQ(prm.get_integer("Number of particles"), 12);
  EXPECT_DOUBLE_EQ(prm.get_double("Large volume fraction"), 0.5); // default
  prm.leave_subsection();
  EXPECT_EQ(get(prm, "Loading", "Gravity"), "0, -9.81, 0");
  prm.enter_subsection("Loading");
  prm.enter_subsection("Inner");
  EXPECT_TRUE(prm.get_bool("Flag"));
  prm.leave_subsection();
  prm.leave_subsection();
}

TEST(core_parameter_handler, BadInputIsOneLineNamingFileLineAndEntry)
{
  const auto message = [](const std::string &text) {
    ParameterHandler prm;
    declare(prm);
    return read(prm, text);
  };
  EXPECT_EQ(message("subsection Particles\n  set Densty = 3\nend\n"),
            "cases/test.prm:2: Particles/Densty: no such entry (entries here: Density, "
            "Large volume fraction, Number of particles)");
  EXPECT_EQ(message("subsection Particles\n\n  set Large volume fraction = 2\nend\n"),
            "cases/test.prm:3: Particles/Large volume fraction = 2: expected a number in [0, 1]");
  EXPECT_EQ(message("subsection Particles\n  set Density = abc\nend\n"),
            "cases/test.prm:2: Particles/Density = abc: expected a number >= 0");
  EXPECT_EQ(message("subsection Particles\n  set Number of particles = 2.5\nend\n"),
            "cases/test.prm:2: Particles/Number of particles = 2.5: expected an integer >= 1");
  EXPECT_EQ(message("set Scene = chute\n"),
            "cases/test.prm:1: Scene = chute: expected one of simple-shear|annular");
  EXPECT_EQ(message("subsection Loading\n  set Gravity = 1, 2\nend\n"),
            "cases/test.prm:2: Loading/Gravity = 1, 2: expected 3 values separated by ',', "
            "each a number");
  EXPECT_EQ(message("subsection Nope\nend\n"),
            "cases/test.prm:1: no subsection 'Nope' (subsections here: LAMMPS, Loading, Particles)");
  EXPECT_EQ(message("end\n"), "cases/test.prm:1: 'end' without a subsection to leave");
  EXPECT_EQ(message("\nsubsection Particles\n  set Density = 1\n"),
            "cases/test.prm:2: subsection 'Particles' has no 'end'");
  EXPECT_EQ(message("set Scene annular\n"),
            "cases/test.prm:1: expected 'set Entry = value', got 'set Scene annular'");
  EXPECT_EQ(message("Scene = annular\n"),
            "cases/test.prm:1: cannot read 'Scene = annular' (expected set, subsection, end, "
            "include or a # comment)");
  // A continued statement is reported at its first line.
  EXPECT_EQ(message("\nset Scene = \\\n  chute\n"),
            "cases/test.prm:2: Scene = chute: expected one of simple-shear|annular");
}

TEST(core_parameter_handler, OverridesFromTheCommandLine)
{
  ParameterHandler prm;
  declare(prm);
  prm.apply_override("Particles/Density=900");
  prm.apply_override("Loading/Inner/Flag=true");
  EXPECT_EQ(get(prm, "Particles", "Density"), "900");
  const auto refused = [&](const std::string &o) {
    try
      {
        prm.apply_override(o);
      }
    catch (const InputError &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  EXPECT_EQ(refused("Particles/Frobnicate=1"),
            "--set Particles/Frobnicate=1: Particles/Frobnicate: no such entry (entries here: "
            "Density, Large volume fraction, Number of particles)");
  EXPECT_EQ(refused("Nope/Density=1"),
            "--set Nope/Density=1: no subsection 'Nope' (subsections here: LAMMPS, Loading, "
            "Particles)");
  EXPECT_EQ(refused("Particles/Density=-1"),
            "--set Particles/Density=-1: Particles/Density = -1: expected a number >= 0");
  EXPECT_EQ(refused("Particles"), "--set Particles: expected Section/Entry=value");
  // A failed override leaves the handler at the top level, the value unchanged.
  EXPECT_EQ(prm.get("Scene"), "simple-shear");
  EXPECT_EQ(get(prm, "Particles", "Density"), "900");
}

TEST(core_parameter_handler, RelativeInputFilesResolveAgainstTheParameterFileFolder)
{
  ParameterHandler prm;
  declare(prm);
  EXPECT_EQ(read(prm, "subsection LAMMPS\n  set Data file = data/chute.data\n"
                      "  set Label = data/x\nend\n"),
            "");
  EXPECT_EQ(get(prm, "LAMMPS", "Data file"), "cases/data/chute.data");
  EXPECT_EQ(get(prm, "LAMMPS", "Label"), "data/x"); // not a file entry
  EXPECT_EQ(read(prm, "subsection LAMMPS\n  set Data file = /abs/chute.data\nend\n"), "");
  EXPECT_EQ(get(prm, "LAMMPS", "Data file"), "/abs/chute.data");
  // Given on the command line, a relative path is relative to the working folder.
  prm.apply_override("LAMMPS/Data file=mine.data");
  EXPECT_EQ(get(prm, "LAMMPS", "Data file"), "mine.data");
}

TEST(core_parameter_handler, PrintedParametersReadBackTheSameValues)
{
  ParameterHandler prm;
  declare(prm);
  prm.apply_override("Particles/Density=1234.5");
  prm.apply_override("Loading/Gravity=0, -9.81, 0");
  for (const auto style : {ParameterHandler::OutputStyle::PRM, ParameterHandler::OutputStyle::ShortPRM})
    {
      std::ostringstream printed;
      prm.print_parameters(printed, style);
      ParameterHandler again;
      declare(again);
      EXPECT_EQ(read(again, printed.str()), "") << printed.str();
      EXPECT_EQ(get(again, "Particles", "Density"), "1234.5");
      EXPECT_EQ(get(again, "Loading", "Gravity"), "0, -9.81, 0");
    }
  std::ostringstream documented;
  prm.print_parameters(documented, ParameterHandler::OutputStyle::PRM);
  EXPECT_NE(documented.str().find("  # kg/m^3 [a number >= 0]\n  set Density               = "
                                  "1234.5 # default: 2500\n"),
            std::string::npos)
    << documented.str();
}
