#include "sim_core/control/action_csv.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace gw::sim {

namespace {

std::string WithoutSpaces(std::string s) {
  s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == ' ' || c == '\r'; }),
          s.end());
  return s;
}

}  // namespace

std::vector<Action> ParseActionCsv(std::string_view text, const std::string& source) {
  std::istringstream lines{std::string(text)};
  std::string line;
  if (!std::getline(lines, line) || WithoutSpaces(line) != kActionCsvHeader) {
    throw ActionCsvError(source + ":1: the header must be '" + std::string(kActionCsvHeader) +
                         "', got '" + WithoutSpaces(line) + "'");
  }
  std::vector<Action> actions;
  for (int number = 2; std::getline(lines, line); ++number) {
    const std::string row = WithoutSpaces(line);
    if (row.empty()) continue;
    std::istringstream in(row);
    Action a;
    char comma = 0;
    std::string rest;
    if (!(in >> a.rotation_rad_s >> comma >> a.translation_mm_s) || comma != ',' || (in >> rest) ||
        !std::isfinite(a.rotation_rad_s) || !std::isfinite(a.translation_mm_s)) {
      throw ActionCsvError(source + ":" + std::to_string(number) +
                           ": expected two finite numbers 'rotation_rad_s,translation_mm_s', "
                           "got '" +
                           row + "'");
    }
    actions.push_back(a);
  }
  return actions;
}

std::vector<Action> ReadActionCsv(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ActionCsvError(path + ": cannot open the action file");
  std::ostringstream text;
  text << file.rdbuf();
  return ParseActionCsv(text.str(), path);
}

}  // namespace gw::sim
