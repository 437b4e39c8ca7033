#include "manipulator_agent/device/pty_port.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace gw::manipulator {

PtyPort::PtyPort(const std::string& path_file, const std::string& link) : link_(link) {
  char name[256] = {0};
  termios raw{};
  cfmakeraw(&raw);
  if (openpty(&master_, &slave_, name, &raw, nullptr) != 0)
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  path_ = name;
  if (!path_file.empty()) {
    const std::string tmp = path_file + ".tmp";
    std::ofstream(tmp) << path_ << "\n";
    if (std::rename(tmp.c_str(), path_file.c_str()) != 0)
      throw std::runtime_error("cannot write " + path_file + ": " + std::strerror(errno));
  }
  if (!link_.empty()) {
    const std::string tmp = link_ + ".tmp";
    std::remove(tmp.c_str());
    if (::symlink(path_.c_str(), tmp.c_str()) != 0 || std::rename(tmp.c_str(), link_.c_str()) != 0)
      throw std::runtime_error("cannot link " + link_ + " to " + path_ + ": " +
                               std::strerror(errno));
  }
}

PtyPort::~PtyPort() {
  ::close(slave_);
  ::close(master_);
  if (!link_.empty()) {
    char target[256] = {0};
    if (::readlink(link_.c_str(), target, sizeof target - 1) > 0 && path_ == target)
      std::remove(link_.c_str());
  }
}

size_t PtyPort::Read(uint8_t* data, size_t capacity, int wait_ms) {
  pollfd p{master_, POLLIN, 0};
  ::poll(&p, 1, wait_ms);
  const ssize_t n = ::read(master_, data, capacity);
  return n > 0 ? static_cast<size_t>(n) : 0;
}

void PtyPort::Write(const std::vector<uint8_t>& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (w <= 0) break;
    done += static_cast<size_t>(w);
  }
}

}  // namespace gw::manipulator
