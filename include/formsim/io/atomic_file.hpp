#pragma once
/// @file
/// Output files that appear complete or not at all.

#include <fstream>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace formsim {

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

  /// Flushes, closes and renames. @throws std::runtime_error naming the file on any write error
  /// (a full disk, say); the partial file is then removed.
  void Commit();

 private:
  std::string path_;
  std::string partial_path_;
  std::vector<char> buffer_;  // before out_: it must outlive the stream
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes @p content to @p path through an AtomicFile (its temporary name as @p partial says).
void WriteFileAtomically(const std::string& path, const std::string& content,
                         PartialName partial = PartialName::kShared);

}  // namespace formsim
