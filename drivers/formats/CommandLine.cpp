#include "drivers/formats/CommandLine.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace explorb::formats::cli {
namespace {

// Out of CLI11's parse, past its own handling (none of them is a CLI::Error).
struct Rejected : std::runtime_error {  // a reader's usage error
  using std::runtime_error::runtime_error;
};
struct FlagValue : std::runtime_error {  // "--flag=x", as typed
  using std::runtime_error::runtime_error;
};
struct Stopped : std::exception {};  // a stopFlag was read

}  // namespace

struct Parser::Impl {
  CLI::App app;
  std::map<std::string, std::string> missing;           // option name (as CLI11 names it) -> its usage error
  std::map<std::string, std::function<void()>> shorts;  // "-h" -> its flag's reading
};

Parser::Parser() : impl_(std::make_unique<Impl>()) {
  impl_->app.set_help_flag();  // the programs print their own usage
  impl_->app.allow_extras();   // the arguments no option names go to parse's `other`
}

Parser::~Parser() = default;

void Parser::option(const std::string& names, int count, std::string missing, Reader read) {
  auto run = [read = std::move(read)](const Values& v) {
    if (const std::string error = read(v); !error.empty()) throw Rejected(error);
  };
  // Short names ("-h") stay out of CLI11, which would read "-hx" as "-h -x": they reach parse as
  // typed, among the other arguments. Only a flag has one.
  std::string longNames;
  std::istringstream in(names);
  for (std::string name; std::getline(in, name, ',');) {
    if (name.rfind("--", 0) == 0) {
      longNames += (longNames.empty() ? "" : ",") + name;
    } else if (count == 0) {
      impl_->shorts[name] = [run] { run({}); };
    } else {
      throw std::invalid_argument("cli::Parser: a short name is for a flag only: " + names);
    }
  }
  if (longNames.empty()) return;
  const std::string first = longNames.substr(0, longNames.find(','));
  CLI::Option* o = impl_->app.add_option(longNames, [run, count, first](const CLI::results_t& r) {
    // A flag's result is "true", or the value of --flag=value: an argument no option names.
    if (count == 0 && (r.size() != 1 || r[0] != "true")) throw FlagValue(first + "=" + (r.empty() ? "" : r.back()));
    run(count == 0 ? Values{} : r);
    return true;
  });
  if (count == 0) {
    o->expected(0);
  } else {
    o->type_size(count)->expected(1);  // all `count` values taken as they come, like "--x"
  }
  o->trigger_on_parse();  // read where it stands: the first mistake is reported first
  impl_->missing[o->get_name()] = std::move(missing);
}

void Parser::text(const std::string& names, std::string& target, std::string missing) {
  option(names, 1, std::move(missing), [&target](const Values& v) {
    target = v[0];
    return std::string();
  });
}

void Parser::flag(const std::string& names, bool& target) {
  option(names, 0, "", [&target](const Values&) {
    target = true;
    return std::string();
  });
}

void Parser::stopFlag(const std::string& names, bool& target) {
  option(names, 0, "", [&target](const Values&) -> std::string {
    target = true;
    throw Stopped();
  });
}

std::string Parser::parse(const Values& args, const Other& other) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  std::string error, flagValue;
  try {
    impl_->app.parse(reversed);
  } catch (const Rejected& e) {
    error = e.what();
  } catch (const FlagValue& e) {
    flagValue = e.what();
  } catch (const Stopped&) {
  } catch (const CLI::ArgumentMismatch& e) {  // the line ended before an option's values: "NAME: ..."
    const std::string what = e.what();
    const auto m = impl_->missing.find(what.substr(0, what.find(':')));
    error = m != impl_->missing.end() ? m->second : what;
  } catch (const CLI::ParseError& e) {  // none expected with these options
    error = e.what();
  }
  // The other arguments came before the option that stopped the reading, if one did: theirs first.
  try {
    for (const std::string& a : impl_->app.remaining()) {
      if (const auto s = impl_->shorts.find(a); s != impl_->shorts.end()) {
        s->second();
      } else if (std::string e = other(a); !e.empty()) {
        return e;
      }
    }
  } catch (const Rejected& e) {
    return e.what();
  } catch (const Stopped&) {
    return "";
  }
  if (!flagValue.empty()) {
    const std::string e = other(flagValue);
    return e.empty() ? flagValue + ": the flag takes no value" : e;
  }
  return error;
}

std::optional<double> number(const std::string& s, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !(v >= lo && v <= hi)) return std::nullopt;
  return v;
}

std::optional<double> wholeNumber(const std::string& s, double lo, double hi) {
  const std::optional<double> v = number(s, lo, hi);
  if (!v || *v != std::floor(*v)) return std::nullopt;
  return v;
}

std::optional<long long> integer(const std::string& s, long long lo, long long hi) {
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> unsignedInteger(const std::string& s, std::uint64_t lo, std::uint64_t hi) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

std::optional<std::size_t> oneOf(const std::string& s, std::initializer_list<std::string_view> choices) {
  const auto it = std::find(choices.begin(), choices.end(), s);
  if (it == choices.end()) return std::nullopt;
  return static_cast<std::size_t>(it - choices.begin());
}

}  // namespace explorb::formats::cli
