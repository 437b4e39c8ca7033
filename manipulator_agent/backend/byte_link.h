// A byte stream to a device: a serial port (serial_port.h) or an in-process device
// (simulated_link.h). Reads never block longer than asked; a link that is gone (the port
// closed, the cable pulled: EIO, a hang-up) is a LinkError naming it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace gw::manipulator {

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteLink {
 public:
  virtual ~ByteLink() = default;
  virtual void Write(const uint8_t* data, size_t size) = 0;
  // Up to `capacity` bytes, waiting at most timeout_ms for the first; 0 if none came.
  virtual size_t Read(uint8_t* data, size_t capacity, int timeout_ms) = 0;
  virtual std::string Describe() const = 0;
};

}  // namespace gw::manipulator
