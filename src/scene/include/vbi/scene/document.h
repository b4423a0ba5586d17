#pragma once
// Scene files are TOML. A Document is one file after resolving `extends`
// chains (key-by-key override, base first). A Table reads typed values and
// remembers which keys were asked for, so finish() can reject the rest with a
// "did you mean" hint. Every error names file:line:column and the key path.
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vbi/core/error.h"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace vbi::scene {

/// Constraint on a number: [min, max] with open or closed ends, and a unit for messages.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< true: value must be > min
  bool max_open = false;  ///< true: value must be < max
  std::string unit;       ///< "m", "Pa", "" ...
  static Range positive(std::string unit) {
    return {0.0, std::numeric_limits<double>::infinity(), true, false, std::move(unit)};
  }
  static Range non_negative(std::string unit) {
    return {0.0, std::numeric_limits<double>::infinity(), false, false, std::move(unit)};
  }
  static Range closed(double lo, double hi, std::string unit) {
    return {lo, hi, false, false, std::move(unit)};
  }
  std::string describe() const;  ///< "a number > 0 (m)"
  bool contains(double v) const;
};

class Document;

/// A view of one TOML table inside a Document, at a key path ("vehicles[0].tyres").
class Table {
 public:
  /// `layers` are the same table in the scene and in each of its bases, most derived first.
  Table(std::shared_ptr<const Document> doc, std::vector<const toml::table*> layers,
        std::string path);

  const std::string& path() const { return path_; }
  bool has(std::string_view key) const;
  /// True when `key` is set to a table (a value that may be a list or a range table).
  bool is_table(std::string_view key) const;
  std::vector<std::string> keys() const;

  double number(std::string_view key, const Range& range) const;
  double number(std::string_view key, const Range& range, double fallback) const;
  std::optional<double> optional_number(std::string_view key, const Range& range) const;
  long integer(std::string_view key, long min, long max) const;
  long integer(std::string_view key, long min, long max, long fallback) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string(std::string_view key, std::string fallback) const;
  /// One of `allowed`; the error lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string choice(std::string_view key, const std::vector<std::string>& allowed,
                     std::string fallback) const;
  std::vector<double> numbers(std::string_view key, const Range& range, std::size_t min_size = 0,
                              std::size_t max_size = std::numeric_limits<std::size_t>::max()) const;
  std::vector<std::string> strings(std::string_view key) const;
  Table table(std::string_view key) const;
  std::optional<Table> optional_table(std::string_view key) const;
  /// An array of tables ([[key]]); empty if absent.
  std::vector<Table> tables(std::string_view key) const;
  /// A path value resolved against the folder of the file that set it.
  std::filesystem::path file_path(std::string_view key) const;

  /// A table that reads `top` first and falls back to `base` key by key (case overrides).
  static Table overlay(const Table& top, const Table& base);

  SourceLocation location(
      std::string_view key) const;  ///< of the value (or of the table if absent)
  SourceLocation location() const;  ///< of the table itself
  std::string key_path(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  /// Marks keys as known without reading them (they are checked elsewhere).
  void accept(std::initializer_list<std::string_view> keys) const;
  /// Throws InputError for every key never asked for (first one reported, with a hint).
  void finish() const;

 private:
  const toml::node* node(std::string_view key) const;
  [[noreturn]] void type_error(std::string_view key, const std::string& expected) const;
  std::shared_ptr<const Document> doc_;
  std::vector<std::shared_ptr<const Document>> keep_alive_;  ///< documents of overlaid layers
  std::vector<const toml::table*> layers_;
  std::string path_;
  std::shared_ptr<std::vector<std::string>> asked_;
};

/// Where scene files are read from: the disk, or a map in memory (tests, the fuzzer).
/// Returns the text of `path`, at most `max_bytes` + 1 bytes of it (so an oversized file
/// is seen without reading it all), or nullopt when there is no such file.
using FileSource = std::function<std::optional<std::string>(const std::filesystem::path& path,
                                                            std::size_t max_bytes)>;

/// Reads regular files from the disk; throws InputError when one cannot be read.
FileSource disk_files();

/// A parsed scene file with its `extends` chain merged in.
class Document : public std::enable_shared_from_this<Document> {
 public:
  /// Reads `path`; throws InputError for a missing file, malformed TOML (with its
  /// line and column), an `extends` cycle or a missing base.
  /// A scene and its bases together may hold at most 16 MiB.
  static std::shared_ptr<Document> load(const std::filesystem::path& path);
  static std::shared_ptr<Document> load(const std::filesystem::path& path,
                                        const FileSource& source);
  /// Parses text (for tests and the fuzzer); `name` stands in for the file name.
  static std::shared_ptr<Document> parse(std::string_view text, const std::string& name);
  ~Document();

  Table root() const;
  const std::filesystem::path& path() const { return path_; }
  /// The files read, the scene itself first, then its bases.
  const std::vector<std::filesystem::path>& files() const { return files_; }
  std::string display_name(const std::string& source_path) const;

 private:
  Document();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  std::vector<std::filesystem::path> files_;
  friend class Table;
};

}  // namespace vbi::scene
