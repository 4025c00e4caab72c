// granulo: one executable, one sub-command per task. This file only
// dispatches; each library declares and runs its own command.
//
// The executable does not link deal.II: the DEM commands run here, with
// granulo's own parameter reader, and start in milliseconds, and so do the
// fits that need no finite-element solver (granulo::fit::
// run_fit_without_dealii); the finite-element commands
// (include/granulo/fem/commands.h) are run by the `granulo-fem` helper
// executable, which this one replaces itself with.

#include <granulo/core/command.h>
#include <granulo/core/input_error.h>
#include <granulo/core/parameter_handler.h>
#include <granulo/fem/commands.h>
#include <granulo/fit/fits.h>
#ifdef GRANULO_HAVE_DEM
#  include <granulo/dem/command.h>
#endif

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

namespace
{
  /// OpenMP threads spin briefly at barriers, then sleep in the kernel
  /// (GOMP_SPINCOUNT=1000), unless the user chose otherwise. With
  /// libgomp's default (spin about 300,000 times first) a run whose cores
  /// are shared with another process loses most of its time to threads
  /// spinning for a descheduled one: two 2-thread chute runs on 2 cores
  /// each ran ~10x slower than alone. Sleeping at once (passive) costs a
  /// kernel wake-up at each of a step's ~8 parallel regions, which on
  /// this VM made a lone 2-thread run 1.5x (chute, 32,000 spheres) to 5x
  /// (2,000 spheres) slower than spinning. A spin of 1000 keeps the lone
  /// speed and most of the passive policy's speed under a busy neighbour
  /// (bench/dem/README.md, "Wait policy"). libgomp reads its environment
  /// when it is loaded, before main() (and glibc resets the environment
  /// after .preinit_array functions), so the process starts itself again
  /// with the policy set (about 2 ms). Returns only if the policy is
  /// already chosen or the restart failed.
  void choose_openmp_wait_policy(char **argv)
  {
    if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT"))
      return;
    ::setenv("GOMP_SPINCOUNT", "1000", 1);
    ::execv("/proc/self/exe", argv);
    ::unsetenv("GOMP_SPINCOUNT"); // could not restart: libgomp keeps its default
  }

  /// Replace this process by the granulo-fem helper (same arguments),
  /// which lives in ../libexec/ next to this executable's folder.
  [[noreturn]] void exec_fem_helper(char **argv)
  {
    std::error_code ec;
    const auto      self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const auto helper = (self.parent_path().parent_path() / "libexec" / "granulo-fem").string();
    ::execv(helper.c_str(), argv);
    throw granulo::core::InputError("the finite-element commands need '" + helper +
                                    "', which cannot be started: " + std::strerror(errno) +
                                    " (build the target granulo-fem)");
  }

  /// Commands that run in this executable.
  std::vector<granulo::core::LightCommand> light_commands()
  {
    std::vector<granulo::core::LightCommand> commands;
#ifdef GRANULO_HAVE_DEM
    commands.push_back(granulo::dem::make_dem_command());
#endif
    return commands;
  }

  /// Number of processes an MPI launcher started and the rank of this one,
  /// from the launcher's environment (Open MPI: OMPI_COMM_WORLD_*, MPICH
  /// and others: PMI_*); {1, 0} outside a launcher. This executable does
  /// not link MPI.
  std::pair<long, long> mpi_world_from_environment()
  {
    auto number = [](const char *name) -> long {
      const char *v = std::getenv(name);
      return v ? std::strtol(v, nullptr, 10) : -1;
    };
    long size = number("OMPI_COMM_WORLD_SIZE");
    long rank = number("OMPI_COMM_WORLD_RANK");
    if (size < 0)
      {
        size = number("PMI_SIZE");
        rank = number("PMI_RANK");
      }
    if (rank < 0)
      rank = number("PMIX_RANK");
    return {size > 0 ? size : 1, rank > 0 ? rank : 0};
  }

  /// Why a command runs in one process only, or nullptr if it is MPI-aware
  /// (`solve`). granulo fit and granulo compare: their forward models are
  /// serial (the 1D solver); granulo dem: it parallelises with OpenMP
  /// threads within one process. N copies would only repeat the same work
  /// and write the same output folder (and checkpoint).
  const char *one_process_reason(const std::string &command)
  {
    if (command == "fit" || command == "compare")
      return "its forward model is the serial 1D solver";
    if (command == "dem")
      return "it uses the cores of one machine through OpenMP threads, "
             "see Integration/Threads";
    return nullptr;
  }

  /// Under a launcher with more than one process, a one-process command
  /// refuses: process 0 with one line, the others silently, all with exit
  /// code 1, before anything is read or written.
  void refuse_mpi_launch(const std::string &command, const char *reason)
  {
    const auto [size, rank] = mpi_world_from_environment();
    if (size <= 1)
      return;
    if (rank != 0)
      std::exit(1);
    throw granulo::core::InputError(
      "granulo " + command + " runs in one process (" + reason + "): "
      "start it without mpirun (mpirun started " + std::to_string(size) + " processes)");
  }

  struct Listed
  {
    std::string name, summary;
    bool        fem;
  };

  /// Every command, in the order of `granulo --help`.
  std::vector<Listed> all_commands()
  {
    std::vector<Listed> commands;
#define GRANULO_LIST_FEM_COMMAND(name, summary) commands.push_back({#name, summary, true});
    GRANULO_FEM_COMMANDS(GRANULO_LIST_FEM_COMMAND)
#undef GRANULO_LIST_FEM_COMMAND
    for (const auto &c : light_commands())
      commands.push_back({c.name, c.summary, false});
    return commands;
  }

  void print_usage(std::ostream &out)
  {
    out << "usage: granulo COMMAND FILE.prm [--set Section/Entry=value]... [--all-defaults]\n"
           "       granulo --print-parameters COMMAND\n\ncommands:\n";
    for (const auto &c : all_commands())
      out << "  " << c.name << "\t" << c.summary << "\n";
  }

  const Listed *find_command(const std::vector<Listed> &commands, const std::string &name)
  {
    for (const auto &c : commands)
      if (c.name == name)
        return &c;
    return nullptr;
  }

  const granulo::core::LightCommand *find_light_command(
    const std::vector<granulo::core::LightCommand> &commands, const std::string &name)
  {
    for (const auto &c : commands)
      if (c.name == name)
        return &c;
    return nullptr;
  }
} // namespace

int main(int argc, char **argv)
{
  // A write past the file-size limit (ulimit -f) would kill the process by
  // SIGXFSZ before any message; ignored, the write fails with EFBIG and the
  // writer reports it (core::close_checked), leaving earlier results whole.
  // (Kept across the exec of granulo-fem.)
  std::signal(SIGXFSZ, SIG_IGN);
  const std::vector<std::string> args(argv + 1, argv + argc);

  if (args.empty() || args[0] == "--help" || args[0] == "-h")
    {
      print_usage(args.empty() ? std::cerr : std::cout);
      return args.empty() ? 2 : 0;
    }

  return granulo::core::run_reporting_errors([&]() {
    const auto  commands = all_commands();
    const bool  print    = args[0] == "--print-parameters";
    if (print && (args.size() != 2 || !find_command(commands, args[1])))
      throw granulo::core::InputError(
        "--print-parameters needs one command name (see granulo --help)");
    const Listed *command = find_command(commands, print ? args[1] : args[0]);
    if (!command)
      throw granulo::core::InputError("unknown command '" + args[0] + "' (see granulo --help)");
    if (!print)
      if (const char *reason = one_process_reason(command->name))
        refuse_mpi_launch(command->name, reason);
    if (command->fem)
      {
        // a local-rheology fit needs no deal.II: run here, in milliseconds
        if (!print && command->name == "fit")
          if (const auto status = granulo::fit::run_fit_without_dealii(
                std::vector<std::string>(args.begin() + 1, args.end())))
            return *status;
        exec_fem_helper(argv); // does not return
      }

    if (!print)
      choose_openmp_wait_policy(argv);
    const auto  light = light_commands();
    const auto *c     = find_light_command(light, command->name);
    granulo::core::ParameterHandler prm;
    c->declare_parameters(prm);
    if (print)
      {
        prm.print_parameters(std::cout, granulo::core::ParameterHandler::OutputStyle::PRM);
        return 0;
      }
    const auto a = granulo::core::parse_command_arguments(
      c->name, std::vector<std::string>(args.begin() + 1, args.end()));
    granulo::core::require_some_entry_in_file(a.prm_file, a.may_set_nothing());
    prm.parse_input(a.prm_file);
    for (const auto &o : a.overrides)
      prm.apply_override(o);
    return c->run(prm, a.prm_file);
  });
}
