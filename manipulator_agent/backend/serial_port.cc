#include "manipulator_agent/backend/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace gw::manipulator {

namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
  }
  return 0;
}

}  // namespace

SerialPort::SerialPort(const std::string& device, int baud_rate)
    : device_(device), baud_rate_(baud_rate) {
  const speed_t speed = BaudConstant(baud_rate);
  if (speed == 0) {
    throw LinkError(device + ": baud rate " + std::to_string(baud_rate) +
                    " is not one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600, "
                    "1000000, 2000000");
  }
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw LinkError(device + ": cannot open: " + std::strerror(errno));
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw LinkError(device + ": not a serial port: " + why);
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw LinkError(device + ": cannot configure: " + why);
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

std::string SerialPort::Describe() const {
  return device_ + " at " + std::to_string(baud_rate_) + " baud";
}

void SerialPort::Write(const uint8_t* data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 5);
      if (p.revents & (POLLHUP | POLLERR)) throw LinkError(device_ + ": hung up");
      continue;
    }
    throw LinkError(device_ + ": write failed: " + std::strerror(errno));
  }
}

size_t SerialPort::Read(uint8_t* data, size_t capacity, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return 0;
    throw LinkError(device_ + ": poll failed: " + std::strerror(errno));
  }
  if (ready == 0) return 0;
  if ((p.revents & POLLIN) == 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)))
    throw LinkError(device_ + ": hung up (the device or its cable is gone)");
  const ssize_t n = ::read(fd_, data, capacity);
  if (n > 0) return static_cast<size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  throw LinkError(device_ +
                  (n == 0 ? ": closed" : ": read failed: " + std::string(std::strerror(errno))));
}

}  // namespace gw::manipulator
