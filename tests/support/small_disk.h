// A small disk for the tests of what happens when one fills up: a tmpfs of a given size
// mounted on a folder, in a mount namespace of the test process's own (unshare(CLONE_NEWNS)),
// so nothing outside the test sees it, and it goes away with the process even if the test
// crashes. Child processes the test starts afterwards inherit the namespace and see the mount.
// Needs CAP_SYS_ADMIN (root, as in CI); Available() says why not where it is missing.
#pragma once

#include <cstdint>
#include <string>

namespace gw::testing {

class SmallDisk {
 public:
  // Whether this process can make one; if not, *why says what is missing.
  static bool Available(std::string* why);
  // Mounts a tmpfs of size_bytes on `folder` (which must exist and be empty). Throws
  // std::runtime_error if it cannot.
  SmallDisk(std::string folder, int64_t size_bytes);
  // Unmounts it (whatever is on it is gone).
  ~SmallDisk();
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  // Writes a filler file of zeros into the folder until the disk is full (ENOSPC); returns its
  // path. Deleting it makes the room again.
  std::string FillUp() const;
  int64_t free_bytes() const;

 private:
  std::string folder_;
};

}  // namespace gw::testing
