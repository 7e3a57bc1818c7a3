#include "sim_bridge/ground/report/Json.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>

namespace explorb::report::json {

Value Value::object() {
  Value v;
  v.type_ = Type::Object;
  return v;
}

const Value* Value::find(std::string_view key) const {
  for (const Member& m : members_) {
    if (m.first == key) return &m.second;
  }
  return nullptr;
}

void Value::set(std::string key, Value v) { members_.emplace_back(std::move(key), std::move(v)); }

std::string Value::describe() const {
  switch (type_) {
    case Type::Null:
      return "null";
    case Type::Bool:
      return bool_ ? "true" : "false";
    case Type::Number: {
      std::array<char, 32> buf{};
      const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), number_);
      return "the number " + std::string(buf.data(), ec == std::errc() ? end : buf.data());
    }
    case Type::String:
      return "the string \"" + string_ + "\"";
    case Type::Array:
      return "an array";
    case Type::Object:
      return "an object";
  }
  return "a value";
}

// Recursive descent over the text; the first error stops it (error_ set, results then ignored).
class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  std::variant<Value, std::string> run() {
    skipSpace();
    Value v = value(0);
    if (error_.empty()) {
      skipSpace();
      if (pos_ < text_.size()) fail("expected the end of the file after the top-level value, got " + here());
    }
    if (!error_.empty()) return error_;
    return v;
  }

 private:
  static constexpr int kMaxDepth = 64;  // far beyond any summary; bounds the recursion

  void fail(const std::string& what) {
    if (error_.empty()) error_ = source_ + ":" + std::to_string(line_) + ": " + what;
  }
  // What is at the cursor, for messages.
  [[nodiscard]] std::string here() const {
    if (pos_ >= text_.size()) return "the end of the file";
    const char c = text_[pos_];
    if (static_cast<unsigned char>(c) < 0x20) return "a control character";
    return "'" + std::string(1, c) + "'";
  }
  void skipSpace() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') ++line_;
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') return;
      ++pos_;
    }
  }
  bool literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  Value value(int depth) {
    Value v;
    v.line_ = line_;
    if (depth > kMaxDepth) {
      fail("nested deeper than " + std::to_string(kMaxDepth) + " levels (expected a flat summary)");
      return v;
    }
    if (pos_ >= text_.size()) {
      fail("expected a value, got the end of the file");
      return v;
    }
    const char c = text_[pos_];
    if (c == '{') {
      object(depth, v);
      return v;
    }
    if (c == '[') {
      array(depth, v);
      return v;
    }
    if (c == '"') {
      v.type_ = Value::Type::String;
      v.string_ = string();
      return v;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      v.type_ = Value::Type::Number;
      v.number_ = number();
      return v;
    }
    if (literal("true") || literal("false")) {
      v.type_ = Value::Type::Bool;
      v.bool_ = c == 't';
      return v;
    }
    if (literal("null")) return v;
    fail("expected a value (object, array, string, number, true, false or null), got " + here());
    return v;
  }

  void object(int depth, Value& v) {
    v.type_ = Value::Type::Object;
    ++pos_;  // '{'
    skipSpace();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return;
    }
    while (error_.empty()) {
      if (pos_ >= text_.size() || text_[pos_] != '"') {
        fail("expected a member name in double quotes, got " + here());
        break;
      }
      const int keyLine = line_;
      std::string key = string();
      if (!error_.empty()) break;
      if (const Value* old = v.find(key); old != nullptr) {
        line_ = keyLine;
        fail("\"" + key + "\" appears twice in one object (first on line " + std::to_string(old->line_) +
             "; expected unique keys)");
        break;
      }
      skipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ':') {
        fail("expected ':' after \"" + key + "\", got " + here());
        break;
      }
      ++pos_;
      skipSpace();
      Value member = value(depth + 1);
      if (!error_.empty()) break;
      v.members_.emplace_back(std::move(key), std::move(member));
      skipSpace();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        skipSpace();
      } else if (pos_ < text_.size() && text_[pos_] == '}') {
        ++pos_;
        break;
      } else {
        fail("expected ',' or '}' after the value of \"" + v.members_.back().first + "\", got " + here());
      }
    }
  }

  void array(int depth, Value& v) {
    v.type_ = Value::Type::Array;
    ++pos_;  // '['
    skipSpace();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return;
    }
    while (error_.empty()) {
      Value item = value(depth + 1);
      if (!error_.empty()) break;
      v.items_.push_back(std::move(item));
      skipSpace();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        skipSpace();
      } else if (pos_ < text_.size() && text_[pos_] == ']') {
        ++pos_;
        break;
      } else {
        fail("expected ',' or ']' after an array element, got " + here());
      }
    }
  }

  // JSON's number grammar checked here (from_chars alone would take "01", ".5", "1."), value by
  // std::from_chars: independent of the locale.
  double number() {
    const std::size_t start = pos_;
    auto digits = [&] {
      const std::size_t from = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      return pos_ - from;
    };
    if (text_[pos_] == '-') ++pos_;
    const std::size_t intStart = pos_;
    const std::size_t intDigits = digits();
    bool ok = intDigits > 0 && !(intDigits > 1 && text_[intStart] == '0');
    if (ok && pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      ok = digits() > 0;
    }
    if (ok && pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      ok = digits() > 0;
    }
    const std::string_view s = text_.substr(start, pos_ - start);
    double v = 0;
    if (ok) {
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      ok = ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
    }
    if (!ok) fail("malformed number '" + std::string(s) + "' (expected e.g. 12, -0.5 or 1.5e-3)");
    return v;
  }

  static void appendUtf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  bool hex4(std::uint32_t& out) {
    if (pos_ + 4 > text_.size()) return false;
    const auto [end, ec] = std::from_chars(text_.data() + pos_, text_.data() + pos_ + 4, out, 16);
    if (ec != std::errc() || end != text_.data() + pos_ + 4) return false;
    pos_ += 4;
    return true;
  }

  std::string string() {
    std::string out;
    ++pos_;  // '"'
    while (true) {
      if (pos_ >= text_.size()) {
        fail("unterminated string (expected a closing '\"')");
        return out;
      }
      const char c = text_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) {
        --pos_;
        fail("a control character inside a string (expected it escaped, e.g. \\n)");
        return out;
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= text_.size()) continue;  // reported as unterminated above
      const char e = text_[pos_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = 0;
          if (!hex4(cp)) {
            fail("expected four hex digits after \\u");
            return out;
          }
          if (cp >= 0xD800 && cp < 0xDC00) {  // a high surrogate: its low half must follow
            std::uint32_t low = 0;
            if (!literal("\\u") || !hex4(low) || low < 0xDC00 || low >= 0xE000) {
              fail("a lone UTF-16 surrogate in \\u escapes (expected a \\uD8xx\\uDCxx pair)");
              return out;
            }
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          } else if (cp >= 0xDC00 && cp < 0xE000) {
            fail("a lone UTF-16 surrogate in \\u escapes (expected a \\uD8xx\\uDCxx pair)");
            return out;
          }
          appendUtf8(out, cp);
          break;
        }
        default:
          --pos_;
          fail("unknown escape '\\" + std::string(1, e) +
               "' (expected one of \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
          return out;
      }
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_{0};
  int line_{1};
  std::string error_;
};

std::variant<Value, std::string> parse(std::string_view text, const std::string& source) {
  return Parser(text, source).run();
}

nlohmann::ordered_json toJson(const Value& v) {
  switch (v.type()) {
    case Value::Type::Null:
      return nullptr;
    case Value::Type::Bool:
      return v.asBool();
    case Value::Type::Number: {
      const double x = v.asNumber();
      if (!std::isfinite(x)) return nullptr;
      // Integers without a fraction, as they were read (exact below 2^53).
      if (x == std::floor(x) && std::fabs(x) < 9007199254740992.0) return static_cast<std::int64_t>(x);
      return x;
    }
    case Value::Type::String:
      return v.asString();
    case Value::Type::Array: {
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (const Value& item : v.items()) a.push_back(toJson(item));
      return a;
    }
    case Value::Type::Object: {
      nlohmann::ordered_json o = nlohmann::ordered_json::object();
      for (const auto& [key, item] : v.members()) o[key] = toJson(item);
      return o;
    }
  }
  return nullptr;
}

}  // namespace explorb::report::json
