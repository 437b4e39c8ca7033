// The layer table of docs/layers.md, enforced: every C++ file of the source folders belongs to a
// layer, and each of its #include lines names a header of a layer it may use (transitively) or a
// third-party package its own layer lists. The checker is tested on made-up files first, so a
// checker that reports nothing cannot pass for a clean tree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Layer {
  std::string name;
  std::vector<std::string> paths;  // "dir/" prefixes or exact file names
  std::set<std::string> may_use;   // layer names; "*" = any
  std::set<std::string> third_party;
};

struct LayerTable {
  std::vector<Layer> layers;
  std::map<std::string, std::set<std::string>> reachable;  // layer -> itself + all it may use

  const Layer* Find(const std::string& name) const {
    for (const Layer& l : layers)
      if (l.name == name) return &l;
    return nullptr;
  }

  // The layer of a repository-relative path (or a generated header's bare name): the longest
  // matching path; nullptr if none.
  const Layer* LayerOf(const std::string& path) const {
    const Layer* best = nullptr;
    size_t best_length = 0;
    for (const Layer& l : layers) {
      for (const std::string& p : l.paths) {
        const bool folder = !p.empty() && p.back() == '/';
        const bool match = folder ? path.rfind(p, 0) == 0 : path == p;
        if (match && p.size() > best_length) {
          best = &l;
          best_length = p.size();
        }
      }
    }
    return best;
  }
};

std::vector<std::string> SplitList(const std::string& cell) {
  std::vector<std::string> out;
  std::stringstream in(cell);
  std::string item;
  while (std::getline(in, item, ',')) {
    item.erase(std::remove(item.begin(), item.end(), '`'), item.end());
    const size_t a = item.find_first_not_of(" \t");
    if (a == std::string::npos) continue;
    out.push_back(item.substr(a, item.find_last_not_of(" \t") - a + 1));
  }
  return out;
}

// Parses the markdown table whose header row starts "| layer |". Throws naming the line on a
// malformed row or an unknown layer in a "may use" cell.
LayerTable ParseLayerTable(std::istream& in, const std::string& source) {
  LayerTable table;
  std::string line;
  bool in_table = false;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("| layer |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("|", 0) != 0) break;
    if (line.rfind("|---", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    std::string cell;
    while (std::getline(row, cell, '|')) cells.push_back(cell);
    if (cells.size() != 4) {
      throw std::runtime_error(source + ":" + std::to_string(number) + ": expected 4 cells, got " +
                               std::to_string(cells.size()));
    }
    Layer l;
    const std::vector<std::string> name = SplitList(cells[0]);
    if (name.size() != 1)
      throw std::runtime_error(source + ":" + std::to_string(number) + ": no layer name");
    l.name = name[0];
    l.paths = SplitList(cells[1]);
    for (const std::string& u : SplitList(cells[2])) l.may_use.insert(u);
    for (const std::string& t : SplitList(cells[3])) l.third_party.insert(t);
    table.layers.push_back(l);
  }
  for (const Layer& l : table.layers) {
    for (const std::string& u : l.may_use) {
      if (u != "*" && table.Find(u) == nullptr) {
        throw std::runtime_error(source + ": layer " + l.name + " may use unknown layer " + u);
      }
    }
  }
  for (const Layer& l : table.layers) {
    std::set<std::string>& seen = table.reachable[l.name];
    std::vector<std::string> todo{l.name};
    while (!todo.empty()) {
      const std::string next = todo.back();
      todo.pop_back();
      if (!seen.insert(next).second) continue;
      if (next == "*") continue;
      for (const std::string& u : table.Find(next)->may_use) todo.push_back(u);
    }
  }
  return table;
}

// The third-party package of an angle-bracket include; "" for the standard library and POSIX.
std::string PackageOf(const std::string& header) {
  static const std::vector<std::pair<std::string, std::string>> kPrefixes = {
      {"Eigen/CholmodSupport", "suitesparse"},
      {"cholmod", "suitesparse"},
      {"Eigen/", "eigen"},
      {"unsupported/Eigen/", "eigen"},
      {"opencv2/", "opencv"},
      {"fastdds/", "fastdds"},
      {"fastrtps/", "fastdds"},
      {"fastcdr/", "fastdds"},
      {"spdlog/", "spdlog"},
      {"fmt/", "spdlog"},
      {"google/protobuf/", "protobuf"},
      {"gtest/", "gtest"},
      {"gmock/", "gtest"},
      {"benchmark/", "benchmark"},
      {"httplib.h", "httplib"},
      {"CLI/", "cli11"},
      {"zlib.h", "zlib"},
      {"openssl/", "openssl"}};
  size_t best = 0;
  std::string package;
  for (const auto& [prefix, name] : kPrefixes) {
    if (header.rfind(prefix, 0) == 0 && prefix.size() > best) {
      best = prefix.size();
      package = name;
    }
  }
  return package;
}

struct SourceFile {
  std::string path;  // relative to the repository root
  std::string text;
};

// Every violation of the table in `files`, one readable line each: the files' own, then each
// third-party package a row lists and none of its files includes.
std::vector<std::string> Violations(const LayerTable& table, const std::vector<SourceFile>& files) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<std::string> out;
  std::map<std::string, std::set<std::string>> packages_used;  // layer -> packages
  for (const SourceFile& f : files) {
    const Layer* layer = table.LayerOf(f.path);
    if (layer == nullptr) {
      out.push_back(f.path + ": in no layer of docs/layers.md");
      continue;
    }
    const std::set<std::string>& allowed = table.reachable.at(layer->name);
    const bool any_layer = allowed.count("*") > 0;
    const bool any_package = layer->third_party.count("*") > 0;
    std::stringstream lines(f.text);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      std::smatch m;
      if (!std::regex_search(line, m, kInclude)) continue;
      const std::string header = m[2];
      const std::string where = f.path + ":" + std::to_string(number) + ": ";
      if (m[1] == "<") {
        const std::string package = PackageOf(header);
        if (!package.empty()) packages_used[layer->name].insert(package);
        if (!package.empty() && !any_package && layer->third_party.count(package) == 0) {
          out.push_back(where + layer->name + " includes <" + header + "> of package " + package +
                        ", which its row does not list");
        }
        continue;
      }
      // Generated protobuf headers live under the .proto's folder: "x/y.pb.h" is x/y.proto's.
      const Layer* target = table.LayerOf(header);
      if (target == nullptr) {
        out.push_back(where + "\"" + header + "\" is in no layer of docs/layers.md");
      } else if (!any_layer && allowed.count(target->name) == 0) {
        out.push_back(where + layer->name + " may not use " + target->name + " (\"" + header +
                      "\")");
      }
    }
  }
  for (const Layer& l : table.layers) {
    for (const std::string& package : l.third_party) {
      if (package != "*" && packages_used[l.name].count(package) == 0) {
        out.push_back("docs/layers.md: " + l.name + " lists " + package +
                      ", which none of its files includes");
      }
    }
  }
  return out;
}

fs::path SourceDir() {
  const char* dir = std::getenv("GWNAV_SOURCE_DIR");
  return dir ? fs::path(dir) : fs::path(".");
}

LayerTable LoadRepositoryTable() {
  const fs::path file = SourceDir() / "docs" / "layers.md";
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  return ParseLayerTable(in, file.string());
}

std::vector<SourceFile> RepositorySources() {
  std::vector<SourceFile> files;
  const fs::path root = SourceDir();
  for (const char* top : {"idl", "deploy", "sim_core", "learner", "actor_worker", "tracker",
                          "manipulator_agent", "tests"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc")) continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      files.push_back({fs::relative(entry.path(), root).generic_string(), text.str()});
    }
  }
  std::sort(files.begin(), files.end(),
            [](const SourceFile& a, const SourceFile& b) { return a.path < b.path; });
  return files;
}

const char kSmallTable[] =
    "| layer | paths | may use | third party |\n"
    "|---|---|---|---|\n"
    "| base | `base/` | | |\n"
    "| maths | `maths/` | base | eigen |\n"
    "| wire | `wire/`, `gen.h` | maths | fastdds, opencv |\n"
    "| tests | `tests/` | * | * |\n";

TEST(IncludeLayers, TheCheckerSeesEveryKindOfViolation) {
  std::stringstream in(kSmallTable);
  const LayerTable table = ParseLayerTable(in, "small");
  const std::vector<SourceFile> files = {
      {"maths/ok.cc",
       "#include \"maths/ok.h\"\n#include \"base/b.h\"\n#include <Eigen/Core>\n"
       "#include <vector>\n"},
      {"wire/ok.cc", "#include \"gen.h\"\n#include \"base/b.h\"\n#include <fastdds/x.hpp>\n"},
      {"maths/upward.cc", "#include \"wire/w.h\"\n"},
      {"maths/package.cc", "#include <opencv2/core.hpp>\n"},
      {"base/package.cc", "#include <Eigen/Core>\n"},
      {"maths/unknown.cc", "#include \"elsewhere/x.h\"\n"},
      {"nowhere/file.cc", "\n"},
      {"tests/anything.cc", "#include \"wire/w.h\"\n#include <opencv2/core.hpp>\n"}};
  const std::vector<std::string> v = Violations(table, files);
  const std::vector<std::string> expected = {
      "maths/upward.cc:1: maths may not use wire (\"wire/w.h\")",
      "maths/package.cc:1: maths includes <opencv2/core.hpp> of package opencv, which its row "
      "does not list",
      "base/package.cc:1: base includes <Eigen/Core> of package eigen, which its row does not list",
      "maths/unknown.cc:1: \"elsewhere/x.h\" is in no layer of docs/layers.md",
      "nowhere/file.cc: in no layer of docs/layers.md",
      "docs/layers.md: wire lists opencv, which none of its files includes"};
  EXPECT_EQ(v, expected);
}

TEST(IncludeLayers, TheTableRefusesAnUnknownLayer) {
  std::stringstream in(
      "| layer | paths | may use | third party |\n|---|---|---|---|\n| a | `a/` | nope | |\n");
  EXPECT_THROW(ParseLayerTable(in, "bad"), std::runtime_error);
}

TEST(IncludeLayers, TheRepositoryKeepsItsLayers) {
  const LayerTable table = LoadRepositoryTable();
  ASSERT_GE(table.layers.size(), 10u);
  const std::vector<SourceFile> files = RepositorySources();
  ASSERT_GE(files.size(), 100u) << "the source folders were not found under " << SourceDir();
  std::string report;
  for (const std::string& v : Violations(table, files)) report += v + "\n";
  EXPECT_EQ(report, "") << "edges docs/layers.md does not allow";
}

// The promises the architecture makes in words, checked against the table itself.
TEST(IncludeLayers, TheLearningMathsAndTheTestbenchSideStayFreeOfWhatTheyMustNotKnow) {
  const LayerTable table = LoadRepositoryTable();
  const std::set<std::string>& learning = table.reachable.at("learning");
  EXPECT_EQ(learning.count("idl"), 0u) << "learning reaches DDS";
  EXPECT_EQ(table.Find("learning")->third_party.count("opencv"), 0u);
  EXPECT_EQ(table.Find("learning")->third_party.count("fastdds"), 0u);
  const std::set<std::string>& task = table.reachable.at("actor_task");
  EXPECT_EQ(task.count("sim_physics"), 0u) << "the task (and so a testbench) reaches the physics";
  EXPECT_EQ(task.count("idl"), 0u);
  // The manipulator agent drives a twin as it drives hardware: through the device protocol only.
  const std::set<std::string>& agent = table.reachable.at("manipulator_node");
  EXPECT_EQ(agent.count("manipulator_twin"), 0u) << "the agent reaches the twin";
  EXPECT_EQ(agent.count("sim_physics"), 0u) << "the agent reaches the physics";
  // The testbench actor runs a policy on a bench: it knows the task and the wire, never a
  // simulator (the twin is a process of its own on the other side of the bench).
  for (const char* bench : {"actor_testbench", "actor_bench_node", "actor_bench_tools"}) {
    EXPECT_EQ(table.reachable.at(bench).count("sim_physics"), 0u)
        << bench << " reaches the physics";
    EXPECT_EQ(table.reachable.at(bench).count("manipulator_twin"), 0u)
        << bench << " reaches the twin";
  }
  for (const char* bottom : {"runtime", "idl_config"}) {
    for (const std::string& u : table.reachable.at(bottom)) {
      EXPECT_TRUE(u == "runtime" || u == "idl_config") << bottom << " reaches " << u;
    }
  }
}

}  // namespace
