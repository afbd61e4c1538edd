#include "app/sim/manifest.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

#include "app/config/settings.hpp"

namespace ramp::sim {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "ramp-sim experiment manifest 1";

std::string hex(const unsigned char* bytes, unsigned n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (unsigned i = 0; i < n; ++i) {
    s += kDigits[bytes[i] >> 4];
    s += kDigits[bytes[i] & 15];
  }
  return s;
}

// The first place where two JSON values differ, as a key path.
std::string first_difference(const json& a, const json& b, const std::string& path) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) return path + "." + key;
      const std::string d = first_difference(value, b.at(key), path + "." + key);
      if (!d.empty()) return d;
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) return path + "." + key;
    }
    return "";
  }
  return a == b ? "" : path;
}

const json& at_path(const json& j, const std::string& path) {
  static const json kNothing = "(none)";
  const json* p = &j;
  std::size_t begin = 0;
  while (begin < path.size()) {
    const std::size_t dot = path.find('.', begin);
    const std::string key = path.substr(begin, dot - begin);
    if (!p->is_object() || !p->contains(key)) return kNothing;
    p = &p->at(key);
    begin = dot == std::string::npos ? path.size() : dot + 1;
  }
  return *p;
}

// The first robot config both manifests name with different digests.
std::string config_difference(const json& a, const std::string& a_name, const json& b,
                              const std::string& b_name) {
  for (const auto& ca : a.value("robot_configs", json::array())) {
    for (const auto& cb : b.value("robot_configs", json::array())) {
      if (ca.at("name") == cb.at("name") && ca.at("sha256") != cb.at("sha256")) {
        return "robot_configs " + ca.at("name").dump() + ": sha256 " + ca.at("sha256").dump() +
               " in " + a_name + ", " + cb.at("sha256").dump() + " in " + b_name;
      }
    }
  }
  return "";
}

}  // namespace

std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned n = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &n, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 of " + path + " failed");
  }
  return hex(digest, n);
}

json experiment_manifest(const Options& o, const ManifestInputs& in) {
  json configs = json::array();
  json config_files = json::array();
  for (const auto& c : in.robot_configs) {
    configs.push_back({{"name", c.name}, {"sha256", file_sha256(c.path)}});
    config_files.push_back(c.path);
  }
  return {
      {"format", kFormat},
      {"experiment",
       {{"commit", source_commit()},
        {"source",
         {{"kind", in.source_kind},
          {"name", in.source_name},
          {"sha256", file_sha256(in.source_file)}}},
        {"pipelines", o.pipelines},
        {"trials", o.trials},
        {"first_seed", o.seed},
        {"alpha_scale", o.alpha_scale}}},
      {"robot_configs", configs},
      {"shard", {{"index", o.shard_index}, {"count", o.shard_count}, {"from", o.shard_from}}},
      {"files", {{"source", in.source_file}, {"robot_configs", config_files}}},
  };
}

void write_manifest(const std::string& dir, const json& m) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + kManifestFile;
  std::ofstream f(path);
  f << m.dump(2) << "\n";
  if (!f) throw std::runtime_error("cannot write " + path);
}

json read_manifest(const std::string& dir) {
  const std::string path = dir + "/" + kManifestFile;
  std::ifstream f(path);
  if (!f) {
    throw app::ConfigError({"'" + path +
                            "': missing, allowed: the --out directory of "
                            "`ramp-sim experiment` (it writes manifest.json first)"});
  }
  json m = json::parse(f, nullptr, false);
  if (m.is_discarded() || !m.is_object() || m.value("format", "") != kFormat ||
      !m.contains("experiment") || !m.contains("shard")) {
    throw app::ConfigError({"'" + path + "': not a manifest, allowed: the manifest.json of `" +
                            "ramp-sim experiment` (\"format\": \"" + kFormat + "\")"});
  }
  return m;
}

std::string experiment_difference(const json& a, const std::string& a_name, const json& b,
                                  const std::string& b_name) {
  const std::string d = first_difference(a.at("experiment"), b.at("experiment"), "experiment");
  if (d.empty()) return config_difference(a, a_name, b, b_name);
  return d + ": " + at_path(a, d).dump() + " in " + a_name + ", " + at_path(b, d).dump() + " in " +
         b_name;
}

std::vector<PlannedTrial> planned_trials(const std::vector<std::string>& pipelines, int trials,
                                         std::uint64_t first_seed, int shard_count) {
  std::vector<PlannedTrial> out;
  for (const auto& pipeline : pipelines) {
    for (int k = 0; k < trials; ++k) {
      const auto g = static_cast<int>(out.size());
      out.push_back({{pipeline, first_seed + static_cast<std::uint64_t>(k)}, g % shard_count});
    }
  }
  return out;
}

std::vector<PlannedTrial> planned_trials(const json& manifest) {
  const json& e = manifest.at("experiment");
  return planned_trials(e.at("pipelines").get<std::vector<std::string>>(),
                        e.at("trials").get<int>(), e.at("first_seed").get<std::uint64_t>(),
                        manifest.at("shard").at("count").get<int>());
}

}  // namespace ramp::sim
