#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>

#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace fs = std::filesystem;

namespace granulo::core
{
  StagedOutputDirectory::StagedOutputDirectory(const std::string &target)
    : target_path(target)
  {
    if (target.empty())
      throw InputError("Output/Directory: must not be empty");
    fs::path t(target);
    if (t.filename().empty())
      t = t.parent_path();
    const fs::path parent = t.parent_path().empty() ? fs::path(".") :
                                                      t.parent_path();
    staging_path = (parent / ("." + t.filename().string() + ".partial-" +
                              std::to_string(::getpid())))
                     .string();
    std::error_code ec;
    fs::create_directories(parent, ec);
    fs::remove_all(staging_path, ec);
    if (!fs::create_directories(staging_path, ec) || ec)
      throw InputError("Output/Directory: cannot create " + staging_path +
                       (ec ? ": " + ec.message() : std::string()));
  }

  StagedOutputDirectory::~StagedOutputDirectory()
  {
    if (!committed)
      {
        std::error_code ec;
        fs::remove_all(staging_path, ec);
      }
  }

  std::string StagedOutputDirectory::file(const std::string &name) const
  {
    return (fs::path(staging_path) / name).string();
  }

  void StagedOutputDirectory::commit()
  {
    std::error_code ec;
    if (fs::exists(target_path))
      fs::remove_all(target_path, ec);
    fs::rename(staging_path, target_path, ec);
    if (ec)
      throw InputError("Output/Directory: cannot move results to " +
                       target_path + ": " + ec.message());
    committed = true;
  }
} // namespace granulo::core
