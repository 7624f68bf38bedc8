#include "mesher/gmsh/geo_guard.hpp"

#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "mesher/gmsh/gmsh_error.hpp"

namespace aniquad {
namespace {

struct Refused {
  const char* command;
  const char* what;
};
constexpr std::array<Refused, 4> kRefused{{{"SystemCall", "runs a shell command"},
                                           {"NonBlockingSystemCall", "runs a shell command"},
                                           {"Exit", "ends the process"},
                                           {"OnelabRun", "starts a program"}}};

void scan(const std::filesystem::path& path, std::set<std::filesystem::path>& seen, int depth) {
  std::error_code ec;
  const auto canon = std::filesystem::weakly_canonical(path, ec);
  if (!seen.insert(ec ? path : canon).second) return;
  if (depth > 32) throw GmshError(path.string() + ": Include nested deeper than 32 files");
  std::ifstream in(path);
  if (!in) throw GmshError(path.string() + ": cannot read this included .geo file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  int line = 1;
  std::string last;  // the identifier before the current token (Include "file")
  for (std::size_t i = 0; i < s.size();) {
    const char ch = s[i];
    if (ch == '\n') {
      ++line, ++i;
    } else if (ch == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (ch == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      for (i += 2; i + 1 < s.size() && !(s[i] == '*' && s[i + 1] == '/'); ++i) line += s[i] == '\n';
      i += 2;
    } else if (ch == '"') {
      std::string str;
      for (++i; i < s.size() && s[i] != '"'; ++i) {
        if (s[i] == '\\' && i + 1 < s.size()) ++i;
        line += s[i] == '\n';
        str += s[i];
      }
      ++i;
      if (last == "Include") scan(path.parent_path() / str, seen, depth + 1);
      last.clear();
    } else if (std::isalpha(static_cast<unsigned char>(ch)) || ch == '_') {
      std::string id;
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) id += s[i++];
      for (const Refused& r : kRefused)
        if (id == r.command)
          throw GmshError(path.string() + ":" + std::to_string(line) + ": " + id + " " + r.what +
                          "; refused (give --trust-geo to run it)");
      last = id;
    } else {
      if (!std::isspace(static_cast<unsigned char>(ch))) last.clear();
      ++i;
    }
  }
}

}  // namespace

void check_geo_commands(const std::string& path) {
  std::set<std::filesystem::path> seen;
  scan(path, seen, 0);
}

}  // namespace aniquad
