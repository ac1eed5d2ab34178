#pragma once
// Strict reading of YAML input files: every value is read through a YamlValue that knows its
// file, its key path and its line, so that every error says where and what was expected, and
// every mapping declares its keys, so that a typo is an error instead of a silently unused key.
// The parser is libyaml's (Debian libyaml-dev): its document loader gives the node graph with
// each node's position, which is all this reader needs. (yaml-cpp, before, took 3.8 M of a 1 s
// run's 52 M instructions to read the experiment and the arm; now 0.8 M: benchmarks/README.md.)
#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sdre {

namespace detail {
struct YamlDocument;  // a parsed document (yaml_reader.cpp), shared by its values
}

class YamlValue {
 public:
  // A value of a parsed document: node is libyaml's 1-based node index, 0 for none (the root
  // of an empty document).
  YamlValue(std::shared_ptr<const detail::YamlDocument> document, int node, std::string file,
            std::string path);

  // "file:line:column (key 'a.b[2].c')" for messages.
  std::string where() const;
  [[noreturn]] void fail(const std::string& expected) const;

  // A plain ~, null, Null, NULL or an empty value is null (YAML's core schema): none of these.
  bool is_map() const;
  bool is_sequence() const;
  bool is_scalar() const;

  // Mapping access; `allow_only` rejects keys outside the list (naming the allowed ones).
  void allow_only(std::initializer_list<const char*> keys) const;
  bool has(const std::string& key) const;
  YamlValue required(const std::string& key) const;
  std::optional<YamlValue> optional(const std::string& key) const;
  std::vector<std::string> keys() const;  // of a mapping, in file order
  std::size_t size_of_map() const;

  // Sequence access.
  std::size_t size() const;
  YamlValue operator[](std::size_t index) const;

  double as_double() const;       // a finite number
  double as_positive() const;     // a finite number > 0
  double as_nonnegative() const;  // a finite number >= 0
  // A whole number in [min, max] (checked before the conversion: 1e300 is an error, not UB).
  std::int64_t as_whole_number(std::int64_t min, std::int64_t max) const;
  std::string as_string() const;
  // true/false, yes/no, on/off, y/n in lower case, upper case or capitalised.
  bool as_bool() const;
  std::vector<double> as_vector() const;  // a sequence of finite numbers
  // A sequence of equal-length rows of finite numbers (row-major).
  Eigen::MatrixXd as_matrix() const;
  // A scalar s (→ s·ones(size)) or a list of `size` numbers.
  Eigen::VectorXd as_vector_or_scalar(Eigen::Index size) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YamlValue child(int node, std::string path) const;
  // The path of the entry `key` of this mapping: "key" at the root, else "path.key".
  std::string key_path(const std::string& key) const;
  // The value of the mapping entry `key`, or 0.
  int find(std::string_view key) const;
  // The name of a mapping key; a key that is not a plain scalar (`? [a, b]`) is an input error.
  std::string key_name(int key) const;

  std::shared_ptr<const detail::YamlDocument> document_;
  int node_ = 0;
  std::string file_;
  std::string path_;
};

// The text of an input file; a missing or unreadable file throws std::invalid_argument.
std::string read_input_file(const std::string& file);
// Parses UTF-8 text (named `name` in messages); a syntax error, bytes that are not UTF-8 text, a
// key given twice in one mapping or a second document that is not empty throws
// std::invalid_argument with the location.
// load_yaml_file(f) is parse_yaml_string(read_input_file(f), f).
YamlValue parse_yaml_string(const std::string& text, const std::string& name);
YamlValue load_yaml_file(const std::string& file);

}  // namespace sdre
