#include "realism/actuation.h"

#include <fmt/format.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "realism/random.h"
#include "sys/errors.h"

namespace basereact {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

// A balanced rotor's centre of mass lies on its spin axis within this (m).
constexpr double kOnAxisTolerance = 1e-6;
// More <include>s than this are an error (a file is included at most once, as in MuJoCo).
constexpr int kMaxIncludes = 1000;

// Whether aux hinge `j` is a reaction wheel (the rule in realism/actuation.h).
bool IsReactionWheel(const mjModel* m, const ArmIndex& arm, int j) {
  const int body = m->jnt_bodyid[j];
  if (m->body_parentid[body] != arm.base_body || m->body_jntnum[body] != 1) return false;
  for (int b = body + 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] == body) return false;
  }
  // the centre of mass relative to the axis (both in the body frame)
  double r[3], along = 0, off = 0;
  for (int k = 0; k < 3; ++k) {
    r[k] = m->body_ipos[3 * body + k] - m->jnt_pos[3 * j + k];
    along += r[k] * m->jnt_axis[3 * j + k];
  }
  for (int k = 0; k < 3; ++k) {
    const double perpendicular = r[k] - along * m->jnt_axis[3 * j + k];
    off += perpendicular * perpendicular;
  }
  return std::sqrt(off) <= kOnAxisTolerance;
}

bool EditsXml(const MotorSettings& c) {
  return c.limit > 0 || c.time_constant_s > 0 || c.friction > 0 || c.damping > 0;
}

// Reads `path` into `doc`; InputError naming the file when it is not XML.
void LoadXml(const std::filesystem::path& path, XMLDocument* doc) {
  if (doc->LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path.string() + ": " + doc->ErrorStr());
  }
  if (!doc->RootElement()) throw InputError(path.string() + ": no root element");
}

// The first <include> element at or below `e` (document order), or null.
XMLElement* FindInclude(XMLElement* e) {
  if (std::string(e->Name()) == "include") return e;
  for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (XMLElement* found = FindInclude(c)) return found;
  }
  return nullptr;
}

// Replaces every <include file> by the children of the included file's top element, as
// MuJoCo 2.2.2 does (file names relative to the main file's directory `dir`; a file at most once).
void InlineIncludes(XMLDocument* doc, const std::filesystem::path& dir) {
  std::set<std::filesystem::path> included;
  for (int count = 0; XMLElement* include = FindInclude(doc->RootElement()); ++count) {
    const char* file = include->Attribute("file");
    if (!file || !*file) throw InputError("<include> without a file");
    const std::filesystem::path path = (dir / file).lexically_normal();
    if (!included.insert(path).second) throw InputError(path.string() + ": included twice");
    if (count >= kMaxIncludes) throw InputError(path.string() + ": too many includes");
    XMLDocument part;
    LoadXml(path, &part);
    XMLNode* parent = include->Parent();
    XMLNode* after = include;
    for (XMLNode* c = part.RootElement()->FirstChild(); c; c = c->NextSibling()) {
      after = parent->InsertAfterChild(after, c->DeepClone(doc));
    }
    parent->DeleteChild(include);
  }
}

// Collects the elements named `name` at or below `e`.
void CollectElements(XMLElement* e, const std::string& name, std::vector<XMLElement*>* out) {
  if (name == e->Name()) out->push_back(e);
  for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    CollectElements(c, name, out);
  }
}

// Makes <compiler meshdir/texturedir/assetdir> absolute, and every file* attribute that no such
// directory applies to (meshes, height fields and skins: meshdir or assetdir; textures:
// texturedir or assetdir; any other element: none).
void MakeFilesAbsolute(XMLElement* root, const std::filesystem::path& dir) {
  std::vector<XMLElement*> compilers;
  CollectElements(root, "compiler", &compilers);
  bool mesh_dir = false, texture_dir = false;
  for (XMLElement* c : compilers) {
    for (const char* key : {"meshdir", "texturedir", "assetdir"}) {
      const char* value = c->Attribute(key);
      if (!value) continue;
      const std::string absolute = (dir / value).lexically_normal().string();
      c->SetAttribute(key, (absolute.back() == '/' ? absolute : absolute + "/").c_str());
      const std::string k = key;
      mesh_dir = mesh_dir || k != "texturedir";
      texture_dir = texture_dir || k != "meshdir";
    }
  }
  std::vector<XMLElement*> stack = {root};
  while (!stack.empty()) {
    XMLElement* e = stack.back();
    stack.pop_back();
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
    const std::string name = e->Name();
    const bool has_dir = ((name == "mesh" || name == "hfield" || name == "skin") && mesh_dir) ||
                         (name == "texture" && texture_dir);
    if (has_dir || name == "compiler") continue;
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string key = a->Name(), value = a->Value();
      if (key.rfind("file", 0) != 0 || value.empty()) continue;
      if (std::filesystem::path(value).is_absolute()) continue;
      // SetAttribute on an existing attribute keeps the list (and `a`) in place
      e->SetAttribute(key.c_str(), (dir / value).lexically_normal().c_str());
    }
  }
}

// The actuator elements in document order (MuJoCo's numbering): the children of every
// <actuator> section.
std::vector<XMLElement*> ActuatorElements(XMLElement* root) {
  std::vector<XMLElement*> out;
  for (XMLElement* s = root->FirstChildElement("actuator"); s;
       s = s->NextSiblingElement("actuator")) {
    for (XMLElement* a = s->FirstChildElement(); a; a = a->NextSiblingElement()) out.push_back(a);
  }
  return out;
}

// The named <joint> elements of the body tree.
std::map<std::string, XMLElement*> JointElements(XMLElement* root) {
  std::vector<XMLElement*> joints;
  for (XMLElement* w = root->FirstChildElement("worldbody"); w;
       w = w->NextSiblingElement("worldbody")) {
    CollectElements(w, "joint", &joints);
  }
  std::map<std::string, XMLElement*> by_name;
  for (XMLElement* j : joints) {
    if (const char* name = j->Attribute("name")) by_name[name] = j;
  }
  return by_name;
}

// Applies motor class `c` to actuator element `e` (actuator `a` of `plain`, named `name`).
void EditActuator(const MotorSettings& c, const mjModel* plain, int a, const std::string& name,
                  XMLElement* e) {
  if (c.limit > 0) {
    double lo = -c.limit, hi = c.limit;
    if (plain->actuator_forcelimited[a]) {  // the file's own, tighter range stays
      const double file_lo = plain->actuator_forcerange[2 * a];
      const double file_hi = plain->actuator_forcerange[2 * a + 1];
      if (std::max(lo, file_lo) < std::min(hi, file_hi)) {
        lo = std::max(lo, file_lo);
        hi = std::min(hi, file_hi);
      }
    }
    e->SetAttribute("forcelimited", "true");
    e->SetAttribute("forcerange", fmt::format("{} {}", lo, hi).c_str());
  }
  if (c.time_constant_s > 0) {
    const std::string kind = e->Name();
    if (kind == "motor") {  // a <motor> is a <general> with these, whatever the default class says
      e->SetName("general");
      e->SetAttribute("gaintype", "fixed");
      e->SetAttribute("gainprm", "1");
      e->SetAttribute("biastype", "none");
    } else if (kind != "general") {
      throw InputError("actuator '" + name +
                       "': a time constant needs a <motor> or <general>, not <" + kind + ">");
    }
    e->SetAttribute("dyntype", "filter");
    e->SetAttribute("dynprm", fmt::format("{}", c.time_constant_s).c_str());
  }
}

// Applies the friction and damping of motor class `c` to joint element `e`.
void EditJoint(const MotorSettings& c, XMLElement* e) {
  if (c.friction > 0) e->SetAttribute("frictionloss", fmt::format("{}", c.friction).c_str());
  if (c.damping > 0) e->SetAttribute("damping", fmt::format("{}", c.damping).c_str());
}

// Moves every stateless actuator element that follows a stateful one to just before the first
// stateful one, the relative order of each kind kept (MuJoCo 2.2.2 requires stateless actuators
// first: e.g. the thrusters after the arm's filtered motors).
void StatelessFirst(const std::vector<XMLElement*>& actuators, const std::vector<bool>& stateful) {
  XMLElement* first_stateful = nullptr;
  for (size_t i = 0; i < actuators.size(); ++i) {
    if (stateful[i]) {
      if (!first_stateful) first_stateful = actuators[i];
      continue;
    }
    if (!first_stateful) continue;
    XMLNode* parent = first_stateful->Parent();
    if (XMLNode* before = first_stateful->PreviousSibling()) {
      parent->InsertAfterChild(before, actuators[i]);  // moves it
    } else {
      parent->InsertFirstChild(actuators[i]);
    }
  }
}

// Applies the motor classes to the document of `plain`'s MJCF (`file` names it in messages).
void EditDocument(const std::vector<const MotorSettings*>& classes, const mjModel* plain,
                  const std::string& file, XMLElement* root) {
  const std::vector<XMLElement*> actuators = ActuatorElements(root);
  if (static_cast<int>(actuators.size()) != plain->nu) {
    throw InputError(file + ": " + std::to_string(actuators.size()) +
                     " actuator elements, the compiled model has " + std::to_string(plain->nu));
  }
  const std::map<std::string, XMLElement*> joints = JointElements(root);
  std::vector<bool> stateful(plain->nu);
  for (int a = 0; a < plain->nu; ++a) {
    const MotorSettings* c = classes[a];
    stateful[a] = plain->actuator_dyntype[a] != mjDYN_NONE || (c && c->time_constant_s > 0);
    if (!c || !EditsXml(*c)) continue;
    const std::string name = ObjectName(plain, mjOBJ_ACTUATOR, a);
    const char* written = actuators[a]->Attribute("name");
    if (written && name != written) {
      throw InputError(file + ": actuator element " + std::to_string(a) + " is '" + written +
                       "', the compiled model's is '" + name + "'");
    }
    EditActuator(*c, plain, a, name, actuators[a]);
    if (plain->actuator_trntype[a] != mjTRN_JOINT || (c->friction == 0 && c->damping == 0)) {
      continue;
    }
    const std::string joint = ObjectName(plain, mjOBJ_JOINT, plain->actuator_trnid[2 * a]);
    auto found = joints.find(joint);
    if (found == joints.end()) {
      throw InputError(file + ": no <joint name=\"" + joint + "\"> in <worldbody>");
    }
    EditJoint(*c, found->second);
  }
  StatelessFirst(actuators, stateful);
}

// The ctrl bound of actuator `a` of class `c` on the side of a command of sign `positive`: its
// limit, else its ctrlrange bound on that side (0 when neither).
double CommandBound(const mjModel* m, int a, const MotorSettings& c, bool positive) {
  if (c.limit > 0) return c.limit;
  if (!m->actuator_ctrllimited[a]) return 0;
  return std::max(0.0, positive ? m->actuator_ctrlrange[2 * a + 1] : -m->actuator_ctrlrange[2 * a]);
}

}  // namespace

std::vector<const MotorSettings*> MotorClasses(const mjModel* m, const ArmIndex& arm,
                                               const RealismSettings& r) {
  std::vector<const MotorSettings*> classes(m->nu, nullptr);
  for (int a : arm.actuators) classes[a] = &r.arm_motor;
  for (int i = 0; i < arm.n_aux(); ++i) {
    const int j = arm.aux_joints[i];
    const MotorSettings* c = &r.arm_motor;  // a counter-arm's hinge
    if (m->jnt_type[j] == mjJNT_SLIDE) {
      c = &r.proof_mass;
    } else if (IsReactionWheel(m, arm, j)) {
      c = &r.wheel;
    }
    classes[arm.aux_actuators[i]] = c;
  }
  return classes;
}

int ResolvedPhysicsSubsteps(const mjModel* m, const ArmIndex& arm, const RealismSettings& r,
                            double dt) {
  if (r.physics_substeps > 0) return r.physics_substeps;
  if (r.control != ControlMode::kDigital) return 1;
  double tau = 0;
  for (const MotorSettings* c : MotorClasses(m, arm, r)) {
    if (c && c->time_constant_s > 0 && (tau == 0 || c->time_constant_s < tau))
      tau = c->time_constant_s;
  }
  if (tau == 0) return 1;
  return std::clamp(static_cast<int>(std::ceil(dt / tau - 1e-9)), 1, 100);
}

std::string TruthModelXml(const std::filesystem::path& mjcf, const mjModel* plain,
                          const ArmIndex& arm, const RealismSettings& r) {
  return TruthModelXml(mjcf, nullptr, plain, arm, r);
}

std::string TruthModelXml(const std::filesystem::path& mjcf, const std::string* text,
                          const mjModel* plain, const ArmIndex& arm, const RealismSettings& r) {
  const std::vector<const MotorSettings*> classes = MotorClasses(plain, arm, r);
  if (std::none_of(classes.begin(), classes.end(),
                   [](const MotorSettings* c) { return c && EditsXml(*c); })) {
    return "";
  }
  XMLDocument doc;
  if (!text) {
    LoadXml(mjcf, &doc);
  } else if (doc.Parse(text->c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) {
    throw InputError(mjcf.string() + " (as composed): " + doc.ErrorStr());
  }
  const std::filesystem::path dir = std::filesystem::absolute(mjcf).parent_path();
  InlineIncludes(&doc, dir);
  MakeFilesAbsolute(doc.RootElement(), dir);
  EditDocument(classes, plain, mjcf.string(), doc.RootElement());
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

std::string LimitBySpeed(const mjModel* m, const ArmIndex& arm, const RealismSettings& r,
                         const mjData* d, mjtNum* ctrl) {
  return LimitBySpeed(m, MotorClasses(m, arm, r), d, ctrl);
}

std::string LimitBySpeed(const mjModel* m, const std::vector<const MotorSettings*>& classes,
                         const mjData* d, mjtNum* ctrl) {
  std::string first;
  for (int a = 0; a < m->nu; ++a) {
    const MotorSettings* c = classes[a];
    if (!c || !(c->max_speed > 0) || m->actuator_trntype[a] != mjTRN_JOINT || ctrl[a] == 0) {
      continue;
    }
    const double u = ctrl[a];
    const double bound = CommandBound(m, a, *c, u > 0);
    if (!(bound > 0)) continue;
    const double w = d->qvel[m->jnt_dofadr[m->actuator_trnid[2 * a]]];
    const bool with_speed = u * w > 0;
    const double cap = with_speed ? bound * std::max(0.0, 1 - std::abs(w) / c->max_speed) : bound;
    if (std::abs(u) <= cap) continue;
    ctrl[a] = std::copysign(cap, u);
    if (first.empty()) {
      first = ObjectName(m, mjOBJ_ACTUATOR, a) +
              (with_speed ? " at its speed limit" : " at its torque limit");
    }
  }
  return first;
}

std::vector<NominalJoint> NominalArmJoints(const mjModel* m, const ArmIndex& arm,
                                           const RealismSettings& r) {
  const MotorSettings& motor = r.arm_motor;
  const double sigma = r.knowledge.friction_sigma;
  std::vector<NominalJoint> joints(arm.n());
  for (int i = 0; i < arm.n(); ++i) {
    const int dof = arm.dofs[i];
    NominalJoint& j = joints[i];
    j.friction = motor.friction > 0 ? motor.friction : m->dof_frictionloss[dof];
    j.damping = motor.damping > 0 ? motor.damping : m->dof_damping[dof];
    j.time_constant_s = motor.time_constant_s;
    j.limit = motor.limit;
    if (sigma > 0) {
      Rng rng(static_cast<std::uint64_t>(r.seed),
              "knowledge/joint/" + ObjectName(m, mjOBJ_JOINT, m->dof_jntid[dof]));
      j.friction *= std::max(0.0, 1 + sigma * rng.Normal());
      j.damping *= std::max(0.0, 1 + sigma * rng.Normal());
    }
  }
  return joints;
}

}  // namespace basereact
