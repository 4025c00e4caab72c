// granulo-fem: the finite-element commands of granulo, in their own
// executable because they need deal.II (about 200 shared libraries, 0.3 s
// and 150 MiB before main). The `granulo` executable starts it for these
// commands only (source/app/main.cc); it takes the same arguments.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <granulo/core/command.h>
#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/fem/commands.h>
#include <granulo/fem/timing.h>

#include <csignal>
#include <cstdlib>
#include <memory>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  std::vector<granulo::core::Command> fem_commands()
  {
    std::vector<granulo::core::Command> commands;
#define GRANULO_ADD_FEM_COMMAND(name, summary_text)                     \
  {                                                                     \
    granulo::core::Command c = granulo::fem::make_##name##_command();  \
    c.summary                = summary_text;                            \
    commands.push_back(c);                                              \
  }
    GRANULO_FEM_COMMANDS(GRANULO_ADD_FEM_COMMAND)
#undef GRANULO_ADD_FEM_COMMAND
    return commands;
  }

  /// Open MPI on one node: its shared-memory transport (pml ob1 with the
  /// vader btl) is what carries the messages, but by default MPI_Init first
  /// probes the network layers (pml ucx and cm with libfabric's providers),
  /// which on this 2-core VM took 0.45 s of a 2-process MPI_Init against
  /// 0.2 s with pml = ob1 (bench/split-bottom/README.md). So when every
  /// process runs on this node (OMPI_COMM_WORLD_LOCAL_SIZE equals
  /// OMPI_COMM_WORLD_SIZE), pml = ob1 is chosen unless the user chose a
  /// pml (mpirun --mca pml ..., or OMPI_MCA_pml).
  void choose_open_mpi_transport_on_one_node()
  {
    const char *size       = std::getenv("OMPI_COMM_WORLD_SIZE");
    const char *local_size = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
    if (size && local_size && std::string(size) == local_size)
      ::setenv("OMPI_MCA_pml", "ob1", 0);
  }
} // namespace

int main(int argc, char **argv)
{
  // See main.cc: a write past ulimit -f fails with EFBIG, reported.
  std::signal(SIGXFSZ, SIG_IGN);
  // exec of granulo, its restart and the exec of this executable, loading
  // the shared libraries
  granulo::fem::timing::phases()["start-up (exec, libraries)"].wall_s =
    granulo::fem::timing::process_age_s();
  // MPI (and p4est, Trilinos) for the distributed 2D solver, when started
  // by an MPI launcher (mpirun -np N granulo ...: `granulo` execs this
  // executable in place, so the launcher's environment is ours). A serial
  // run does not initialise MPI: Open MPI's singleton start runs a PMIx
  // server that needs shared-memory files (it fails under ulimit -f) and
  // costs start-up time. The arguments are not handed on, so that no
  // library reads granulo's options as its own.
  const bool under_mpi_launcher = std::getenv("OMPI_COMM_WORLD_SIZE") ||
                                  std::getenv("PMIX_RANK") ||
                                  std::getenv("PMI_RANK");
  int  mpi_argc = 1;
  std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi;
  if (under_mpi_launcher)
    {
      choose_open_mpi_transport_on_one_node();
      const granulo::fem::timing::Scope scope("MPI init");
      mpi = std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(mpi_argc,
                                                                       argv, 1);
    }
  const std::vector<std::string> args(argv + 1, argv + argc);
  const auto                     commands = fem_commands();
  const auto find = [&](const std::string &name) -> const granulo::core::Command * {
    for (const auto &c : commands)
      if (c.name == name)
        return &c;
    return nullptr;
  };

  return granulo::core::run_reporting_errors([&]() {
    if (args.size() == 2 && args[0] == "--print-parameters" && find(args[1]))
      {
        dealii::ParameterHandler prm;
        find(args[1])->declare_parameters(prm);
        prm.print_parameters(std::cout, dealii::ParameterHandler::OutputStyle::PRM);
        return 0;
      }
    const auto *command = args.empty() ? nullptr : find(args[0]);
    if (!command)
      throw granulo::core::InputError(
        "granulo-fem runs the finite-element commands of granulo; see granulo --help");
    const auto a = granulo::core::parse_command_arguments(
      command->name, std::vector<std::string>(args.begin() + 1, args.end()));
    dealii::ParameterHandler prm;
    command->declare_parameters(prm);
    granulo::core::read_parameters(prm, a.prm_file, a.overrides, a.all_defaults);
    return command->run(prm, a.prm_file);
  });
}
