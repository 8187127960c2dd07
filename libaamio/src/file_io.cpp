// Whole-file reads and atomic writes.
//
// note: files are read fully into memory rather than memory-mapped: AAM
// files are at most a few hundred MB, a read of that size runs at memory
// speed, and a private buffer cannot change under the parser if another
// process rewrites the file.
#include <aam/aamio.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <pthread.h>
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

/// What a file of `mode` is, for messages.
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

/// The temporaries write_temporary made that are neither renamed nor
/// removed yet, for remove_live_temporaries in a signal handler: fixed
/// slots (no allocation, no lock). A slot is claimed (kWriting) before its
/// path is copied and published (kLive) after, so the handler only ever
/// reads complete paths.
constexpr size_t kLiveSlots = 256;
constexpr size_t kLivePathMax = 4096;
enum : int { kFree = 0, kWriting = 1, kLive = 2 };
char g_live_paths[kLiveSlots][kLivePathMax];
std::atomic<int> g_live_state[kLiveSlots];

void register_live(const std::string& path) {
  if (path.size() >= kLivePathMax) return; // best effort: too long to keep
  for (size_t i = 0; i < kLiveSlots; ++i) {
    int expected = kFree;
    if (!g_live_state[i].compare_exchange_strong(expected, kWriting, std::memory_order_acquire)) continue;
    std::memcpy(g_live_paths[i], path.c_str(), path.size() + 1);
    g_live_state[i].store(kLive, std::memory_order_release);
    return;
  }
}

void unregister_live(const std::string& path) {
  for (size_t i = 0; i < kLiveSlots; ++i)
    if (g_live_state[i].load(std::memory_order_acquire) == kLive && path == g_live_paths[i]) {
      g_live_state[i].store(kFree, std::memory_order_release);
      return;
    }
}

/// Holds back the signals that end a process with its temporaries removed
/// (SIGINT, SIGTERM, SIGHUP) for a scope: a handler that runs between the
/// creation of a temporary and its registration would miss it, and one
/// that runs between two renames of a group would leave half the group
/// replaced. A signal that arrives meanwhile is delivered when the scope
/// ends.
class TerminationSignalsHeld {
public:
  TerminationSignalsHeld() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : {SIGINT, SIGTERM, SIGHUP})
      sigaddset(&set, sig);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~TerminationSignalsHeld() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  TerminationSignalsHeld(const TerminationSignalsHeld&) = delete;
  TerminationSignalsHeld& operator=(const TerminationSignalsHeld&) = delete;

private:
  sigset_t previous_;
};

} // namespace

void remove_live_temporaries() noexcept {
  for (size_t i = 0; i < kLiveSlots; ++i)
    if (g_live_state[i].load(std::memory_order_acquire) == kLive) ::unlink(g_live_paths[i]);
}

Status resolve_output(const std::string& path, std::string* target) {
  // note: links are followed one at a time (lstat + readlink) rather than
  // with realpath(), which needs the final file to exist and resolves every
  // directory link on the way too: only the last component's links decide
  // where the new file goes.
  std::string at = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(at.c_str(), &st) != 0) {
      if (errno != ENOENT) return Status::io(path + ": cannot look at the file: " + std::strerror(errno));
      if (at != path)
        return Status::io(path + ": is a symbolic link to " + at +
                          ", which does not exist; refusing to write through a dangling link");
      *target = at;
      return Status::success();
    }
    if (S_ISREG(st.st_mode)) {
      *target = at;
      return Status::success();
    }
    if (!S_ISLNK(st.st_mode))
      return Status::io(path + ": is " + kind_of(st.st_mode) +
                        (at != path ? " (through a symbolic link)" : "") +
                        "; only a regular file is replaced");
    if (hops >= 40) return Status::io(path + ": too many levels of symbolic links");
    char buf[4096];
    const ssize_t n = ::readlink(at.c_str(), buf, sizeof buf);
    if (n < 0 || n == static_cast<ssize_t>(sizeof buf))
      return Status::io(path + ": cannot read the symbolic link: " + std::strerror(errno));
    std::string link(buf, static_cast<size_t>(n));
    if (link.empty() || link[0] != '/') {
      const size_t slash = at.find_last_of('/');
      if (slash != std::string::npos) link = at.substr(0, slash + 1) + link;
    }
    at = std::move(link);
  }
}

Status check_regular_input(const std::string& path, int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Status::io(path + ": cannot read the file: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return Status::io(path + ": is " + std::string(kind_of(st.st_mode)) + ", not a regular file");
  return Status::success();
}

std::optional<std::string> read_bytes(const std::string& path, std::string* error) {
  // note: O_NONBLOCK, so that opening a FIFO returns at once (a blocking
  // open waits for a writer forever); what is not a regular file is then
  // refused before a byte is read. Regular files ignore the flag.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (error) *error = std::strerror(errno);
    return std::nullopt;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    if (error) *error = std::string("it is ") + kind_of(st.st_mode) + ", not a regular file";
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
  std::string target;
  if (Status s = resolve_output(path, &target); !s.ok()) return s;
  // The temporary lives in the target's directory, so rename() is atomic.
  std::string tmp = target + ".tmp-XXXXXX";
  int fd = -1;
  {
    TerminationSignalsHeld held;
    fd = ::mkstemp(tmp.data());
    if (fd >= 0) register_live(tmp);
  }
  if (fd < 0) return Status::io(path + ": cannot create a temporary file: " + std::strerror(errno));
  auto discard = [&] {
    ::unlink(tmp.c_str());
    unregister_live(tmp);
  };
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      std::string why = std::strerror(errno);
      ::close(fd);
      discard();
      return Status::io(path + ": write failed: " + why);
    }
    done += static_cast<size_t>(n);
  }
  // mkstemp makes the file 0600: keep the permissions of the file we replace,
  // or give a new one the usual rw-r--r--.
  struct stat old {};
  ::fchmod(fd, ::stat(target.c_str(), &old) == 0 ? (old.st_mode & 07777) : 0644);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::string why = std::strerror(errno);
    discard();
    return Status::io(path + ": write failed: " + why);
  }
  *temporary = std::move(tmp);
  return Status::success();
}

Status rename_temporary(const std::string& temporary, const std::string& path) {
  std::string target;
  Status status = resolve_output(path, &target);
  if (status.ok() && ::rename(temporary.c_str(), target.c_str()) != 0)
    status = Status::io(path + ": cannot replace the file: " + std::strerror(errno));
  if (!status.ok()) ::unlink(temporary.c_str());
  unregister_live(temporary);
  return status;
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
    for (size_t i = from; i < temporaries.size(); ++i) {
      ::unlink(temporaries[i].c_str());
      unregister_live(temporaries[i]);
    }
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
  TerminationSignalsHeld held; // a signal does not cut the group of renames in two
  for (size_t i = 0; i < files.size(); ++i)
    if (Status s = rename_temporary(temporaries[i], files[i].path); !s.ok()) {
      discard(i + 1);
      if (failed) *failed = i;
      return s;
    }
  return Status::success();
}

} // namespace aam
