#include "vbi/scene/document.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>

#include "prescan.h"
#include "vbi/core/text.h"

namespace vbi::scene {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Range

std::string Range::describe() const {
  auto num = [](double v) { return fmt::format("{:g}", v); };
  std::string s;
  bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    s = fmt::format("a number in {}{}, {}{}", min_open ? "(" : "[", num(min), num(max),
                    max_open ? ")" : "]");
  else if (has_min)
    s = fmt::format("a number {} {}", min_open ? ">" : ">=", num(min));
  else if (has_max)
    s = fmt::format("a number {} {}", max_open ? "<" : "<=", num(max));
  else
    s = "a finite number";
  if (!unit.empty()) s += fmt::format(" ({})", unit);
  return s;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

// ---------------------------------------------------------------------------
// Document

struct Document::Impl {
  // Most derived first; each is the parsed root of one file.
  std::vector<std::unique_ptr<toml::table>> layers;
};

Document::Document() : impl_(std::make_unique<Impl>()) {}
Document::~Document() = default;

namespace {

std::string describe_node_type(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return fmt::format("the string \"{}\"", *n.value<std::string>());
    case toml::node_type::integer:
      return fmt::format("the integer {}", *n.value<int64_t>());
    case toml::node_type::floating_point:
      return fmt::format("the number {:g}", *n.value<double>());
    case toml::node_type::boolean:
      return *n.value<bool>() ? "true" : "false";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

// The value of a node for which is_number() holds. toml++'s value<double>() is empty for
// an integer beyond 2^53 (not exactly representable), yet such a literal is still a number.
double number_value(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return n.as_floating_point()->get();
}

SourceLocation location_of(const toml::source_region& r, const std::string& fallback_file) {
  SourceLocation loc;
  loc.file = r.path ? *r.path : fallback_file;
  loc.line = static_cast<int>(r.begin.line);
  loc.column = static_cast<int>(r.begin.column);
  return loc;
}

std::unique_ptr<toml::table> parse_text(std::string_view text, const std::string& name) {
  prescan(text, name);
  try {
    return std::make_unique<toml::table>(toml::parse(text, name));
  } catch (const toml::parse_error& e) {
    throw InputError(location_of(e.source(), name), "",
                     fmt::format("malformed TOML: {}", e.description()));
  }
}

std::string read_file(const FileSource& source, const fs::path& path, std::size_t max_bytes,
                      const SourceLocation& referenced_from, const std::string& key) {
  std::optional<std::string> text = source(path, max_bytes);
  SourceLocation where = referenced_from;
  if (where.file.empty()) where.file = path.string();
  if (!text)
    throw InputError(where, key,
                     fmt::format("cannot read scene file {}: no such file", path.string()));
  if (text->size() > max_bytes)
    throw InputError(where, key,
                     fmt::format("scene file {} is too large: a scene and its `extends` bases "
                                 "hold at most {} MiB together",
                                 path.string(), kMaxSceneBytes >> 20));
  return std::move(*text);
}

// Files are shown as given on the command line (relative stays relative).
std::string shown_name(const fs::path& p) { return p.lexically_normal().string(); }

}  // namespace

std::shared_ptr<Document> Document::parse(std::string_view text, const std::string& name) {
  std::shared_ptr<Document> doc(new Document());
  doc->path_ = name;
  doc->files_.push_back(name);
  doc->impl_->layers.push_back(parse_text(text, name));
  if (doc->impl_->layers.front()->contains("extends")) {
    const auto* n = doc->impl_->layers.front()->get("extends");
    throw InputError(location_of(n->source(), name), "extends",
                     "`extends` needs a scene file on disk; parse() got text");
  }
  return doc;
}

FileSource disk_files() {
  return [](const fs::path& path, std::size_t max_bytes) -> std::optional<std::string> {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return std::nullopt;
    // Only as much as may be used: a 300 MB base is refused, not read.
    const auto size = fs::file_size(path, ec);
    const std::size_t want =
        ec ? max_bytes + 1
           : static_cast<std::size_t>(std::min<std::uintmax_t>(size, max_bytes + 1));
    std::ifstream in(path, std::ios::binary);
    std::string text(want, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (in.bad() || !in.is_open())
      throw InputError(SourceLocation{path.string()}, "", "cannot read scene file");
    text.resize(static_cast<std::size_t>(in.gcount()));
    return text;
  };
}

std::shared_ptr<Document> Document::load(const fs::path& path) { return load(path, disk_files()); }

std::shared_ptr<Document> Document::load(const fs::path& path, const FileSource& source) {
  std::shared_ptr<Document> doc(new Document());
  std::size_t budget = kMaxSceneBytes;  // what the rest of the chain may still hold
  doc->path_ = path;
  std::vector<fs::path> chain;  // canonical paths, to detect cycles
  fs::path current = path;
  SourceLocation referenced_from;
  std::string referencing_key;
  for (;;) {
    std::string text = read_file(source, current, budget, referenced_from, referencing_key);
    budget -= text.size();
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(current, ec);
    if (std::find(chain.begin(), chain.end(), canonical) != chain.end()) {
      std::string cycle;
      for (const auto& c : chain) cycle += shown_name(c) + " -> ";
      cycle += shown_name(canonical);
      throw InputError(referenced_from, "extends", fmt::format("extends cycle: {}", cycle));
    }
    chain.push_back(canonical);
    doc->files_.push_back(current);
    auto table = parse_text(text, shown_name(current));
    const toml::node* ext = table->get("extends");
    doc->impl_->layers.push_back(std::move(table));
    if (ext == nullptr) break;
    referenced_from = location_of(ext->source(), shown_name(current));
    referencing_key = "extends";
    auto base = ext->value<std::string>();
    if (!base || base->empty())
      throw InputError(
          referenced_from, "extends",
          fmt::format("expected the path of a base scene file, got {}", describe_node_type(*ext)));
    fs::path next = fs::path(*base);
    if (next.is_relative()) next = current.parent_path() / next;
    current = next;
  }
  return doc;
}

Table Document::root() const {
  std::vector<const toml::table*> layers;
  for (const auto& l : impl_->layers) layers.push_back(l.get());
  return Table(shared_from_this(), std::move(layers), "");
}

std::string Document::display_name(const std::string& source_path) const { return source_path; }

// ---------------------------------------------------------------------------
// Table

Table::Table(std::shared_ptr<const Document> doc, std::vector<const toml::table*> layers,
             std::string path)
    : doc_(std::move(doc)),
      layers_(std::move(layers)),
      path_(std::move(path)),
      asked_(std::make_shared<std::vector<std::string>>()) {
  // `extends` is consumed by Document::load at the root.
  if (path_.empty()) asked_->push_back("extends");
}

Table Table::overlay(const Table& top, const Table& base) {
  std::vector<const toml::table*> layers = top.layers_;
  layers.insert(layers.end(), base.layers_.begin(), base.layers_.end());
  // Key paths follow the base: the overlay only replaces values.
  Table t(top.doc_, std::move(layers), base.path_);
  t.keep_alive_ = top.keep_alive_;
  t.keep_alive_.push_back(base.doc_);
  t.keep_alive_.insert(t.keep_alive_.end(), base.keep_alive_.begin(), base.keep_alive_.end());
  return t;
}

const toml::node* Table::node(std::string_view key) const {
  asked_->emplace_back(key);
  for (const auto* layer : layers_) {
    if (const toml::node* n = layer->get(key)) return n;
  }
  return nullptr;
}

bool Table::has(std::string_view key) const {
  for (const auto* layer : layers_)
    if (layer->contains(key)) return true;
  return false;
}

bool Table::is_table(std::string_view key) const {
  const toml::node* n = node(key);
  return n != nullptr && n->is_table();
}

std::vector<std::string> Table::keys() const {
  std::vector<std::string> out;
  for (const auto* layer : layers_)
    for (const auto& [k, v] : *layer) {
      std::string s(k.str());
      if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
  return out;
}

std::string Table::key_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return fmt::format("{}.{}", path_, key);
}

SourceLocation Table::location() const {
  for (const auto* layer : layers_) {
    const auto& src = layer->source();
    if (src.begin.line > 0) return location_of(src, doc_->path().string());
  }
  // The root table has no position of its own: point at the file.
  SourceLocation loc;
  if (!layers_.empty() && layers_.front()->source().path)
    loc.file = *layers_.front()->source().path;
  if (loc.file.empty()) loc.file = shown_name(doc_->path());
  return loc;
}

SourceLocation Table::location(std::string_view key) const {
  for (const auto* layer : layers_)
    if (const toml::node* n = layer->get(key))
      return location_of(n->source(), shown_name(doc_->path()));
  return location();
}

void Table::fail(std::string_view key, const std::string& message) const {
  throw InputError(location(key), key_path(key), message);
}

void Table::type_error(std::string_view key, const std::string& expected) const {
  const toml::node* n = node(key);
  fail(key, fmt::format("expected {}, got {}", expected, n ? describe_node_type(*n) : "nothing"));
}

std::optional<double> Table::optional_number(std::string_view key, const Range& range) const {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_number()) type_error(key, range.describe());
  double v = number_value(*n);
  if (!range.contains(v)) fail(key, fmt::format("expected {}, got {:g}", range.describe(), v));
  return v;
}

double Table::number(std::string_view key, const Range& range) const {
  auto v = optional_number(key, range);
  if (!v) fail(key, fmt::format("missing required key: expected {}", range.describe()));
  return *v;
}

double Table::number(std::string_view key, const Range& range, double fallback) const {
  return optional_number(key, range).value_or(fallback);
}

long Table::integer(std::string_view key, long min, long max) const {
  const toml::node* n = node(key);
  auto expected = fmt::format("an integer in [{}, {}]", min, max);
  if (n == nullptr) fail(key, "missing required key: expected " + expected);
  if (!n->is_integer()) type_error(key, expected);
  int64_t v = *n->value<int64_t>();
  if (v < min || v > max) fail(key, fmt::format("expected {}, got {}", expected, v));
  return static_cast<long>(v);
}

long Table::integer(std::string_view key, long min, long max, long fallback) const {
  if (!has(key)) {
    asked_->emplace_back(key);
    return fallback;
  }
  return integer(key, min, max);
}

bool Table::boolean(std::string_view key, bool fallback) const {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  if (!n->is_boolean()) type_error(key, "true or false");
  return *n->value<bool>();
}

std::string Table::string(std::string_view key) const {
  const toml::node* n = node(key);
  if (n == nullptr) fail(key, "missing required key: expected a string");
  if (!n->is_string()) type_error(key, "a string");
  return *n->value<std::string>();
}

std::string Table::string(std::string_view key, std::string fallback) const {
  if (!has(key)) {
    asked_->emplace_back(key);
    return fallback;
  }
  return string(key);
}

namespace {
std::string quoted_list(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += i + 1 == items.size() ? " or " : ", ";
    s += "\"" + items[i] + "\"";
  }
  return s;
}
}  // namespace

std::string Table::choice(std::string_view key, const std::vector<std::string>& allowed) const {
  const toml::node* n = node(key);
  if (n == nullptr) fail(key, "missing required key: expected one of " + quoted_list(allowed));
  if (!n->is_string()) type_error(key, "one of " + quoted_list(allowed));
  std::string v = *n->value<std::string>();
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string hint = closest_match(v, allowed);
    fail(key, fmt::format("expected one of {}, got \"{}\"{}", quoted_list(allowed), v,
                          hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint)));
  }
  return v;
}

std::string Table::choice(std::string_view key, const std::vector<std::string>& allowed,
                          std::string fallback) const {
  if (!has(key)) {
    asked_->emplace_back(key);
    return fallback;
  }
  return choice(key, allowed);
}

std::vector<double> Table::numbers(std::string_view key, const Range& range, std::size_t min_size,
                                   std::size_t max_size) const {
  const toml::node* n = node(key);
  std::string expected = fmt::format("an array of {}", range.describe());
  if (n == nullptr) {
    if (min_size == 0) return {};
    fail(key, "missing required key: expected " + expected);
  }
  const toml::array* a = n->as_array();
  if (a == nullptr) type_error(key, expected);
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    auto item_path = fmt::format("{}[{}]", key_path(key), i);
    if (!e.is_number())
      throw InputError(location_of(e.source(), shown_name(doc_->path())), item_path,
                       fmt::format("expected {}, got {}", range.describe(), describe_node_type(e)));
    double v = number_value(e);
    if (!range.contains(v))
      throw InputError(location_of(e.source(), shown_name(doc_->path())), item_path,
                       fmt::format("expected {}, got {:g}", range.describe(), v));
    out.push_back(v);
  }
  if (out.size() < min_size || out.size() > max_size) {
    std::string count = max_size == std::numeric_limits<std::size_t>::max()
                            ? fmt::format("at least {}", min_size)
                            : (min_size == max_size ? fmt::format("exactly {}", min_size)
                                                    : fmt::format("{} to {}", min_size, max_size));
    fail(key, fmt::format("expected {} values, got {}", count, out.size()));
  }
  return out;
}

std::vector<std::string> Table::strings(std::string_view key) const {
  const toml::node* n = node(key);
  if (n == nullptr) return {};
  const toml::array* a = n->as_array();
  if (a == nullptr) type_error(key, "an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_string())
      throw InputError(location_of(e.source(), shown_name(doc_->path())),
                       fmt::format("{}[{}]", key_path(key), i),
                       fmt::format("expected a string, got {}", describe_node_type(e)));
    out.push_back(*e.value<std::string>());
  }
  return out;
}

std::optional<Table> Table::optional_table(std::string_view key) const {
  asked_->emplace_back(key);
  std::vector<const toml::table*> sub;
  for (const auto* layer : layers_) {
    const toml::node* n = layer->get(key);
    if (n == nullptr) continue;
    if (!n->is_table()) {
      if (sub.empty()) type_error(key, "a table");
      break;  // a base's non-table value is overridden by the derived table
    }
    sub.push_back(n->as_table());
  }
  if (sub.empty()) return std::nullopt;
  Table t(doc_, std::move(sub), key_path(key));
  t.keep_alive_ = keep_alive_;
  return t;
}

Table Table::table(std::string_view key) const {
  auto t = optional_table(key);
  if (!t) fail(key, "missing required table");
  return *t;
}

std::vector<Table> Table::tables(std::string_view key) const {
  const toml::node* n = node(key);
  if (n == nullptr) return {};
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    type_error(key, "an array of tables ([[" + std::string(key) + "]])");
  std::vector<Table> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.emplace_back(doc_, std::vector<const toml::table*>{a->get(i)->as_table()},
                     fmt::format("{}[{}]", key_path(key), i));
    out.back().keep_alive_ = keep_alive_;
  }
  return out;
}

fs::path Table::file_path(std::string_view key) const {
  std::string value = string(key);
  fs::path p(value);
  if (p.is_relative()) {
    // Relative to the file that set the value, so a base scene's paths keep working.
    fs::path file = location(key).file;
    p = file.parent_path() / p;
  }
  return p.lexically_normal();
}

void Table::accept(std::initializer_list<std::string_view> keys) const {
  for (auto k : keys) asked_->emplace_back(k);
}

void Table::finish() const {
  std::vector<std::string> known(asked_->begin(), asked_->end());
  std::sort(known.begin(), known.end());
  known.erase(std::unique(known.begin(), known.end()), known.end());
  for (const auto* layer : layers_) {
    for (const auto& [k, v] : *layer) {
      std::string key(k.str());
      if (std::binary_search(known.begin(), known.end(), key)) continue;
      (void)v;
      std::string hint = closest_match(key, known);
      throw InputError(
          location_of(k.source(), shown_name(doc_->path())), key_path(key),
          hint.empty() ? "unknown key" : fmt::format("unknown key (did you mean \"{}\"?)", hint));
    }
  }
}

}  // namespace vbi::scene
