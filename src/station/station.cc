#include "station/station.h"

#include <fmt/format.h>
#include <tinyxml2.h>

#include <Eigen/Core>
#include <cmath>
#include <regex>
#include <set>

#include "model/model.h"
#include "sys/errors.h"

namespace basereact {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

constexpr double kPi = 3.14159265358979323846;

std::string Triple(const std::array<double, 3>& v) {
  return fmt::format("{} {} {}", v[0], v[1], v[2]);
}

std::string Triple(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", v[0], v[1], v[2]); }

// What the rack carries: the arm's mass (kg) and its inertia about the base's origin (kg m^2,
// world axes) at the model's reference configuration (qpos0).
struct Carried {
  double mass = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

Carried CarriedByRack(const std::filesystem::path& mounted_file) {
  ModelPtr m = LoadModel(mounted_file);
  DataPtr d = MakeData(m.get());
  mj_forward(m.get(), d.get());
  const int base = mj_name2id(m.get(), mjOBJ_BODY, "base");
  const Eigen::Vector3d origin(d->xpos + 3 * base);
  Carried c;
  for (int b = 1; b < m->nbody; ++b) {
    const double mass = m->body_mass[b];
    c.mass += mass;
    const Eigen::Vector3d r = Eigen::Vector3d(d->xipos + 3 * b) - origin;
    Eigen::Matrix3d R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = d->ximat[9 * b + i];
    const Eigen::Vector3d I(m->body_inertia + 3 * b);
    c.inertia += R * I.asDiagonal() * R.transpose() +
                 mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  return c;
}

XMLElement* Child(XMLElement* parent, const char* name, const char* attribute,
                  const std::string& value) {
  for (XMLElement* e = parent->FirstChildElement(name); e; e = e->NextSiblingElement(name)) {
    const char* a = e->Attribute(attribute);
    if (a && value == a) return e;
  }
  return nullptr;
}

// The rack body at `pos` (world) with its six spring-damper joints.
XMLElement* MakeRack(XMLDocument* doc, const StationSettings& s, const Eigen::Vector3d& pos,
                     const Carried& carried) {
  XMLElement* rack = doc->NewElement("body");
  rack->SetAttribute("name", "rack");
  rack->SetAttribute("pos", Triple(pos).c_str());
  const double w = 2 * kPi * RackFrequencyHz(s), z = RackDampingRatio(s);
  const double m = s.rack_mass_kg + carried.mass;
  // the rack as a uniform 1 m cube of its mass: I = m (1^2 + 1^2) / 12 per axis
  const double rack_inertia = s.rack_mass_kg / 6;
  const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
  const char* names[3] = {"x", "y", "z"};
  // a spring-damper joint of what it moves (mass or inertia): k = i w^2, c = 2 z i w
  auto joint = [&](const std::string& name, const char* type, const char* axis, double i) {
    XMLElement* j = doc->NewElement("joint");
    j->SetAttribute("name", name.c_str());
    j->SetAttribute("type", type);
    j->SetAttribute("axis", axis);
    j->SetAttribute("stiffness", fmt::format("{}", i * w * w).c_str());
    j->SetAttribute("damping", fmt::format("{}", 2 * z * i * w).c_str());
    j->SetAttribute("limited", "false");
    rack->InsertEndChild(j);
  };
  for (int k = 0; k < 3; ++k) joint(fmt::format("rack_{}", names[k]), "slide", axes[k], m);
  for (int k = 0; k < 3; ++k) {
    joint(fmt::format("rack_r{}", names[k]), "hinge", axes[k],
          rack_inertia + carried.inertia(k, k));
  }
  XMLElement* inertial = doc->NewElement("inertial");
  inertial->SetAttribute("pos", "0 0 0");
  inertial->SetAttribute("mass", fmt::format("{}", s.rack_mass_kg).c_str());
  inertial->SetAttribute("diaginertia", fmt::format("{0} {0} {0}", rack_inertia).c_str());
  rack->InsertEndChild(inertial);
  return rack;
}

// A site on `body` and its accelerometer.
void AddSite(XMLDocument* doc, XMLElement* body, XMLElement* sensors, const StationSite& site) {
  XMLElement* e = doc->NewElement("site");
  e->SetAttribute("name", site.name.c_str());
  e->SetAttribute("pos", Triple(site.pos).c_str());
  e->SetAttribute("size", "0.05");
  e->SetAttribute("rgba", "0.2 0.8 1 1");
  body->InsertFirstChild(e);
  XMLElement* a = doc->NewElement("accelerometer");
  a->SetAttribute("name", ("acc_" + site.name).c_str());
  a->SetAttribute("site", site.name.c_str());
  sensors->InsertEndChild(a);
}

}  // namespace

double RackFrequencyHz(const StationSettings& s) {
  if (s.rack_frequency_hz > 0) return s.rack_frequency_hz;
  return s.rack == "isolated" ? 0.5 : 25;
}

double RackDampingRatio(const StationSettings& s) {
  if (s.rack_damping_ratio > 0) return s.rack_damping_ratio;
  return s.rack == "isolated" ? 0.7 : 0.05;
}

std::vector<StationSite> StationSites(const StationSettings& s) {
  if (!s.sites.empty()) return s.sites;
  return {{"near", s.rack == "none" ? "station" : "rack", {0, 0, 0}},
          {"lab", "station", {0, 5, 0}}};
}

void CheckStationSettings(const StationSettings& s, const std::string& context) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw InputError(fmt::format("{}: [station] {}: {}", context, key, why));
  };
  if (!(s.mass_kg > 0)) fail("mass_kg", "must be > 0");
  const auto& I = s.inertia_kgm2;
  if (!(I[0] > 0 && I[1] > 0 && I[2] > 0)) fail("inertia_kgm2", "must be 3 numbers > 0");
  if (I[0] + I[1] < I[2] || I[1] + I[2] < I[0] || I[0] + I[2] < I[1]) {
    fail("inertia_kgm2", "must satisfy the triangle inequality");
  }
  if (s.rack != "none" && s.rack != "hard" && s.rack != "isolated") {
    fail("rack", "none, hard or isolated");
  }
  if (!(s.rack_mass_kg > 0)) fail("rack_mass_kg", "must be > 0");
  if (!(s.rack_frequency_hz >= 0)) fail("rack_frequency_hz", "must be >= 0 (0: the rack's kind)");
  if (!(s.rack_damping_ratio >= 0 && s.rack_damping_ratio <= 1)) {
    fail("rack_damping_ratio", "must be in (0, 1] (0: the rack's kind)");
  }
  if (!(s.settle_ug > 0)) fail("settle_ug", "must be > 0");
  if (s.hold != "linear" && s.hold != "simulate") fail("hold", "linear or simulate");
  if (s.estimate && s.rack != "none") {
    fail("estimate", "the rigid-station estimate has no rack: rack = \"none\"");
  }
  static const std::regex kName("[A-Za-z][A-Za-z0-9_]*");
  std::set<std::string> names;
  for (const StationSite& site : s.sites) {
    if (!std::regex_match(site.name, kName)) {
      fail("sites." + site.name, "a site name is a letter, then letters, digits or _");
    }
    if (!names.insert(site.name).second) fail("sites." + site.name, "named twice");
    if (site.body != "station" && site.body != "rack") {
      fail("sites." + site.name + ".body", "'" + site.body + "' is no body: station or rack");
    }
    if (site.body == "rack" && s.rack == "none") {
      fail("sites." + site.name + ".body", "rack, but [station] rack = \"none\"");
    }
  }
}

std::vector<StationAccelerometer> StationAccelerometers(const mjModel* m) {
  std::vector<StationAccelerometer> out;
  for (int i = 0; i < m->nsensor; ++i) {
    const char* name = mj_id2name(m, mjOBJ_SENSOR, i);
    if (m->sensor_type[i] != mjSENS_ACCELEROMETER || !name || std::string(name).rfind("acc_", 0))
      continue;
    out.push_back({mj_id2name(m, mjOBJ_SITE, m->sensor_objid[i]), m->sensor_adr[i]});
  }
  return out;
}

std::string StationModelXml(const std::filesystem::path& mounted_file, const StationSettings& s) {
  XMLDocument doc;
  if (doc.LoadFile(mounted_file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(mounted_file.string() + ": " + doc.ErrorStr());
  }
  XMLElement* root = doc.RootElement();
  XMLElement* world = root ? root->FirstChildElement("worldbody") : nullptr;
  XMLElement* base = world ? Child(world, "body", "name", "base") : nullptr;
  if (!base) throw InputError(mounted_file.string() + ": no body 'base' in the worldbody");
  if (base->FirstChildElement("joint") || base->FirstChildElement("freejoint")) {
    throw InputError(mounted_file.string() +
                     ": the station needs the mounted arm (a joint on "
                     "'base')");
  }
  Eigen::Vector3d base_pos = Eigen::Vector3d::Zero();
  if (const char* p = base->Attribute("pos")) {
    std::sscanf(p, "%lf %lf %lf", &base_pos[0], &base_pos[1], &base_pos[2]);
  }

  // the station: its frame is the world's at t = 0, its CoM at base + com_m
  XMLElement* station = doc.NewElement("body");
  station->SetAttribute("name", "station");
  station->SetAttribute("pos", "0 0 0");
  XMLElement* free = doc.NewElement("joint");
  free->SetAttribute("name", "station_free");
  free->SetAttribute("type", "free");
  station->InsertEndChild(free);
  XMLElement* inertial = doc.NewElement("inertial");
  const Eigen::Vector3d com = base_pos + Eigen::Vector3d(s.com_m[0], s.com_m[1], s.com_m[2]);
  inertial->SetAttribute("pos", Triple(com).c_str());
  inertial->SetAttribute("mass", fmt::format("{}", s.mass_kg).c_str());
  inertial->SetAttribute("diaginertia", Triple(s.inertia_kgm2).c_str());
  station->InsertEndChild(inertial);
  world->InsertAfterChild(base, station);

  XMLElement* carrier = station;  // the body the arm's base hangs from
  if (s.rack != "none") {
    carrier = MakeRack(&doc, s, base_pos, CarriedByRack(mounted_file));
    station->InsertEndChild(carrier);
    base->SetAttribute("pos", "0 0 0");
  }
  carrier->InsertEndChild(base);  // moves it

  XMLElement* sensors = root->FirstChildElement("sensor");
  if (!sensors) sensors = root->InsertEndChild(doc.NewElement("sensor"))->ToElement();
  for (const StationSite& site : StationSites(s)) {
    StationSite placed = site;
    if (site.body == "station") {  // the station's frame is the world's: from the arm's base
      for (int k = 0; k < 3; ++k) placed.pos[k] += base_pos[k];
    }
    AddSite(&doc, site.body == "rack" ? carrier : station, sensors, placed);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

}  // namespace basereact
