#pragma once
// The reader explorb-report needs for the run's summaries (robot.json, timing.json, sim.json:
// objects of numbers, strings, booleans and arrays of such objects). It keeps the line of every
// value, so that a wrong field is reported as FILE:LINE, and refuses duplicate keys: nlohmann::json,
// which writes every JSON file of the project (metrics.json through toJson), keeps neither (its DOM
// has no positions, and a duplicate key silently takes the last value).
// RFC 8259 without extensions: no comments, no NaN or Infinity, no trailing commas; duplicate keys
// are an error (a summary that says two things about one field is not trusted). Not a hot path:
// values own their children (std::vector), exceptions are not used.
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace explorb::report::json {

class Value {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Member = std::pair<std::string, Value>;

  Value() = default;
  static Value object();

  [[nodiscard]] Type type() const { return type_; }
  [[nodiscard]] bool isNull() const { return type_ == Type::Null; }
  [[nodiscard]] bool isBool() const { return type_ == Type::Bool; }
  [[nodiscard]] bool isNumber() const { return type_ == Type::Number; }
  [[nodiscard]] bool isString() const { return type_ == Type::String; }
  [[nodiscard]] bool isArray() const { return type_ == Type::Array; }
  [[nodiscard]] bool isObject() const { return type_ == Type::Object; }
  [[nodiscard]] bool asBool() const { return bool_; }
  [[nodiscard]] double asNumber() const { return number_; }
  [[nodiscard]] const std::string& asString() const { return string_; }
  [[nodiscard]] const std::vector<Value>& items() const { return items_; }       // Array
  [[nodiscard]] const std::vector<Member>& members() const { return members_; }  // Object, in file order
  [[nodiscard]] int line() const { return line_; }  // 1-based line where the value starts; 0 = built, not read

  // Object member by key, or nullptr (also when this is not an object).
  [[nodiscard]] const Value* find(std::string_view key) const;
  // Object: appends (the caller keeps keys unique). Nothing is returned: a reference into the
  // storage would dangle after the next append.
  void set(std::string key, Value v);

  // The value's kind in a message's words: "a string", "an array", ...
  [[nodiscard]] std::string describe() const;

 private:
  friend class Parser;
  Type type_{Type::Null};
  bool bool_{false};
  double number_{0};
  std::string string_;
  std::vector<Value> items_;
  std::vector<Member> members_;
  int line_{0};
};

// The whole text must be one value (white space around it). The error names source:line and what
// was expected there.
[[nodiscard]] std::variant<Value, std::string> parse(std::string_view text, const std::string& source);

// The value as nlohmann::json (which writes every JSON of the project): keys in file order, integral
// numbers as integers, a non-finite number as null.
[[nodiscard]] nlohmann::ordered_json toJson(const Value& v);

}  // namespace explorb::report::json
