// The operator console's keys (gw-teleop), as a pure function of the bytes a terminal sends,
// so the mapping is tested without a terminal.
//
//   up / w      insert        down / s    retract
//   right / d   rotate +      left / a    rotate -
//   space       stop          e           e-stop (latched)
//   r           reset e-stop  h           home (re-arms after a fault)
//   g           give control back to the policy
//   q           quit (the wire is stopped first; control stays with the operator)
#pragma once

#include <string>
#include <vector>

namespace gw::manipulator {

enum class TeleopKey {
  kInsert,
  kRetract,
  kRotatePlus,
  kRotateMinus,
  kStop,
  kEstop,
  kResetEstop,
  kHome,
  kRelease,
  kQuit,
};

// The keys in `bytes` (arrow keys are the escape sequences ESC [ A..D); unknown bytes are
// skipped. `rest` keeps an escape sequence cut at the end of the chunk for the next call.
std::vector<TeleopKey> ParseTeleopKeys(const std::string& bytes, std::string* rest);

}  // namespace gw::manipulator
