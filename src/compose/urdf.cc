#include "compose/urdf.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "model/model.h"
#include "sys/errors.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

const std::set<std::string> kJointTypes = {"revolute", "continuous", "prismatic",
                                           "fixed",    "floating",   "planar"};
const std::set<std::string> kMeshTypes = {".stl", ".obj", ".msh"};  // what MuJoCo 2.2.2 reads

std::string NameOf(const XMLElement* e) {
  const char* n = e->Attribute("name");
  return n ? n : "";
}

// The URDF's links and joints, in file order.
struct Urdf {
  fs::path file;
  XMLElement* robot = nullptr;
  std::vector<XMLElement*> links, joints;
  std::map<std::string, XMLElement*> link;  // by name

  [[noreturn]] void Fail(const XMLElement* e, const std::string& what) const {
    throw InputError(
        fmt::format("[robot] urdf {}: line {}: {}", file.string(), e->GetLineNum(), what));
  }
  // The link named by joint j's <parent> or <child> (`tag`), checked.
  XMLElement* LinkOf(const XMLElement* j, const char* tag) const {
    const XMLElement* e = j->FirstChildElement(tag);
    const char* name = e ? e->Attribute("link") : nullptr;
    if (!name) Fail(j, fmt::format("joint '{}' has no <{} link=\"...\">", NameOf(j), tag));
    auto it = link.find(name);
    if (it == link.end()) {
      std::string names;
      for (const XMLElement* l : links) names += (names.empty() ? "" : ", ") + NameOf(l);
      Fail(e, fmt::format("joint '{}': its {} link '{}' does not exist (the links: {})", NameOf(j),
                          tag, name, names));
    }
    return it->second;
  }
};

void LoadUrdf(const fs::path& file, XMLDocument* doc) {
  if (!fs::is_regular_file(file)) {
    throw InputError("[robot] urdf " + file.string() + ": file not found");
  }
  if (doc->LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(
        fmt::format("[robot] urdf {}: malformed XML: {}", file.string(), doc->ErrorStr()));
  }
}

// The links and joints, each checked: named, links once, joints of a URDF type between links that
// exist, each link the child of one joint at most.
Urdf Index(const fs::path& file, XMLDocument* doc) {
  Urdf u;
  u.file = file;
  u.robot = doc->RootElement();
  if (!u.robot || std::string(u.robot->Name()) != "robot") {
    const std::string root = u.robot ? u.robot->Name() : "";
    throw InputError(fmt::format(
        "[robot] urdf {}: not a URDF: no <robot> element (the root is <{}>){}", file.string(), root,
        root == "mujoco" ? "; an MJCF file goes in [robot] mjcf" : ""));
  }
  for (XMLElement* e = u.robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "link") {
      if (NameOf(e).empty()) u.Fail(e, "a <link> without a name");
      if (u.link.count(NameOf(e))) u.Fail(e, "a second link named '" + NameOf(e) + "'");
      u.link[NameOf(e)] = e;
      u.links.push_back(e);
    } else if (tag == "joint") {
      u.joints.push_back(e);
    }
  }
  std::map<const XMLElement*, XMLElement*> parent_joint;  // by child link
  for (XMLElement* j : u.joints) {
    if (NameOf(j).empty()) u.Fail(j, "a <joint> without a name");
    const char* type = j->Attribute("type");
    if (!type || !kJointTypes.count(type)) {
      u.Fail(j, fmt::format("joint '{}': type '{}' is not a URDF joint type (revolute, "
                            "continuous, prismatic, fixed, floating, planar)",
                            NameOf(j), type ? type : ""));
    }
    u.LinkOf(j, "parent");
    const XMLElement* child = u.LinkOf(j, "child");
    if (parent_joint.count(child)) {
      u.Fail(j, fmt::format("link '{}' is the child of joints '{}' and '{}'", NameOf(child),
                            NameOf(parent_joint[child]), NameOf(j)));
    }
    parent_joint[child] = j;
  }
  for (const XMLElement* joint : u.joints) {  // every link's ancestors end at a root
    const XMLElement* child = u.LinkOf(joint, "child");
    const XMLElement* link = child;
    for (size_t up = 0; parent_joint.count(link); ++up) {
      if (up > u.links.size()) {
        u.Fail(joint, fmt::format("joint '{}' closes a loop of joints through link '{}': a URDF "
                                  "is a tree",
                                  NameOf(joint), NameOf(child)));
      }
      link = u.LinkOf(parent_joint.at(link), "parent");
    }
  }
  return u;
}

double MassOf(const XMLElement* link) {
  const XMLElement* inertial = link->FirstChildElement("inertial");
  const XMLElement* mass = inertial ? inertial->FirstChildElement("mass") : nullptr;
  return mass ? mass->DoubleAttribute("value", 0) : 0;
}

// A moving link (the child of a joint that is not fixed) has mass, or a link fixed to it has
// (MuJoCo 2.2.2 accepts a massless moving body whose static children carry mass; not
// grandchildren).
void CheckMasses(const Urdf& u) {
  for (const XMLElement* j : u.joints) {
    const std::string type = j->Attribute("type");
    const XMLElement* child = u.LinkOf(j, "child");
    if (type == "fixed" || MassOf(child) > 0) continue;
    const bool carried = std::any_of(u.joints.begin(), u.joints.end(), [&](const XMLElement* f) {
      return std::string(f->Attribute("type")) == "fixed" && u.LinkOf(f, "parent") == child &&
             MassOf(u.LinkOf(f, "child")) > 0;
    });
    if (carried) continue;
    u.Fail(child,
           fmt::format("link '{}' (moved by {} joint '{}') has {}: a URDF link's mass is its "
                       "<inertial>'s, and MuJoCo 2.2.2 refuses a moving body without mass and "
                       "inertia; give the link an <inertial> with <mass> and <inertia>",
                       NameOf(child), type, NameOf(j),
                       child->FirstChildElement("inertial") ? "zero mass" : "no <inertial>"));
  }
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A mesh filename as a path: package://NAME/PATH from `packages`, file://PATH, a relative path
// from `mesh_dir`. `where` names the element for the messages.
fs::path MeshPath(const Urdf& u, const XMLElement* mesh, const std::string& where,
                  const fs::path& mesh_dir, const std::map<std::string, fs::path>& packages) {
  const std::string name = mesh->Attribute("filename");
  const std::string package = "package://", file = "file://";
  if (name.rfind(package, 0) == 0) {
    const std::string rest = name.substr(package.size());
    const std::string pkg = rest.substr(0, rest.find('/'));
    auto it = packages.find(pkg);
    if (it == packages.end()) {
      u.Fail(mesh, fmt::format("{}: package '{}' is not mapped; map it to its directory in the "
                               "scenario: [robot] packages = {{ {} = \"/path/to/{}\" }}",
                               where, pkg, pkg, pkg));
    }
    return (it->second / (rest.size() > pkg.size() ? rest.substr(pkg.size() + 1) : ""))
        .lexically_normal();
  }
  if (name.rfind(file, 0) == 0) return (mesh_dir / name.substr(file.size())).lexically_normal();
  if (name.find("://") != std::string::npos) {
    u.Fail(mesh, where + ": only package:// and file:// URIs (or plain paths) are read");
  }
  return (mesh_dir / name).lexically_normal();
}

// Every <mesh filename> of a <visual> or <collision> made an absolute path to a file MuJoCo 2.2.2
// reads.
void ResolveMeshes(const Urdf& u, const fs::path& mesh_dir,
                   const std::map<std::string, fs::path>& packages) {
  for (XMLElement* link : u.links) {
    for (XMLElement* part = link->FirstChildElement(); part; part = part->NextSiblingElement()) {
      const std::string tag = part->Name();
      XMLElement* geometry = part->FirstChildElement("geometry");
      XMLElement* mesh = geometry ? geometry->FirstChildElement("mesh") : nullptr;
      if ((tag != "visual" && tag != "collision") || !mesh) continue;
      const char* filename = mesh->Attribute("filename");
      const std::string where = fmt::format(
          "link '{}' <{}{}> <mesh filename=\"{}\">", NameOf(link), tag,
          NameOf(part).empty() ? "" : " name=\"" + NameOf(part) + "\"", filename ? filename : "");
      if (!filename || !*filename) u.Fail(mesh, where + ": no filename");
      const fs::path path = MeshPath(u, mesh, where, mesh_dir, packages);
      if (!fs::is_regular_file(path)) u.Fail(mesh, where + ": file not found: " + path.string());
      if (!kMeshTypes.count(Lower(path.extension().string()))) {
        u.Fail(mesh, where + ": MuJoCo 2.2.2 reads STL, OBJ and MSH meshes only; convert " +
                         path.string() + " (e.g. to STL) and name the converted file");
      }
      mesh->SetAttribute("filename", path.c_str());
    }
  }
}

// MuJoCo's URDF options in <robot><mujoco><compiler> (the file's own kept but for these); returns
// the directory relative mesh paths are read from: the file's meshdir (relative to the URDF's
// directory), removed, as ResolveMeshes makes every mesh path absolute, or the URDF's directory.
fs::path SetCompilerOptions(const Urdf& u, bool balance_inertia) {
  XMLElement* mujoco = u.robot->FirstChildElement("mujoco");
  if (!mujoco) mujoco = u.robot->InsertNewChildElement("mujoco");
  XMLElement* compiler = mujoco->FirstChildElement("compiler");
  if (!compiler) compiler = mujoco->InsertNewChildElement("compiler");
  fs::path mesh_dir = u.file.parent_path();
  if (const char* dir = compiler->Attribute("meshdir")) mesh_dir /= dir;
  compiler->DeleteAttribute("meshdir");
  compiler->SetAttribute("fusestatic", "false");
  compiler->SetAttribute("strippath", "false");
  compiler->SetAttribute("inertiafromgeom", "false");
  if (!compiler->Attribute("discardvisual")) compiler->SetAttribute("discardvisual", "false");
  if (balance_inertia) compiler->SetAttribute("balanceinertia", "true");
  return mesh_dir;
}

std::string Print(const XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// The line in the file as written of the element printed at `line` of the patched text: the two
// trees walked together (the patch only appends elements, which have no counterpart).
int LineAsWritten(const std::string& patched, const XMLDocument& original, int line) {
  XMLDocument doc;
  if (doc.Parse(patched.c_str()) != tinyxml2::XML_SUCCESS) return line;
  std::function<int(const XMLElement*, const XMLElement*)> walk = [&](const XMLElement* p,
                                                                      const XMLElement* o) {
    if (p->GetLineNum() == line) return o->GetLineNum();
    for (const XMLElement *pc = p->FirstChildElement(), *oc = o->FirstChildElement(); pc && oc;
         pc = pc->NextSiblingElement(), oc = oc->NextSiblingElement()) {
      if (int found = walk(pc, oc)) return found;
    }
    return 0;
  };
  const int found = walk(doc.RootElement(), original.RootElement());
  return found ? found : line;
}

// The patched URDF compiled by MuJoCo 2.2.2; its message, lines as in the file, when it does not.
ModelPtr CompileUrdf(const std::string& patched, const XMLDocument& original,
                     const fs::path& file) {
  try {
    return LoadModelFromString(patched);
  } catch (const InputError& e) {
    std::string what = e.what();
    const std::string prefix = "inline model: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    std::smatch m;
    if (std::regex_search(what, m, std::regex("line ([0-9]+)"))) {
      const int line = LineAsWritten(patched, original, std::stoi(m[1]));
      what = std::string(m.prefix()) + "line " + std::to_string(line) + std::string(m.suffix());
    }
    const std::string hint = what.find("balanceinertia") != std::string::npos
                                 ? "\nhint: [robot] balanceinertia = true makes MuJoCo do so"
                                 : "";
    throw InputError("[robot] urdf " + file.string() + ": " + what + hint);
  }
}

// mj_saveLastXML's text of the model MuJoCo compiled last (`m`), through a temporary file.
std::string SaveLastXml(const mjModel* m) {
  static std::atomic<long> count{0};
  const fs::path dir = fs::temp_directory_path() / "basereact-robot";
  fs::create_directories(dir);
  const fs::path file =
      dir / fmt::format("urdf-{}-{}.xml", std::hash<std::thread::id>{}(std::this_thread::get_id()),
                        count++);
  char error[1024] = "";
  int saved = 0;
  MujocoGuarded("mj_saveLastXML",
                [&] { saved = mj_saveLastXML(file.c_str(), m, error, sizeof(error)); });
  if (!saved) throw RunError(std::string("[robot] urdf: mj_saveLastXML: ") + error);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(file);
  return text.str();
}

std::string Numbers(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += fmt::format("{}{}", i ? " " : "", v[i]);
  return s;
}

void ForEach(XMLElement* e, const std::function<void(XMLElement*)>& f) {
  f(e);
  for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) ForEach(c, f);
}

// The saved model's body frames, inertias and joints set to m's exact values (round trip), and
// its geoms massless.
void SetExactValues(const mjModel* m, XMLElement* root) {
  ForEach(root, [&](XMLElement* e) {
    const std::string tag = e->Name();
    if (tag == "geom") e->SetAttribute("mass", "0");
    const int b = tag == "body" ? mj_name2id(m, mjOBJ_BODY, NameOf(e).c_str()) : -1;
    if (b > 0) {
      e->SetAttribute("pos", Numbers(m->body_pos + 3 * b, 3).c_str());
      e->SetAttribute("quat", Numbers(m->body_quat + 4 * b, 4).c_str());
      if (XMLElement* inertial = e->FirstChildElement("inertial")) {
        inertial->DeleteAttribute("fullinertia");
        inertial->SetAttribute("pos", Numbers(m->body_ipos + 3 * b, 3).c_str());
        inertial->SetAttribute("quat", Numbers(m->body_iquat + 4 * b, 4).c_str());
        inertial->SetAttribute("mass", Numbers(m->body_mass + b, 1).c_str());
        inertial->SetAttribute("diaginertia", Numbers(m->body_inertia + 3 * b, 3).c_str());
      }
    }
    const int j = tag == "joint" ? mj_name2id(m, mjOBJ_JOINT, NameOf(e).c_str()) : -1;
    if (j >= 0 && (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE)) {
      const int dof = m->jnt_dofadr[j];
      e->SetAttribute("pos", Numbers(m->jnt_pos + 3 * j, 3).c_str());
      e->SetAttribute("axis", Numbers(m->jnt_axis + 3 * j, 3).c_str());
      if (m->jnt_limited[j]) e->SetAttribute("range", Numbers(m->jnt_range + 2 * j, 2).c_str());
      e->SetAttribute("damping", Numbers(m->dof_damping + dof, 1).c_str());
      e->SetAttribute("frictionloss", Numbers(m->dof_frictionloss + dof, 1).c_str());
    }
  });
}

// The MJCF compiles to the URDF's model (mj_saveLastXML saves the model parsed last, process-wide:
// another thread's load in between would have saved another model).
void CheckSameModel(const mjModel* urdf, const std::string& mjcf, const fs::path& file) {
  ModelPtr m = LoadModelFromString(mjcf);
  bool same = m->nbody == urdf->nbody && m->njnt == urdf->njnt && m->nq == urdf->nq;
  for (int b = 0; same && b < m->nbody; ++b) {
    same = std::abs(m->body_mass[b] - urdf->body_mass[b]) <= 1e-12 * (1 + urdf->body_mass[b]);
  }
  if (!same) {
    throw RunError("[robot] urdf " + file.string() +
                   ": the MJCF saved by MuJoCo is not the URDF's model (was another model loaded "
                   "meanwhile?)");
  }
}

}  // namespace

std::string UrdfToMjcf(const fs::path& urdf, const std::map<std::string, fs::path>& packages,
                       bool balance_inertia) {
  XMLDocument original, doc;
  LoadUrdf(urdf, &original);
  LoadUrdf(urdf, &doc);
  const Urdf u = Index(urdf, &doc);
  CheckMasses(u);
  const fs::path mesh_dir = SetCompilerOptions(u, balance_inertia);
  ResolveMeshes(u, mesh_dir, packages);
  const std::string patched = Print(doc);
  ModelPtr m = CompileUrdf(patched, original, urdf);
  const std::string saved = SaveLastXml(m.get());
  XMLDocument mjcf;
  if (mjcf.Parse(saved.c_str()) != tinyxml2::XML_SUCCESS || !mjcf.RootElement()) {
    throw RunError("[robot] urdf " + urdf.string() + ": the MJCF MuJoCo saved does not parse");
  }
  SetExactValues(m.get(), mjcf.RootElement());
  const std::string out = Print(mjcf);
  CheckSameModel(m.get(), out, urdf);
  return out;
}

}  // namespace basereact
