#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <system_error>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace granulo::core
{
  namespace
  {
    constexpr const char *results_header = "granulo output folder";
    constexpr const char *staging_header = "granulo staging folder";

    std::string quoted(const fs::path &p) { return "'" + p.string() + "'"; }

    /// fsync one file or folder; the system's reason on failure, else "".
    std::string sync_path(const fs::path &p, const bool folder)
    {
      const int fd = ::open(p.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
      if (fd < 0)
        return std::strerror(errno);
      const bool ok  = ::fsync(fd) == 0 || errno == EINVAL; // EINVAL: cannot be synced
      const int  err = errno;
      ::close(fd);
      return ok ? std::string() : std::strerror(err);
    }

    /// Before the rename that publishes the results: every file on disk,
    /// so that a crash after it cannot leave a published but empty file.
    void sync_tree(const fs::path &folder)
    {
      std::error_code ec;
      for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file() || (it->is_directory() && !it->is_symlink()))
          if (const auto why = sync_path(it->path(), it->is_directory()); !why.empty())
            throw OutputError("Output/Directory: cannot write " + quoted(it->path()) + ": " + why);
      if (const auto why = sync_path(folder, true); !why.empty())
        throw OutputError("Output/Directory: cannot write " + quoted(folder) + ": " + why);
    }

    /// Relative paths of every entry below `folder` (symbolic links are
    /// listed, not followed), the marker excluded.
    std::vector<std::string> entries_below(const fs::path &folder)
    {
      std::vector<std::string> out;
      std::error_code          ec;
      for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end;
           it.increment(ec))
        {
          const std::string rel = fs::relative(it->path(), folder, ec).generic_string();
          if (rel != output_marker_name)
            out.push_back(rel);
        }
      if (ec)
        throw InputError("Output/Directory: cannot list " + quoted(folder) + ": " +
                         ec.message());
      std::sort(out.begin(), out.end());
      return out;
    }

    std::string marker_header(const fs::path &folder)
    {
      std::ifstream in(folder / output_marker_name);
      std::string   line;
      std::getline(in, line);
      return line;
    }

    void write_marker(const fs::path &folder, const char *header,
                      const std::vector<std::string> &entries)
    {
      const fs::path marker = folder / output_marker_name;
      std::ofstream  out(marker, std::ios::trunc);
      out << header << '\n';
      for (const auto &e : entries)
        out << e << '\n';
      close_checked(out, marker.string());
    }

    /// Is `p` the current folder, one of its parents, the home folder or
    /// the root? Replacing any of them would take the user's files along.
    std::string protected_location(const fs::path &p)
    {
      std::error_code ec;
      const fs::path  target = fs::weakly_canonical(p, ec);
      if (ec)
        return "";
      const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
      if (!ec)
        {
          if (target == cwd)
            return "the current folder";
          for (fs::path a = cwd.parent_path(); !a.empty(); a = a.parent_path())
            {
              if (target == a)
                return "a parent of the current folder";
              if (a == a.parent_path())
                break;
            }
        }
      if (const char *home = std::getenv("HOME"); home && *home)
        {
          const fs::path h = fs::weakly_canonical(home, ec);
          if (!ec && target == h)
            return "the home folder";
        }
      if (target == target.root_path())
        return "the root folder";
      return "";
    }

    /// Delete from `folder` exactly what its marker lists, then the marker
    /// and the folder itself if nothing else is left in it.
    void remove_marked(const fs::path &folder)
    {
      std::vector<std::string> entries = marked_entries(folder.string());
      // Deepest first, so that folders are empty when their turn comes.
      std::sort(entries.begin(), entries.end(), [](const auto &a, const auto &b) {
        return a.size() > b.size();
      });
      std::error_code ec;
      for (const auto &e : entries)
        fs::remove(folder / e, ec); // a non-empty folder stays
      fs::remove(folder / output_marker_name, ec);
      fs::remove(folder, ec);
      if (fs::exists(folder))
        std::cerr << "granulo: warning: " << quoted(folder)
                  << " kept: it holds files that granulo did not write" << std::endl;
    }

    /// Staging folders of earlier runs that were killed: hidden, named
    /// after the target, marked as granulo's staging folders and owned by a
    /// process that no longer exists.
    void remove_abandoned_staging(const fs::path &parent, const std::string &name)
    {
      const std::string prefix = "." + name + ".partial-";
      std::error_code   ec;
      for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec))
        {
          const std::string entry = it->path().filename().string();
          if (entry.rfind(prefix, 0) != 0 || !it->is_directory() || it->is_symlink())
            continue;
          char       *tail = nullptr;
          const long  pid  = std::strtol(entry.c_str() + prefix.size(), &tail, 10);
          const bool  alive = pid > 0 && *tail == '\0' &&
                             (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
          if (alive && pid != ::getpid())
            continue;
          if (marker_header(it->path()) != staging_header)
            continue;
          std::error_code rm;
          fs::remove_all(it->path(), rm);
        }
    }
  } // namespace

  OutputError::OutputError(const std::string &message)
    : std::runtime_error(short_message(message))
  {}

  void close_checked(std::ofstream &out, const std::string &file)
  {
    if (!out.is_open())
      throw OutputError("cannot create " + quoted(fs::path(file)) + ": " + std::strerror(errno));
    errno = 0;
    out.flush();
    const bool written = static_cast<bool>(out);
    const int  err     = errno;
    out.close();
    if (!written || !out)
      throw OutputError("cannot write " + quoted(fs::path(file)) + ": " +
                        (err != 0 ? std::strerror(err) : errno != 0 ? std::strerror(errno) :
                                                                      "write failed") +
                        " (disk full or file-size limit?)");
  }

  void write_file_atomically(const std::string &file, const char *data, const std::size_t size)
  {
    const std::string tmp  = file + ".tmp";
    auto              fail = [&](const std::string &what, const int err) {
      ::unlink(tmp.c_str());
      throw OutputError("cannot write " + quoted(fs::path(file)) + ": " + what + ": " + std::strerror(err));
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
      throw OutputError("cannot create " + quoted(fs::path(tmp)) + ": " + std::strerror(errno));
    for (std::size_t done = 0; done < size;)
      {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n < 0 && errno == EINTR)
          continue;
        if (n <= 0)
          {
            const int err = n < 0 ? errno : ENOSPC;
            ::close(fd);
            fail("wrote " + std::to_string(done) + " of " + std::to_string(size) + " bytes", err);
          }
        done += static_cast<std::size_t>(n);
      }
    if (::fsync(fd) != 0)
      {
        const int err = errno;
        ::close(fd);
        fail("fsync", err);
      }
    if (::close(fd) != 0)
      fail("close", errno);
    if (::rename(tmp.c_str(), file.c_str()) != 0)
      fail("rename", errno);
    const fs::path parent = fs::path(file).parent_path();
    sync_path(parent.empty() ? fs::path(".") : parent, true); // best effort
  }

  std::vector<std::string> marked_entries(const std::string &folder)
  {
    std::ifstream            in(fs::path(folder) / output_marker_name);
    std::vector<std::string> out;
    std::string              line;
    if (!std::getline(in, line))
      return out;
    while (std::getline(in, line))
      if (!line.empty())
        out.push_back(line);
    return out;
  }

  void check_replaceable_output_directory(const std::string &path, const std::string &entry)
  {
    const fs::path  p(path);
    std::error_code ec;
    const auto      status = fs::symlink_status(p, ec);
    if (ec || status.type() == fs::file_type::not_found)
      return;
    const std::string where = entry + ": " + quoted(p) + " ";
    if (status.type() == fs::file_type::symlink)
      throw InputError(where + "is a symbolic link; granulo writes only into a new folder "
                               "or one it made itself");
    if (status.type() != fs::file_type::directory)
      throw InputError(where + "exists and is not a folder; choose another name");
    if (const std::string what = protected_location(p); !what.empty())
      throw InputError(where + "is " + what + "; choose a new folder for the results");
    const auto present = entries_below(p);
    if (present.empty())
      return;
    if (marker_header(p) != results_header)
      throw InputError(where + "holds files that granulo did not write (e.g. '" + present.front() +
                       "'); choose a new folder or move them");
    const auto                  listed = marked_entries(path);
    const std::set<std::string> own(listed.begin(), listed.end());
    for (const auto &e : present)
      if (own.count(e) == 0)
        throw InputError(where + "holds '" + e +
                         "', which granulo did not write; choose a new folder or move it");
  }

  StagedOutputDirectory::StagedOutputDirectory(const std::string &target)
    : target_path(target)
  {
    if (target.empty())
      throw InputError("Output/Directory: must not be empty");
    fs::path t(target);
    while (t.filename().empty() && t.has_parent_path() && t != t.root_path())
      t = t.parent_path();
    if (t.filename() == "." || t.filename() == ".." || t == t.root_path())
      {
        check_replaceable_output_directory(target, "Output/Directory");
        throw InputError("Output/Directory: '" + target + "' names no new folder");
      }
    target_path = t.string();
    check_replaceable_output_directory(target_path, "Output/Directory");

    const fs::path parent = t.parent_path().empty() ? fs::path(".") : t.parent_path();
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec)
      throw InputError("Output/Directory: cannot create " + quoted(parent) + ": " + ec.message());
    remove_abandoned_staging(parent, t.filename().string());
    staging_path =
      (parent / ("." + t.filename().string() + ".partial-" + std::to_string(::getpid()))).string();
    if (!fs::create_directory(staging_path, ec) || ec)
      throw InputError("Output/Directory: cannot create " + staging_path +
                       (ec ? ": " + ec.message() : std::string()));
    write_marker(staging_path, staging_header, {});
  }

  StagedOutputDirectory::~StagedOutputDirectory()
  {
    if (!committed && marker_header(staging_path) == staging_header)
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
    write_marker(staging_path, results_header, entries_below(staging_path));
    sync_tree(staging_path);
    std::error_code ec;
    const bool      replace = fs::exists(fs::symlink_status(target_path, ec));
    if (!replace)
      {
        fs::rename(staging_path, target_path, ec);
        if (ec)
          throw InputError("Output/Directory: cannot move results to " + target_path + ": " +
                           ec.message());
        committed = true;
        const fs::path parent = fs::path(target_path).parent_path();
        sync_path(parent.empty() ? fs::path(".") : parent, true); // the rename itself
        return;
      }

    // The target may have changed while we ran: check again, and keep the
    // new results where they are rather than touch a user's file.
    try
      {
        check_replaceable_output_directory(target_path, "Output/Directory");
      }
    catch (const InputError &e)
      {
        committed = true;
        throw InputError(std::string(e.what()) + " (results kept in " + staging_path + ")");
      }

    std::string old_path = staging_path;
    if (::renameat2(AT_FDCWD, staging_path.c_str(), AT_FDCWD, target_path.c_str(),
                    RENAME_EXCHANGE) != 0)
      {
        // File systems without an atomic exchange: move the old results
        // aside first (still granulo's own, still marked).
        old_path = (fs::path(staging_path).parent_path() /
                    ("." + fs::path(target_path).filename().string() + ".old-" +
                     std::to_string(::getpid())))
                     .string();
        fs::rename(target_path, old_path, ec);
        if (!ec)
          fs::rename(staging_path, target_path, ec);
        if (ec)
          throw InputError("Output/Directory: cannot replace " + target_path + ": " +
                           ec.message());
      }
    committed = true;
    const fs::path parent = fs::path(target_path).parent_path();
    sync_path(parent.empty() ? fs::path(".") : parent, true); // the rename itself
    remove_marked(old_path);
  }
} // namespace granulo::core
