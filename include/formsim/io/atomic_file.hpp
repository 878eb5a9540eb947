#pragma once
/// @file
/// Output files that appear complete or not at all.

#include <fstream>
#include <stdexcept>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace formsim {

/// A file that could not be written (a full disk, a file-size limit, an I/O error): its message
/// names the file and the system's reason. Not the run's fault: a study does not record it as the
/// run's result.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The name an AtomicFile is written under before its rename.
enum class PartialName {
  kShared,      ///< "<path>.partial"
  /// "<path>.<pid>.partial": for a file that several processes sharing a folder may write at the
  /// same time (a study's shards write one study.json); none writes into another's temporary
  /// file, each renames a whole copy into place.
  kPerProcess,
};

/// Writes to "<path>.partial" (or PartialName::kPerProcess's name) and renames it to <path> on Commit(). A file that is never
/// committed (an exception, a crash before Commit) is removed by the destructor, so a reader never
/// mistakes a half-written file for a whole one.
class AtomicFile {
 public:
  /// @throws std::runtime_error naming the file if it cannot be created.
  explicit AtomicFile(std::string path) : AtomicFile(std::move(path), 0) {}
  /// The same with a write buffer of @p buffer_bytes (0: the library's own, a few KiB): a large
  /// file written in big blocks takes fewer system calls.
  AtomicFile(std::string path, std::size_t buffer_bytes)
      : AtomicFile(std::move(path), buffer_bytes, PartialName::kShared) {}
  /// The same, written under the temporary name @p partial says.
  AtomicFile(std::string path, std::size_t buffer_bytes, PartialName partial);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }

  /// Writes @p size bytes through stream(). @returns false on a write error, whose reason (the
  /// system's, e.g. "No space left on device", "File too large") is kept for error().
  bool Write(const char* data, std::size_t size);
  /// "<path>: write failed (<reason>)" once a Write() has failed; empty before.
  const std::string& error() const { return error_; }

  /// Flushes, closes and renames. @throws WriteError naming the file and the system's
  /// reason on any write error (a full disk, a file-size limit); the partial file is then
  /// removed.
  void Commit();

 private:
  std::string path_;
  std::string partial_path_;
  std::vector<char> buffer_;  // before out_: it must outlive the stream
  std::ofstream out_;
  bool committed_ = false;
  std::string error_;

  std::string FailureMessage(int error_number) const;
};

/// Writes @p content to @p path through an AtomicFile (its temporary name as @p partial says).
void WriteFileAtomically(const std::string& path, const std::string& content,
                         PartialName partial = PartialName::kShared);

}  // namespace formsim
