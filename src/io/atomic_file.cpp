#include "formsim/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace formsim {

AtomicFile::AtomicFile(std::string path, std::size_t buffer_bytes, PartialName partial)
    : path_(std::move(path)),
      partial_path_(partial == PartialName::kPerProcess
                        ? path_ + "." + std::to_string(::getpid()) + ".partial"
                        : path_ + ".partial"),
      buffer_(buffer_bytes) {
  // A filebuf takes a buffer only before it opens its file.
  if (buffer_bytes > 0) {
    out_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  }
  out_.open(partial_path_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw std::runtime_error(path_ + ": cannot create the file (" + std::strerror(errno) + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(partial_path_.c_str());
  }
}

void AtomicFile::Commit() {
  out_.flush();
  const bool write_ok = static_cast<bool>(out_);
  out_.close();
  if (!write_ok || out_.fail()) {
    std::remove(partial_path_.c_str());
    committed_ = true;
    throw std::runtime_error(path_ + ": write failed (disk full or I/O error)");
  }
  if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(partial_path_.c_str());
    committed_ = true;
    throw std::runtime_error(path_ + ": cannot rename the finished file into place (" + why + ")");
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& content, PartialName partial) {
  AtomicFile file(path, 0, partial);
  file.stream() << content;
  file.Commit();
}

}  // namespace formsim
