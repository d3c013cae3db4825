// malformed_family.hpp: generates the malformed variants of a JSON document (every key removed, of
// the wrong type, out of range, an unknown key beside it; broken files) and checks how a program
// that reads the document ends: exit 2 and the key named, or exit 0 when the variant is still
// valid.
#pragma once

#include "tests/badinput/program_run.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace gyrorts::badinput {

// What a variant must lead to.
enum class outcome {
  valid,    // exit 0 (the program accepts it)
  invalid,  // exit 2, the message naming `pointer` (or a key under it)
  either,   // 0, or 2 naming `pointer` (or a key under it)
  broken    // exit 2 with a message (a file that is not a JSON document of the right shape)
};

struct variant {
  std::string name;     // e.g. "wrong type /site/lat"
  std::string pointer;  // the key the message must name
  std::string text;     // the file's contents
  outcome expected = outcome::invalid;
};

// Every node of `doc` but the root, as (JSON pointer, node, parent is an object).
struct node_ref {
  std::string pointer;
  const nlohmann::json* value;
  bool in_object;
};

inline void collect_nodes(const nlohmann::json& v, const std::string& at, bool in_object,
                          std::vector<node_ref>& out) {
  if (!at.empty()) out.push_back({at, &v, in_object});
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it)
      collect_nodes(*it, at + "/" + it.key(), true, out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i)
      collect_nodes(v[i], at + "/" + std::to_string(i), false, out);
  }
}

inline std::vector<node_ref> nodes_of(const nlohmann::json& doc) {
  std::vector<node_ref> out;
  collect_nodes(doc, "", false, out);
  return out;
}

inline std::string last_key(const std::string& pointer) {
  return pointer.substr(pointer.rfind('/') + 1);
}

// The first JSON pointer a message names: the text after the first ": /" up to the next ": "
// (file paths are replaced by "FILE" beforehand, so that they are not taken for a key).
inline std::optional<std::string> named_pointer(std::string message, const std::string& file) {
  for (std::size_t at; !file.empty() && (at = message.find(file)) != std::string::npos;)
    message.replace(at, file.size(), "FILE");
  const auto start = message.find(": /");
  if (start == std::string::npos) return std::nullopt;
  const auto from = start + 2;
  auto end = message.find(": ", from);
  const auto eol = message.find('\n', from);
  if (end == std::string::npos || (eol != std::string::npos && eol < end)) end = eol;
  return message.substr(from, end == std::string::npos ? std::string::npos : end - from);
}

inline bool names_key(const std::optional<std::string>& named, const std::string& pointer) {
  return named && (*named == pointer || named->rfind(pointer + "/", 0) == 0);
}

// The structural variants of `base`: removal (keys of objects), wrong type, out of range and an
// unknown key, with `classify` giving the outcome of a removal and `out_of_range` the values that
// no key of that pointer accepts (empty: no out-of-range variant).
struct family_rules {
  std::function<outcome(const std::string& pointer)> removal;
  // The key the message must name when `pointer` is removed (default: `pointer` itself), e.g. the
  // reference to a list that is gone.
  std::function<std::string(const std::string& pointer)> removal_blame;
  std::function<std::vector<nlohmann::json>(const std::string& pointer, const nlohmann::json& v)>
      out_of_range;
  outcome out_of_range_outcome = outcome::invalid;
};

inline nlohmann::json wrong_type_of(const nlohmann::json& v) {
  if (v.is_number()) return "12.5";
  if (v.is_string()) return 12;
  if (v.is_boolean()) return "yes";
  if (v.is_array()) return nlohmann::json{{"a", 1}};
  if (v.is_object()) return 5;
  return nlohmann::json::array();
}

inline std::vector<variant> structural_variants(const nlohmann::json& base,
                                                const family_rules& rules) {
  std::vector<variant> out;
  const auto emit = [&](std::string name, std::string pointer, const nlohmann::json& doc,
                        outcome expected) {
    out.push_back({std::move(name), std::move(pointer), doc.dump(2), expected});
  };
  for (const auto& n : nodes_of(base)) {
    const nlohmann::json::json_pointer ptr(n.pointer);
    if (n.in_object) {
      nlohmann::json doc = base;
      doc[ptr.parent_pointer()].erase(last_key(n.pointer));
      emit("removed " + n.pointer, rules.removal_blame ? rules.removal_blame(n.pointer) : n.pointer,
           doc, rules.removal(n.pointer));
    }
    {
      nlohmann::json doc = base;
      doc[ptr] = wrong_type_of(*n.value);
      emit("wrong type " + n.pointer, n.pointer, doc, outcome::invalid);
    }
    for (const auto& bad : rules.out_of_range(n.pointer, *n.value)) {
      nlohmann::json doc = base;
      doc[ptr] = bad;
      emit("out of range " + n.pointer + " = " + bad.dump(), n.pointer, doc,
           rules.out_of_range_outcome);
    }
    if (n.value->is_object()) {
      nlohmann::json doc = base;
      doc[ptr]["x_unknown_key"] = 1;
      emit("unknown key in " + n.pointer, n.pointer + "/x_unknown_key", doc, outcome::invalid);
    }
  }
  nlohmann::json doc = base;
  doc["x_unknown_key"] = true;
  emit("unknown key at the root", "/x_unknown_key", doc, outcome::invalid);
  return out;
}

// Files that are not a JSON object at all, or only barely: empty, truncated, invalid UTF-8, deep,
// huge. Each must be refused with exit 2 (`huge_valid` is the one that must still be accepted).
inline std::vector<variant> file_variants(const nlohmann::json& base) {
  std::vector<variant> out;
  const std::string text = base.dump(2);
  const auto broken = [&](std::string name, std::string body) {
    out.push_back({std::move(name), "", std::move(body), outcome::broken});
  };
  broken("empty file", "");
  broken("only white space", " \n\t\r\n ");
  broken("null", "null");
  broken("an array", "[]");
  broken("a number", "42");
  broken("a string", "\"config\"");
  broken("one brace", "{");
  broken("trailing comma", text.substr(0, text.rfind('}')) + ",}");
  broken("NaN", "{\"site\": NaN}");
  broken("single quotes", "{'site': {}}");
  broken("binary garbage", std::string("\x7f"
                                       "ELF\x02\x01\x01\0\0\0\xff\xfe",
                                       12));
  broken("deep nesting", std::string(100000, '[') + std::string(100000, ']'));
  broken("deep objects", [] {
    std::string s;
    for (int i = 0; i < 20000; ++i) s += "{\"a\":";
    return s + "1" + std::string(20000, '}');
  }());
  for (std::size_t cut = 1; cut < text.size(); cut += text.size() / 37 + 1)
    broken("truncated at " + std::to_string(cut), text.substr(0, cut));
  {
    std::string bad = text;
    const auto at = bad.find("CP-R1");
    if (at != std::string::npos) bad.replace(at, 2, "\xff\xfe");
    broken("invalid UTF-8 in a string", bad);
  }
  {
    std::string bad = text;
    const auto at = bad.find("CP-R1");
    if (at != std::string::npos) bad.replace(at, 1, "\\ud800");
    // A lone surrogate escape: invalid too.
    broken("lone surrogate escape", bad);
  }
  {
    nlohmann::json doc = base;
    doc["x_huge_unknown_key"] = std::string(16u << 20, 'z');
    out.push_back({"huge file (16 MiB string under an unknown key)", "/x_huge_unknown_key",
                   doc.dump(), outcome::invalid});
  }
  out.push_back({"huge file (16 MiB of white space, valid)", "", std::string(16u << 20, ' ') + text,
                 outcome::valid});
  return out;
}

// Runs `variants` through `run` (which writes the file and starts the program), two at a time,
// and returns one line per variant whose ending broke the rules.
using variant_runner =
    std::function<program_result(const variant&, std::size_t index, std::string& file_path)>;

inline std::vector<std::string> check_variants(const std::vector<variant>& variants,
                                               const variant_runner& run,
                                               std::map<std::string, int>* tally = nullptr) {
  std::vector<std::string> problems;
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i; (i = next++) < variants.size();) {
      const auto& v = variants[i];
      std::string file;
      const program_result r = run(v, i, file);
      const auto named = named_pointer(r.err, file);
      std::string problem;
      const std::string where = v.name + " (exit " + std::to_string(r.status) + "): ";
      const std::string said = "stderr: " + r.err.substr(0, 400);
      if (r.crashed()) {
        problem = where + "crash or sanitizer report; " + said;
      } else if (r.timed_out) {
        problem = where + "did not end in time";
      } else if (v.expected == outcome::valid && r.status != 0) {
        problem = where + "a valid file was refused; " + said;
      } else if (v.expected == outcome::invalid &&
                 (r.status != 2 || !names_key(named, v.pointer))) {
        problem = where + "expected exit 2 naming " + v.pointer + "; " + said;
      } else if (v.expected == outcome::either &&
                 !(r.status == 0 || (r.status == 2 && names_key(named, v.pointer)))) {
        problem = where + "expected 0, or 2 naming " + v.pointer + "; " + said;
      } else if (v.expected == outcome::broken && (r.status != 2 || r.err.empty())) {
        problem = where + "expected exit 2 with a message; " + said;
      }
      std::lock_guard lock(mutex);
      if (tally) ++(*tally)[r.status == 0 ? "accepted" : "refused"];
      if (!problem.empty()) problems.push_back(problem);
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  return problems;
}

}  // namespace gyrorts::badinput
