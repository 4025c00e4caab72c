#ifndef GRANULO_CORE_OUTPUT_DIRECTORY_H
#define GRANULO_CORE_OUTPUT_DIRECTORY_H

#include <string>

namespace granulo::core
{
  /// An output directory that appears only when the run succeeds.
  ///
  /// Files are written into a hidden staging directory beside the target;
  /// commit() replaces the target by it in one rename. If the object is
  /// destroyed without commit() (error, exception, non-converged solve) the
  /// staging directory is removed, so no half-written output is left.
  class StagedOutputDirectory
  {
  public:
    explicit StagedOutputDirectory(const std::string &target);
    ~StagedOutputDirectory();

    StagedOutputDirectory(const StagedOutputDirectory &) = delete;
    StagedOutputDirectory &operator=(const StagedOutputDirectory &) = delete;

    /// Path of a file inside the staging directory.
    std::string file(const std::string &name) const;

    /// Move the staging directory to the target (replacing an older one).
    void commit();

    const std::string &target() const { return target_path; }

  private:
    std::string target_path;
    std::string staging_path;
    bool        committed = false;
  };
} // namespace granulo::core

#endif
