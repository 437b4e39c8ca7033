#include "manipulator_agent/node/teleop_keys.h"

namespace gw::manipulator {

std::vector<TeleopKey> ParseTeleopKeys(const std::string& bytes, std::string* rest) {
  const std::string in = *rest + bytes;
  rest->clear();
  std::vector<TeleopKey> keys;
  for (size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (c == '\x1b') {
      if (i + 2 >= in.size()) {  // an escape sequence cut short: keep it for the next chunk
        *rest = in.substr(i);
        break;
      }
      if (in[i + 1] == '[') {
        switch (in[i + 2]) {
          case 'A':
            keys.push_back(TeleopKey::kInsert);
            break;
          case 'B':
            keys.push_back(TeleopKey::kRetract);
            break;
          case 'C':
            keys.push_back(TeleopKey::kRotatePlus);
            break;
          case 'D':
            keys.push_back(TeleopKey::kRotateMinus);
            break;
          default:
            break;
        }
        i += 2;
      }
      continue;
    }
    switch (c) {
      case 'w':
      case 'W':
        keys.push_back(TeleopKey::kInsert);
        break;
      case 's':
      case 'S':
        keys.push_back(TeleopKey::kRetract);
        break;
      case 'd':
      case 'D':
        keys.push_back(TeleopKey::kRotatePlus);
        break;
      case 'a':
      case 'A':
        keys.push_back(TeleopKey::kRotateMinus);
        break;
      case ' ':
        keys.push_back(TeleopKey::kStop);
        break;
      case 'e':
      case 'E':
        keys.push_back(TeleopKey::kEstop);
        break;
      case 'r':
      case 'R':
        keys.push_back(TeleopKey::kResetEstop);
        break;
      case 'h':
      case 'H':
        keys.push_back(TeleopKey::kHome);
        break;
      case 'g':
      case 'G':
        keys.push_back(TeleopKey::kRelease);
        break;
      case 'q':
      case 'Q':
      case '\x03':
        keys.push_back(TeleopKey::kQuit);
        break;  // Ctrl-C too
      default:
        break;
    }
  }
  return keys;
}

}  // namespace gw::manipulator
