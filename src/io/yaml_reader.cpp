#include "formsim/io/yaml_reader.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <limits>

namespace formsim {
namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

const char* KindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

}  // namespace

std::string ScenarioLoadError::OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string JoinKey(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

std::string IndexKey(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

const std::string* YamlReader::OverrideOf(const std::string& key) const {
  for (std::string k = key;;) {
    if (auto it = overrides_.find(k); it != overrides_.end()) return &it->second;
    const size_t cut = k.find_last_of(".[");
    if (cut == std::string::npos) return nullptr;
    k = k.substr(0, cut);
  }
}

ScenarioErrorLocation YamlReader::Locate(const YAML::Mark* mark, const std::string& key) const {
  ScenarioErrorLocation where;
  where.key = key;
  // The longest overridden prefix of key wins: its value came from the command line.
  if (const std::string* option = OverrideOf(key)) {
    where.option = *option;
    return where;
  }
  const bool located = mark != nullptr && mark->line >= 0;
  // A node that --set created has no place in the file: blame the option that created it
  // (`--set controler.gain=1` creates the misspelt section "controler").
  if (!located && !key.empty()) {
    for (const auto& [k, option] : overrides_) {
      if (k.compare(0, key.size(), key) == 0 &&
          (k.size() == key.size() || k[key.size()] == '.' || k[key.size()] == '[')) {
        where.option = option;
        return where;
      }
    }
  }
  where.file = source_;
  if (located) {
    where.line = mark->line + 1;
    where.column = mark->column + 1;
    return where;
  }
  // No better place (an empty document, a default that conflicts with a value in the file):
  // the start of the file, so that every message has the same "file:line:col" shape.
  where.line = 1;
  where.column = 1;
  return where;
}

void YamlReader::Throw(const YAML::Mark* mark, const std::string& key,
                       const std::string& problem) const {
  const ScenarioErrorLocation where = Locate(mark, key);
  const std::string place = !where.option.empty()
                                ? "--set " + where.option
                                : where.file + ":" + std::to_string(where.line) + ":" +
                                      std::to_string(where.column);
  throw ScenarioLoadError(place + ": " + (key.empty() ? "scenario" : key) + ": " + problem, where);
}

void YamlReader::Fail(const YAML::Node& node, const std::string& key,
                      const std::string& problem) const {
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  Throw(&mark, key, problem);
}

void YamlReader::FailKey(const std::string& key, const std::string& problem) const {
  for (std::string k = key;;) {
    if (auto it = marks_.find(k); it != marks_.end()) Throw(&it->second, key, problem);
    const size_t cut = k.find_last_of(".[");
    if (cut == std::string::npos) break;
    k = k.substr(0, cut);
  }
  // Nothing of the key is in the file (a default): point at the document itself.
  const auto root = marks_.find("");
  Throw(root == marks_.end() ? nullptr : &root->second, key, problem);
}

void YamlReader::Remember(const YAML::Node& node, const std::string& key) {
  if (node.IsDefined()) marks_[key] = node.Mark();
}

void YamlReader::ExpectMap(const YAML::Node& node, const std::string& key,
                           const std::vector<std::string>& allowed) {
  Remember(node, key);
  if (!node.IsMap()) Fail(node, key, std::string("expected a mapping, got ") + KindName(node));
  // yaml-cpp keeps the first of two equal keys and drops the second without a word; a scenario
  // that says `gain:` twice is a mistake either way.
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) Fail(kv.first, key, "keys must be plain names");
    const std::string name = kv.first.Scalar();
    if (const auto [it, fresh] = seen.emplace(name, kv.first.Mark()); !fresh) {
      Fail(kv.first, JoinKey(key, name),
           "duplicate key (first given at line " + std::to_string(it->second.line + 1) + ")");
    }
    if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
    std::string hint;
    size_t best = 3;
    for (const std::string& a : allowed) {
      const size_t d = EditDistance(name, a);
      if (d < best) {
        best = d;
        hint = " (did you mean '" + a + "'?)";
      }
    }
    if (hint.empty()) {
      hint = " (known keys:";
      for (const std::string& a : allowed) hint += " " + a;
      hint += ")";
    }
    Fail(kv.first, JoinKey(key, name), "unknown key" + hint);
  }
}

size_t YamlReader::ExpectSeq(const YAML::Node& node, const std::string& key, long min_size,
                             long max_size) {
  Remember(node, key);
  if (!node.IsSequence()) Fail(node, key, std::string("expected a list, got ") + KindName(node));
  const long n = static_cast<long>(node.size());
  if (min_size >= 0 && max_size == min_size && n != min_size) {
    Fail(node, key, "expected " + std::to_string(min_size) + " entries, got " + std::to_string(n));
  }
  if (min_size >= 0 && n < min_size) {
    Fail(node, key, "expected at least " + std::to_string(min_size) + " entries, got " +
                        std::to_string(n));
  }
  if (max_size >= 0 && n > max_size) {
    Fail(node, key, "expected at most " + std::to_string(max_size) + " entries, got " +
                        std::to_string(n));
  }
  return node.size();
}

double YamlReader::Double(const YAML::Node& node, const std::string& key) {
  Remember(node, key);
  if (!node.IsScalar()) Fail(node, key, std::string("expected a number, got ") + KindName(node));
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value)) {
    Fail(node, key, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) Fail(node, key, "must be a finite number, got " + node.Scalar());
  return value;
}

long YamlReader::Int(const YAML::Node& node, const std::string& key) {
  Remember(node, key);
  if (!node.IsScalar()) Fail(node, key, std::string("expected an integer, got ") + KindName(node));
  long value = 0;
  if (!YAML::convert<long>::decode(node, value)) {
    Fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
  }
  return value;
}

int YamlReader::SmallInt(const YAML::Node& node, const std::string& key) {
  const long value = Int(node, key);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    Fail(node, key, "integer " + node.Scalar() + " is out of range");
  }
  return static_cast<int>(value);
}

bool YamlReader::Bool(const YAML::Node& node, const std::string& key) {
  Remember(node, key);
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    Fail(node, key, "expected true or false, got '" + (node.IsScalar() ? node.Scalar() : KindName(node)) + "'");
  }
  return value;
}

std::string YamlReader::String(const YAML::Node& node, const std::string& key) {
  Remember(node, key);
  if (!node.IsScalar()) Fail(node, key, std::string("expected a string, got ") + KindName(node));
  return node.Scalar();
}

Vector2d YamlReader::Vec2(const YAML::Node& node, const std::string& key) {
  ExpectSeq(node, key, 2, 2);
  return Vector2d(Double(node[0], IndexKey(key, 0)), Double(node[1], IndexKey(key, 1)));
}

std::vector<double> YamlReader::Doubles(const YAML::Node& node, const std::string& key, long size) {
  ExpectSeq(node, key, size, size);
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i) out.push_back(Double(node[i], IndexKey(key, i)));
  return out;
}

namespace {

// "4 MiB", "512 kiB" or "100 bytes": the cap as a person would say it.
std::string HumanSize(std::uintmax_t bytes) {
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (1u << 10) && bytes % (1u << 10) == 0) return std::to_string(bytes >> 10) + " kiB";
  return std::to_string(bytes) + " bytes";
}

}  // namespace

std::string ReadInputFile(const std::string& path, const std::string& kind,
                          std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // stat: never opens, so never blocks
  if (fs::is_directory(status)) throw ScenarioLoadError(path + ": is a folder, not a " + kind + " file");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    throw ScenarioLoadError(path + ": not a regular file (a " + kind +
                            " must be a file, not a device, FIFO or socket)");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw ScenarioLoadError(path + ": file is " + std::to_string(size) + " bytes, more than the " +
                            HumanSize(max_bytes) + " a " + kind + " may be");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioLoadError(path + ": cannot open the " + kind + " file");
  // Read at most one byte past the stat's size (or the cap): a file that grew is refused too.
  std::string text(static_cast<size_t>(ec ? max_bytes : size) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ScenarioLoadError(path + ": cannot read the " + kind + " file");
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > max_bytes) {
    throw ScenarioLoadError(path + ": file is more than the " + HumanSize(max_bytes) + " a " + kind +
                            " may be");
  }
  return text;
}

}  // namespace formsim
