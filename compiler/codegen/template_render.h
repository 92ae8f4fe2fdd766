#pragma once
// Rendering of codegen templates (kainjow mustache) against a flat JSON view
// model, with two safety rails:
//   - identity escaping (mustache HTML-escapes by default, which would turn
//     "a < b" in C into "a &lt; b");
//   - a missing key is an error, not an empty string: every tag of the
//     template is checked against the model before rendering. Sections are
//     checked against each element of a list (and against the enclosing
//     context for booleans, also when false), so a typo in a branch that is
//     not taken for this model is caught as well. The body of an empty list
//     cannot be checked (its names are the elements'), only parsed.
// Partials, set-delimiter tags and dotted names are refused: the templates
// do not need them and the checker would have to model them.
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace qlcc::codegen {

class TemplateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "line N: name" for each tag whose name no context provides; empty when the
// template is complete for this model. Throws TemplateError for a malformed
// template (unclosed tag or section, unsupported tag kind).
std::vector<std::string> FindMissingTags(const std::string& template_text,
                                         const nlohmann::json& model);

// Renders; throws TemplateError naming the template and the missing tags.
// Values must be strings, booleans, objects or arrays (numbers are printed by
// the view model itself, so that their text is fixed there).
std::string RenderTemplate(const std::string& template_name, const std::string& template_text,
                           const nlohmann::json& model);

}  // namespace qlcc::codegen
