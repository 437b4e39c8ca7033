// The device's end of a serial line, as a pseudo-terminal (openpty, raw mode): what gw-device-emu
// and gw-twin serve the device protocol on, so the host's serial backend opens the other end
// (path()) as it would /dev/ttyUSB0. Optionally the path is written to a file (atomically, for a
// script to wait on) and a symbolic link is kept to it: a stable port name across restarts, as a
// USB-serial adapter keeps its name when a cable is replugged.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gw::manipulator {

class PtyPort {
 public:
  // Throws std::runtime_error naming what failed (openpty, the file, the link).
  PtyPort(const std::string& path_file, const std::string& link);
  ~PtyPort();  // closes the terminal; removes the link unless a newer port replaced it
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;

  const std::string& path() const { return path_; }
  // Waits up to wait_ms for bytes from the host; returns how many were read (0: none).
  size_t Read(uint8_t* data, size_t capacity, int wait_ms);
  // Writes what the host can take now; with no host reading, the bytes are dropped, as on a
  // real line.
  void Write(const std::vector<uint8_t>& bytes);

 private:
  int master_ = -1, slave_ = -1;
  std::string path_, link_;
};

}  // namespace gw::manipulator
