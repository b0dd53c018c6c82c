// URDF arms (`[robot] urdf`, docs/robot.md "URDF"): MuJoCo 2.2.2 compiles URDF itself; this checks
// and patches the URDF first (tinyxml2) and returns the MJCF that ComposeRobotModel composes as it
// composes any MJCF arm:
//   - checked before MuJoCo reads the file: the XML, the <robot> root, unique link names, every
//     joint's type and its parent and child links (a tree), every moving link's mass, every mesh
//     file (package:// through `packages`, file://, a relative path against the URDF's directory or
//     its <mujoco><compiler meshdir>); each InputError names the file, the element and its line;
//   - MuJoCo's URDF compiler options (a <mujoco><compiler> child of <robot>, merged into the
//     file's own): fusestatic="false" (links on fixed joints stay bodies: a tool link can be the
//     tip), strippath="false" with the mesh paths made absolute, discardvisual="false" (unless the
//     file says), inertiafromgeom="false" (a URDF link's mass is its <inertial>'s alone, none from
//     its collision geometry), balanceinertia="true" when asked;
//   - compiled and saved by mj_saveLastXML, whose six significant digits are replaced by the
//     compiled model's exact body frames, inertias and joint axes, ranges, damping and friction,
//     and every geom given mass="0" (the saved file drops inertiafromgeom).
#ifndef BASEREACT_COMPOSE_URDF_H_
#define BASEREACT_COMPOSE_URDF_H_

#include <filesystem>
#include <map>
#include <string>

namespace basereact {

// The URDF `urdf` as MJCF (the layout above). `packages` maps a package name to its directory
// (package://NAME/PATH is packages[NAME]/PATH); `balance_inertia` sets MuJoCo's balanceinertia
// (inertias that break the triangle inequality made to satisfy it). Returns the MJCF text. Throws
// InputError, with "[robot] urdf FILE" and the element's line, for malformed XML, a root other than
// <robot>, a link without a name or named twice, a joint of an unknown type, without a parent or
// child, naming a link that does not exist or closing a loop, a moving link without mass, a mesh
// whose package is not mapped or whose file does not exist or is not STL, OBJ or MSH, and for what
// MuJoCo 2.2.2 refuses (its message).
std::string UrdfToMjcf(const std::filesystem::path& urdf,
                       const std::map<std::string, std::filesystem::path>& packages,
                       bool balance_inertia);

}  // namespace basereact

#endif  // BASEREACT_COMPOSE_URDF_H_
