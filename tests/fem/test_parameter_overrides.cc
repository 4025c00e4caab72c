// core::apply_override (the --set parser) on deal.II's ParameterHandler: a
// refused override leaves the handler exactly as it was. deal.II's
// enter_subsection creates a subsection that does not exist, so
// "--set Nope/X=1" used to leave an empty "Nope" behind, after which
// print_parameters failed (found by fuzz_set_override, which reuses one
// handler for many inputs).

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/fem/problem_parameters.h>

#include <gtest/gtest.h>

#include <sstream>

using namespace granulo;

namespace
{
  std::string listing(const dealii::ParameterHandler &prm)
  {
    std::ostringstream out;
    prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::ShortPRM);
    return out.str();
  }
} // namespace

TEST(ParameterOverrides, RefusedOverrideLeavesTheHandlerAsItWas)
{
  dealii::ParameterHandler prm;
  fem::ProblemParameters::declare_parameters(prm);
  const std::string before = listing(prm);
  for (const std::string bad : {"Nope/X=1", "/Type=annulus", "Geometry//Type=annulus",
                                "Geometry/Nope/Type=annulus", "Geometry/Type/X=1",
                                "Boundary conditions/Mesh file/Nope=1"})
    {
      try
        {
          core::apply_override(prm, bad);
          ADD_FAILURE() << bad << " was accepted";
        }
      catch (const core::InputError &e)
        {
          EXPECT_NE(std::string(e.what()).find("--set " + bad), std::string::npos) << e.what();
        }
      EXPECT_EQ(listing(prm), before) << bad;
    }
  // and a good one still works at the top level afterwards
  core::apply_override(prm, "Geometry/Height=0.05");
  prm.enter_subsection("Geometry");
  EXPECT_EQ(prm.get_double("Height"), 0.05);
  prm.leave_subsection();
}
