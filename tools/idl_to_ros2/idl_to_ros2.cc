// Our DDS types as a ROS 2 interface package, and the check that the two agree.
//
//   idl_to_ros2 msg IDL OUT_DIR        writes one .msg per struct of IDL (Name_ -> Name.msg)
//   idl_to_ros2 check IDL ROSIDL_DIR   compares every struct of IDL with the one rosidl made
//                                      from our .msg files (`rosidl translate --to idl`,
//                                      ROSIDL_DIR/msg/Name.idl): the same members, types and
//                                      order, so the DDS types a ROS 2 graph builds are ours
//
// The IDL is the subset src/comms/idl/interceptor_msgs.idl uses: nested modules, @final keyless
// structs, members of the basic types, strings, fixed arrays, unbounded sequences and structs
// of the same module, `//` comments. Exit 0 when all is well, 1 with the differences otherwise,
// 2 on bad use. tests/ros2/ros2_msgs_test.sh runs both.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Member {
  std::string type;  // as in the IDL: double, string, Vector3_, ...
  std::string name;
  std::optional<int> array;  // fixed length
  bool sequence = false;
  std::string comment;
};

struct Struct {
  std::string name;
  std::vector<std::string> doc;  // the comment lines right above it
  std::vector<Member> members;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// One declaration: "double x", "sequence<Detection_> items", "double r_wb[9]",
// "interceptor_msgs::msg::Vector3 p_w" (rosidl's spelling of a type of the package).
Member ParseMember(std::string decl) {
  Member m;
  decl = Trim(decl);
  if (decl.rfind("sequence<", 0) == 0) {
    const auto close = decl.find('>');
    m.sequence = true;
    m.type = Trim(decl.substr(9, close - 9));
    decl = Trim(decl.substr(close + 1));
  } else {
    const auto space = decl.find_last_of(" \t");
    m.type = Trim(decl.substr(0, space));
    decl = Trim(decl.substr(space + 1));
  }
  if (const auto bracket = decl.find('['); bracket != std::string::npos) {
    m.array = std::stoi(decl.substr(bracket + 1));
    decl = decl.substr(0, bracket);
  }
  m.name = decl;
  if (const auto colons = m.type.rfind("::"); colons != std::string::npos) m.type = m.type.substr(colons + 2);
  return m;
}

// The line without its string literals (an annotation's text may hold anything).
std::string WithoutStrings(const std::string& line) {
  std::string out;
  bool in_string = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\\' && in_string) {
      ++i;
      continue;
    }
    if (line[i] == '"') {
      in_string = !in_string;
      continue;
    }
    if (!in_string) out += line[i];
  }
  return out;
}

// Every struct in the text, with its members and the comments around them. Annotations with
// arguments (rosidl's @verbatim comments) are skipped, typedefs of fixed arrays resolved.
std::vector<Struct> ParseIdl(const std::string& text) {
  std::vector<Struct> out;
  std::vector<std::string> doc;
  std::optional<Struct> open;
  std::map<std::string, Member> typedefs;
  int annotation_depth = 0;  // open parentheses of an annotation running over lines
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const std::string bare = WithoutStrings(line);
    const bool opens = Trim(bare).rfind("@", 0) == 0 && bare.find('(') != std::string::npos;
    if (annotation_depth > 0 || opens) {  // the whole line is the annotation's (rosidl puts nothing else there)
      for (char c : bare) annotation_depth += c == '(' ? 1 : c == ')' ? -1 : 0;
      continue;
    }
    std::string code = line, comment;
    if (const auto c = line.find("//"); c != std::string::npos) {
      code = line.substr(0, c);
      comment = Trim(line.substr(c + 2));
    }
    code = Trim(code);
    if (code.rfind("typedef ", 0) == 0) {
      const Member t = ParseMember(code.substr(8, code.find(';') - 8));
      typedefs[t.name] = t;
      continue;
    }
    if (!open) {
      if (code.empty() && !comment.empty()) {
        doc.push_back(comment);
        continue;
      }
      const auto s = code.find("struct ");
      if (s == std::string::npos) {
        if (!code.empty() || comment.empty()) doc.clear();
        continue;
      }
      Struct st;
      const auto brace = code.find('{', s);
      st.name = Trim(code.substr(s + 7, brace - s - 7));
      st.doc = doc;
      doc.clear();
      open = st;
      code = brace == std::string::npos ? "" : code.substr(brace + 1);
    }
    const auto end = code.find('}');
    std::string body = end == std::string::npos ? code : code.substr(0, end);
    std::vector<Member> on_line;
    std::istringstream decls(body);
    for (std::string d; std::getline(decls, d, ';');) {
      if (Trim(d).empty() || Trim(d)[0] == '@') continue;
      Member m = ParseMember(d);
      if (const auto t = typedefs.find(m.type); t != typedefs.end()) m.type = t->second.type, m.array = t->second.array;
      on_line.push_back(m);
    }
    if (!on_line.empty()) on_line.back().comment = comment;
    for (Member& m : on_line) open->members.push_back(std::move(m));
    if (end != std::string::npos) {
      out.push_back(*open);
      open.reset();
    }
  }
  return out;
}

std::string RosName(const std::string& idl_name) {
  return !idl_name.empty() && idl_name.back() == '_' ? idl_name.substr(0, idl_name.size() - 1) : idl_name;
}

// A .msg field type from our IDL's.
std::string MsgType(const Member& m) {
  static const std::map<std::string, std::string> kBasic = {
      {"double", "float64"}, {"float", "float32"}, {"boolean", "bool"},  {"uint8", "uint8"},
      {"int32", "int32"},    {"uint64", "uint64"}, {"string", "string"}, {"int64", "int64"}};
  const auto it = kBasic.find(m.type);
  std::ostringstream t;  // (not string +=: GCC 12's -Wrestrict misfires on it)
  t << (it != kBasic.end() ? it->second : RosName(m.type));
  if (m.sequence) t << "[]";
  if (m.array) t << "[" << *m.array << "]";
  return t.str();
}

int WriteMsgs(const std::string& idl, const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (const Struct& s : ParseIdl(Read(idl))) {
    std::ofstream out(dir + "/" + RosName(s.name) + ".msg");
    out << "# interceptor_msgs/" << RosName(s.name) << ": generated from src/comms/idl/interceptor_msgs.idl by\n"
        << "# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type\n"
        << "# interceptor_msgs::msg::dds_::" << s.name << ".\n";
    for (const std::string& d : s.doc) out << "# " << d << "\n";
    for (const Member& m : s.members) {
      out << MsgType(m) << " " << m.name;
      if (!m.comment.empty()) out << "  # " << m.comment;
      out << "\n";
    }
  }
  return 0;
}

// rosidl's IDL spells the basic types as ours does (double, boolean, string, uint8, ...) and a
// struct of the package by its .msg name; ours ends each in `_` (the DDS naming).
bool SameType(const Member& ours, const Member& theirs) {
  if (ours.sequence != theirs.sequence || ours.array != theirs.array) return false;
  return ours.type == theirs.type || RosName(ours.type) == theirs.type;
}

int Check(const std::string& idl, const std::string& rosidl_dir) {
  int differences = 0;
  const auto say = [&](const std::string& what) {
    std::cerr << what << "\n";
    ++differences;
  };
  for (const Struct& s : ParseIdl(Read(idl))) {
    const std::string path = rosidl_dir + "/msg/" + RosName(s.name) + ".idl";
    if (!std::filesystem::exists(path)) {
      say(s.name + ": rosidl made no " + path + " (no .msg for it?)");
      continue;
    }
    std::vector<Struct> theirs = ParseIdl(Read(path));
    const Struct* t = nullptr;
    for (const Struct& x : theirs)
      if (x.name == RosName(s.name)) t = &x;
    if (!t) {
      say(path + ": no struct " + RosName(s.name));
      continue;
    }
    if (t->members.size() != s.members.size())
      say(s.name + ": " + std::to_string(s.members.size()) + " members here, " + std::to_string(t->members.size()) +
          " in rosidl's");
    for (std::size_t i = 0; i < std::min(t->members.size(), s.members.size()); ++i) {
      const Member &a = s.members[i], &b = t->members[i];
      if (a.name != b.name || !SameType(a, b))
        say(s.name + " member " + std::to_string(i) + ": " + a.type + " " + a.name + " here, " + b.type + " " + b.name +
            " in rosidl's");
    }
  }
  for (const auto& e : std::filesystem::directory_iterator(rosidl_dir + "/msg")) {
    bool known = false;
    for (const Struct& s : ParseIdl(Read(idl))) known |= RosName(s.name) + ".idl" == e.path().filename().string();
    if (!known) say(e.path().string() + ": a .msg with no struct in " + idl);
  }
  if (differences == 0) std::cout << "interceptor_msgs: every struct agrees with rosidl's translation of its .msg\n";
  return differences == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 3 && a[0] == "msg") return WriteMsgs(a[1], a[2]);
    if (a.size() == 3 && a[0] == "check") return Check(a[1], a[2]);
  } catch (const std::exception& e) {
    std::cerr << "idl_to_ros2: " << e.what() << "\n";
    return 2;
  }
  std::cerr << "usage: idl_to_ros2 msg IDL OUT_DIR | idl_to_ros2 check IDL ROSIDL_DIR\n";
  return 2;
}
