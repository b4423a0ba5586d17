#pragma once
// Read-only access to summary.json that tolerates missing optional fields and
// reports a present field of the wrong type as vbi::InputError with its key path.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vbi::report {

class JsonView {
 public:
  JsonView() = default;
  JsonView(const nlohmann::ordered_json* node, std::string path, std::string file)
      : node_(node), path_(std::move(path)), file_(std::move(file)) {}

  /// True when the field is present and not null.
  bool exists() const { return node_ != nullptr && !node_->is_null(); }
  bool is_object() const { return exists() && node_->is_object(); }
  bool is_array() const { return exists() && node_->is_array(); }
  bool is_number() const { return exists() && node_->is_number(); }
  const std::string& path() const { return path_; }

  /// The member `key` (a view of nothing when absent). Throws if this is not an object.
  JsonView operator[](std::string_view key) const;
  /// Element i of an array (i < size()).
  JsonView at(std::size_t i) const;
  /// Number of elements of an array; 0 when absent. Throws if present and not an array.
  std::size_t size() const;
  /// Member names of an object, in file order; empty when absent.
  std::vector<std::string> keys() const;

  std::optional<double> number() const;
  std::optional<std::string> string() const;
  std::optional<bool> boolean() const;
  std::vector<double> numbers() const;
  std::vector<std::string> strings() const;
  /// number() or string() rendered as text ("" when absent), for generic tables.
  std::string text() const;

  [[noreturn]] void fail(std::string_view expected) const;

 private:
  const nlohmann::ordered_json* node_ = nullptr;
  std::string path_;
  std::string file_;
};

}  // namespace vbi::report
