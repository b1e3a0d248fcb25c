#include "gltf/json_parse.h"

#include <vector>

#include "volskin/errors.h"

namespace volskin {
namespace {

using json = nlohmann::json;

// Where the parser is, kept from its callback: one entry per open object or
// array, with the key or index being read.
struct Location {
  struct Level {
    bool array = false;
    size_t index = 0;
    std::string key;
  };
  std::vector<Level> levels;

  std::string path() const {
    std::string p;
    for (const Level& l : levels) p = l.array ? json_path_index(p, l.index) : l.key.empty() ? p : json_path_key(p, l.key);
    return p;
  }
  // A value (of any kind) has been read: the next one in an array has the next index.
  void value_done() {
    if (!levels.empty() && levels.back().array) ++levels.back().index;
  }
};

// nlohmann's messages read "[json.exception.parse_error.101] parse error at
// line 1, column 6103: syntax error while parsing value - invalid string:
// missing closing quote; last read: '"yyyy...'": keep the position and the
// reason, drop the tag and the excerpt of the file.
std::string syntax_problem(const std::string& what) {
  std::string s = what;
  const size_t tag = s.find("] ");
  if (tag != std::string::npos) s = s.substr(tag + 2);
  const size_t excerpt = s.find("; last read");
  if (excerpt != std::string::npos) s = s.substr(0, excerpt);
  if (s.rfind("parse error ", 0) == 0) s = s.substr(12);
  const size_t verbose = s.find("syntax error while parsing ");
  if (verbose != std::string::npos) s.replace(verbose, 27, "while parsing ");
  return "syntax error " + s;
}

// The number's text from nlohmann's "number overflow parsing '1e309'", cut short.
std::string overflow_token(const std::string& what) {
  const size_t open = what.find('\''), close = what.rfind('\'');
  if (open == std::string::npos || close <= open) return "a number";
  std::string token = what.substr(open + 1, close - open - 1);
  if (token.size() > 40) token = token.substr(0, 37) + "...";
  return token;
}

}  // namespace

std::string json_path_key(const std::string& path, const std::string& key) {
  const std::string k = key.size() > 40 ? key.substr(0, 37) + "..." : key;
  return path.empty() ? k : path + "." + k;
}

std::string json_path_index(const std::string& path, size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

json parse_gltf_json(const std::string& path, const char* text, size_t size) {
  Location at;
  // Called by nlohmann for every event; the parser itself does not recurse,
  // so refusing here at kMaxJsonDepth is what keeps tinygltf from overflowing.
  const json::parser_callback_t track = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxJsonDepth)
          throw InputError(path, at.path().empty() ? "JSON" : at.path(),
                           "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (volskin's limit)");
        at.levels.push_back({event == json::parse_event_t::array_start, 0, ""});
        break;
      case json::parse_event_t::key: at.levels.back().key = parsed.get<std::string>(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        at.levels.pop_back();
        at.value_done();
        break;
      case json::parse_event_t::value: at.value_done(); break;
    }
    return true;
  };
  try {
    return json::parse(text, text + size, track);
  } catch (const json::parse_error& e) {
    const std::string where = at.path();
    throw InputError(path, "JSON", syntax_problem(e.what()) + (where.empty() ? "" : " (in " + where + ")"));
  } catch (const json::out_of_range& e) {
    // 406: a number beyond the range of a double (1e309).
    throw InputError(path, at.path().empty() ? "JSON" : at.path(),
                     "the number " + overflow_token(e.what()) + " is beyond the range of a double");
  }
}

}  // namespace volskin
