#ifndef GRANULO_TESTS_DEM_RUN_HELPERS_H
#define GRANULO_TESTS_DEM_RUN_HELPERS_H

#include <granulo/core/output_directory.h>
#include <granulo/dem/run.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace granulo::dem::test
{
  /// The contact law of the tests' hand-made contacts: the thesis law with
  /// k_n = 1e5 N/m (10 N per 0.1 mm of overlap), k_t = 2/7 k_n,
  /// restitution 0.7 and the given friction.
  inline void use_hand_made_contact_law(ContactParameters &contact,
                                        const double       friction)
  {
    contact.model                = ContactModel::thesis;
    contact.normal_stiffness     = 1e5;
    contact.tangential_stiffness = 2.0 / 7.0 * 1e5;
    contact.restitution          = 0.7;
    contact.friction             = friction;
  }

  /// A path private to this test process (ctest runs tests in parallel,
  /// and the tests of one fixture in separate processes).
  inline std::string scratch(const std::string &name)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("granulo-dem-tests-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }

  /// Removes this process's scratch directory when the test binary exits.
  inline struct ScratchCleanup
  {
    ~ScratchCleanup()
    {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                    ("granulo-dem-tests-" + std::to_string(::getpid())),
                                  ec);
    }
  } scratch_cleanup;

  inline std::string read_text(const std::string &file)
  {
    std::ifstream     in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// Run @p prm to completion into its output directory (committed).
  inline bool run(const RunParameters &prm)
  {
    core::StagedOutputDirectory out(prm.output_directory);
    std::ostringstream          log;
    const bool                  done = run_dem(prm, out, log);
    if (done)
      out.commit();
    return done;
  }

  inline nlohmann::json summary(const RunParameters &prm)
  {
    return nlohmann::json::parse(read_text(prm.output_directory + "/summary.json"));
  }

  /// Columns of a CSV file by header name.
  inline std::vector<double> csv_column(const std::string &file, const std::string &name)
  {
    std::ifstream in(file);
    std::string   line, cell;
    std::getline(in, line);
    std::stringstream  header(line);
    int                index = -1, k = 0;
    while (std::getline(header, cell, ','))
      {
        if (cell == name)
          index = k;
        ++k;
      }
    std::vector<double> values;
    while (index >= 0 && std::getline(in, line))
      {
        std::stringstream row(line);
        for (int c = 0; std::getline(row, cell, ','); ++c)
          if (c == index)
            values.push_back(std::stod(cell));
      }
    return values;
  }

  /// A small mono-disperse Lees–Edwards simple shear at I = 0.1.
  inline RunParameters small_simple_shear(const std::string &name)
  {
    RunParameters p;
    p.scene             = SceneType::simple_shear;
    p.sizes             = SizeDistribution::mono;
    p.n_particles       = 400;
    p.n_steps           = 3000;
    p.preparation_strain = 0;
    p.threads           = 1;
    p.progress_interval = 0;
    p.sample_interval   = 50;
    p.time_series_interval = 50;
    p.output_directory  = scratch(name);
    p.checkpoint_file   = scratch(name + ".checkpoint");
    return p;
  }
} // namespace granulo::dem::test

#endif
