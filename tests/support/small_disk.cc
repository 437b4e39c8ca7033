#include "tests/support/small_disk.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace gw::testing {
namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

// The test process's own mount namespace, made once; mounts in it propagate nowhere.
bool EnterPrivateMountNamespace(std::string* why) {
  static bool done = false;
  static std::string error;
  if (!done && error.empty()) {
    if (::unshare(CLONE_NEWNS) != 0) {
      error = Errno("unshare(CLONE_NEWNS)");
    } else if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
      error = Errno("making / private in the new mount namespace");
    } else {
      done = true;
    }
  }
  if (why) *why = error;
  return done;
}

}  // namespace

bool SmallDisk::Available(std::string* why) {
  if (::geteuid() != 0) {
    if (why) *why = "mounting a tmpfs needs root (CAP_SYS_ADMIN)";
    return false;
  }
  return EnterPrivateMountNamespace(why);
}

SmallDisk::SmallDisk(std::string folder, int64_t size_bytes) : folder_(std::move(folder)) {
  std::string why;
  if (!EnterPrivateMountNamespace(&why)) throw std::runtime_error(why);
  const std::string options = "size=" + std::to_string(size_bytes) + ",mode=0755";
  if (::mount("tmpfs", folder_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) != 0) {
    throw std::runtime_error(Errno("mounting a tmpfs on " + folder_));
  }
}

SmallDisk::~SmallDisk() { ::umount2(folder_.c_str(), MNT_DETACH); }

std::string SmallDisk::FillUp() const {
  const std::string path = folder_ + "/filler";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(Errno("cannot create " + path));
  const std::vector<char> zeros(1 << 16, 0);
  while (true) {
    const ssize_t n = ::write(fd, zeros.data(), zeros.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // ENOSPC, or a short write at the very end
  }
  // A last write of one byte at a time fills the final partial block.
  while (::write(fd, zeros.data(), 1) == 1) {
  }
  ::close(fd);
  return path;
}

int64_t SmallDisk::free_bytes() const {
  struct statvfs s {};
  if (::statvfs(folder_.c_str(), &s) != 0) return -1;
  return static_cast<int64_t>(s.f_bavail) * static_cast<int64_t>(s.f_frsize);
}

}  // namespace gw::testing
