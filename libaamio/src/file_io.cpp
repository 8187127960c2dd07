// Whole-file reads and atomic writes.
//
// note: files are read fully into memory rather than memory-mapped: AAM
// files are at most a few hundred MB, a read of that size runs at memory
// speed, and a private buffer cannot change under the parser if another
// process rewrites the file.
#include <aam/aamio.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace aam {

namespace {

/// Asks the kernel for transparent huge pages under a large buffer that is
/// about to be filled: 2 MB pages instead of 4 KB ones, so filling a 100 MB
/// file costs 50 page faults instead of 25,000.
/// note: only a hint (THP may be off, or "madvise" only, as on Debian);
/// the page-aligned interior of the buffer is advised, nothing else.
void advise_huge_pages(char* data, size_t size) {
  constexpr size_t kHuge = size_t(2) << 20;
  if (size < 2 * kHuge) return;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + size) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

} // namespace

std::optional<std::string> read_bytes(const std::string& path, std::string* error) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (error) *error = std::strerror(errno);
    return std::nullopt;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    if (error) *error = S_ISDIR(st.st_mode) ? "a directory" : "not a regular file";
    ::close(fd);
    return std::nullopt;
  }
  std::string bytes;
  const size_t size = static_cast<size_t>(st.st_size);
  bytes.reserve(size);
  advise_huge_pages(bytes.data(), size);
  bytes.resize(size);
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  bytes.resize(done); // the file may have shrunk since fstat
  // ... or grown: take the rest too.
  char buf[65536];
  for (;;) {
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return bytes;
}

Status write_temporary(const std::string& path, std::string_view bytes, std::string* temporary) {
  // The temporary lives in the same directory, so rename() is atomic.
  std::string tmp = path + ".tmp-XXXXXX";
  int fd = ::mkstemp(tmp.data());
  if (fd < 0) return Status::io(path + ": cannot create a temporary file: " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      return Status::io(path + ": write failed: " + why);
    }
    done += static_cast<size_t>(n);
  }
  // mkstemp makes the file 0600: keep the permissions of the file we replace,
  // or give a new one the usual rw-r--r--.
  struct stat old {};
  ::fchmod(fd, ::stat(path.c_str(), &old) == 0 ? (old.st_mode & 07777) : 0644);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    return Status::io(path + ": write failed: " + why);
  }
  *temporary = std::move(tmp);
  return Status::success();
}

Status rename_temporary(const std::string& temporary, const std::string& path) {
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    std::string why = std::strerror(errno);
    ::unlink(temporary.c_str());
    return Status::io(path + ": cannot replace the file: " + why);
  }
  return Status::success();
}

Status write_bytes_atomic(const std::string& path, std::string_view bytes) {
  std::string tmp;
  if (Status s = write_temporary(path, bytes, &tmp); !s.ok()) return s;
  return rename_temporary(tmp, path);
}

Status write_files_atomic(const std::vector<FileToWrite>& files, const std::function<bool()>& proceed,
                          size_t* failed) {
  std::vector<std::string> temporaries;
  auto discard = [&](size_t from) {
    for (size_t i = from; i < temporaries.size(); ++i)
      ::unlink(temporaries[i].c_str());
  };
  for (const FileToWrite& f : files) {
    std::string tmp;
    if (Status s = write_temporary(f.path, f.bytes, &tmp); !s.ok()) {
      discard(0);
      if (failed) *failed = temporaries.size();
      return s;
    }
    temporaries.push_back(std::move(tmp));
  }
  if (proceed && !proceed()) {
    discard(0);
    return Status::cancelled("cancelled before the files were renamed into place; none was written");
  }
  for (size_t i = 0; i < files.size(); ++i)
    if (Status s = rename_temporary(temporaries[i], files[i].path); !s.ok()) {
      discard(i + 1);
      if (failed) *failed = i;
      return s;
    }
  return Status::success();
}

} // namespace aam
