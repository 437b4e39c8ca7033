// A sequence of actions as a CSV file, for replaying a manoeuvre (gw-sim run --actions FILE):
//
//   rotation_rad_s,translation_mm_s
//   0,5
//   0.5,2.5
//
// One action per row, two finite numbers; blank lines and spaces are ignored. The values are
// not clamped here: the simulator clamps them to its ActionLimits as it clamps any controller.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim_core/control/action.h"

namespace gw::sim {

class ActionCsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view kActionCsvHeader = "rotation_rad_s,translation_mm_s";

// Parses `text`; errors name `source`, the line and what was wrong ("a.csv:3: expected two
// numbers 'rotation_rad_s,translation_mm_s', got '1;2'").
std::vector<Action> ParseActionCsv(std::string_view text, const std::string& source);
// Reads and parses a file (ActionCsvError if it cannot be opened).
std::vector<Action> ReadActionCsv(const std::string& path);

}  // namespace gw::sim
