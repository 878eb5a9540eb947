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

bool AtomicFile::Write(const char* data, std::size_t size) {
  errno = 0;
  out_.write(data, static_cast<std::streamsize>(size));
  if (!out_ && error_.empty()) error_ = FailureMessage(errno);
  return static_cast<bool>(out_);
}

std::string AtomicFile::FailureMessage(int error_number) const {
  // The stream keeps no errno: the system's reason is that of the failed write(2) just made.
  return path_ + ": write failed (" +
         (error_number != 0 ? std::string(std::strerror(error_number)) : "I/O error") + ")";
}

void AtomicFile::Commit() {
  errno = 0;
  out_.flush();
  const int flush_errno = errno;
  const bool write_ok = static_cast<bool>(out_);
  errno = 0;
  out_.close();
  const int close_errno = errno;
  if (!write_ok || out_.fail()) {
    std::string why = error_;
    if (why.empty()) why = FailureMessage(flush_errno != 0 ? flush_errno : close_errno);
    std::remove(partial_path_.c_str());
    committed_ = true;
    throw WriteError(why);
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
