#pragma once
// The command line as every program of the project reads it, on CLI11 (issue 21): a program declares
// its options here, and CLI11, which only this file's .cpp includes, matches the arguments to them.
// The conventions they share:
//  - no generated help: a program's -h/--help is its own flag, and the program prints its own usage;
//  - every mistake is worded by the program (its readers, `missing`, its handler of other arguments),
//    and each option is read where it stands, so the first mistake on the command line is the one
//    reported; the program exits 2 for it;
//  - an option's values are the arguments after it, whatever they look like ("--out --x": the file
//    "--x"); `--name=value` is `--name value`; a repeated option is read again (the last one wins).
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace explorb::formats::cli {

using Values = std::vector<std::string>;
// Reads an option's values into the program's options: "" when they are good, else the usage error.
using Reader = std::function<std::string(const Values&)>;
// An argument that no option names (a positional one, or an unknown option): "" when the program takes
// it, else the usage error.
using Other = std::function<std::string(const std::string&)>;

class Parser {
 public:
  Parser();
  ~Parser();
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;

  // `names` ("--out"; a flag may have a short one too: "-h,--help") followed by `count` values for
  // `read`; `missing` is the usage error when the command line ends before them. A count of 0 is a
  // flag (`read` gets no values). Short flags are not grouped: "-hx" is an unknown argument.
  void option(const std::string& names, int count, std::string missing, Reader read);
  // Any single value, also an empty one.
  void text(const std::string& names, std::string& target, std::string missing);
  void flag(const std::string& names, bool& target);
  // A flag that ends the reading where it stands: what follows it is not looked at (--help).
  void stopFlag(const std::string& names, bool& target);

  // Reads `args` (without the program's name); `other` gets the arguments no option names, in order.
  // A flag given a value (--flag=x) is such an argument. Returns the first mistake, or "".
  [[nodiscard]] std::string parse(const Values& args, const Other& other);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Value checks, each the whole string or nothing.
constexpr double kMax = std::numeric_limits<double>::max();
// A number as strtod reads it, within lo..hi (never NaN; an infinite hi lets infinity in).
std::optional<double> number(const std::string& s, double lo = -kMax, double hi = kMax);
// The same with a whole value ("1e3" is 1000).
std::optional<double> wholeNumber(const std::string& s, double lo, double hi);
// An integer as strtoll reads it in base 10 (a sign and leading blanks allowed), within lo..hi.
std::optional<long long> integer(const std::string& s, long long lo, long long hi);
// Decimal digits only, within lo..hi.
std::optional<std::uint64_t> unsignedInteger(const std::string& s, std::uint64_t lo, std::uint64_t hi);
// The index of `s` among `choices`.
std::optional<std::size_t> oneOf(const std::string& s, std::initializer_list<std::string_view> choices);

}  // namespace explorb::formats::cli
