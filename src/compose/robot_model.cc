#include "compose/robot_model.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "compose/urdf.h"
#include "model/arm.h"
#include "model/model.h"
#include "sys/errors.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

constexpr int kMaxIncludes = 1000;

// Calls f on `e` and every element below it (document order; f must not delete elements).
void ForEach(XMLElement* e, const std::function<void(XMLElement*)>& f) {
  f(e);
  for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) ForEach(c, f);
}

std::vector<XMLElement*> Collect(XMLElement* root, const std::set<std::string>& names) {
  std::vector<XMLElement*> out;
  ForEach(root, [&](XMLElement* e) {
    if (names.count(e->Name())) out.push_back(e);
  });
  return out;
}

std::string NameOf(const XMLElement* e) {
  const char* n = e->Attribute("name");
  return n ? n : "";
}

// The element <tag name=name> below `root`, or null.
XMLElement* Find(XMLElement* root, const std::string& tag, const std::string& name) {
  for (XMLElement* e : Collect(root, {tag})) {
    if (NameOf(e) == name) return e;
  }
  return nullptr;
}

void LoadXml(const fs::path& path, XMLDocument* doc) {
  if (doc->LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path.string() + ": " + doc->ErrorStr());
  }
  if (!doc->RootElement()) throw InputError(path.string() + ": no root element");
}

// Replaces every <include file> by the children of the included file's root (MuJoCo resolves
// include files from the main file's directory `dir`).
void InlineIncludes(XMLDocument* doc, const fs::path& dir) {
  for (int count = 0;; ++count) {
    std::vector<XMLElement*> includes = Collect(doc->RootElement(), {"include"});
    if (includes.empty()) return;
    if (count >= kMaxIncludes) throw InputError("too many <include>s");
    XMLElement* include = includes.front();
    const char* file = include->Attribute("file");
    if (!file || !*file) throw InputError("<include> without a file");
    XMLDocument part;
    LoadXml((dir / file).lexically_normal(), &part);
    XMLNode* parent = include->Parent();
    XMLNode* after = include;
    for (XMLNode* c = part.RootElement()->FirstChild(); c; c = c->NextSibling()) {
      after = parent->InsertAfterChild(after, c->DeepClone(doc));
    }
    parent->DeleteChild(include);
  }
}

// Every file attribute of an asset made absolute (meshes, skins and height fields from
// <compiler meshdir>, textures from texturedir, both relative to `dir`), the directories
// dropped. Throws InputError naming the path of a file that does not exist.
void MakeAssetPathsAbsolute(XMLElement* root, const fs::path& dir, const fs::path& mjcf) {
  fs::path mesh_dir = dir, texture_dir = dir;
  for (XMLElement* c : Collect(root, {"compiler"})) {
    if (const char* v = c->Attribute("meshdir")) mesh_dir = dir / v;
    if (const char* v = c->Attribute("texturedir")) texture_dir = dir / v;
    c->DeleteAttribute("meshdir");
    c->DeleteAttribute("texturedir");
  }
  for (XMLElement* e : Collect(root, {"mesh", "skin", "hfield", "texture"})) {
    if (e->Parent() && std::string(e->Parent()->Value()) == "default") continue;
    const fs::path& from = std::string(e->Name()) == "texture" ? texture_dir : mesh_dir;
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string key = a->Name(), value = a->Value();
      if (key.rfind("file", 0) != 0 || value.empty()) continue;
      const fs::path path =
          fs::path(value).is_absolute() ? fs::path(value) : (from / value).lexically_normal();
      if (!fs::is_regular_file(path)) {
        throw InputError(fmt::format("{}: {} '{}': file not found: {}", mjcf.string(), e->Name(),
                                     NameOf(e), path.string()));
      }
      e->SetAttribute(key.c_str(), path.c_str());  // keeps `a` valid
    }
  }
}

// The file compiled by MuJoCo 2.2.2 as written; its message (and a hint for what a newer
// MuJoCo knows) when it does not compile.
ModelPtr CompileAsWritten(const fs::path& mjcf) {
  try {
    return LoadModel(mjcf);
  } catch (const InputError& e) {
    const std::string what = e.what();
    std::string hint;
    for (const char* s : {"unrecognized attribute", "unrecognized element", "invalid keyword"}) {
      if (what.find(s) != std::string::npos) {
        hint = "\nhint: MuJoCo " + MujocoVersion() +
               " does not know this: the file was written for MuJoCo >= 2.3; change or remove "
               "the attribute, value or element named above (e.g. integrator=\"implicitfast\": "
               "RK4)";
        break;
      }
    }
    throw InputError("[robot] mjcf " + what + hint);
  }
}

// The base-tip chain: the bodies strictly below `base` down to `tip_body`, top down.
std::vector<XMLElement*> Chain(XMLElement* base, XMLElement* tip_body, const RobotSpec& spec) {
  std::vector<XMLElement*> chain;
  for (XMLElement* b = tip_body; b != base; b = b->Parent() ? b->Parent()->ToElement() : nullptr) {
    if (!b || std::string(b->Name()) != "body") {
      throw InputError(fmt::format("[robot] tip '{}' is not below base '{}'",
                                   spec.tip_site.empty() ? spec.tip_body : spec.tip_site,
                                   spec.base));
    }
    chain.push_back(b);
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

struct Located {
  XMLElement* world = nullptr;
  XMLElement* base = nullptr;
  XMLElement* tip_body = nullptr;
  XMLElement* tip_site = nullptr;  // null: tip_body + offset
  std::vector<XMLElement*> arm;    // the arm's joint elements, chain order
};

// The base, the tip and the arm's joints. Throws InputError for what is missing or off the chain.
Located Locate(XMLElement* root, const RobotSpec& spec) {
  Located l;
  const bool urdf = !spec.urdf.empty();
  const std::string model = urdf ? "the URDF" : "the model", body = urdf ? "link" : "body";
  l.world = root->FirstChildElement("worldbody");
  if (!l.world)
    throw InputError(fmt::format("[robot] {} has no {}", urdf ? "urdf" : "mjcf",
                                 urdf ? "link below the world" : "<worldbody>"));
  l.base = Find(l.world, "body", spec.base);
  if (!l.base) {
    throw InputError(fmt::format("[robot] base: {} has no {} named '{}'", model, body, spec.base));
  }
  if (!spec.tip_site.empty()) {
    l.tip_site = Find(l.world, "site", spec.tip_site);
    if (!l.tip_site) {
      throw InputError("[robot] tip: the model has no site named '" + spec.tip_site + "'");
    }
    l.tip_body = l.tip_site->Parent()->ToElement();
  } else {
    l.tip_body = Find(l.world, "body", spec.tip_body);
    if (!l.tip_body) {
      throw InputError(
          fmt::format("[robot] tip_body: {} has no {} named '{}'", model, body, spec.tip_body));
    }
  }
  std::vector<XMLElement*> chain_joints;
  for (XMLElement* b : Chain(l.base, l.tip_body, spec)) {
    for (XMLElement* j = b->FirstChildElement(); j; j = j->NextSiblingElement()) {
      const std::string tag = j->Name();
      if (tag == "joint" || tag == "freejoint") chain_joints.push_back(j);
    }
  }
  std::string chain_names;
  for (XMLElement* j : chain_joints) chain_names += (chain_names.empty() ? "" : ", ") + NameOf(j);
  for (const std::string& name : spec.joints) {
    if (!Find(l.world, "joint", name) && !Find(l.world, "freejoint", name)) {
      throw InputError("[robot] joints: " + model + " has no joint named '" + name + "'");
    }
    if (std::none_of(chain_joints.begin(), chain_joints.end(),
                     [&](XMLElement* j) { return NameOf(j) == name; })) {
      throw InputError(fmt::format(
          "[robot] joints: '{}' is not on the chain from base '{}' to the tip (its joints: {})",
          name, spec.base, chain_names));
    }
  }
  for (XMLElement* j : chain_joints) {
    const std::string name = NameOf(j);
    if (spec.joints.empty() ||
        std::find(spec.joints.begin(), spec.joints.end(), name) != spec.joints.end()) {
      l.arm.push_back(j);
    }
  }
  if (l.arm.empty()) throw InputError("[robot] no joint between base '" + spec.base + "' and tip");
  return l;
}

// The arm's joint types from the file as compiled: ball and free joints are refused.
void CheckJointTypes(const mjModel* m, const std::vector<XMLElement*>& arm) {
  for (XMLElement* j : arm) {
    const std::string name = NameOf(j);
    const int id = name.empty() ? -1 : mj_name2id(m, mjOBJ_JOINT, name.c_str());
    const int type = std::string(j->Name()) == "freejoint" ? mjJNT_FREE
                     : id >= 0                             ? m->jnt_type[id]
                                                           : mjJNT_HINGE;
    if (type == mjJNT_FREE || type == mjJNT_BALL) {
      throw InputError(fmt::format(
          "[robot] joints: '{}' is a {} joint; the arm has hinges and slides only (name the "
          "arm's joints in [robot] joints, or split a ball into three hinges)",
          name, type == mjJNT_FREE ? "free" : "ball"));
    }
  }
}

// The home keyframe's angles of the arm's joints (deg), from the file as compiled.
std::vector<double> HomeAngles(const mjModel* m, const RobotSpec& spec,
                               const std::vector<XMLElement*>& arm) {
  const int key = mj_name2id(m, mjOBJ_KEY, spec.home.c_str());
  if (key < 0)
    throw InputError("[robot] home: the model has no keyframe named '" + spec.home + "'");
  std::vector<double> deg;
  for (XMLElement* j : arm) {
    const int id = mj_name2id(m, mjOBJ_JOINT, NameOf(j).c_str());
    if (id < 0) throw InputError("[robot] home: the arm's joints must be named");
    deg.push_back(m->key_qpos[key * m->nq + m->jnt_qposadr[id]] * 180.0 / M_PI);
  }
  return deg;
}

// Renames references (attributes in `keys`, and objname of the sensors whose objtype is in
// `objtypes`) from old to new names.
void RenameReferences(XMLElement* root, const std::map<std::string, std::string>& names,
                      const std::set<std::string>& keys, const std::set<std::string>& objtypes) {
  ForEach(root, [&](XMLElement* e) {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string key = a->Name();
      const bool ref = keys.count(key) || (key == "objname" && e->Attribute("objtype") &&
                                           objtypes.count(e->Attribute("objtype")));
      auto it = names.find(a->Value());
      if (ref && it != names.end()) e->SetAttribute(key.c_str(), it->second.c_str());
    }
  });
}

// Deletes the elements of the sections `sections` that refer (attribute in `keys`) to a name in
// `gone`, or to a tendon so deleted; each listed in *removed.
void RemoveReferring(XMLElement* root, std::set<std::string> gone,
                     std::vector<std::string>* removed) {
  const std::set<std::string> keys = {"joint",  "joint1",  "joint2",  "actuator",
                                      "tendon", "tendon1", "tendon2", "objname"};
  for (const char* section : {"tendon", "equality", "sensor"}) {
    for (XMLElement* s : Collect(root, {section})) {
      if (s->Parent() != root) continue;
      std::vector<XMLElement*> doomed;
      for (XMLElement* e = s->FirstChildElement(); e; e = e->NextSiblingElement()) {
        bool refers = false;
        ForEach(e, [&](XMLElement* x) {
          for (const tinyxml2::XMLAttribute* a = x->FirstAttribute(); a; a = a->Next()) {
            refers = refers || (keys.count(a->Name()) && gone.count(a->Value()));
          }
        });
        if (refers) doomed.push_back(e);
      }
      for (XMLElement* e : doomed) {
        removed->push_back(fmt::format("{} {} '{}'", section, e->Name(), NameOf(e)));
        if (std::string(section) == "tendon") gone.insert(NameOf(e));
        s->DeleteChild(e);
      }
      if (!s->FirstChildElement()) root->DeleteChild(s);  // nothing left in the section
    }
  }
}

// Removes the file's actuators and keyframes; returns the actuators' names.
std::set<std::string> RemoveActuatorsAndKeys(XMLElement* root, std::vector<std::string>* removed) {
  std::set<std::string> names;
  for (const char* section : {"actuator", "keyframe"}) {
    for (XMLElement* s : Collect(root, {section})) {
      if (s->Parent() != root) continue;  // <default> holds actuator defaults, kept
      for (XMLElement* e = s->FirstChildElement(); e; e = e->NextSiblingElement()) {
        removed->push_back(fmt::format("{} {} '{}'", section, e->Name(), NameOf(e)));
        if (std::string(section) == "actuator" && !NameOf(e).empty()) names.insert(NameOf(e));
      }
      root->DeleteChild(s);
    }
  }
  return names;
}

// The inherited childclass of `e` (its own, else its nearest ancestor's), or empty.
std::string ChildClass(XMLElement* e) {
  for (XMLNode* n = e; n && n->ToElement(); n = n->Parent()) {
    if (const char* c = n->ToElement()->Attribute("childclass")) return c;
  }
  return "";
}

// A nested base moved into the worldbody at its world pose (qpos0 of the file as compiled).
void MoveBaseToWorld(const mjModel* m, const RobotSpec& spec, Located* l) {
  if (l->base->Parent() == l->world) return;
  DataPtr d = MakeData(m);
  MujocoGuarded("mj_kinematics", [&] { mj_kinematics(m, d.get()); });
  const int b = mj_name2id(m, mjOBJ_BODY, spec.base.c_str());
  const std::string childclass = ChildClass(l->base);
  if (!childclass.empty()) l->base->SetAttribute("childclass", childclass.c_str());
  for (const char* key : {"euler", "axisangle", "xyaxes", "zaxis"}) l->base->DeleteAttribute(key);
  const double* p = d->xpos + 3 * b;
  const double* q = d->xquat + 4 * b;
  l->base->SetAttribute("pos", fmt::format("{} {} {}", p[0], p[1], p[2]).c_str());
  l->base->SetAttribute("quat", fmt::format("{} {} {} {}", q[0], q[1], q[2], q[3]).c_str());
  l->world->InsertEndChild(l->base);  // moves it
}

// Removes the joints below the base that are not the arm's and the base's own; renames the
// arm's joints j1.., the base `base` and j1's body `link1`, with every reference to them.
void LockAndRename(XMLElement* root, Located* l, ComposedRobot* out, std::set<std::string>* gone) {
  std::set<const XMLElement*> arm(l->arm.begin(), l->arm.end());
  std::vector<XMLElement*> doomed;
  ForEach(l->base, [&](XMLElement* e) {
    const std::string tag = e->Name();
    if ((tag == "joint" || tag == "freejoint") && !arm.count(e)) doomed.push_back(e);
  });
  for (XMLElement* j : doomed) {
    if (j->Parent() != l->base) out->locked.push_back(NameOf(j));
    gone->insert(NameOf(j));
    j->Parent()->DeleteChild(j);
  }
  std::map<std::string, std::string> joints, bodies;
  for (size_t i = 0; i < l->arm.size(); ++i) {
    out->joints.push_back(NameOf(l->arm[i]));
    const std::string name = fmt::format("j{}", i + 1);
    if (!out->joints.back().empty()) joints[out->joints.back()] = name;
    l->arm[i]->SetAttribute("name", name.c_str());
  }
  XMLElement* link1 = l->arm.front()->Parent()->ToElement();
  for (auto [body, name] : {std::pair{l->base, "base"}, {link1, "link1"}}) {
    if (!NameOf(body).empty()) bodies[NameOf(body)] = name;
    body->SetAttribute("name", name);
  }
  RenameReferences(root, joints, {"joint", "joint1", "joint2", "jointinparent"}, {"joint"});
  RenameReferences(root, bodies, {"body", "body1", "body2", "target"}, {"body", "xbody"});
}

// Where the mount goes: j1's anchor in the base frame and in link1's (m), from the arm
// compiled without sensors and motors.
struct Anchors {
  Eigen::Vector3d in_base, in_link1;
};

Anchors JointOneAnchors(const std::string& xml) {
  ModelPtr m = LoadModelFromString(xml);
  DataPtr d = MakeData(m.get());
  MujocoGuarded("mj_kinematics", [&] { mj_kinematics(m.get(), d.get()); });
  const int j1 = mj_name2id(m.get(), mjOBJ_JOINT, "j1");
  const int base = mj_name2id(m.get(), mjOBJ_BODY, "base");
  Eigen::Matrix3d R;
  for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = d->xmat[9 * base + i];
  const Eigen::Vector3d anchor(d->xanchor + 3 * j1), origin(d->xpos + 3 * base);
  return {R.transpose() * (anchor - origin), Eigen::Vector3d(m->jnt_pos + 3 * j1)};
}

std::string Triple(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", v[0], v[1], v[2]); }

XMLElement* NewChild(XMLDocument* doc, XMLElement* parent, const char* tag,
                     std::initializer_list<std::pair<const char*, std::string>> attributes) {
  XMLElement* e = doc->NewElement(tag);
  for (const auto& [key, value] : attributes) e->SetAttribute(key, value.c_str());
  parent->InsertEndChild(e);
  return e;
}

// The free joint and the base's inertia: a uniform cube of spec.base_mass centred at j1.
void MakeFloating(XMLDocument* doc, const RobotSpec& spec, const Anchors& a, XMLElement* base) {
  for (XMLElement* i = base->FirstChildElement("inertial"); i;
       i = base->FirstChildElement("inertial")) {
    base->DeleteChild(i);
  }
  XMLElement* free = doc->NewElement("freejoint");
  free->SetAttribute("name", "base_free");
  base->InsertFirstChild(free);
  XMLElement* inertial = doc->NewElement("inertial");
  inertial->SetAttribute("pos", Triple(a.in_base).c_str());
  inertial->SetAttribute("mass", fmt::format("{}", spec.base_mass).c_str());
  const auto& I = spec.base_inertia;
  inertial->SetAttribute("diaginertia", fmt::format("{} {} {}", I[0], I[1], I[2]).c_str());
  base->InsertAfterChild(free, inertial);
}

// Sites mount and ee, their sensors, a motor per arm joint, and the options.
void AddProjectParts(XMLDocument* doc, const RobotSpec& spec, const Anchors& a, Located* l) {
  XMLElement* root = doc->RootElement();
  XMLElement* link1 = Find(l->world, "body", "link1");
  XMLElement* mount_body = spec.floating ? link1 : l->base;
  XMLElement* mount = doc->NewElement("site");
  mount->SetAttribute("name", "mount");
  mount->SetAttribute("pos", Triple(spec.floating ? a.in_link1 : a.in_base).c_str());
  mount->SetAttribute("size", "0.03");
  mount_body->InsertFirstChild(mount);
  if (!l->tip_site || NameOf(l->tip_site) != "ee") {
    XMLElement* ee =
        l->tip_site ? l->tip_site->DeepClone(doc)->ToElement() : doc->NewElement("site");
    ee->SetAttribute("name", "ee");
    if (!l->tip_site) {
      const auto& o = spec.tip_offset;
      ee->SetAttribute("pos", fmt::format("{} {} {}", o[0], o[1], o[2]).c_str());
      ee->SetAttribute("size", "0.02");
    }
    l->tip_body->InsertEndChild(ee);
  }
  XMLElement* actuators = NewChild(doc, root, "actuator", {});
  for (size_t i = 1; i <= l->arm.size(); ++i) {
    NewChild(doc, actuators, "motor",
             {{"name", fmt::format("m{}", i)},
              {"joint", fmt::format("j{}", i)},
              {"gear", "1"},
              {"ctrllimited", "false"},
              {"forcelimited", "false"}});
  }
  XMLElement* sensors = root->FirstChildElement("sensor");
  if (!sensors) sensors = NewChild(doc, root, "sensor", {});
  NewChild(doc, sensors, "force", {{"name", "mount_force"}, {"site", "mount"}});
  NewChild(doc, sensors, "torque", {{"name", "mount_torque"}, {"site", "mount"}});
  XMLElement* option = root->FirstChildElement("option");
  if (!option) {
    option = doc->NewElement("option");
    root->InsertFirstChild(option);
  }
  option->SetAttribute("gravity", "0 0 0");
  option->SetAttribute("integrator", "RK4");
  if (!spec.contacts) {
    XMLElement* flag = option->FirstChildElement("flag");
    if (!flag) flag = NewChild(doc, option, "flag", {});
    flag->SetAttribute("contact", "disable");
  }
}

std::string Print(const XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// The project's names must be free in the file (apart from the elements they will name).
void CheckNamesFree(XMLElement* world, const Located& l) {
  const XMLElement* link1 = l.arm.front()->Parent()->ToElement();
  for (auto [tag, name, self] :
       {std::tuple<const char*, const char*, const XMLElement*>{"body", "base", l.base},
        {"body", "link1", link1},
        {"site", "mount", nullptr},
        {"site", "ee", l.tip_site}}) {
    XMLElement* e = Find(world, tag, name);
    if (e && e != self) {
      throw InputError(fmt::format(
          "[robot] the model has a {} named '{}', a name the composed model gives to its own; "
          "rename it in the file",
          tag, name));
    }
  }
}

// The arm joints' armature (spec.armature: one value for all, or one per joint).
void SetArmature(const RobotSpec& spec, const std::vector<XMLElement*>& arm) {
  if (spec.armature.empty()) return;
  if (spec.armature.size() != 1 && spec.armature.size() != arm.size()) {
    throw InputError(fmt::format(
        "[robot] armature: one number (every arm joint) or {} (one per arm joint), not {}",
        arm.size(), spec.armature.size()));
  }
  for (size_t i = 0; i < arm.size(); ++i) {
    const double a = spec.armature[spec.armature.size() == 1 ? 0 : i];
    arm[i]->SetAttribute("armature", fmt::format("{}", a).c_str());
  }
}

// The file in `doc` (a URDF: compiled and saved as MJCF; an MJCF: includes inlined and asset paths
// made absolute) and the model MuJoCo compiles from it as written.
ModelPtr ReadModel(const RobotSpec& spec, XMLDocument* doc) {
  if (!spec.urdf.empty()) {
    const std::string mjcf = UrdfToMjcf(spec.urdf, spec.packages, spec.balance_inertia);
    doc->Parse(mjcf.c_str());
    return LoadModelFromString(mjcf);
  }
  const fs::path dir = spec.mjcf.parent_path();
  LoadXml(spec.mjcf, doc);
  if (std::string(doc->RootElement()->Name()) == "robot") {
    throw InputError("[robot] mjcf " + spec.mjcf.string() +
                     " is a URDF (its root is <robot>): give it as [robot] urdf");
  }
  InlineIncludes(doc, dir);
  MakeAssetPathsAbsolute(doc->RootElement(), dir, spec.mjcf);
  return CompileAsWritten(spec.mjcf);
}

}  // namespace

ComposedRobot ComposeRobotModel(const RobotSpec& spec) {
  XMLDocument doc;
  ModelPtr written = ReadModel(spec, &doc);
  XMLElement* root = doc.RootElement();
  Located l = Locate(root, spec);
  CheckJointTypes(written.get(), l.arm);
  CheckNamesFree(l.world, l);
  ComposedRobot out;
  if (!spec.home.empty()) out.home_deg = HomeAngles(written.get(), spec, l.arm);
  MoveBaseToWorld(written.get(), spec, &l);
  std::set<std::string> gone = RemoveActuatorsAndKeys(root, &out.removed);
  LockAndRename(root, &l, &out, &gone);
  gone.erase("");
  RemoveReferring(root, gone, &out.removed);
  SetArmature(spec, l.arm);
  const Anchors anchors = JointOneAnchors(Print(doc));
  if (spec.floating) MakeFloating(&doc, spec, anchors, l.base);
  AddProjectParts(&doc, spec, anchors, &l);
  out.xml = Print(doc);
  ModelPtr composed = LoadModelFromString(out.xml);
  IndexArm(composed.get());  // the conventions hold (InputError otherwise)
  return out;
}

DeviceSizing SizeDevices(const std::string& composed_xml) {
  ModelPtr m = LoadModelFromString(composed_xml);
  const ArmIndex arm = IndexArm(m.get());
  DataPtr d = MakeData(m.get());
  MujocoGuarded("mj_kinematics", [&] { mj_kinematics(m.get(), d.get()); });
  DeviceSizing z;
  for (int b = arm.link1_body; b < m->nbody; ++b) {
    if (InSubtree(m.get(), b, arm.link1_body)) z.arm_mass += m->body_mass[b];
  }
  // the chain's length: joint 1, the tip's ancestors below link1 top down, the tip
  std::vector<Eigen::Vector3d> points = {Eigen::Vector3d(d->xanchor + 3 * arm.joints[0])};
  std::vector<int> bodies;
  for (int b = m->site_bodyid[arm.ee_site]; b > arm.link1_body; b = m->body_parentid[b]) {
    bodies.insert(bodies.begin(), b);
  }
  for (int b : bodies) points.emplace_back(d->xpos + 3 * b);
  points.emplace_back(d->site_xpos + 3 * arm.ee_site);
  for (size_t i = 1; i < points.size(); ++i) z.reach += (points[i] - points[i - 1]).norm();
  const double mass = z.arm_mass / 3.0, length = z.reach / 3.0, inertia = mass * length * length;
  z.wheel_mass = 2.0 * mass;
  z.wheel_spin_inertia = 0.1 * inertia;
  z.wheel_transverse = 0.05 * inertia;
  z.wheel_max_torque = 40.0 * inertia;
  z.pm_mass = 10.0 * mass;
  z.pm_inertia = 0.02 * inertia;
  z.pm_stroke = 0.3 * length;
  z.pm_max_force = 150.0 * mass;
  z.offset = 0.35 * length;
  z.depth = 0.35 * length;
  z.thrust_max = 60.0 * mass;
  z.couple_max = 60.0 * inertia;
  return z;
}

namespace {

std::string Num(double x) { return fmt::format("{}", x); }

// Three reaction wheels and three proof masses on the base around `c` (joint 1, base frame).
void AddDevices(XMLDocument* doc, XMLElement* base, XMLElement* actuators, const DeviceSizing& z,
                const Eigen::Vector3d& c) {
  const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
  const char* names[3] = {"x", "y", "z"};
  const double wheel_xy[3][2] = {{0, -1}, {-1, 0}, {0, 0}},
               mass_xy[3][2] = {{0, 1}, {1, 0}, {1, 1}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d p =
        c + Eigen::Vector3d(wheel_xy[k][0] * z.offset, wheel_xy[k][1] * z.offset, -z.depth);
    XMLElement* body = NewChild(doc, base, "body",
                                {{"name", fmt::format("wheel_{}", names[k])}, {"pos", Triple(p)}});
    NewChild(doc, body, "joint",
             {{"name", fmt::format("rw_{}", names[k])},
              {"type", "hinge"},
              {"pos", "0 0 0"},
              {"axis", axes[k]},
              {"limited", "false"},
              {"damping", "0"},
              {"armature", "0"}});
    Eigen::Vector3d spin = Eigen::Vector3d::Constant(z.wheel_transverse);
    spin[k] = z.wheel_spin_inertia;
    NewChild(doc, body, "inertial",
             {{"pos", "0 0 0"}, {"mass", Num(z.wheel_mass)}, {"diaginertia", Triple(spin)}});
    NewChild(doc, actuators, "motor",
             {{"name", fmt::format("rw_{}_motor", names[k])},
              {"joint", fmt::format("rw_{}", names[k])},
              {"gear", "1"},
              {"ctrllimited", "true"},
              {"forcelimited", "false"},
              {"ctrlrange", fmt::format("{} {}", -z.wheel_max_torque, z.wheel_max_torque)}});
  }
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d p =
        c + Eigen::Vector3d(mass_xy[k][0] * z.offset, mass_xy[k][1] * z.offset, -z.depth);
    XMLElement* body = NewChild(doc, base, "body",
                                {{"name", fmt::format("mass_{}", names[k])}, {"pos", Triple(p)}});
    NewChild(doc, body, "joint",
             {{"name", fmt::format("pm_{}", names[k])},
              {"type", "slide"},
              {"pos", "0 0 0"},
              {"axis", axes[k]},
              {"limited", "true"},
              {"damping", "0"},
              {"armature", "0"},
              {"range", fmt::format("{} {}", -z.pm_stroke, z.pm_stroke)}});
    NewChild(doc, body, "inertial",
             {{"pos", "0 0 0"},
              {"mass", Num(z.pm_mass)},
              {"diaginertia", Triple(Eigen::Vector3d::Constant(z.pm_inertia))}});
    NewChild(doc, actuators, "motor",
             {{"name", fmt::format("pm_{}_motor", names[k])},
              {"joint", fmt::format("pm_{}", names[k])},
              {"gear", "1"},
              {"ctrllimited", "true"},
              {"forcelimited", "false"},
              {"ctrlrange", fmt::format("{} {}", -z.pm_max_force, z.pm_max_force)}});
  }
}

// Six thruster channels (forces along, couples about the base axes) at `com` (base frame).
void AddThrusters(XMLDocument* doc, XMLElement* base, XMLElement* actuators, const DeviceSizing& z,
                  const Eigen::Vector3d& com) {
  NewChild(doc, base, "site", {{"name", "thrusters"}, {"pos", Triple(com)}, {"size", "0.04"}});
  const char* channels[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
  for (int k = 0; k < 6; ++k) {
    std::string gear = "0 0 0 0 0 0";
    gear[2 * k] = '1';
    const double limit = k < 3 ? z.thrust_max : z.couple_max;
    NewChild(doc, actuators, "general",
             {{"name", fmt::format("thr_{}", channels[k])},
              {"site", "thrusters"},
              {"gear", gear},
              {"dyntype", "none"},
              {"gaintype", "fixed"},
              {"gainprm", "1"},
              {"biastype", "none"},
              {"ctrllimited", "true"},
              {"forcelimited", "false"},
              {"ctrlrange", fmt::format("{} {}", -limit, limit)}});
  }
}

}  // namespace

std::string RobotVariantXml(const std::string& composed_xml, const std::string& variant,
                            bool floating) {
  if (variant != "devices" && variant != "thrusters") {
    throw InputError(
        "[robot]: balancing-arm is not available for a composed arm: its counter-arm is designed "
        "from the shipped arms' link geometry (models/generate_variants.py), and a counter-arm for "
        "any arm is not derived; use base-actuators");
  }
  const DeviceSizing z = SizeDevices(composed_xml);
  const Anchors a = JointOneAnchors(composed_xml);
  XMLDocument doc;
  doc.Parse(composed_xml.c_str());
  XMLElement* root = doc.RootElement();
  XMLElement* base = Find(root->FirstChildElement("worldbody"), "body", "base");
  XMLElement* link1 = Find(base, "body", "link1");
  XMLElement* actuators = root->FirstChildElement("actuator");
  XMLElement* sensors = root->FirstChildElement("sensor");
  if (variant == "devices") {
    AddDevices(&doc, base, actuators, z, a.in_base);
  } else {
    AddThrusters(&doc, base, actuators, z, a.in_base);
  }
  if (floating) {  // the base IMU at the base's centre of mass (the composed cube's: j1)
    NewChild(&doc, base, "site",
             {{"name", "base_com"}, {"pos", Triple(a.in_base)}, {"size", "0.02"}});
    for (auto [tag, name] : {std::pair{"framelinacc", "base_linacc"},
                             {"frameangacc", "base_angacc"},
                             {"frameangvel", "base_angvel"}}) {
      NewChild(&doc, sensors, tag, {{"name", name}, {"objtype", "site"}, {"objname", "base_com"}});
    }
  } else {  // the arm's own reaction on link1 at joint 1
    NewChild(&doc, link1, "site",
             {{"name", "arm_mount"}, {"pos", Triple(a.in_link1)}, {"size", "0.02"}});
    NewChild(&doc, sensors, "force", {{"name", "arm_force"}, {"site", "arm_mount"}});
    NewChild(&doc, sensors, "torque", {{"name", "arm_torque"}, {"site", "arm_mount"}});
  }
  const std::string xml = Print(doc);
  IndexArm(LoadModelFromString(xml).get());  // the conventions hold (InputError otherwise)
  return xml;
}

std::vector<std::string> ShippedRobots(const fs::path& models_dir) {
  std::set<std::string> families;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(models_dir, ec)) {
    const std::string stem = entry.path().stem().string();
    const std::string suffix = "_mounted";
    if (entry.path().extension() == ".xml" && stem.size() > suffix.size() &&
        stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0) {
      families.insert(stem.substr(0, stem.size() - suffix.size()));
    }
  }
  return {families.begin(), families.end()};
}

}  // namespace basereact
