#pragma once
// One reader for every JSON file a user hands the toolkit (metric, graph, plan, votes, path):
// bounded nesting, no duplicate keys, no text after the value, numbers and strings checked, and
// errors that name the file, the field and where it stands.

#include <cstdint>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>

namespace motion::detail {

using json = nlohmann::ordered_json;

/// How deep objects and arrays may nest: far more than any of the toolkit's files need.
constexpr int json_max_depth = 64;

/// A parsed JSON text and where each value began in it.
class json_document {
  public:
    /// Parses `text` as one JSON value. Input errors (with line and column): not JSON, nesting
    /// deeper than json_max_depth, a key twice in one object, text or a NUL byte after the value, a
    /// number beyond double, ill-formed UTF-8.
    json_document(std::string_view text, std::string source);

    const json& root() const { return root_; }
    const std::string& source() const { return source_; }
    /// Line and column (from 1) where the value at `pointer` (a JSON pointer) begins, or its
    /// nearest enclosing value's.
    std::pair<int, int> position(std::string pointer) const;

  private:
    std::string source_;
    json root_;
    std::map<std::string, std::pair<int, int>> positions_;
};

/// A value of a document being read, with its place: a JSON pointer for positions and a path
/// for messages (`terms.angles.weights.Head`, `trials[3].chosen`).
class json_field {
  public:
    json_field(const json_document& document, const json& value, std::string pointer, std::string path)
        : document_(&document), value_(&value), pointer_(std::move(pointer)), path_(std::move(path)) {}
    /// The document's root.
    explicit json_field(const json_document& document) : json_field(document, document.root(), "", "") {}

    const json& value() const { return *value_; }
    const std::string& path() const { return path_; }
    bool is_null() const { return value_->is_null(); }

    /// Objects: the member (which must be there: else "missing; expected <expected>"), whether
    /// it is there, and that no other is.
    json_field member(const std::string& key, std::string_view expected = {}) const;
    bool has(const std::string& key) const;
    void allow_only(std::initializer_list<std::string_view> keys) const;
    /// Every member, in file order.
    std::vector<std::pair<std::string, json_field>> members() const;
    /// Arrays: the items, of which there must be between `least` and `most`.
    std::vector<json_field> items(std::size_t least = 0, std::size_t most = SIZE_MAX) const;

    /// A finite number in [low, high] (exclusive ends where asked).
    double number(double low, double high, bool low_open = false, bool high_open = false) const;
    /// A number for the scorer, which works in float: within float's range and [low, high].
    double single(double low, double high, bool low_open = false) const;
    /// A whole number in [low, high].
    std::int64_t integer(std::int64_t low, std::int64_t high) const;
    std::string string() const;
    bool boolean() const;

    /// Throws input_error: file:line:column: path: message.
    [[noreturn]] void fail(const std::string& message) const;

  private:
    const json_document* document_;
    const json* value_;
    std::string pointer_;
    std::string path_;
};

/// A value as it reads in JSON, cut to a few dozen characters: for messages.
std::string shown(const json& value);
/// What a value is: "an object", "an array", or the value as shown().
std::string type_of(const json& value);

}  // namespace motion::detail
