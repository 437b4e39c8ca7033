// A serial port in raw mode (termios): 8N1, no flow control, no echo, no line discipline, at a
// standard baud rate. Works on a USB-serial adapter and on a pseudo-terminal (gw-device-emu).
#pragma once

#include <string>

#include "manipulator_agent/backend/byte_link.h"

namespace gw::manipulator {

class SerialPort : public ByteLink {
 public:
  // Throws LinkError if the device cannot be opened or configured, or for a baud rate termios
  // has no constant for.
  SerialPort(const std::string& device, int baud_rate);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void Write(const uint8_t* data, size_t size) override;
  size_t Read(uint8_t* data, size_t capacity, int timeout_ms) override;
  std::string Describe() const override;

 private:
  std::string device_;
  int baud_rate_;
  int fd_ = -1;
};

}  // namespace gw::manipulator
