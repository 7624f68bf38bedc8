// check_msh_file(): the counts and node references of a .msh file, checked before Gmsh 4.8
// reads it. Gmsh trusts them: an element naming node -1 crashed it (a null vertex in
// getElementsByType), a header declaring 1e12 nodes was a bare std::bad_alloc, a shifted binary
// $NodeData block took seconds of allocation. This is no reader: it walks the sections Gmsh
// will read and checks only what Gmsh does not.
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "mesher/gmsh/gmsh_error.hpp"
#include "mesher/gmsh/msh_io.hpp"

namespace aniquad {
namespace {

/// Nodes per element of Gmsh's element types (those a surface or volume file may hold).
int nodes_per_element(int type) {
  static const std::map<int, int> n = {{1, 2},   {2, 3},   {3, 4},   {4, 4},   {5, 8},   {6, 6},   {7, 5},
                                       {8, 3},   {9, 6},   {10, 9},  {11, 10}, {12, 27}, {13, 18}, {14, 14},
                                       {15, 1},  {16, 8},  {17, 20}, {18, 15}, {19, 13}, {20, 9},  {21, 10},
                                       {22, 12}, {23, 15}, {24, 15}, {25, 21}, {26, 4},  {27, 5},  {28, 6},
                                       {29, 20}, {30, 35}, {31, 56}, {92, 64}, {93, 125}};
  const auto it = n.find(type);
  return it == n.end() ? -1 : it->second;
}

class Scan {
 public:
  explicit Scan(const std::string& path)
      : path_(path),
        in_(path, std::ios::binary),
        size_(static_cast<double>(std::filesystem::file_size(path))) {}

  void run() {
    std::string line;
    while (std::getline(in_, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line == "$MeshFormat") format();
      if (line == "$Nodes") nodes();
      if (line == "$Elements") elements();
      if (line == "$NodeData") node_data();
      if (stop_) return;  // a layout this scan does not know: Gmsh alone decides
    }
  }

 private:
  [[noreturn]] void corrupt(const std::string& what) const {
    throw GmshError(fmt::format("{}: {} (a corrupt file)", path_, what));
  }
  std::string line() {
    std::string l;
    if (!std::getline(in_, l)) corrupt("ends inside a section");
    if (!l.empty() && l.back() == '\r') l.pop_back();
    return l;
  }
  std::vector<double> numbers() {
    std::istringstream h(line());
    std::vector<double> v;
    for (double x = 0; h >> x;) v.push_back(x);
    return v;
  }
  template <class T>
  T raw() {
    T v{};
    in_.read(reinterpret_cast<char*>(&v), sizeof v);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
    if (!in_) corrupt("ends inside a binary block");
    return v;
  }
  void fits(double count, double bytes_each, const std::string& what, const char* noun = "entries") const {
    if (count < 0 || count * bytes_each > size_)
      corrupt(fmt::format("{} declares {:.0f} {}, more than its {} bytes can hold", what, count, noun,
                          static_cast<std::uint64_t>(size_)));
  }
  void node_ref(double tag, const std::string& where) const {
    if (tag < 1 || (max_node_ >= 0 && tag > max_node_))
      corrupt(fmt::format("{} names node {:.0f}, not a node of the file", where, tag));
  }

  void format() {
    const auto v = numbers();
    if (v.size() < 3) corrupt("$MeshFormat has no version, file type and data size");
    v4_ = v[0] >= 4.1 - 1e-9;  // the 4.1 layout (4.0 had other section headers)
    binary_ = v[1] == 1;
    data_size_ = static_cast<int>(v[2]);
    if (binary_) {  // the endianness mark: 1, or 1 in the other byte order (left to Gmsh)
      const auto mark = raw<std::int32_t>();
      if (mark == 0x01000000)
        stop_ = true;
      else if (mark != 1)
        corrupt(fmt::format("$MeshFormat's endianness mark is {}, not 1", mark));
    }
    // msh 4.0, and msh 2 in binary: left to Gmsh (msh 2 ASCII: its counts only)
    if ((v[0] >= 4.0 && !v4_) || (!v4_ && binary_)) stop_ = true;
  }

  void nodes() {
    if (!v4_) {  // msh 2: "count", then "tag x y z" lines; tags are free
      const auto h = numbers();
      fits(h.empty() ? -1 : h[0], 8, "$Nodes", "nodes");
      stop_ = true;
      return;
    }
    double head[4];
    read_head(head);
    fits(head[1], 8, "$Nodes", "nodes");
    max_node_ = head[3];
    for (double b = 0; b < head[0]; ++b) {
      double block[4];  // entity dim, entity tag, parametric, count
      read_block(block);
      fits(block[3], binary_ ? 32 : 8, "$Nodes block");
      for (double k = 0; k < block[3]; ++k) {
        const double tag = binary_ ? static_cast<double>(raw<std::uint64_t>()) : first_number();
        if (tag < head[2] || tag > head[3])
          corrupt(
              fmt::format("$Nodes has tag {:.0f} outside its range {:.0f}..{:.0f}", tag, head[2], head[3]));
      }
      const double per = 3 + (block[2] != 0 ? block[0] : 0);
      for (double k = 0; k < block[3]; ++k) {
        if (binary_) {
          in_.ignore(static_cast<std::streamsize>(per) * 8);
        } else {
          (void)line();
        }
      }
    }
  }

  void elements() {
    if (!v4_) {
      const auto h = numbers();
      fits(h.empty() ? -1 : h[0], 4, "$Elements", "elements");
      stop_ = true;
      return;
    }
    double head[4];
    read_head(head);
    fits(head[1], 4, "$Elements", "elements");
    for (double b = 0; b < head[0]; ++b) {
      double block[4];  // entity dim, entity tag, element type, count
      read_block(block);
      const int npe = nodes_per_element(static_cast<int>(block[2]));
      if (npe < 0) {
        stop_ = true;
        return;
      }
      fits(block[3], binary_ ? 8.0 * (1 + npe) : 2.0 * (1 + npe), "$Elements block");
      const std::string where = fmt::format("an element of type {:.0f} on entity {:.0f}", block[2], block[1]);
      for (double k = 0; k < block[3]; ++k) {
        std::vector<double> e;
        if (binary_) {
          for (int j = 0; j <= npe; ++j) e.push_back(static_cast<double>(raw<std::uint64_t>()));
        } else {
          e = numbers();
        }
        if (static_cast<int>(e.size()) != npe + 1)
          corrupt(fmt::format("{} has {} node tags, its type has {}", where, e.size() - 1, npe));
        if (e[0] < 1) corrupt(fmt::format("{} has tag {:.0f}", where, e[0]));
        for (int j = 1; j <= npe; ++j)
          node_ref(e[static_cast<std::size_t>(j)], fmt::format("element {:.0f}", e[0]));
      }
    }
  }

  void node_data() {
    auto count = [&](const std::string& what, double hi) {
      const auto v = numbers();
      if (v.empty() || v[0] < 0 || v[0] > hi) corrupt(fmt::format("$NodeData: bad {}", what));
      return v[0];
    };
    std::string name;
    const double n_strings = count("number of string tags", 64);
    for (double k = 0; k < n_strings; ++k) {
      const std::string s = line();
      if (k == 0) name = s;
    }
    const double n_reals = count("number of real tags", 64);
    for (double k = 0; k < n_reals; ++k) (void)line();
    const double n_ints = count("number of integer tags", 64);
    double ints[3] = {0, 1, 0};  // time step, components, entries
    for (double k = 0; k < n_ints; ++k) {
      const double v = count("integer tag", 1e18);
      if (k < 3) ints[static_cast<int>(k)] = v;
    }
    const std::string what = "$NodeData " + name;
    if (ints[1] < 1 || ints[1] > 9) corrupt(fmt::format("{} has {:.0f} components", what, ints[1]));
    // Binary: an int and the values; ASCII: at least a digit and a separator for each.
    fits(ints[2], binary_ ? 4.0 + ints[1] * data_size_ : 2.0 * (1 + ints[1]), what);
    for (double k = 0; k < ints[2]; ++k) {
      double tag = 0;
      if (binary_) {
        tag = raw<std::int32_t>();
        in_.ignore(static_cast<std::streamsize>(ints[1]) * data_size_);
      } else {
        tag = first_number();
      }
      node_ref(tag, fmt::format("{} entry {:.0f}", what, k));
    }
  }

  void read_head(double* h) {  // numEntityBlocks, count, minTag, maxTag
    if (binary_) {
      for (int k = 0; k < 4; ++k) h[k] = static_cast<double>(raw<std::uint64_t>());
    } else {
      const auto v = numbers();
      if (v.size() < 4) corrupt("a section header has " + std::to_string(v.size()) + " numbers, not 4");
      for (int k = 0; k < 4; ++k) h[k] = v[static_cast<std::size_t>(k)];
    }
    fits(h[0], 8, "a section's entity blocks");
  }
  void read_block(double* b) {  // three ints and a count
    if (binary_) {
      for (int k = 0; k < 3; ++k) b[k] = raw<std::int32_t>();
      b[3] = static_cast<double>(raw<std::uint64_t>());
    } else {
      const auto v = numbers();
      if (v.size() < 4) corrupt("a block header has " + std::to_string(v.size()) + " numbers, not 4");
      for (int k = 0; k < 4; ++k) b[k] = v[static_cast<std::size_t>(k)];
    }
  }
  double first_number() {
    const auto v = numbers();
    if (v.empty()) corrupt("an empty line inside a block");
    return v[0];
  }

  std::string path_;
  std::ifstream in_;
  double size_;
  bool v4_ = true, binary_ = false, stop_ = false;
  int data_size_ = 8;
  double max_node_ = -1;  // unknown
};

}  // namespace

void check_msh_file(const std::string& path) {
  Scan(path).run();
}

}  // namespace aniquad
