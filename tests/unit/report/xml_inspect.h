#pragma once
// A strict little XML reader for the SVG tests: it rejects mismatched or
// unclosed tags, unquoted attributes, unknown entities and trailing content,
// and decodes character references, so the tests can check that PLplot's
// SVG is well-formed and read its text ("time t (s)") and polylines.
#include <cctype>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace qlcc::report::testing {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<XmlElement>> children;
  std::string text;  // character data directly inside, decoded (UTF-8)
  std::string attr(const std::string& key) const {
    auto it = attributes.find(key);
    return it == attributes.end() ? "" : it->second;
  }
};

class XmlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline void AppendUtf8(std::string& out, unsigned long cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s) {}

  std::unique_ptr<XmlElement> Document() {
    SkipMisc();
    if (!Starts("<")) throw XmlError("no root element");
    auto root = Element();
    SkipMisc();
    if (pos_ != s_.size()) throw XmlError("content after the root element at " + std::to_string(pos_));
    return root;
  }

 private:
  bool Starts(const char* p) const { return s_.compare(pos_, std::char_traits<char>::length(p), p) == 0; }
  void SkipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void SkipPast(const char* end) {
    std::size_t p = s_.find(end, pos_);
    if (p == std::string::npos) throw XmlError(std::string("unterminated, expected ") + end);
    pos_ = p + std::char_traits<char>::length(end);
  }
  // Prolog, doctype, comments, processing instructions, white space.
  void SkipMisc() {
    for (;;) {
      SkipSpace();
      if (Starts("<?")) SkipPast("?>");
      else if (Starts("<!--")) SkipPast("-->");
      else if (Starts("<!DOCTYPE")) SkipPast(">");
      else return;
    }
  }
  std::string Name() {
    std::size_t b = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == ':' ||
                                s_[pos_] == '-' || s_[pos_] == '_' || s_[pos_] == '.'))
      ++pos_;
    if (b == pos_) throw XmlError("expected a name at " + std::to_string(pos_));
    return s_.substr(b, pos_ - b);
  }
  std::string Decode(const std::string& raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '<') throw XmlError("'<' in character data");
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      std::size_t semi = raw.find(';', i);
      if (semi == std::string::npos) throw XmlError("unterminated entity");
      std::string ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() > 2 && ent[0] == '#' && (ent[1] == 'x' || ent[1] == 'X'))
        AppendUtf8(out, std::stoul(ent.substr(2), nullptr, 16));
      else if (ent.size() > 1 && ent[0] == '#')
        AppendUtf8(out, std::stoul(ent.substr(1), nullptr, 10));
      else
        throw XmlError("unknown entity &" + ent + ";");
      i = semi;
    }
    return out;
  }
  std::unique_ptr<XmlElement> Element() {
    ++pos_;  // '<'
    auto e = std::make_unique<XmlElement>();
    e->name = Name();
    for (;;) {
      SkipSpace();
      if (pos_ >= s_.size()) throw XmlError("unterminated tag <" + e->name);
      if (Starts("/>")) {
        pos_ += 2;
        return e;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      std::string key = Name();
      SkipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '=') throw XmlError("attribute " + key + " without value");
      ++pos_;
      SkipSpace();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) throw XmlError("unquoted attribute " + key);
      char q = s_[pos_++];
      std::size_t end = s_.find(q, pos_);
      if (end == std::string::npos) throw XmlError("unterminated attribute " + key);
      if (e->attributes.count(key)) throw XmlError("duplicate attribute " + key);
      e->attributes[key] = Decode(s_.substr(pos_, end - pos_));
      pos_ = end + 1;
    }
    for (;;) {
      if (pos_ >= s_.size()) throw XmlError("unclosed <" + e->name + ">");
      if (Starts("</")) {
        pos_ += 2;
        std::string closing = Name();
        if (closing != e->name) throw XmlError("</" + closing + "> closes <" + e->name + ">");
        SkipSpace();
        if (pos_ >= s_.size() || s_[pos_] != '>') throw XmlError("bad closing tag");
        ++pos_;
        return e;
      }
      if (Starts("<!--")) {
        SkipPast("-->");
        continue;
      }
      if (s_[pos_] == '<') {
        e->children.push_back(Element());
        continue;
      }
      std::size_t next = s_.find('<', pos_);
      if (next == std::string::npos) throw XmlError("unclosed <" + e->name + ">");
      e->text += Decode(s_.substr(pos_, next - pos_));
      pos_ = next;
    }
  }

  const std::string& s_;
  std::size_t pos_ = 0;
};

inline void Collect(const XmlElement& e, const std::string& name, std::vector<const XmlElement*>& out) {
  if (e.name == name) out.push_back(&e);
  for (const auto& c : e.children) Collect(*c, name, out);
}

}  // namespace detail

// Throws XmlError when the document is not well-formed.
inline std::unique_ptr<XmlElement> ParseXml(const std::string& text) { return detail::Parser(text).Document(); }

inline std::vector<const XmlElement*> FindAll(const XmlElement& root, const std::string& name) {
  std::vector<const XmlElement*> out;
  detail::Collect(root, name, out);
  return out;
}

// All character data of the element and its descendants, in order.
inline std::string TextContent(const XmlElement& e) {
  std::string s = e.text;
  for (const auto& c : e.children) s += TextContent(*c);
  return s;
}

// The texts of every <text> element.
inline std::vector<std::string> SvgTexts(const XmlElement& root) {
  std::vector<std::string> out;
  for (const XmlElement* t : FindAll(root, "text")) out.push_back(TextContent(*t));
  return out;
}

// Polylines stroked in `color` ("#1F77B4").
inline std::vector<const XmlElement*> PolylinesOfColor(const XmlElement& root, const std::string& color) {
  std::vector<const XmlElement*> out;
  for (const XmlElement* p : FindAll(root, "polyline"))
    if (p->attr("stroke") == color) out.push_back(p);
  return out;
}

// "x1,y1 x2,y2 ..." -> pairs.
inline std::vector<std::pair<double, double>> PolylinePoints(const XmlElement& polyline) {
  std::vector<std::pair<double, double>> pts;
  const std::string s = polyline.attr("points");
  std::size_t i = 0;
  // PLplot wraps long point lists over several lines.
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i >= s.size()) break;
    std::size_t comma = s.find(',', i);
    std::size_t space = s.find_first_of(" \t\r\n", comma);
    if (comma == std::string::npos) throw XmlError("bad points attribute");
    double x = std::stod(s.substr(i, comma - i));
    double y = std::stod(s.substr(comma + 1, space == std::string::npos ? std::string::npos : space - comma - 1));
    pts.emplace_back(x, y);
    i = space == std::string::npos ? s.size() : space;
  }
  return pts;
}

}  // namespace qlcc::report::testing
