#include "formsim/io/study_loader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <random>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "formsim/io/yaml_reader.hpp"

namespace formsim {
namespace {

std::string Where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string FlowYaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

/// A value's runs.csv cell: a scalar as written, a list of scalars joined by spaces, anything
/// else as flow YAML.
std::string Cell(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) {
    std::string cell;
    for (const YAML::Node& entry : node) {
      if (!entry.IsScalar()) return FlowYaml(node);
      cell += (cell.empty() ? "" : " ") + entry.Scalar();
    }
    return cell;
  }
  return FlowYaml(node);
}

/// Requires a mapping with plain, distinct keys (any names: scenario keys).
void ExpectOpenMap(YamlReader& r, const YAML::Node& node, const std::string& key) {
  r.Remember(node, key);
  if (!node.IsMap()) r.Fail(node, key, "expected a mapping of scenario keys");
  std::map<std::string, int> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) r.Fail(kv.first, key, "keys must be plain names");
    const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
    if (!fresh) {
      r.Fail(kv.first, JoinKey(key, kv.first.Scalar()),
             "duplicate key (first given at line " + std::to_string(it->second) + ")");
    }
  }
}

/// Checks a swept or fixed key's spelling (the scenario loader checks that it exists).
void CheckKey(YamlReader& r, const YAML::Node& key_node, const std::string& section,
              std::map<std::string, std::string>& seen) {
  const std::string key = key_node.Scalar();
  const std::string where = JoinKey(section, key);
  if (key.empty() || key.find('=') != std::string::npos ||
      key.find_first_of(" \t") != std::string::npos) {
    r.Fail(key_node, where, "not a scenario key (expected a --set key such as controller.gain)");
  }
  if (const auto [it, fresh] = seen.emplace(key, section); !fresh) {
    r.Fail(key_node, where, "already given in " + it->second + " (each key once)");
  }
}

void ReadRandom(YamlReader& r, const YAML::Node& node, Study& study,
                std::map<std::string, std::string>& seen) {
  r.ExpectMap(node, "random", {"count", "seed", "keys"});
  if (!node["count"]) r.Fail(node, "random.count", "missing (the number of samples)");
  const long count = r.Int(node["count"], "random.count");
  if (count < 1 || count > 1000000) {
    r.Fail(node["count"], "random.count", "must be 1 .. 1000000, got " + std::to_string(count));
  }
  study.random_count = static_cast<int>(count);
  if (!node["seed"]) r.Fail(node, "random.seed", "missing (samples are drawn from it)");
  const long seed = r.Int(node["seed"], "random.seed");
  if (seed < 0) r.Fail(node["seed"], "random.seed", "must be >= 0, got " + std::to_string(seed));
  study.random_seed = static_cast<std::uint64_t>(seed);
  if (!node["keys"]) r.Fail(node, "random.keys", "missing (the keys to draw)");
  const YAML::Node keys = node["keys"];
  ExpectOpenMap(r, keys, "random.keys");
  if (keys.size() == 0) r.Fail(keys, "random.keys", "expected at least one key");
  for (const auto& kv : keys) {
    const std::string key = kv.first.Scalar();
    const std::string where = JoinKey("random.keys", key);
    CheckKey(r, kv.first, "random.keys", seen);
    const YAML::Node spec = kv.second;
    r.ExpectMap(spec, where, {"uniform", "integers"});
    if (spec.size() != 1) r.Fail(spec, where, "expected one of uniform: [lo, hi] or integers: [lo, hi]");
    RandomKey k;
    k.key = key;
    k.where = Where(r.source(), kv.first);
    const bool uniform = static_cast<bool>(spec["uniform"]);
    k.kind = uniform ? RandomKey::Kind::kUniform : RandomKey::Kind::kIntegers;
    const std::string range_key = JoinKey(where, uniform ? "uniform" : "integers");
    const YAML::Node range = spec[uniform ? "uniform" : "integers"];
    r.ExpectSeq(range, range_key, 2, 2);
    const YAML::Node lo = range[0];
    const YAML::Node hi = range[1];
    const std::string lo_key = IndexKey(range_key, 0);
    const std::string hi_key = IndexKey(range_key, 1);
    auto number = [&](const YAML::Node& n, const std::string& nkey) {
      if (uniform) return r.Double(n, nkey);
      const long v = r.Int(n, nkey);
      if (std::abs(v) > (1L << 52)) r.Fail(n, nkey, "integer bound too large (at most 2^52)");
      return static_cast<double>(v);
    };
    if (lo.IsSequence() || hi.IsSequence()) {
      const size_t size = r.ExpectSeq(lo, lo_key, 1);
      r.ExpectSeq(hi, hi_key, static_cast<long>(size), static_cast<long>(size));
      k.vector = true;
      for (size_t c = 0; c < size; ++c) {
        k.lo.push_back(number(lo[c], IndexKey(lo_key, c)));
        k.hi.push_back(number(hi[c], IndexKey(hi_key, c)));
      }
    } else {
      k.lo.push_back(number(lo, lo_key));
      k.hi.push_back(number(hi, hi_key));
    }
    for (size_t c = 0; c < k.lo.size(); ++c) {
      if (k.hi[c] < k.lo[c]) r.Fail(range, range_key, "lo is above hi");
      if (uniform && !std::isfinite(k.hi[c] - k.lo[c])) r.Fail(range, range_key, "range too wide");
    }
    study.random_keys.push_back(k);
  }
}

}  // namespace

std::string ShortestDouble(double value) {
  char text[64];
  const std::to_chars_result r = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, r.ptr);
}

double DrawUniform(std::uint64_t x, double lo, double hi) {
  const double u = static_cast<double>(x >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

long long DrawInteger(std::uint64_t x, long long lo, long long hi) {
  const auto span = static_cast<std::uint64_t>(hi - lo) + 1;  // bounds are at most 2^52 apart
  return lo + static_cast<long long>(x % span);
}

Study LoadStudyText(const std::string& text, const std::string& source,
                    const std::vector<std::string>& plant_names) {
  YamlReader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioLoadError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                            std::to_string(e.mark.column + 1) + ": nested too deep");
  } catch (const YAML::ParserException& e) {
    throw ScenarioLoadError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                            std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  Study study;
  study.source = source;
  try {
    if (!root.IsMap()) {
      throw ScenarioLoadError(source + ":1:1: study: expected a mapping with plants, grid, ...");
    }
    r.ExpectMap(root, "",
                {"name", "description", "scenario", "plants", "set", "grid", "random", "keep"});
    namespace fs = std::filesystem;
    study.name = root["name"] ? r.String(root["name"], "name") : fs::path(source).stem().string();
    if (study.name.empty() || study.name.find('/') != std::string::npos) {
      r.Fail(root["name"], "name", "must be a non-empty name without '/'");
    }
    if (root["description"]) study.description = r.String(root["description"], "description");
    if (root["scenario"]) {
      const std::string path = r.String(root["scenario"], "scenario");
      if (path.empty()) r.Fail(root["scenario"], "scenario", "must be a file name");
      fs::path p(path);
      if (p.is_relative()) p = fs::path(source).parent_path() / p;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) {
        r.Fail(root["scenario"], "scenario", "no such scenario file: " + p.string());
      }
      // Absolute, so that study.json reads the same whichever folder a shard or a --list command
      // starts in and however it names the study file.
      study.scenario_path = fs::absolute(p, ec).lexically_normal().string();
    }

    if (!root["plants"]) r.Fail(root, "plants", "missing (the plants to fly each run on)");
    const size_t plant_count = r.ExpectSeq(root["plants"], "plants", 1);
    for (size_t i = 0; i < plant_count; ++i) {
      const YAML::Node node = root["plants"][i];
      const std::string plant = r.String(node, IndexKey("plants", i));
      if (std::find(plant_names.begin(), plant_names.end(), plant) == plant_names.end()) {
        std::string known;
        for (const std::string& p : plant_names) known += (known.empty() ? "" : ", ") + p;
        r.Fail(node, IndexKey("plants", i), "unknown plant '" + plant + "' (known: " + known + ")");
      }
      if (std::find(study.plants.begin(), study.plants.end(), plant) != study.plants.end()) {
        r.Fail(node, IndexKey("plants", i), "plant '" + plant + "' given twice");
      }
      study.plants.push_back(plant);
    }

    std::map<std::string, std::string> seen;  // key -> the section that gave it
    if (const YAML::Node set = root["set"]) {
      ExpectOpenMap(r, set, "set");
      for (const auto& kv : set) {
        CheckKey(r, kv.first, "set", seen);
        if (kv.second.IsNull()) r.Fail(kv.first, JoinKey("set", kv.first.Scalar()), "no value");
        r.Remember(kv.second, JoinKey("set", kv.first.Scalar()));
        study.set.push_back(kv.first.Scalar() + "=" + FlowYaml(kv.second));
        study.set_where.push_back(Where(source, kv.first));
      }
    }
    if (const YAML::Node grid = root["grid"]) {
      ExpectOpenMap(r, grid, "grid");
      for (const auto& kv : grid) {
        CheckKey(r, kv.first, "grid", seen);
        const std::string where = JoinKey("grid", kv.first.Scalar());
        GridKey key;
        key.key = kv.first.Scalar();
        key.where = Where(source, kv.first);
        const YAML::Node values = kv.second;
        if (values.IsNull() || values.IsMap()) {
          r.Fail(kv.first, where, "expected a value or a list of values, e.g. [0.01, 0.03]");
        }
        if (values.IsScalar()) {
          key.values.push_back({FlowYaml(values), Cell(values)});
        } else {
          r.ExpectSeq(values, where, 1);
          for (const YAML::Node& v : values) {
            if (v.IsNull()) r.Fail(v, where, "a grid value is empty");
            key.values.push_back({FlowYaml(v), Cell(v)});
          }
        }
        study.grid.push_back(key);
      }
    }
    if (const YAML::Node random = root["random"]) ReadRandom(r, random, study, seen);
    if (const YAML::Node keep = root["keep"]) {
      const std::string k = r.String(keep, "keep");
      if (k == "none") {
        study.keep = StudyKeep::kNone;
      } else if (k == "summary") {
        study.keep = StudyKeep::kSummary;
      } else if (k == "all") {
        study.keep = StudyKeep::kAll;
      } else {
        r.Fail(keep, "keep", "expected none, summary or all, got '" + k + "'");
      }
    }
    double runs = static_cast<double>(study.plants.size()) * std::max(1, study.random_count);
    for (const GridKey& g : study.grid) runs *= static_cast<double>(g.values.size());
    if (runs > static_cast<double>(kMaxStudyRuns)) {
      r.Fail(root, "study", "expands to " + ShortestDouble(runs) + " runs, more than the " +
                                std::to_string(kMaxStudyRuns) + " a study may have");
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioLoadError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                            std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return study;
}

Study LoadStudyFile(const std::string& path, const std::vector<std::string>& plant_names) {
  return LoadStudyText(ReadInputFile(path, "study"), path, plant_names);
}

std::vector<std::string> SweptKeys(const Study& study) {
  std::vector<std::string> keys;
  for (const GridKey& g : study.grid) keys.push_back(g.key);
  for (const RandomKey& k : study.random_keys) keys.push_back(k.key);
  return keys;
}

long StudyRunCount(const Study& study) {
  long runs = static_cast<long>(study.plants.size()) * std::max(1, study.random_count);
  for (const GridKey& g : study.grid) runs *= static_cast<long>(g.values.size());
  return runs;
}

std::vector<StudyRun> ExpandStudy(const Study& study) {
  // The samples first, in one stream: the same for every grid point and every shard.
  const long samples = std::max(1, study.random_count);
  std::vector<std::vector<StudyValue>> drawn(static_cast<size_t>(samples));
  std::mt19937_64 rng(study.random_seed);
  for (long s = 0; s < study.random_count; ++s) {
    for (const RandomKey& k : study.random_keys) {
      std::vector<std::string> parts;
      for (size_t c = 0; c < k.lo.size(); ++c) {
        const std::uint64_t x = rng();
        parts.push_back(k.kind == RandomKey::Kind::kUniform
                            ? ShortestDouble(DrawUniform(x, k.lo[c], k.hi[c]))
                            : std::to_string(DrawInteger(x, static_cast<long long>(k.lo[c]),
                                                         static_cast<long long>(k.hi[c]))));
      }
      StudyValue v;
      for (size_t c = 0; c < parts.size(); ++c) {
        v.yaml += (c ? ", " : "") + parts[c];
        v.cell += (c ? " " : "") + parts[c];
      }
      if (k.vector) v.yaml = "[" + v.yaml + "]";
      drawn[static_cast<size_t>(s)].push_back(v);
    }
  }

  long combinations = 1;
  for (const GridKey& g : study.grid) combinations *= static_cast<long>(g.values.size());
  const long total = StudyRunCount(study);
  const size_t width = std::max<size_t>(4, std::to_string(std::max(0L, total - 1)).size());
  std::vector<StudyRun> runs;
  runs.reserve(static_cast<size_t>(total));
  for (long g = 0; g < combinations; ++g) {
    // Grid combination g in mixed radix, the last key fastest.
    std::vector<const StudyValue*> point(study.grid.size());
    long rest = g;
    for (size_t k = study.grid.size(); k-- > 0;) {
      const long n = static_cast<long>(study.grid[k].values.size());
      point[k] = &study.grid[k].values[static_cast<size_t>(rest % n)];
      rest /= n;
    }
    for (long s = 0; s < samples; ++s) {
      for (const std::string& plant : study.plants) {
        StudyRun run;
        run.index = static_cast<long>(runs.size());
        run.run_id = std::to_string(run.index);
        run.run_id.insert(0, width - run.run_id.size(), '0');
        run.plant = plant;
        run.grid_index = g;
        run.sample_index = s;
        run.overrides = study.set;
        for (size_t k = 0; k < study.grid.size(); ++k) {
          run.overrides.push_back(study.grid[k].key + "=" + point[k]->yaml);
          run.cells.push_back(point[k]->cell);
        }
        for (size_t k = 0; k < study.random_keys.size(); ++k) {
          const StudyValue& v = drawn[static_cast<size_t>(s)][k];
          run.overrides.push_back(study.random_keys[k].key + "=" + v.yaml);
          run.cells.push_back(v.cell);
        }
        runs.push_back(std::move(run));
      }
    }
  }
  return runs;
}

}  // namespace formsim
