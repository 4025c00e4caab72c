#include <granulo/fem/solve_report.h>

#include <iomanip>
#include <sstream>

namespace granulo::fem
{
  std::string format_number(const double x)
  {
    std::ostringstream s;
    s << std::setprecision(3) << x;
    return s.str();
  }

  void append_stage(SolveReport &total, const SolveReport &stage)
  {
    total.iterations += stage.iterations;
    total.residual_history.insert(total.residual_history.end(),
                                  stage.residual_history.begin(),
                                  stage.residual_history.end());
    total.step_lengths.insert(total.step_lengths.end(),
                              stage.step_lengths.begin(),
                              stage.step_lengths.end());
  }

  std::string not_converged(const std::string &method,
                            const std::string &unit,
                            const double       tolerance,
                            const unsigned int max_iterations,
                            const double       norm)
  {
    return method + " did not reach the tolerance " + format_number(tolerance) +
           " in " + std::to_string(max_iterations) + " " + unit +
           " (last residual " + format_number(norm) + ")";
  }
} // namespace granulo::fem
