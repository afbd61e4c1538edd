// docs/foxglove/ramp.json against what ramp publishes: every topic a panel
// names is one of ramp's outputs (app/dds/output_topics.hpp) or recorded
// inputs (app/dds/input_tap.hpp) under the default settings, and every
// message path resolves, field by field, in that topic's ROS 2 definition
// (app/record/ros2msg.cc, the text a recording carries).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/dds/input_tap.hpp"
#include "app/dds/output_topics.hpp"
#include "app/dds/ros_convert.hpp"
#include "app/record/ros2msg.hpp"

namespace ramp::app::dds {
namespace {

using nlohmann::json;

struct Field {
  std::string type;  // "float64", "ramp_msgs/StageTiming"
  bool array = false;
};
using MsgType = std::map<std::string, Field>;  // field name -> field
struct TopicType {
  std::string root;                    // "ramp_msgs/Status"
  std::map<std::string, MsgType> all;  // the root and every type it uses
};

// One type's .msg text (constants skipped).
MsgType parse_fields(const std::string& text) {
  MsgType out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string type, name;
    if (!(words >> type >> name) || line.find('=') != std::string::npos) continue;
    const std::size_t bracket = type.find('[');
    out[name] = {type.substr(0, bracket), bracket != std::string::npos};
  }
  return out;
}

// A ros2msg definition: the root's text, then "=...=\nMSG: pkg/Name\n" sections.
TopicType parse_definition(const std::string& ros_type) {
  TopicType t;
  std::string key = ros_type;
  key.erase(key.find("/msg/"), 4);
  t.root = key;
  const std::string text = record::ros2msg_definition(ros_type);
  const std::string sep = std::string(80, '=') + "\nMSG: ";
  std::size_t at = 0;
  std::string name = key;
  while (true) {
    const std::size_t next = text.find(sep, at);
    t.all[name] = parse_fields(text.substr(at, next - at));
    if (next == std::string::npos) break;
    const std::size_t eol = text.find('\n', next + sep.size());
    name = text.substr(next + sep.size(), eol - next - sep.size());
    at = eol + 1;
  }
  return t;
}

// "/ramp/map" -> its type, for every topic ramp writes or records.
std::map<std::string, TopicType> ramp_topics() {
  const DdsParams d;
  std::map<std::string, TopicType> out;
  const auto add = [&](const std::string& name, const dds_topic_descriptor_t* type) {
    out["/" + name] = parse_definition(record::ros_type_name(type->m_typename));
  };
  for (const OutputTopic& t : kOutputTopics) add(output_topic_name(d, t), t.type);
  for (const RecordedInputTopic& in : kRecordedInputs) add(d.*in.topic, in.type);
  return out;
}

bool is_primitive(const std::string& type) { return type.find('/') == std::string::npos; }

// A Foxglove message path, "/topic.field[i]{key==value}.field", resolved in
// the topic's definition; "" when it resolves to a primitive, else what is wrong.
std::string check_path(const std::map<std::string, TopicType>& topics, const std::string& path) {
  const std::size_t dot = path.find('.');
  const std::string topic = path.substr(0, dot);
  const auto t = topics.find(topic);
  if (t == topics.end()) return path + ": ramp publishes no topic " + topic;
  if (dot == std::string::npos) return "";
  std::string type = t->second.root;
  std::size_t at = dot;
  while (at < path.size()) {
    if (path[at] != '.') return path + ": expected '.' at " + std::to_string(at);
    const std::size_t end = path.find_first_of(".[{", at + 1);
    const std::string name = path.substr(at + 1, end - at - 1);
    if (is_primitive(type)) return path + ": " + type + " has no field '" + name + "'";
    const MsgType& m = t->second.all.at(type);
    const auto f = m.find(name);
    if (f == m.end()) return path + ": " + type + " has no field '" + name + "'";
    type = f->second.type;
    at = end == std::string::npos ? path.size() : end;
    if (at < path.size() && path[at] == '[') {
      if (!f->second.array) return path + ": '" + name + "' is not an array";
      at = path.find(']', at) + 1;
    }
    if (at < path.size() && path[at] == '{') {
      const std::size_t close = path.find('}', at);
      const std::string key = path.substr(at + 1, path.find("==", at) - at - 1);
      if (is_primitive(type) || t->second.all.at(type).count(key) == 0) {
        return path + ": the filter's '" + key + "' is no field of " + type;
      }
      at = close + 1;
    }
  }
  return is_primitive(type) ? "" : path + ": ends at " + type + ", not a value";
}

json load_layout() {
  std::ifstream f(RAMP_SOURCE_DIR "/docs/foxglove/ramp.json");
  return json::parse(f);
}

std::string kind_of(const std::string& panel_id) { return panel_id.substr(0, panel_id.find('!')); }

// Every topic or message path a panel's configuration names.
std::vector<std::string> referenced_paths(const json& layout) {
  std::vector<std::string> out;
  for (const auto& [id, cfg] : layout.at("configById").items()) {
    const std::string kind = kind_of(id);
    if (kind == "3D") {
      for (const auto& [topic, settings] : cfg.at("topics").items()) out.push_back(topic);
      if (cfg.contains("publish")) out.push_back(cfg["publish"].value("poseTopic", ""));
    } else if (kind == "Plot") {
      for (const json& p : cfg.at("paths")) out.push_back(p.at("value"));
    } else if (kind == "RawMessages") {
      out.push_back(cfg.at("topicPath"));
    } else if (kind == "DiagnosticSummary" || kind == "DiagnosticStatusPanel") {
      out.push_back(cfg.at("topicToRender"));
    } else {
      out.push_back("a panel this test does not know: " + id);
    }
  }
  return out;
}

void collect_leaves(const json& node, std::vector<std::string>& out) {
  if (node.is_string()) {
    out.push_back(node);
    return;
  }
  collect_leaves(node.at("first"), out);
  collect_leaves(node.at("second"), out);
}

TEST(FoxgloveLayout, EveryTopicAndMessagePathIsOneRampPublishes) {
  const auto topics = ramp_topics();
  const std::vector<std::string> paths = referenced_paths(load_layout());
  ASSERT_GE(paths.size(), 10u);
  for (const std::string& p : paths) EXPECT_EQ(check_path(topics, p), "") << p;
}

TEST(FoxgloveLayout, ShowsTheMapPlanRolloutsScanStatusAndDiagnostics) {
  const DdsParams d;
  const std::vector<std::string> paths = referenced_paths(load_layout());
  for (Output o : {Output::kTerrainGrid, Output::kMap, Output::kPlan, Output::kRollouts,
                   Output::kScan, Output::kStatus, Output::kCmd, Output::kDiagnostics}) {
    const std::string topic = "/" + output_topic_name(d, output_topic(o));
    const bool named = std::any_of(paths.begin(), paths.end(),
                                   [&](const std::string& p) { return p.rfind(topic, 0) == 0; });
    EXPECT_TRUE(named) << topic;
  }
}

TEST(FoxgloveLayout, EveryPanelIsPlacedAndEvery3DPanelIsInOdomColouringTheGridByAField) {
  const json layout = load_layout();
  std::vector<std::string> placed;
  collect_leaves(layout.at("layout"), placed);
  const json& panels = layout.at("configById");
  EXPECT_EQ(placed.size(), panels.size());
  for (const std::string& id : placed) EXPECT_TRUE(panels.contains(id)) << id;
  const DdsParams d;
  const std::string grid = "/" + output_topic_name(d, output_topic(Output::kTerrainGrid));
  int grids = 0;
  for (const auto& [id, cfg] : panels.items()) {
    if (kind_of(id) != "3D") continue;
    EXPECT_EQ(cfg.at("followTf"), d.odom_frame_id) << id;
    if (!cfg.at("topics").contains(grid)) continue;
    const std::string field = cfg["topics"][grid].at("colorField");
    const bool known = std::any_of(std::begin(kTerrainGridFields), std::end(kTerrainGridFields),
                                   [&](const auto& f) { return field == f.name; });
    EXPECT_TRUE(known) << id << " colours the Grid by '" << field << "'";
    ++grids;
  }
  EXPECT_GE(grids, 1);
}

// The checker itself refuses what does not resolve.
TEST(FoxgloveLayout, CheckerRefusesUnknownTopicsFieldsFiltersAndNonValues) {
  const auto topics = ramp_topics();
  EXPECT_EQ(check_path(topics, "/ramp/status.stages[:]{name==\"plan\"}.p99_ms"), "");
  EXPECT_EQ(check_path(topics, "/odom.twist.twist.linear.x"), "");
  for (const char* bad : {"/ramp/nothing", "/ramp/status.stage[:]{name==\"plan\"}.p99_ms",
                          "/ramp/status.stages[:]{nme==\"plan\"}.p99_ms", "/ramp/status.stages",
                          "/ramp/cmd.left_mps.x", "/ramp/cmd.left_mps[0]", "/map"}) {
    EXPECT_NE(check_path(topics, bad), "") << bad;
  }
}

}  // namespace
}  // namespace ramp::app::dds
