#include "experiments/yaml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace sdre {

YamlValue::YamlValue(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {}

std::string YamlValue::where() const {
  std::string location = file_;
  const YAML::Mark mark = node_.Mark();
  if (!mark.is_null()) {
    location += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  }
  if (!path_.empty()) location += " (key '" + path_ + "')";
  return location;
}

void YamlValue::fail(const std::string& expected) const {
  std::string got;
  if (!node_.IsDefined() || node_.IsNull()) {
    got = "nothing";
  } else if (node_.IsScalar()) {
    got = "'" + node_.Scalar() + "'";
  } else if (node_.IsSequence()) {
    got = "a list of " + std::to_string(node_.size());
  } else {
    got = "a mapping";
  }
  throw std::invalid_argument(where() + ": expected " + expected + ", got " + got);
}

std::string YamlValue::key_name(const YAML::Node& key) const {
  if (!key.IsScalar()) YamlValue(key, file_, path_).fail("a key that is a plain name");
  return key.Scalar();
}

void YamlValue::allow_only(std::initializer_list<const char*> keys) const {
  if (!node_.IsMap()) fail("a mapping");
  for (const auto& entry : node_) {
    const std::string key = key_name(entry.first);
    bool known = false;
    for (const char* allowed : keys) known = known || key == allowed;
    if (!known) {
      std::string list;
      for (const char* allowed : keys) list += (list.empty() ? "" : ", ") + std::string(allowed);
      const std::string child = path_.empty() ? key : path_ + "." + key;
      YamlValue(entry.first, file_, child).fail("one of the keys {" + list + "}");
    }
  }
}

bool YamlValue::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

YamlValue YamlValue::required(const std::string& key) const {
  if (!node_.IsMap()) fail("a mapping with the key '" + key + "'");
  const YAML::Node child = node_[key];
  if (!child) {
    throw std::invalid_argument(where() + ": missing required key '" + key + "'");
  }
  return YamlValue(child, file_, path_.empty() ? key : path_ + "." + key);
}

std::optional<YamlValue> YamlValue::optional(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return required(key);
}

std::vector<std::string> YamlValue::keys() const {
  if (!node_.IsMap()) fail("a mapping");
  std::vector<std::string> out;
  for (const auto& entry : node_) out.push_back(key_name(entry.first));
  return out;
}

std::size_t YamlValue::size_of_map() const { return node_.IsMap() ? node_.size() : 0; }

std::size_t YamlValue::size() const {
  if (!node_.IsSequence()) fail("a list");
  return node_.size();
}

YamlValue YamlValue::operator[](std::size_t index) const {
  if (!node_.IsSequence() || index >= node_.size())
    fail("a list with an entry " + std::to_string(index));
  return YamlValue(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

double YamlValue::as_double() const {
  if (!node_.IsScalar()) fail("a number");
  double value = 0.0;
  if (!YAML::convert<double>::decode(node_, value) || !std::isfinite(value)) {
    fail("a finite number");
  }
  return value;
}

double YamlValue::as_positive() const {
  const double value = as_double();
  if (!(value > 0.0)) fail("a positive number");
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
  if (!node_.IsScalar()) fail("a string");
  return node_.Scalar();
}

bool YamlValue::as_bool() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) fail("true or false");
  return value;
}

std::vector<double> YamlValue::as_vector() const {
  if (!node_.IsSequence()) fail("a list of numbers");
  std::vector<double> values;
  values.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) values.push_back((*this)[i].as_double());
  return values;
}

Eigen::MatrixXd YamlValue::as_matrix() const {
  if (!node_.IsSequence() || node_.size() == 0) fail("a matrix as a non-empty list of rows");
  const std::size_t rows = node_.size();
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
  if (node_.IsScalar()) return Eigen::VectorXd::Constant(size, as_double());
  const std::vector<double> values = as_vector();
  if (static_cast<Eigen::Index>(values.size()) != size) {
    fail("a number or a list of " + std::to_string(size) + " numbers");
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

YamlValue parse_yaml_string(const std::string& text, const std::string& name) {
  try {
    return YamlValue(YAML::Load(text), name, "");
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                                std::to_string(e.mark.column + 1) +
                                ": YAML syntax error: " + e.msg);
  }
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
