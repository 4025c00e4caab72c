// Fits against data with known answers: profiles made by the solver with a
// known A and noise (fixed seed), synthetic mu(I) / phi(I) points, an exact
// exponential shear band, and fluidity fields of a solver profile.

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fit/data_table.h>
#include <granulo/fit/fits.h>

#include "read_problem_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <algorithm>

using namespace granulo;

namespace
{
  fem::ProblemParameters couette(const std::vector<std::string> &overrides = {})
  {
    return fem::testing::read_prm("prm/couette-1d-nonlocal.prm", overrides);
  }

  std::string temp_file(const std::string &name)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("granulo-fit-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }

  fit::FitParameters fit_of(const std::string &file, const fit::FitParameters::Type type,
                            const std::vector<std::string> &names = {})
  {
    fit::FitParameters f;
    f.type       = type;
    f.data_file  = file;
    f.parameters = names;
    f.prm_file   = "test.prm";
    return f;
  }

  /// 200 points of v_theta from the solver at amplitude A, uniform in r,
  /// multiplied by exp(N(0, noise)); err = noise |v|; points beyond
  /// 1e-8 v_wall are not written (below any instrument).
  std::string synthetic_profile(const double A, const double noise, const unsigned seed)
  {
    auto p       = couette();
    p.rheology.A = A;
    fem::SteadySolver<1> s(p);
    s.setup();
    EXPECT_TRUE(s.solve().converged);
    std::mt19937                     rng(seed);
    std::normal_distribution<double> normal(0., 1.);
    const std::string                file = temp_file("profile-A" + std::to_string(A) + ".csv");
    std::ofstream                    out(file);
    out << std::setprecision(12) << "r,v_theta,v_theta_err,extra\n";
    for (int i = 0; i < 200; ++i)
      {
        const double r = 0.06 + 0.06 * i / 200.;
        const double v = s.point_values(dealii::Point<1>(r)).velocity;
        if (v < 1e-8 * 0.06)
          break;
        out << r << ',' << v * std::exp(noise * normal(rng)) << ',' << noise * v << ",7\n";
      }
    return file;
  }
} // namespace

// The profile fit recovers A (fitted in ln A from the default start 0.48)
// within its 95 % interval, for A = 0.1, 0.48, 2 with 2 % noise.
TEST(ProfileFit, SyntheticRoundTrip)
{
  unsigned seed = 11;
  for (const double A : {0.1, 0.48, 2.})
    {
      const auto file = synthetic_profile(A, 0.02, seed++);
      const auto out  = fit::fit_profile(couette(), fit_of(file, fit::FitParameters::Type::profile));
      ASSERT_EQ(out.fits.size(), 1u);
      const auto &q = out.fits[0].parameters[0];
      EXPECT_EQ(q.name, "Nonlocal amplitude");
      EXPECT_LE(q.ci95_low, A) << "A = " << A << " fitted " << q.value;
      EXPECT_GE(q.ci95_high, A) << "A = " << A << " fitted " << q.value;
      EXPECT_LT(std::abs(q.value / A - 1.), 0.05) << A;
      EXPECT_LT(q.ci95_high / q.ci95_low, 1.2) << A; // the data determine A
      EXPECT_NEAR(out.fits[0].reduced_chi2, 1., 0.35) << A;
      EXPECT_LT(out.forward_solves, 40u);
      // xi/d at mu = 1.1 mu_s = A (0.1 mu_s)^-1/2
      const double xid = out.extra["xi_over_d_at_1.1_mu_s"]["value"].get<double>();
      EXPECT_NEAR(xid, q.value / std::sqrt(0.1 * 0.3819), 1e-9 * xid);
    }
}

// The forward model's re-solve (SteadySolver::resolve): from the configured
// start it gives the solution of a new solver; warm-started from the
// solution at a nearby A it converges to the same solution in fewer
// iterations, and a finite-difference step of 1e-6 in A still moves it by
// the derivative that two new solvers give.
TEST(ForwardModel, ResolveMatchesNewSolver)
{
  using Start = fem::SteadySolver<1>::Start;
  auto base   = couette();
  fem::SteadySolver<1> reused(base);
  reused.setup();
  ASSERT_TRUE(reused.solve().converged);
  auto velocities = [](const fem::SteadySolver<1> &s) {
    std::vector<double> v;
    for (int i = 0; i <= 40; ++i)
      v.push_back(s.point_values(dealii::Point<1>(0.06 + 0.06 * i / 40.)).velocity);
    return v;
  };
  auto fresh = [&](const double A) {
    auto p       = base;
    p.rheology.A = A;
    auto s       = std::make_unique<fem::SteadySolver<1>>(p);
    s->setup();
    const auto report = s->solve();
    EXPECT_TRUE(report.converged);
    return std::make_pair(velocities(*s), report.iterations);
  };
  // the tail of the reference profile falls to about 1e-9 of the wall speed
  auto expect_same = [](const std::vector<double> &a, const std::vector<double> &b,
                        const double tolerance, const std::string &what) {
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_NEAR(a[i], b[i], tolerance * std::abs(b[i])) << what << " point " << i;
  };

  fem::Rheology r = base.rheology;
  r.A             = 1.3;
  const auto cold = reused.resolve(r, Start::configured);
  ASSERT_TRUE(cold.converged);
  EXPECT_FALSE(cold.warm_start);
  expect_same(velocities(reused), fresh(1.3).first, 1e-12, "configured start, A = 1.3");

  r.A                 = 1.4;
  const auto warm     = reused.resolve(r, Start::current_solution);
  const auto new_1_4  = fresh(1.4);
  ASSERT_TRUE(warm.converged);
  EXPECT_TRUE(warm.warm_start);
  EXPECT_LE(warm.iterations, 8u);
  expect_same(velocities(reused), new_1_4.first, 1e-8, "warm start, A = 1.3 -> 1.4");

  // a finite-difference step: at least one Newton step is taken
  const auto v0 = velocities(reused);
  const double h = 1e-6;
  r.A            = 1.4 * (1. + h);
  const auto fd  = reused.resolve(r, Start::current_solution);
  ASSERT_TRUE(fd.converged);
  EXPECT_GE(fd.iterations, 1u);
  const auto v1       = velocities(reused);
  const auto new_step = fresh(1.4 * (1. + h)).first;
  for (std::size_t i = 1; i + 1 < v0.size(); ++i)
    {
      const double warm_derivative = (v1[i] - v0[i]) / (1.4 * h);
      const double new_derivative  = (new_step[i] - new_1_4.first[i]) / (1.4 * h);
      EXPECT_NEAR(warm_derivative, new_derivative, 1e-3 * std::abs(new_derivative) + 1e-12)
        << "point " << i;
    }
}

// Warm start changes the cost, not the answer.
TEST(ProfileFit, WarmAndColdStartsAgree)
{
  const auto file = synthetic_profile(1.7, 0.02, 5);
  auto       f    = fit_of(file, fit::FitParameters::Type::profile);
  const auto warm = fit::fit_profile(couette(), f);
  f.warm_start    = false;
  const auto cold = fit::fit_profile(couette(), f);
  EXPECT_NEAR(warm.fits[0].values[0], cold.fits[0].values[0], 1e-5 * cold.fits[0].values[0]);
  EXPECT_NEAR(warm.fits[0].parameters[0].ci95_high, cold.fits[0].parameters[0].ci95_high,
              1e-3 * cold.fits[0].parameters[0].ci95_high);
  EXPECT_GT(warm.extra["forward_solve_statistics"]["warm_starts"].get<unsigned>(), 0u);
  EXPECT_EQ(cold.extra["forward_solve_statistics"]["warm_starts"].get<unsigned>(), 0u);
}

// Robust from the default start: the ends of A in [0.05, 5] (noise-free).
TEST(ProfileFit, RecoversExtremeAmplitudesFromDefaultStart)
{
  for (const double A : {0.05, 5.})
    {
      const auto file = synthetic_profile(A, 0., 1);
      const auto out  = fit::fit_profile(couette(), fit_of(file, fit::FitParameters::Type::profile));
      EXPECT_NEAR(out.fits[0].values[0], A, 1e-4 * A);
    }
}

// The progress log on stderr: a header, then one line per forward solve
// with the evaluation number, why, the value of A, the start, Newton
// iterations, misfit and time; the first from the start A = 0.48, every
// step at most one e-fold of A away from the point of its Jacobian (the
// way to A = 0.05 is longer: ln(0.48/0.05) = 2.26 e-folds), the last at
// the fitted A.
TEST(ProfileFit, ProgressLogOnStderr)
{
  const auto file = synthetic_profile(0.05, 0., 1);
  testing::internal::CaptureStderr();
  const auto        out = fit::fit_profile(couette(), fit_of(file, fit::FitParameters::Type::profile));
  const std::string log = testing::internal::GetCapturedStderr();
  std::istringstream lines(log);
  std::string        line;
  std::vector<std::pair<std::string, double>> evaluations; // why, A
  unsigned int header = 0, forward_lines = 0;
  while (std::getline(lines, line))
    {
      if (line.rfind("granulo fit: profile fit of " + file, 0) == 0)
        ++header;
      const std::string tag = "granulo fit: evaluation ";
      if (line.rfind(tag, 0) != 0)
        {
          forward_lines += line.rfind("granulo fit: forward solve ", 0) == 0;
          continue;
        }
      std::istringstream s(line.substr(tag.size()));
      unsigned int       n = 0;
      s >> n;
      EXPECT_EQ(n, evaluations.size() + 1) << line;
      const auto open = line.find('('), close = line.find("):");
      ASSERT_NE(close, std::string::npos) << line;
      const auto at = line.find("Nonlocal amplitude = ");
      ASSERT_NE(at, std::string::npos) << line;
      evaluations.emplace_back(line.substr(open + 1, close - open - 1),
                               std::stod(line.substr(at + 21)));
      EXPECT_NE(line.find("; converged, "), std::string::npos) << line;
      EXPECT_NE(line.find(" Newton iterations; misfit "), std::string::npos) << line;
    }
  EXPECT_EQ(header, 1u) << log;
  ASSERT_EQ(evaluations.size() + forward_lines, out.forward_solves) << log;
  EXPECT_EQ(evaluations.front().first, "start");
  EXPECT_DOUBLE_EQ(evaluations.front().second, 0.48);
  double       base  = 0;
  unsigned int steps = 0;
  for (const auto &[why, A] : evaluations)
    {
      if (why == "Jacobian")
        base = A;
      if (why != "step")
        continue;
      ++steps;
      ASSERT_GT(base, 0.) << "a step before its Jacobian";
      EXPECT_LE(std::abs(std::log(A / base)), 1. + 1e-9) << "from " << base << " to " << A;
    }
  EXPECT_GE(steps, 3u) << log;
  EXPECT_EQ(evaluations.back().first, "optimum");
  EXPECT_NEAR(evaluations.back().second, out.fits[0].values[0], 1e-8 * out.fits[0].values[0]);
  EXPECT_NEAR(out.fits[0].values[0], 0.05, 1e-4 * 0.05);
}

// A and the exponent together from a profile.
TEST(ProfileFit, AmplitudeAndExponent)
{
  auto p         = couette();
  p.rheology.nu  = 0.6;
  p.rheology.A   = 0.3;
  fem::SteadySolver<1> s(p);
  s.setup();
  ASSERT_TRUE(s.solve().converged);
  const std::string file = temp_file("profile-nu.csv");
  {
    std::ofstream out(file);
    out << std::setprecision(14) << "r,v_theta\n";
    for (int i = 0; i < 100; ++i)
      {
        const double r = 0.06 + 0.03 * i / 100.;
        out << r << ',' << s.point_values(dealii::Point<1>(r)).velocity << '\n';
      }
  }
  const auto out = fit::fit_profile(
    couette(), fit_of(file, fit::FitParameters::Type::profile,
                      {"Nonlocal amplitude", "Cooperativity exponent"}));
  EXPECT_NEAR(out.fits[0].values[0], 0.3, 1e-4);
  EXPECT_NEAR(out.fits[0].values[1], 0.6, 1e-4);
}

// mu(I) (Jop) and phi(I) from synthetic points with 0.5 % / 0.001 noise.
TEST(LocalRheologyFit, RecoversJopAndPackingFromSyntheticPoints)
{
  const double mu_s = 0.41, mu_2 = 0.67, I_0 = 0.31, phi_max = 0.591, phi_min = 0.553;
  std::mt19937                     rng(5);
  std::normal_distribution<double> normal(0., 1.);
  const std::string                file = temp_file("mu-of-I.csv");
  {
    std::ofstream out(file);
    out << std::setprecision(12) << "I,mu,mu_err,phi,phi_err\n";
    for (int k = 0; k < 12; ++k)
      {
        const double I   = 1e-3 * std::pow(1e3, k / 11.);
        const double mu  = mu_s + (mu_2 - mu_s) / (I_0 / I + 1.);
        const double phi = phi_max - (phi_max - phi_min) * I;
        out << I << ',' << mu * (1 + 0.005 * normal(rng)) << ',' << 0.005 * mu << ','
            << phi + 0.001 * normal(rng) << ",0.001\n";
      }
  }
  auto scene         = couette({"Rheology/Local law=jop"});
  const auto out     = fit::fit_local_rheology(scene.rheology, fit_of(file, fit::FitParameters::Type::local_rheology));
  ASSERT_EQ(out.fits.size(), 2u);
  std::map<std::string, double> truth = {{"mu_s", mu_s}, {"mu_2", mu_2}, {"I_0", I_0},
                                         {"Maximum packing fraction", phi_max},
                                         {"Minimum packing fraction", phi_min}};
  unsigned int n = 0;
  for (const auto &f : out.fits)
    for (const auto &q : f.parameters)
      {
        ++n;
        EXPECT_LE(q.ci95_low, truth[q.name]) << q.name << " " << q.value;
        EXPECT_GE(q.ci95_high, truth[q.name]) << q.name << " " << q.value;
        EXPECT_LT(q.ci95_high - q.ci95_low, 0.35 * truth[q.name]) << q.name;
      }
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(out.extra_files.count("table.csv"), 1u);
}

// Exact exponential: lambda to round-off, and the fit holds everywhere.
TEST(ShearBandFit, ExactExponential)
{
  const double R_in = 0.06, Omega = 1., lambda = 8.2e-3;
  const std::string file = temp_file("band.csv");
  {
    std::ofstream out(file);
    out << std::setprecision(16) << "r,v_theta\n";
    for (int i = 0; i < 50; ++i)
      {
        const double r = R_in + 0.06 * i / 49.;
        out << r << ',' << Omega * R_in * std::exp(-(r - R_in) / lambda) << '\n';
      }
  }
  const auto out = fit::fit_shear_band(couette(), fit_of(file, fit::FitParameters::Type::shear_band));
  EXPECT_NEAR(out.fits[0].values[0], lambda, 1e-10 * lambda);
  EXPECT_NEAR(out.extra["fit_holds"]["to"].get<double>(), 0.12, 1e-12);
  EXPECT_EQ(out.extra["fit_holds"]["points"].get<unsigned>(), 50u);
}

// A profile whose first point is far below the model (a bottom-driven cell,
// where the grains at the inner cylinder slip): the fit holds nowhere.
// Before, fit_holds reported "to" = the first point's r, as if it held
// there (validation/thesis-dem: "holds to 21.65 mm" with the first bin at a
// third of Omega R_in).
TEST(ShearBandFit, HoldsNowhereWhenTheFirstPointIsOff)
{
  const double R_in = 0.06, Omega = 1., lambda = 8.2e-3;
  const std::string file = temp_file("band-first-off.csv");
  {
    std::ofstream out(file);
    out << std::setprecision(16) << "r,v_theta\n";
    for (int i = 0; i < 20; ++i)
      {
        const double r = R_in + 0.03 * i / 19.;
        out << r << ',' << Omega * R_in * std::exp(-(r - R_in) / lambda) * (i == 0 ? 0.3 : 1.)
            << '\n';
      }
  }
  const auto out = fit::fit_shear_band(couette(), fit_of(file, fit::FitParameters::Type::shear_band));
  // equal weights in ln v: the 19 exact points keep lambda close; the first
  // point stays a factor ~3 below the model, beyond the 25 % tolerance
  EXPECT_NEAR(out.fits[0].values[0], lambda, 0.2 * lambda);
  EXPECT_EQ(out.extra["fit_holds"]["points"].get<unsigned>(), 0u);
  EXPECT_TRUE(out.extra["fit_holds"]["to"].is_null());
  EXPECT_NEAR(out.extra["fit_holds"]["from"].get<double>(), R_in, 1e-15);
  EXPECT_NE(out.title.find("holds nowhere"), std::string::npos) << out.title;
}

// Bins whose grains moved less than a diameter (granulo dem's
// `displacement` column, in mean diameters) are left out: here they carry
// a wrong speed, and the fit is still exact.
TEST(ShearBandFit, LeavesOutBinsThatDidNotMove)
{
  const double R_in = 0.06, lambda = 5e-3;
  const std::string file = temp_file("band-displacement.csv");
  {
    std::ofstream out(file);
    out << std::setprecision(16) << "r,v_theta,displacement\n";
    for (int i = 0; i < 30; ++i)
      {
        const double r    = R_in + 0.06 * i / 29.;
        const bool   still = i >= 25;
        out << r << ',' << R_in * std::exp(-(r - R_in) / lambda) * (still ? 10. : 1.) << ','
            << (still ? 0.5 : 3.) << '\n';
      }
  }
  const auto out = fit::fit_shear_band(couette(), fit_of(file, fit::FitParameters::Type::shear_band));
  EXPECT_NEAR(out.fits[0].values[0], lambda, 1e-10 * lambda);
  EXPECT_EQ(out.extra["left_out_small_displacement"].get<unsigned>(), 5u);
}

// Rows without a position, speed or speed error (nan, as granulo dem writes
// them for bins without grains and inside a wall's sphere layer): left out
// and counted at the ends of the file, refused between rows with values
// unless Fit/Missing values = skip, refused anywhere with refuse.
TEST(VelocityProfile, MissingValues)
{
  const auto scene = couette(); // R_in = 0.06, R_out = 0.12
  const std::string file = temp_file("missing.csv");
  auto write = [&](const std::string &content) { std::ofstream(file) << content; };
  auto read  = [&](const fit::FitParameters::MissingValues mv) {
    auto f           = fit_of(file, fit::FitParameters::Type::shear_band);
    f.missing_values = mv;
    return fit::read_velocity_profile(f, scene);
  };
  auto refused = [&](const fit::FitParameters::MissingValues mv, const std::string &text) {
    try
      {
        read(mv);
        ADD_FAILURE() << "accepted";
      }
    catch (const core::InputError &e)
      {
        const std::string m = e.what();
        EXPECT_NE(m.find(text), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      }
  };
  using MV = fit::FitParameters::MissingValues;
  // two leading rows (one inside the wall: r < R_in), one trailing, one
  // without an error only
  write("r,v_theta,v_theta_err\n0.059,nan,nan\n0.06,nan,nan\n0.07,1,0.1\n0.08,0.5,0.05\n"
        "0.09,0.2,0.02\n0.10,0.1,nan\n0.13,nan,nan\n");
  {
    const auto d = read(MV::skip_at_ends);
    EXPECT_EQ(d.n_missing, 4u);
    ASSERT_EQ(d.x.size(), 3u);
    EXPECT_EQ(d.x[0], 0.07);
    EXPECT_EQ(d.x[2], 0.09);
    EXPECT_EQ(d.err[1], 0.05);
    EXPECT_NE(d.where[0].find("missing.csv:4"), std::string::npos) << d.where[0];
    EXPECT_TRUE(d.has_errors);
  }
  refused(MV::refuse, "missing.csv:2: column 'v_theta' is not finite (nan) (Fit/Missing values = refuse)");
  // a hole between rows with values
  write("r,v_theta\n0.07,1\n0.08,nan\n0.09,0.2\n0.10,nan\n");
  refused(MV::skip_at_ends, "missing.csv:3: column 'v_theta' is not finite (nan) between rows with values");
  {
    const auto d = read(MV::skip);
    EXPECT_EQ(d.n_missing, 2u);
    ASSERT_EQ(d.x.size(), 2u);
    EXPECT_EQ(d.x[1], 0.09);
  }
  // a missing position, inf, and a file of missing rows only
  write("r,v_theta\nnan,1\n0.07,1\n0.08,inf\n0.09,0.2\n");
  refused(MV::skip_at_ends, "missing.csv:4: column 'v_theta' is not finite (inf)");
  EXPECT_EQ(read(MV::skip).n_missing, 2u);
  write("r,v_theta\n0.07,nan\n0.08,nan\n");
  refused(MV::skip_at_ends, "missing.csv: no row has a finite r and v_theta");
  // order is checked on the rows kept: the missing row does not hide a
  // duplicate
  write("r,v_theta\n0.07,1\n0.08,nan\n0.07,0.5\n");
  refused(MV::skip, "missing.csv:4: column 'r': duplicate position 0.07");
  // a row without a displacement counts as one whose grains did not move
  write("r,v_theta,displacement\n0.06,nan,nan\n0.07,1,5\n0.08,0.5,nan\n0.09,0.2,0.5\n0.10,0.1,2\n");
  {
    const auto d = read(MV::skip_at_ends);
    EXPECT_EQ(d.n_missing, 1u);
    EXPECT_EQ(d.n_small_displacement, 2u);
    EXPECT_EQ(d.used, (std::vector<bool>{true, false, false, true}));
  }
}

// The profile.csv of a granulo dem annular run as it stands (the first run
// of validation/dem-to-xi, main 53057b9, kept in tests/fit/data/: 16 bins,
// nan in the two inside the walls' sphere layers (the DEM of the time
// started its bins at the wall centres), 9 of the 14 others moved >= 1 d)
// gives the fit of the 9 bins selected by hand (the way
// validation/dem-to-xi/run.py did it before), and that fit's A = 0.68
// (0.59 .. 0.78), with the scene of validation/dem-to-xi/fit-annular.prm.
TEST(ProfileFit, RawDemProfile)
{
  const std::string prm_file = "validation/dem-to-xi/fit-annular.prm";
  auto read = [&](const std::string &data) {
    dealii::ParameterHandler prm;
    fem::ProblemParameters::declare_parameters(prm);
    fit::FitParameters::declare_parameters(prm);
    core::read_parameters(prm, prm_file, {"Fit/Data file=" + data, "Fit/Plot=false"});
    fem::ProblemParameters scene;
    scene.parse_parameters(prm, prm_file);
    scene.solver.verbose = false;
    fit::FitParameters f;
    f.parse_parameters(prm, prm_file);
    return std::make_pair(scene, f);
  };
  // relative to the parameter file's folder
  const std::string raw = "../../tests/fit/data/dem-annular-53057b9/profile.csv";
  const auto [scene, f] = read(raw);
  EXPECT_EQ(f.missing_values, fit::FitParameters::MissingValues::skip_at_ends);
  EXPECT_EQ(f.minimum_displacement, 1.);
  const auto out = fit::fit_profile(scene, f);

  // by hand: the rows between the wall surfaces that moved at least 1 d
  const std::string by_hand = temp_file("annular-by-hand.csv");
  {
    std::ifstream in("validation/dem-to-xi/" + raw);
    std::ofstream out_csv(by_hand);
    std::string   header, line;
    std::getline(in, header);
    out_csv << "r,v_theta,v_theta_err\n";
    std::vector<std::string> names;
    {
      std::stringstream ss(header);
      for (std::string c; std::getline(ss, c, ',');)
        names.push_back(c);
    }
    auto col = [&](const std::string &n) {
      return std::find(names.begin(), names.end(), n) - names.begin();
    };
    unsigned n_kept = 0;
    while (std::getline(in, line))
      {
        std::vector<std::string> cells;
        std::stringstream        ss(line);
        for (std::string c; std::getline(ss, c, ',');)
          cells.push_back(c);
        const double r = std::stod(cells[col("r")]);
        if (r > 0.021 && r < 0.0389 && std::stod(cells[col("displacement")]) >= 1.)
          {
            out_csv << cells[col("r")] << ',' << cells[col("v_theta")] << ','
                    << cells[col("v_theta_err")] << '\n';
            ++n_kept;
          }
      }
    EXPECT_EQ(n_kept, 9u);
  }
  const auto [scene2, f2] = read(by_hand);
  const auto ref          = fit::fit_profile(scene2, f2);

  EXPECT_EQ(out.extra["left_out_missing_values"].get<unsigned>(), 2u);
  EXPECT_EQ(out.extra["left_out_small_displacement"].get<unsigned>(), 5u);
  EXPECT_EQ(out.extra["points_in_file"].get<unsigned>(), 16u);
  const double A = out.fits[0].values[0];
  EXPECT_NEAR(A, ref.fits[0].values[0], 1e-9 * A);
  EXPECT_NEAR(out.fits[0].parameters[0].ci95_low, ref.fits[0].parameters[0].ci95_low, 1e-8 * A);
  EXPECT_GT(A, 0.59);
  EXPECT_LT(A, 0.78);
}

// xi from the solver's own fields: xi^2 = (g - g_loc)/lap g holds exactly in
// the continuum, so the power law gives back A and nu (to the error of the
// second differences on 1 mm bins).
TEST(DemFieldsFit, RecoversAmplitudeAndExponentFromSolverFields)
{
  auto p = couette();
  fem::SteadySolver<1> s(p);
  s.setup();
  ASSERT_TRUE(s.solve().converged);
  const std::string file = temp_file("fields.csv");
  {
    std::ofstream out(file);
    out << std::setprecision(15) << "r,g,mu,P\n";
    for (int i = 0; i <= 60; ++i)
      {
        const auto v = s.point_values(dealii::Point<1>(0.06 + 0.06 * i / 60.));
        out << v.coordinate << ',' << v.g << ',' << v.mu << ',' << v.P << '\n';
      }
  }
  auto f              = fit_of(file, fit::FitParameters::Type::dem_fields);
  f.signal_to_noise   = 2.;
  const auto out      = fit::fit_dem_fields(p, f);
  EXPECT_NEAR(out.fits[0].values[0], 0.48, 0.02);
  EXPECT_NEAR(out.fits[0].values[1], 0.5, 0.02);
  EXPECT_GT(out.fits[0].parameters.size(), 1u);

  // a DEM run as it stands leaves g undefined (nan) where a bin has no
  // centred shear rate: those bins' stencils are left out, not refused
  const std::string with_nan = temp_file("fields-nan.csv");
  {
    std::ifstream in(file);
    std::ofstream out(with_nan);
    std::string   line;
    for (int row = -1; std::getline(in, line); ++row)
      {
        if (row == 1 || row == 30)
          line = line.substr(0, line.find(',')) + ",nan,nan,nan";
        out << line << '\n';
      }
  }
  const auto out_nan = fit::fit_dem_fields(p, fit_of(with_nan, fit::FitParameters::Type::dem_fields));
  EXPECT_NEAR(out_nan.fits[0].values[0], out.fits[0].values[0], 0.02);
  // rows 1 and 30 spoil the stencils of bins 1, 2 and 29, 30, 31 (bin 0 is an end)
  EXPECT_EQ(out_nan.extra["well_conditioned"]["undefined_g_mu_or_P_in_stencil"].get<unsigned>(), 5u);
}

// Malformed data files: one line naming the file and line.
TEST(DataTable, RejectsMalformedFiles)
{
  auto expect_error = [](const std::string &content, const std::string &text) {
    const std::string file = temp_file("bad.csv");
    std::ofstream(file) << content;
    try
      {
        const auto t = fit::DataTable::read_csv(file);
        fit::require_increasing(t, "r");
        t.column("v_theta");
        FAIL() << "accepted: " << content;
      }
    catch (const core::InputError &e)
      {
        const std::string m = e.what();
        EXPECT_NE(m.find(text), std::string::npos) << m;
        EXPECT_NE(m.find(file), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      }
  };
  expect_error("r,v\n0.06,1\n", "no column 'v_theta'");
  expect_error("r,v_theta\n0.06,1\n0.07,abc\n", ":3: column 'v_theta': 'abc' is not a number");
  expect_error("r,v_theta\n0.07,1\n0.06,1\n", ":3: column 'r': unsorted");
  expect_error("r,v_theta\n0.06,1\n0.06,1\n", ":3: column 'r': duplicate");
  expect_error("r,v_theta\n0.06,1\n0.07,nan\n", ":3: column 'v_theta' is not finite");
  expect_error("r,v_theta\n0.06,1,3\n", ":2: 3 cells, the header has 2");
}
