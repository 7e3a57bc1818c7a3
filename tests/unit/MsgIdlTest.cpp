// The shipped ROS 2 .msg files of explorb_msgs and the IDL the system uses on the wire must agree
// field by field (rmw_cyclonedds matches types by name only, so a drift would corrupt silently).
// Parses both and compares, with the .msg -> IDL mapping of DDS_NOTES.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;  // (type, name)
const std::string kDir = std::string(EXPLORB_SOURCE_DIR) + "/drivers/dds";

std::string idlType(const std::string& msgType) {
  static const std::map<std::string, std::string> basic = {
      {"bool", "boolean"},  {"byte", "octet"},  {"char", "uint8"},    {"float32", "float"}, {"float64", "double"},
      {"int8", "int8"},     {"uint8", "uint8"}, {"int16", "int16"},   {"uint16", "uint16"}, {"int32", "int32"},
      {"uint32", "uint32"}, {"int64", "int64"}, {"uint64", "uint64"}, {"string", "string"}};
  std::string t = msgType;
  const bool seq = t.size() > 2 && t.substr(t.size() - 2) == "[]";
  if (seq) t = t.substr(0, t.size() - 2);
  std::string mapped;
  if (auto it = basic.find(t); it != basic.end()) {
    mapped = it->second;
  } else if (auto slash = t.find('/'); slash != std::string::npos) {
    mapped = t.substr(0, slash) + "::msg::dds_::" + t.substr(slash + 1) + "_";
  } else {
    mapped = t + "_";  // same package; the IDL may qualify it or not
  }
  return seq ? "sequence<" + mapped + ">" : mapped;
}

Fields parseMsg(const std::string& path) {
  std::ifstream in(path);
  Fields out;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    std::string type, name;
    if (!(ls >> type >> name) || name.find('=') != std::string::npos) continue;  // blank or constant
    out.emplace_back(idlType(type), name);
  }
  return out;
}

// The fields of `struct Name_ { ... };` in the IDL file, with namespaces of this package dropped.
Fields parseIdlStruct(const std::string& text, const std::string& name) {
  const std::regex head("struct\\s+" + name + "_\\s*\\{([^}]*)\\}");
  std::smatch m;
  Fields out;
  if (!std::regex_search(text, m, head)) return out;
  std::string body = std::regex_replace(m[1].str(), std::regex("//[^\n]*"), "");
  body = std::regex_replace(body, std::regex("explorb_msgs::msg::dds_::"), "");
  std::istringstream fields(body);
  std::string decl;
  while (std::getline(fields, decl, ';')) {
    std::istringstream ds(decl);
    std::string type, field;
    if (!(ds >> type)) continue;
    if (type.rfind("sequence<", 0) == 0) {
      while (type.find('>') == std::string::npos && ds >> field) type += field;
    }
    if (!(ds >> field)) continue;
    out.emplace_back(type, field);
  }
  return out;
}

TEST(MsgIdl, EveryExplorbMsgMatchesItsIdlStruct) {
  std::ifstream idl(kDir + "/idl/explorb_msgs.idl");
  std::stringstream buffer;
  buffer << idl.rdbuf();
  const std::string text = buffer.str();
  ASSERT_FALSE(text.empty());
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kDir + "/msg/explorb_msgs/msg")) {
    const std::string name = entry.path().stem().string();
    const Fields msg = parseMsg(entry.path().string());
    const Fields idlFields = parseIdlStruct(text, name);
    ASSERT_FALSE(idlFields.empty()) << "no IDL struct " << name << "_ for " << entry.path();
    EXPECT_EQ(msg, idlFields) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 12);
}

TEST(MsgIdl, ParserCatchesADifference) {
  const std::string idl = "struct Demo_ { uint32 a; double b; };";
  EXPECT_EQ(parseIdlStruct(idl, "Demo"), (Fields{{"uint32", "a"}, {"double", "b"}}));
  EXPECT_NE(parseIdlStruct(idl, "Demo"), (Fields{{"double", "b"}, {"uint32", "a"}})) << "order matters";
  EXPECT_EQ(idlType("geometry_msgs/Point[]"), "sequence<geometry_msgs::msg::dds_::Point_>");
}

}  // namespace
