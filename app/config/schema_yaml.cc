// The non-template half of the schema walkers. Configuration time only.
#include "app/config/schema_yaml.hpp"

#include <cstdio>
#include <exception>
#include <sstream>

#include "yaml-cpp/eventhandler.h"
#include "yaml-cpp/parser.h"

namespace ramp::app::schema {

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string where_in_file(const YAML::Node& n) { return where_in_file(n.Mark()); }

std::string where_in_file(const YAML::Mark& m) {
  if (m.is_null()) return "";
  return " (line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ")";
}

std::string scalar_text(const YAML::Node& n) {
  constexpr std::size_t kShown = 60;  // a value pasted by mistake can be huge
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    return s.size() <= kShown ? s : s.substr(0, kShown) + "...";
  }
  if (n.IsSequence()) return "<a list>";
  if (n.IsMap()) return "<a mapping>";
  return "<null>";
}

namespace {

// Counts a stream's documents, at most two, and where the second starts.
// Not YAML::LoadAll: on some malformed streams yaml-cpp 0.7 yields empty
// documents without end, and LoadAll never returns (found by the fuzzer).
struct DocumentCount {
  int documents = 0;
  YAML::Mark second = YAML::Mark::null_mark();
};
class DocumentCounter : public YAML::EventHandler {
 public:
  explicit DocumentCounter(DocumentCount& c) : c_(c) {}
  void OnDocumentStart(const YAML::Mark& m) override {
    if (++c_.documents == 2) c_.second = m;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  DocumentCount& c_;
};
DocumentCount count_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCount count;
  DocumentCounter counter(count);
  for (int i = 0; i < 2 && parser.HandleNextDocument(counter); ++i) {
  }
  return count;
}

}  // namespace

YAML::Node parse_document(const std::string& text, std::vector<std::string>& problems) {
  if (text.size() > kMaxTextBytes) {
    problems.push_back("the file is " + std::to_string(text.size()) + " bytes, allowed: at most " +
                       std::to_string(kMaxTextBytes) + " bytes (a configuration is a few kB)");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  // yaml-cpp reads some binary files as an empty document (a NUL ends its
  // input, a stray byte pair is taken for a UTF-16 mark): a config holding
  // control bytes is a corrupt copy, not "all defaults".
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      problems.push_back("binary byte " + std::string(hex) + " at offset " + std::to_string(i) +
                         ", allowed: a UTF-8 text file");
      return YAML::Node(YAML::NodeType::Undefined);
    }
  }
  try {
    const DocumentCount docs = count_documents(text);
    if (docs.documents > 1) {
      const std::string where = where_in_file(docs.second);
      problems.push_back("the file holds more than one YAML document" +
                         (where.empty() ? "" : ", the second at" + where) +
                         ", allowed: one document (a '---' line starts another, never read)");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // e.msg without yaml-cpp's own "yaml-cpp: error at line..." prefix.
    problems.push_back("YAML syntax error: " + e.msg + where_in_file(e.mark));
  } catch (const std::exception& e) {
    problems.push_back(std::string("YAML syntax error: ") + e.what());
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

bool has_key(const YAML::Node& root, const std::string& path) {
  const auto dot = path.find('.');
  if (!root.IsMap()) return false;
  const YAML::Node& map = root;  // const operator[] never inserts the key
  const YAML::Node child = map[path.substr(0, dot)];
  if (!child.IsDefined() || child.IsNull()) return false;
  return dot == std::string::npos || has_key(child, path.substr(dot + 1));
}

void cap_problems(std::vector<std::string>& problems) {
  if (problems.size() <= kMaxProblems) return;
  const std::size_t more = problems.size() - kMaxProblems;
  problems.resize(kMaxProblems);
  problems.push_back("... and " + std::to_string(more) + " more problems");
}

void YamlReader::text_list(std::string_view key, std::vector<std::string>& field,
                           std::string_view /*doc*/) {
  const YAML::Node n = child(key);
  if (!n) return;
  if (!n.IsSequence()) {
    problem(key, n, "a list of strings");
    return;
  }
  std::vector<std::string> items;
  for (const auto& item : n) {
    if (!item.IsScalar()) {
      problem(key, item, "a list of strings");
      return;
    }
    items.push_back(item.Scalar());
  }
  field = std::move(items);
}

void YamlReader::report_unknown_keys() {
  std::map<std::string, int> times_given;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      // A complex "? [a, b]" key: legal YAML, never a setting.
      problems_.push_back((path_.empty() ? std::string("top level") : path_) + ": found a key " +
                          scalar_text(kv.first) + where_in_file(kv.first) +
                          ", allowed: plain key names");
      continue;
    }
    const std::string& key = kv.first.Scalar();
    if (++times_given[key] == 2) {
      problems_.push_back(join(path_, key) + where_in_file(kv.first) +
                          ": key given more than once, allowed: each key once");
    }
    if (seen_.count(key) == 0) {
      std::string known;
      for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
      problems_.push_back(join(path_, key) + ": unknown key" + where_in_file(kv.first) +
                          " (known here: " + known + ")");
    }
  }
}

YAML::Node YamlReader::child(std::string_view key) {
  seen_.insert(std::string(key));
  const YAML::Node& root = node_;  // const operator[] never inserts the key
  const YAML::Node n = root[std::string(key)];
  if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return n;
}

void YamlReader::problem(std::string_view key, const YAML::Node& n, const std::string& allowed) {
  problems_.push_back(join(path_, key) + ": found '" + scalar_text(n) + "', allowed: " + allowed +
                      where_in_file(n));
}

namespace {

// ["a", "b"]: a list value as the describers print it.
std::string quoted_list(const std::vector<std::string>& items) {
  std::string v = "[";
  for (std::size_t i = 0; i < items.size(); ++i) v += (i ? ", \"" : "\"") + items[i] + "\"";
  return v + "]";
}

}  // namespace

void Describer::text_list(std::string_view key, std::vector<std::string>& field,
                          std::string_view doc) {
  line(key, quoted_list(field), "", doc);
}

void RowCollector::text_list(std::string_view key, std::vector<std::string>& field,
                             std::string_view doc) {
  row(key, "list of strings", quoted_list(field), "any texts", "", doc);
}

void RowCollector::row(std::string_view key, std::string type, std::string value,
                       std::string allowed, std::string_view unit, std::string_view doc) {
  rows_.push_back({section_, join(path_, key), std::move(type), std::move(value),
                   std::move(allowed), std::string(unit), std::string(doc)});
}

namespace {

// A table cell: '|' would end the cell, a line break the row.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c == '\n' ? ' ' : c;
    }
  }
  return out;
}

// `text` as inline code, or empty when there is nothing to show.
std::string code(const std::string& text) { return text.empty() ? "" : "`" + cell(text) + "`"; }

}  // namespace

std::string markdown_tables(const std::vector<ParamRow>& rows) {
  std::ostringstream out;
  const std::string* open_section = nullptr;
  for (const auto& r : rows) {
    if (!open_section || *open_section != r.section) {
      out << (open_section ? "\n" : "") << "## " << (r.section.empty() ? "top level" : r.section)
          << "\n\n| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
      open_section = &r.section;
    }
    out << "| " << code(r.key) << " | " << r.type << " | " << code(r.value) << " | "
        << cell(r.allowed) << " | " << cell(r.unit) << " | " << cell(r.doc) << " |\n";
  }
  return out.str();
}

void Describer::line(std::string_view key, const std::string& value, std::string_view unit,
                     std::string_view doc) {
  out_ << join(path_, key) << ": " << value << "  # ";
  if (!unit.empty()) out_ << "[" << unit << "] ";
  out_ << doc << "\n";
}

}  // namespace ramp::app::schema
