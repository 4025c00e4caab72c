#include <granulo/core/parameter_handler.h>
#include <granulo/core/output_directory.h>
#include <granulo/dem/command.h>
#include <granulo/dem/parameters.h>
#include <granulo/dem/run.h>

#include <fstream>
#include <iostream>

namespace granulo::dem
{
  core::LightCommand make_dem_command()
  {
    core::LightCommand c;
    c.name               = "dem";
    c.summary            = "discrete-element run (simple shear, plane shear, annular, LAMMPS)";
    c.declare_parameters = [](core::ParameterHandler &prm) { declare_parameters(prm); };
    c.run = [](core::ParameterHandler &prm, const std::string &prm_file) {
      const RunParameters         p = parse_parameters(prm, prm_file);
      check_checkpoint_target(p);
      core::StagedOutputDirectory out(p.output_directory);
      prm.print_parameters(out.file("parameters.prm"), core::ParameterHandler::OutputStyle::ShortPRM);
      if (!run_dem(p, out, std::cout))
        return 0; // stopped at a checkpoint on request: no final output
      out.commit();
      std::cout << "granulo dem: results in " << p.output_directory << std::endl;
      return 0;
    };
    return c;
  }
} // namespace granulo::dem
