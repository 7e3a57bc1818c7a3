# Writes ExplorbMsgSchemas.cpp: the text of every explorb_msgs .msg file, for the MCAP schemas.
# -DMSG_DIR=... -DOUT=...
file(GLOB msgs "${MSG_DIR}/*.msg")
list(SORT msgs)
set(body "")
foreach(m ${msgs})
  get_filename_component(name ${m} NAME_WE)
  file(READ ${m} text)
  string(APPEND body "      {\"explorb_msgs/msg/${name}\", R\"msg(${text})msg\"},\n")
endforeach()
file(WRITE ${OUT}.tmp "// Generated from ${MSG_DIR} by GenerateSchemas.cmake. Do not edit.\n#include <map>\n#include <string>\n\nnamespace explorb::gs {\nconst std::map<std::string, std::string>& explorbMsgDefinitions() {\n  static const std::map<std::string, std::string> defs = {\n${body}  };\n  return defs;\n}\n}  // namespace explorb::gs\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
