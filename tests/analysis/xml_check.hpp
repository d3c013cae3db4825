// xml_check.hpp: a small XML 1.0 well-formedness checker for the SVG tests (elements, attributes,
// entities, nesting, one root) that also collects the elements for content checks.
#pragma once

#include <cctype>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::testing {

struct xml_element {
  std::string name;
  std::map<std::string, std::string> attributes;  // values with entities decoded
  std::string text;                               // character data directly inside it
  int depth = 0;
};

struct xml_result {
  bool ok = false;
  std::string error;                  // what was wrong, and where
  std::vector<xml_element> elements;  // in document order
};

inline xml_result check_xml(std::string_view doc) {
  xml_result r;
  std::size_t i = 0;
  std::vector<std::size_t> open;  // indices into r.elements
  bool root_seen = false;
  const auto fail = [&](const std::string& why) {
    r.ok = false;
    r.error = why + " at byte " + std::to_string(i);
    return r;
  };
  const auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' ||
           c == '.';
  };
  const auto skip_space = [&] {
    while (i < doc.size() && std::isspace(static_cast<unsigned char>(doc[i]))) ++i;
  };
  const auto read_name = [&]() {
    const std::size_t start = i;
    if (i < doc.size() && (std::isdigit(static_cast<unsigned char>(doc[i])) || doc[i] == '-'))
      return std::string();
    while (i < doc.size() && name_char(doc[i])) ++i;
    return std::string(doc.substr(start, i - start));
  };
  // Decodes character data up to `stop`; false on a bare '&', an unknown entity or a '<'.
  const auto decode = [&](std::string_view text, std::string& out) {
    for (std::size_t k = 0; k < text.size(); ++k) {
      if (text[k] == '<') return false;
      if (text[k] != '&') {
        out += text[k];
        continue;
      }
      const auto semi = text.find(';', k);
      if (semi == std::string_view::npos) return false;
      const std::string_view ent = text.substr(k + 1, semi - k - 1);
      if (ent == "amp")
        out += '&';
      else if (ent == "lt")
        out += '<';
      else if (ent == "gt")
        out += '>';
      else if (ent == "quot")
        out += '"';
      else if (ent == "apos")
        out += '\'';
      else if (ent.size() > 1 && ent[0] == '#')
        out += '?';
      else
        return false;
      k = semi;
    }
    return true;
  };
  if (doc.substr(0, 5) == "<?xml") {
    const auto end = doc.find("?>");
    if (end == std::string_view::npos) return fail("unterminated XML declaration");
    i = end + 2;
  }
  while (i < doc.size()) {
    if (doc[i] != '<') {
      const auto next = doc.find('<', i);
      const std::string_view text =
          doc.substr(i, next == std::string_view::npos ? doc.size() - i : next - i);
      std::string decoded;
      if (!decode(text, decoded)) return fail("bad character data");
      if (open.empty()) {
        for (const char c : decoded)
          if (!std::isspace(static_cast<unsigned char>(c))) return fail("text outside the root");
      } else {
        r.elements[open.back()].text += decoded;
      }
      i += text.size();
      continue;
    }
    if (doc.substr(i, 4) == "<!--") {
      const auto end = doc.find("-->", i + 4);
      if (end == std::string_view::npos) return fail("unterminated comment");
      i = end + 3;
      continue;
    }
    if (doc.substr(i, 2) == "</") {
      i += 2;
      const std::string name = read_name();
      skip_space();
      if (i >= doc.size() || doc[i] != '>') return fail("bad end tag");
      ++i;
      if (open.empty() || r.elements[open.back()].name != name)
        return fail("end tag </" + name + "> does not match");
      open.pop_back();
      continue;
    }
    ++i;
    xml_element e;
    e.name = read_name();
    if (e.name.empty()) return fail("bad element name");
    if (open.empty()) {
      if (root_seen) return fail("a second root element");
      root_seen = true;
    }
    e.depth = static_cast<int>(open.size());
    bool self_closing = false;
    for (;;) {
      const std::size_t before = i;
      skip_space();
      if (i >= doc.size()) return fail("unterminated tag");
      if (doc[i] == '>') {
        ++i;
        break;
      }
      if (doc.substr(i, 2) == "/>") {
        i += 2;
        self_closing = true;
        break;
      }
      if (i == before) return fail("attributes must be separated by space");
      const std::string attr = read_name();
      if (attr.empty()) return fail("bad attribute name");
      skip_space();
      if (i >= doc.size() || doc[i] != '=') return fail("attribute without '='");
      ++i;
      skip_space();
      if (i >= doc.size() || (doc[i] != '"' && doc[i] != '\'')) return fail("unquoted attribute");
      const char quote = doc[i++];
      const auto end = doc.find(quote, i);
      if (end == std::string_view::npos) return fail("unterminated attribute");
      std::string value;
      if (!decode(doc.substr(i, end - i), value)) return fail("bad attribute value");
      if (!e.attributes.emplace(attr, value).second) return fail("duplicate attribute " + attr);
      i = end + 1;
    }
    r.elements.push_back(std::move(e));
    if (!self_closing) open.push_back(r.elements.size() - 1);
  }
  if (!open.empty()) return fail("unclosed <" + r.elements[open.back()].name + ">");
  if (!root_seen) return fail("no root element");
  r.ok = true;
  return r;
}

}  // namespace gyrorts::testing
