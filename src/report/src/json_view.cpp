#include "json_view.h"

#include <fmt/format.h>

#include "vbi/core/error.h"

namespace vbi::report {

void JsonView::fail(std::string_view expected) const {
  std::string found = node_ ? std::string(node_->type_name()) : std::string("nothing");
  throw InputError(SourceLocation{file_}, path_,
                   fmt::format("expected {}, found {}", expected, found));
}

JsonView JsonView::operator[](std::string_view key) const {
  std::string child = path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  if (!exists()) return JsonView(nullptr, child, file_);
  if (!node_->is_object()) fail("an object");
  auto it = node_->find(key);
  return JsonView(it == node_->end() ? nullptr : &*it, child, file_);
}

JsonView JsonView::at(std::size_t i) const {
  std::string child = fmt::format("{}[{}]", path_, i);
  if (!is_array() || i >= node_->size()) return JsonView(nullptr, child, file_);
  return JsonView(&(*node_)[i], child, file_);
}

std::size_t JsonView::size() const {
  if (!exists()) return 0;
  if (!node_->is_array()) fail("an array");
  return node_->size();
}

std::vector<std::string> JsonView::keys() const {
  std::vector<std::string> out;
  if (!exists()) return out;
  if (!node_->is_object()) fail("an object");
  for (auto it = node_->begin(); it != node_->end(); ++it) out.push_back(it.key());
  return out;
}

std::optional<double> JsonView::number() const {
  if (!exists()) return std::nullopt;
  if (!node_->is_number()) fail("a number");
  return node_->get<double>();
}

std::optional<std::string> JsonView::string() const {
  if (!exists()) return std::nullopt;
  if (!node_->is_string()) fail("a string");
  return node_->get<std::string>();
}

std::optional<bool> JsonView::boolean() const {
  if (!exists()) return std::nullopt;
  if (!node_->is_boolean()) fail("true or false");
  return node_->get<bool>();
}

std::vector<double> JsonView::numbers() const {
  std::vector<double> out;
  for (std::size_t i = 0; i < size(); ++i) {
    auto n = at(i).number();
    if (!n) at(i).fail("a number");
    out.push_back(*n);
  }
  return out;
}

std::vector<std::string> JsonView::strings() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < size(); ++i) {
    auto s = at(i).string();
    if (!s) at(i).fail("a string");
    out.push_back(*s);
  }
  return out;
}

std::string JsonView::text() const {
  if (!exists()) return {};
  if (node_->is_string()) return node_->get<std::string>();
  if (node_->is_number_integer()) return fmt::format("{}", node_->get<long long>());
  if (node_->is_number()) return fmt::format("{:.6g}", node_->get<double>());
  if (node_->is_boolean()) return node_->get<bool>() ? "yes" : "no";
  return node_->dump();
}

}  // namespace vbi::report
