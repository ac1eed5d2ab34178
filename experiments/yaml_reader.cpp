#include "experiments/yaml_reader.hpp"

#include <yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace sdre {

namespace detail {

// libyaml's node graph of one document: nodes are numbered from 1 in the order the loader made
// them, an alias is the number of its anchor's node.
struct YamlDocument {
  yaml_document_t document{};
  bool loaded = false;
  YamlDocument() = default;
  YamlDocument(const YamlDocument&) = delete;
  YamlDocument& operator=(const YamlDocument&) = delete;
  ~YamlDocument() {
    if (loaded) yaml_document_delete(&document);
  }
  int size() const { return static_cast<int>(document.nodes.top - document.nodes.start); }
  const yaml_node_t& node(int index) const { return document.nodes.start[index - 1]; }
};

}  // namespace detail

namespace {

enum class Kind { kNothing, kNull, kScalar, kSequence, kMap };

// libyaml's node is a C union tagged by its type: every read of the union is in these four.
// NOLINTBEGIN(cppcoreguidelines-pro-type-union-access)
std::string_view scalar_text(const yaml_node_t& node) {
  return {reinterpret_cast<const char*>(node.data.scalar.value), node.data.scalar.length};
}
bool plain_scalar(const yaml_node_t& node) {
  return node.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
}
template <class T>
struct Range {
  const T* first;
  const T* last;
  const T* begin() const { return first; }
  const T* end() const { return last; }
  std::size_t size() const { return static_cast<std::size_t>(last - first); }
};
Range<yaml_node_item_t> items(const yaml_node_t& node) {
  return {node.data.sequence.items.start, node.data.sequence.items.top};
}
Range<yaml_node_pair_t> pairs(const yaml_node_t& node) {
  return {node.data.mapping.pairs.start, node.data.mapping.pairs.top};
}
// NOLINTEND(cppcoreguidelines-pro-type-union-access)

Kind kind_of(const detail::YamlDocument& document, int index) {
  if (index <= 0 || index > document.size()) return Kind::kNothing;
  const yaml_node_t& node = document.node(index);
  switch (node.type) {
    case YAML_SCALAR_NODE: {
      if (!plain_scalar(node)) return Kind::kScalar;
      const std::string_view text = scalar_text(node);
      return text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL"
                 ? Kind::kNull
                 : Kind::kScalar;
    }
    case YAML_SEQUENCE_NODE:
      return Kind::kSequence;
    case YAML_MAPPING_NODE:
      return Kind::kMap;
    default:
      return Kind::kNothing;
  }
}

std::string position(const std::string& name, const yaml_mark_t& mark) {
  return name + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string syntax_error(const yaml_parser_t& parser, const std::string& text,
                         const std::string& name) {
  if (parser.error == YAML_MEMORY_ERROR) return name + ": YAML parser: out of memory";
  if (parser.error == YAML_READER_ERROR) {
    // The reader reports a byte offset only: the line and column (in characters, as libyaml's
    // marks: UTF-8 continuation bytes are not counted) are counted here.
    const std::size_t offset = std::min(parser.problem_offset, text.size());
    yaml_mark_t mark{};
    for (std::size_t i = 0; i < offset; ++i) {
      if (text[i] == '\n') {
        ++mark.line;
        mark.column = 0;
      } else if ((static_cast<unsigned char>(text[i]) & 0xC0U) != 0x80U) {
        ++mark.column;
      }
    }
    std::string message = position(name, mark) + ": not YAML text: ";
    message += parser.problem != nullptr ? parser.problem : "unreadable input";
    if (offset < text.size()) {
      constexpr char kHex[] = "0123456789abcdef";
      const auto byte = static_cast<unsigned char>(text[offset]);
      message += std::string(" (byte 0x") + kHex[byte >> 4] + kHex[byte & 15] + ")";
    }
    return message + "; YAML files are UTF-8 text";
  }
  std::string message = position(name, parser.problem_mark) + ": YAML syntax error: ";
  if (parser.error == YAML_COMPOSER_ERROR && parser.context != nullptr) {
    // "found duplicate anchor; first occurrence" at the context mark, "second occurrence" here.
    return message + parser.context + " at line " + std::to_string(parser.context_mark.line + 1) +
           ", " + (parser.problem != nullptr ? parser.problem : "") + " here";
  }
  message += parser.problem != nullptr ? parser.problem : "unreadable input";
  if (parser.context != nullptr) {
    message += std::string(" (") + parser.context + " at line " +
               std::to_string(parser.context_mark.line + 1) + ")";
  }
  return message;
}

// A key given twice in one mapping would otherwise be read once and silently dropped once.
void reject_repeated_keys(const detail::YamlDocument& document, const std::string& name) {
  std::vector<std::pair<std::string_view, int>> keys;
  for (int index = 1; index <= document.size(); ++index) {
    const yaml_node_t& node = document.node(index);
    if (node.type != YAML_MAPPING_NODE) continue;
    keys.clear();
    for (const yaml_node_pair_t& pair : pairs(node)) {
      if (kind_of(document, pair.key) == Kind::kScalar)
        keys.emplace_back(scalar_text(document.node(pair.key)), pair.key);
    }
    // Sorted by text, and within one text in file order (the loader numbers nodes in order).
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first != keys[i - 1].first) continue;
      const yaml_node_t& first = document.node(keys[i - 1].second);
      throw std::invalid_argument(position(name, document.node(keys[i].second).start_mark) +
                                  ": the key '" + std::string(keys[i].first) +
                                  "' is given twice in one mapping (first at line " +
                                  std::to_string(first.start_mark.line + 1) + ")");
    }
  }
}

// yaml-cpp's flexible case, which this reader accepted before: lower, upper or capitalised.
bool flexible_case_equals(std::string_view text, std::string_view lower) {
  if (text.size() != lower.size()) return false;
  std::string upper(lower), capitalised(lower);
  for (char& c : upper) c = static_cast<char>(c - 'a' + 'A');
  if (!capitalised.empty()) capitalised[0] = upper[0];
  return text == lower || text == upper || text == capitalised;
}

}  // namespace

YamlValue::YamlValue(std::shared_ptr<const detail::YamlDocument> document, int node,
                     std::string file, std::string path)
    : document_(std::move(document)), node_(node), file_(std::move(file)), path_(std::move(path)) {}

YamlValue YamlValue::child(int node, std::string path) const {
  return YamlValue(document_, node, file_, std::move(path));
}

std::string YamlValue::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool YamlValue::is_map() const { return kind_of(*document_, node_) == Kind::kMap; }
bool YamlValue::is_sequence() const { return kind_of(*document_, node_) == Kind::kSequence; }
bool YamlValue::is_scalar() const { return kind_of(*document_, node_) == Kind::kScalar; }

std::string YamlValue::where() const {
  std::string location = kind_of(*document_, node_) == Kind::kNothing
                             ? file_
                             : position(file_, document_->node(node_).start_mark);
  if (!path_.empty()) location += " (key '" + path_ + "')";
  return location;
}

void YamlValue::fail(const std::string& expected) const {
  std::string got;
  switch (kind_of(*document_, node_)) {
    case Kind::kScalar:
      got = "'" + std::string(scalar_text(document_->node(node_))) + "'";
      break;
    case Kind::kSequence:
      got = "a list of " + std::to_string(items(document_->node(node_)).size());
      break;
    case Kind::kMap:
      got = "a mapping";
      break;
    default:
      got = "nothing";
  }
  throw std::invalid_argument(where() + ": expected " + expected + ", got " + got);
}

std::string YamlValue::key_name(int key) const {
  if (kind_of(*document_, key) != Kind::kScalar)
    child(key, path_).fail("a key that is a plain name");
  return std::string(scalar_text(document_->node(key)));
}

int YamlValue::find(std::string_view key) const {
  if (!is_map()) return 0;
  const yaml_node_t& node = document_->node(node_);
  for (const yaml_node_pair_t& pair : pairs(node)) {
    if (kind_of(*document_, pair.key) == Kind::kScalar &&
        scalar_text(document_->node(pair.key)) == key)
      return pair.value;
  }
  return 0;
}

void YamlValue::allow_only(std::initializer_list<const char*> keys) const {
  if (!is_map()) fail("a mapping");
  const yaml_node_t& node = document_->node(node_);
  for (const yaml_node_pair_t& pair : pairs(node)) {
    const std::string key = key_name(pair.key);
    bool known = false;
    for (const char* allowed : keys) known = known || key == allowed;
    if (!known) {
      std::string list;
      for (const char* allowed : keys) list += (list.empty() ? "" : ", ") + std::string(allowed);
      child(pair.key, key_path(key)).fail("one of the keys {" + list + "}");
    }
  }
}

bool YamlValue::has(const std::string& key) const { return find(key) != 0; }

YamlValue YamlValue::required(const std::string& key) const {
  if (!is_map()) fail("a mapping with the key '" + key + "'");
  const int value = find(key);
  if (value == 0) throw std::invalid_argument(where() + ": missing required key '" + key + "'");
  return child(value, key_path(key));
}

std::optional<YamlValue> YamlValue::optional(const std::string& key) const {
  const int value = find(key);
  if (value == 0) return std::nullopt;
  return child(value, key_path(key));
}

std::vector<std::string> YamlValue::keys() const {
  if (!is_map()) fail("a mapping");
  const yaml_node_t& node = document_->node(node_);
  std::vector<std::string> out;
  for (const yaml_node_pair_t& pair : pairs(node)) out.push_back(key_name(pair.key));
  return out;
}

std::size_t YamlValue::size_of_map() const {
  return is_map() ? pairs(document_->node(node_)).size() : 0;
}

std::size_t YamlValue::size() const {
  if (!is_sequence()) fail("a list");
  return items(document_->node(node_)).size();
}

YamlValue YamlValue::operator[](std::size_t index) const {
  if (!is_sequence() || index >= items(document_->node(node_)).size())
    fail("a list with an entry " + std::to_string(index));
  const yaml_node_t& node = document_->node(node_);
  return child(items(node).begin()[index], path_ + "[" + std::to_string(index) + "]");
}

double YamlValue::as_double() const {
  if (!is_scalar()) fail("a number");
  // What yaml-cpp's conversion accepted before: a decimal number with an optional sign and
  // trailing white space (none leading); .inf and .nan too, which are not finite.
  std::string_view text = scalar_text(document_->node(node_));
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  while (!text.empty() &&
         std::string_view(" \t\n\r\v\f").find(text.back()) != std::string_view::npos)
    text.remove_suffix(1);
  const char* const first = text.data();
  const char* const last = first + text.size();
  double value = 0.0;
  std::from_chars_result read = std::from_chars(first, last, value);
  if (read.ec == std::errc::result_out_of_range) {
    // Beyond double's range: 1e-400 is read as 0, as before; 1e400 is not finite below.
    long double wide = 0.0L;
    read = std::from_chars(first, last, wide);
    value = static_cast<double>(wide);
  }
  if (read.ec != std::errc() || read.ptr != last || !std::isfinite(value)) fail("a finite number");
  return value;
}

double YamlValue::as_positive() const {
  const double value = as_double();
  if (!(value > 0.0)) fail("a positive number");
  return value;
}

double YamlValue::as_nonnegative() const {
  const double value = as_double();
  if (!(value >= 0.0)) fail("a non-negative number");
  return value;
}

std::int64_t YamlValue::as_whole_number(std::int64_t min, std::int64_t max) const {
  const double value = as_double();
  if (!(value >= static_cast<double>(min) && value <= static_cast<double>(max)) ||
      value != std::floor(value)) {
    fail("a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<std::int64_t>(value);
}

std::string YamlValue::as_string() const {
  if (!is_scalar()) fail("a string");
  return std::string(scalar_text(document_->node(node_)));
}

bool YamlValue::as_bool() const {
  if (is_scalar()) {
    const std::string_view text = scalar_text(document_->node(node_));
    for (const char* yes : {"true", "yes", "on", "y"})
      if (flexible_case_equals(text, yes)) return true;
    for (const char* no : {"false", "no", "off", "n"})
      if (flexible_case_equals(text, no)) return false;
  }
  fail("true or false");
}

std::vector<double> YamlValue::as_vector() const {
  if (!is_sequence()) fail("a list of numbers");
  const std::size_t n = size();
  std::vector<double> values;
  values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) values.push_back((*this)[i].as_double());
  return values;
}

Eigen::MatrixXd YamlValue::as_matrix() const {
  if (!is_sequence() || size() == 0) fail("a matrix as a non-empty list of rows");
  const std::size_t rows = size();
  std::size_t cols = 0;
  Eigen::MatrixXd matrix;
  for (std::size_t i = 0; i < rows; ++i) {
    const YamlValue row = (*this)[i];
    const std::vector<double> values = row.as_vector();
    if (i == 0) {
      cols = values.size();
      if (cols == 0) row.fail("a non-empty row of numbers");
      matrix.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    } else if (values.size() != cols) {
      row.fail("a row of " + std::to_string(cols) + " numbers like the first row");
    }
    for (std::size_t j = 0; j < cols; ++j) {
      matrix(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = values[j];
    }
  }
  return matrix;
}

Eigen::VectorXd YamlValue::as_vector_or_scalar(Eigen::Index size) const {
  if (is_scalar()) return Eigen::VectorXd::Constant(size, as_double());
  const std::vector<double> values = as_vector();
  if (static_cast<Eigen::Index>(values.size()) != size) {
    fail("a number or a list of " + std::to_string(size) + " numbers");
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

YamlValue parse_yaml_string(const std::string& text, const std::string& name) {
  yaml_parser_t parser;
  if (yaml_parser_initialize(&parser) == 0) throw std::runtime_error(name + ": out of memory");
  const std::unique_ptr<yaml_parser_t, void (*)(yaml_parser_t*)> owner(&parser, yaml_parser_delete);
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                               text.size());
  auto document = std::make_shared<detail::YamlDocument>();
  if (yaml_parser_load(&parser, &document->document) == 0)
    throw std::invalid_argument(syntax_error(parser, text, name));
  document->loaded = true;
  // One document a file: a second one would not be read, so it is an error, not ignored. An
  // empty one (a trailing `---`, or one with comments only) holds nothing to lose.
  for (;;) {
    detail::YamlDocument next;
    if (yaml_parser_load(&parser, &next.document) == 0)
      throw std::invalid_argument(syntax_error(parser, text, name));
    next.loaded = true;
    if (next.size() == 0) break;  // the end of the text
    if (kind_of(next, 1) != Kind::kNull) {
      throw std::invalid_argument(position(name, next.node(1).start_mark) +
                                  ": a second YAML document (one document a file is read)");
    }
  }
  reject_repeated_keys(*document, name);
  return YamlValue(document, document->size() > 0 ? 1 : 0, name, "");
}

std::string read_input_file(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw std::invalid_argument(file + ": no such file (expected a YAML file)");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot be read");
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw std::invalid_argument(file + ": cannot be read");
  return text;
}

YamlValue load_yaml_file(const std::string& file) {
  return parse_yaml_string(read_input_file(file), file);
}

}  // namespace sdre
