#ifndef GRANULO_CORE_OUTPUT_DIRECTORY_H
#define GRANULO_CORE_OUTPUT_DIRECTORY_H

#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace granulo::core
{
  /// Name of the marker file that makes a folder granulo's own. It lists,
  /// one per line, every file and folder granulo wrote into it.
  inline constexpr const char *output_marker_name = ".granulo-output";

  /// An output directory that appears only when the run succeeds, and that
  /// never costs the user a file.
  ///
  /// The constructor checks the target before any work is done and throws
  /// InputError (one line) if replacing it could remove anything granulo did
  /// not write: an existing file or symbolic link, the current folder, a
  /// parent of it, the home folder, or a folder without granulo's marker or
  /// with entries its marker does not list. Files are then written into a
  /// hidden staging folder beside the target (itself marked, so a run killed
  /// mid-way leaves a folder that later runs recognise and clear); commit()
  /// swaps it with the target in one atomic rename (renameat2 with
  /// RENAME_EXCHANGE), so the previous results stay whole until the new ones
  /// are in place, and then deletes, from the old results, only the entries
  /// their marker lists.
  class StagedOutputDirectory
  {
  public:
    explicit StagedOutputDirectory(const std::string &target);
    ~StagedOutputDirectory();

    StagedOutputDirectory(const StagedOutputDirectory &) = delete;
    StagedOutputDirectory &operator=(const StagedOutputDirectory &) = delete;

    /// Path of a file inside the staging directory.
    std::string file(const std::string &name) const;

    /// Move the staging directory to the target (replacing an older one of
    /// granulo's).
    void commit();

    const std::string &target() const { return target_path; }

  private:
    std::string target_path;
    std::string staging_path;
    bool        committed = false;
  };

  /// A results or checkpoint file that could not be written completely (disk
  /// full, file-size limit, I/O error). The message is one line naming the
  /// file and the system's reason; the run ends with a non-zero exit and
  /// the previous results (or checkpoint) are left as they were.
  class OutputError : public std::runtime_error
  {
  public:
    explicit OutputError(const std::string &message);
  };

  /// Flush and close @p out, which was opened on @p file; throws
  /// OutputError if it never opened or any write failed. Every writer of a
  /// results file ends with it: a short file must never be committed.
  void close_checked(std::ofstream &out, const std::string &file);

  /// Write @p size bytes to @p file through a new temporary beside it
  /// (file + ".tmp"), fsync it, rename it over @p file and fsync the folder:
  /// afterwards @p file holds either its old content or all of the new one,
  /// even after a crash or a power cut. Throws OutputError (the temporary
  /// removed) if any step fails.
  void write_file_atomically(const std::string &file, const char *data, std::size_t size);

  /// Throws InputError (naming `entry`) unless `path` may be made or
  /// replaced as granulo's output folder; see StagedOutputDirectory.
  void check_replaceable_output_directory(const std::string &path,
                                          const std::string &entry);

  /// The entries granulo's marker in `folder` lists (relative paths), or
  /// nothing if the folder has no marker.
  std::vector<std::string> marked_entries(const std::string &folder);
} // namespace granulo::core

#endif
