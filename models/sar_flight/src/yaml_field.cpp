#include "yaml_field.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace abt::detail {

namespace {

std::string place(const std::string& source, const YAML::Mark& mark) {
  if (mark.line < 0) return source;
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

/// Walks the parser's events of the first document and refuses a mapping
/// that has the same key twice. yaml-cpp keeps both entries and a lookup
/// finds the first, so the second (usually the later edit) would be ignored
/// without a word. Events rather than the loaded nodes, so that an alias is
/// never walked again (a document of nested aliases is small as text but
/// huge as a tree).
class DuplicateKeys : public YAML::EventHandler {
 public:
  explicit DuplicateKeys(const std::string& source) : source_(source) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, "~", true); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, "", false); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    node(mark, value, true);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  struct Collection {
    bool map = false;
    std::string path;                  ///< the key path of the collection itself
    bool at_key = true;                ///< a map's next node is a key
    std::string key;                   ///< a map's current key
    std::size_t index = 0;             ///< a sequence's next index
    std::map<std::string, int> lines;  ///< a map's keys so far, with their lines (from 1)
  };

  /// The key path of the node starting now, and the bookkeeping of its
  /// parent: a key of a map is checked against the keys before it.
  std::string child(const YAML::Mark& mark, const std::string& text, bool scalar) {
    if (stack_.empty()) return "";
    Collection& parent = stack_.back();
    if (!parent.map) {
      return parent.path + "[" + std::to_string(parent.index++) + "]";
    }
    if (!parent.at_key) {
      parent.at_key = true;
      return parent.path.empty() ? parent.key : parent.path + "." + parent.key;
    }
    parent.at_key = false;
    parent.key = scalar ? text : "?";
    if (scalar) {
      const auto [first, added] = parent.lines.emplace(text, mark.line + 1);
      if (!added) {
        const std::string path = parent.path.empty() ? text : parent.path + "." + text;
        raise<InvalidArgument>(place(source_, mark) + ": " + path +
                               ": the key is given twice in one mapping (first on line " +
                               std::to_string(first->second) + ")");
      }
    }
    return parent.key;
  }

  void node(const YAML::Mark& mark, const std::string& text, bool scalar) {
    (void)child(mark, text, scalar);
  }

  void open(const YAML::Mark& mark, bool map) {
    Collection c;
    c.path = child(mark, "", false);
    c.map = map;
    stack_.push_back(std::move(c));
  }

  const std::string& source_;
  std::vector<Collection> stack_;
};

}  // namespace

YAML::Node load_yaml(std::string_view yaml, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(std::string(yaml));
    std::istringstream text{std::string(yaml)};
    YAML::Parser parser(text);
    DuplicateKeys check(source);
    (void)parser.HandleNextDocument(check);
    return root;
  } catch (const YAML::Exception& e) {
    raise<InvalidArgument>(place(source, e.mark) + ": not valid YAML: " + e.msg);
  }
}

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) raise<InvalidArgument>(path.string() + ": cannot open the " + std::string(what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) raise<InvalidArgument>(path.string() + ": cannot read the " + std::string(what));
  return text.str();
}

}  // namespace abt::detail
