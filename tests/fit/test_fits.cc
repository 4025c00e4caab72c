// Fits against data with known answers: profiles made by the solver with a
// known A and noise (fixed seed), synthetic mu(I) / phi(I) points, an exact
// exponential shear band, and fluidity fields of a solver profile.

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fit/data_table.h>
#include <granulo/fit/fits.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>

using namespace granulo;

namespace
{
  fem::ProblemParameters couette(const std::vector<std::string> &overrides = {})
  {
    dealii::ParameterHandler prm;
    fem::ProblemParameters::declare_parameters(prm);
    core::read_parameters(prm, "prm/couette-1d-nonlocal.prm", overrides);
    fem::ProblemParameters p;
    p.parse_parameters(prm, "prm/couette-1d-nonlocal.prm");
    p.solver.verbose = false;
    return p;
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
  const auto out     = fit::fit_local_rheology(scene, fit_of(file, fit::FitParameters::Type::local_rheology));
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
