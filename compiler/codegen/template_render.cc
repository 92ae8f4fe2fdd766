#include "compiler/codegen/template_render.h"

#include <fmt/format.h>
#include <kainjow/mustache.hpp>

namespace qlcc::codegen {
namespace {

struct Tag {
  enum Kind { kText, kVariable, kSection, kInverted, kClose } kind = kText;
  std::string name;
  int line = 0;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<Tag> Tokenize(const std::string& text) {
  std::vector<Tag> tags;
  size_t pos = 0;
  int line = 1;
  while (true) {
    const size_t open = text.find("{{", pos);
    if (open == std::string::npos) break;
    for (size_t i = pos; i < open; ++i) line += text[i] == '\n';
    const bool triple = text.compare(open, 3, "{{{") == 0;
    const std::string closer = triple ? "}}}" : "}}";
    const size_t body = open + (triple ? 3 : 2);
    const size_t close = text.find(closer, body);
    if (close == std::string::npos) throw TemplateError(fmt::format("line {}: unclosed tag", line));
    std::string inner = text.substr(body, close - body);
    for (char ch : inner) line += ch == '\n';
    pos = close + closer.size();
    Tag tag;
    tag.line = line;
    if (triple) {
      tag.kind = Tag::kVariable;
      tag.name = Trim(inner);
    } else {
      const char sigil = inner.empty() ? ' ' : inner[0];
      switch (sigil) {
        case '!': continue;  // comment
        case '#': tag.kind = Tag::kSection; break;
        case '^': tag.kind = Tag::kInverted; break;
        case '/': tag.kind = Tag::kClose; break;
        case '&': tag.kind = Tag::kVariable; break;
        case '>':
        case '=':
          throw TemplateError(fmt::format("line {}: partials and set-delimiter tags are not supported", line));
        default: tag.kind = Tag::kVariable; inner = " " + inner; break;
      }
      tag.name = Trim(inner.substr(1));
    }
    if (tag.name.empty()) throw TemplateError(fmt::format("line {}: empty tag", line));
    if (tag.name != "." && tag.name.find('.') != std::string::npos) {
      throw TemplateError(fmt::format("line {}: dotted name '{}' is not supported", line, tag.name));
    }
    tags.push_back(tag);
  }
  return tags;
}

const nlohmann::json* Lookup(const std::vector<const nlohmann::json*>& stack, const std::string& name) {
  if (name == ".") return stack.back();
  for (auto it = stack.rbegin(); it != stack.rend(); ++it) {
    if ((*it)->is_object()) {
      auto found = (*it)->find(name);
      if (found != (*it)->end()) return &*found;
    }
  }
  return nullptr;
}

// Checks tags[begin, end) in the given context stack; returns the index after
// the closing tag of `section` (or end).
size_t Check(const std::vector<Tag>& tags, size_t begin, const std::string& section,
             std::vector<const nlohmann::json*>& stack, std::vector<std::string>& missing) {
  size_t i = begin;
  while (i < tags.size()) {
    const Tag& tag = tags[i];
    if (tag.kind == Tag::kClose) {
      if (tag.name != section) {
        throw TemplateError(fmt::format("line {}: closing '{}' does not match '{}'", tag.line,
                                        tag.name, section.empty() ? "(none)" : section));
      }
      return i + 1;
    }
    const nlohmann::json* value = Lookup(stack, tag.name);
    if (!value) missing.push_back(fmt::format("line {}: {}", tag.line, tag.name));
    if (tag.kind == Tag::kVariable) {
      if (value && !value->is_string()) {
        missing.push_back(fmt::format("line {}: {} is not a string", tag.line, tag.name));
      }
      ++i;
      continue;
    }
    // A section: check its body against each element of a list (even when
    // inverted), otherwise against the enclosing context plus an object.
    size_t after = i + 1;
    if (value && value->is_array() && tag.kind == Tag::kSection && !value->empty()) {
      for (const auto& element : *value) {
        stack.push_back(&element);
        after = Check(tags, i + 1, tag.name, stack, missing);
        stack.pop_back();
      }
    } else if (value && value->is_object() && tag.kind == Tag::kSection) {
      stack.push_back(value);
      after = Check(tags, i + 1, tag.name, stack, missing);
      stack.pop_back();
    } else if (value && value->is_array() && value->empty()) {
      // Nothing to check the body against (its names are the elements').
      std::vector<std::string> ignored;
      after = Check(tags, i + 1, tag.name, stack, ignored);
    } else {
      after = Check(tags, i + 1, tag.name, stack, missing);
    }
    i = after;
  }
  if (!section.empty()) throw TemplateError(fmt::format("section '{}' is not closed", section));
  return i;
}

kainjow::mustache::data ToMustache(const nlohmann::json& j) {
  using kainjow::mustache::data;
  if (j.is_object()) {
    data d{data::type::object};
    for (auto it = j.begin(); it != j.end(); ++it) d.set(it.key(), ToMustache(it.value()));
    return d;
  }
  if (j.is_array()) {
    kainjow::mustache::list l;
    for (const auto& element : j) l.push_back(ToMustache(element));
    return data{l};
  }
  if (j.is_string()) return data{j.get<std::string>()};
  if (j.is_boolean()) return data{j.get<bool>()};
  throw TemplateError("view model values must be strings, booleans, objects or arrays: " + j.dump());
}

}  // namespace

std::vector<std::string> FindMissingTags(const std::string& template_text, const nlohmann::json& model) {
  const std::vector<Tag> tags = Tokenize(template_text);
  std::vector<const nlohmann::json*> stack{&model};
  std::vector<std::string> missing;
  Check(tags, 0, "", stack, missing);
  return missing;
}

std::string RenderTemplate(const std::string& template_name, const std::string& template_text,
                           const nlohmann::json& model) {
  std::vector<std::string> missing;
  try {
    missing = FindMissingTags(template_text, model);
  } catch (const TemplateError& e) {
    throw TemplateError(fmt::format("template {}: {}", template_name, e.what()));
  }
  if (!missing.empty()) {
    throw TemplateError(fmt::format("template {}: no value for {}", template_name,
                                    fmt::join(missing, ", ")));
  }
  kainjow::mustache::mustache tmpl{template_text};
  if (!tmpl.is_valid()) {
    throw TemplateError(fmt::format("template {}: {}", template_name, tmpl.error_message()));
  }
  tmpl.set_custom_escape([](const std::string& s) { return s; });
  std::string out = tmpl.render(ToMustache(model));
  if (!tmpl.is_valid()) {
    throw TemplateError(fmt::format("template {}: {}", template_name, tmpl.error_message()));
  }
  return out;
}

}  // namespace qlcc::codegen
