#include "geometry/urdf.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "core/atomic_file.h"
#include "core/error.h"

namespace dvr::geometry {
namespace {

// Collects what urdfdom prints through console_bridge while it parses.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

struct CapsuleSpec {
  double radius = 0.0;
  double length = 0.0;
};

// Facts gathered in the validation pass, keyed by unprefixed names.
struct Validated {
  std::vector<std::string> joint_order;                   // file order
  std::map<std::string, std::map<int, CapsuleSpec>> capsules;  // link -> collision index -> capsule
};

class Validator {
 public:
  explicit Validator(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const TiXmlElement* element, const std::string& key, const std::string& message) const {
    core::InputLocation where;
    where.file = source_;
    if (element) {
      where.line = element->Row();
      where.column = element->Column();
    }
    where.key = key;
    throw core::InputError(where, message);
  }

  std::string required_attribute(const TiXmlElement* e, const char* attribute, const std::string& key) const {
    const char* value = e->Attribute(attribute);
    if (!value || !*value) {
      fail(e, key + "@" + attribute, std::string("<") + e->Value() + "> needs a non-empty '" + attribute + "' attribute");
    }
    return value;
  }

  // Parses `count` (or, with count < 0, any number of) whitespace-separated finite numbers.
  std::vector<double> numbers(const TiXmlElement* e, const char* attribute, int count, const std::string& key,
                              bool required) const {
    const char* raw = e->Attribute(attribute);
    if (!raw) {
      if (required) fail(e, key + "@" + attribute, std::string("<") + e->Value() + "> needs attribute '" + attribute + "'");
      return {};
    }
    std::vector<double> out;
    std::istringstream words{std::string(raw)};
    std::string word;
    while (words >> word) {
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (end == word.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
        fail(e, key + "@" + attribute, "malformed number '" + word + "' in attribute " + attribute + "=\"" + raw + "\"");
      }
      out.push_back(v);
    }
    if (count >= 0 && static_cast<int>(out.size()) != count) {
      fail(e, key + "@" + attribute,
           std::string("attribute ") + attribute + "=\"" + raw + "\": " +
               core::expected_got(std::to_string(count) + " numbers", std::to_string(out.size())));
    }
    return out;
  }

  void origin(const TiXmlElement* parent, const std::string& key) const {
    if (const TiXmlElement* o = parent->FirstChildElement("origin")) {
      numbers(o, "xyz", 3, key + ".origin", false);
      numbers(o, "rpy", 3, key + ".origin", false);
    }
  }

  void positive(const TiXmlElement* e, const char* attribute, const std::string& key) const {
    const double v = numbers(e, attribute, 1, key, true)[0];
    if (!(v > 0.0)) fail(e, key + "@" + attribute, std::string(attribute) + " must be positive, got " + e->Attribute(attribute));
  }

  // Validates a <geometry>; rewrites a <capsule> into a <cylinder> urdfdom understands and returns it.
  std::optional<CapsuleSpec> geometry(TiXmlElement* g, const std::string& key) const {
    TiXmlElement* shape = g->FirstChildElement();
    if (!shape) fail(g, key, "<geometry> needs one of <box>, <cylinder>, <sphere>, <capsule>");
    const std::string type = shape->Value();
    const std::string k = key + "." + type;
    if (type == "box") {
      auto size = numbers(shape, "size", 3, k, true);
      for (double s : size) {
        if (!(s > 0.0)) fail(shape, k + "@size", "box sizes must be positive, got " + std::string(shape->Attribute("size")));
      }
    } else if (type == "cylinder") {
      positive(shape, "radius", k);
      positive(shape, "length", k);
    } else if (type == "sphere") {
      positive(shape, "radius", k);
    } else if (type == "capsule") {
      positive(shape, "radius", k);
      const double length = numbers(shape, "length", 1, k, true)[0];
      if (!(length >= 0.0)) fail(shape, k + "@length", "capsule length must be >= 0");
      CapsuleSpec capsule{numbers(shape, "radius", 1, k, true)[0], length};
      // urdfdom has no capsule: hand it a cylinder (length 0 is not a valid cylinder).
      shape->SetValue("cylinder");
      shape->SetDoubleAttribute("length", std::max(length, 1e-9));
      return capsule;
    } else if (type == "mesh") {
      fail(shape, k, "mesh collision geometry is not supported (use box, cylinder, sphere or capsule)");
    } else {
      fail(shape, k, "unknown geometry '" + type + "' (expected box, cylinder, sphere or capsule)");
    }
    return std::nullopt;
  }

  Validated run(TiXmlElement* robot) const {
    Validated out;
    std::set<std::string> links;
    for (TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
      const std::string name = required_attribute(link, "name", "link");
      const std::string key = "link[" + name + "]";
      if (!links.insert(name).second) fail(link, key, "duplicate link '" + name + "'");
      int index = 0;
      for (TiXmlElement* c = link->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision"), ++index) {
        const std::string ck = key + ".collision[" + std::to_string(index) + "]";
        origin(c, ck);
        TiXmlElement* g = c->FirstChildElement("geometry");
        if (!g) fail(c, ck, "<collision> needs a <geometry>");
        if (auto capsule = geometry(g, ck + ".geometry")) out.capsules[name][index] = *capsule;
      }
      for (TiXmlElement* v = link->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual")) {
        origin(v, key + ".visual");
        // Visual geometry is ignored by dvr; only make a visual capsule acceptable to urdfdom.
        if (TiXmlElement* g = v->FirstChildElement("geometry")) {
          if (TiXmlElement* s = g->FirstChildElement("capsule")) s->SetValue("cylinder");
        }
      }
    }
    if (links.empty()) fail(robot, "robot", "<robot> has no <link>");
    std::set<std::string> joints;
    // The joints must form a tree over the links. urdfdom builds its link graph from shared
    // pointers before it checks that: a joint cycle (a link that is its own ancestor) would leave
    // a reference cycle behind, leaked on every rejected file.
    struct ParentJoint {
      std::string parent_link;
      std::string joint;
      const TiXmlElement* element;
    };
    std::map<std::string, ParentJoint> parent_of;  // by child link
    for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const std::string name = required_attribute(j, "name", "joint");
      const std::string key = "joint[" + name + "]";
      if (!joints.insert(name).second) fail(j, key, "duplicate joint '" + name + "'");
      const std::string type = required_attribute(j, "type", key);
      static const std::set<std::string> kSupported = {"revolute", "continuous", "prismatic", "fixed"};
      if (type == "floating" || type == "planar") {
        fail(j, key + "@type", "joint type '" + type + "' is not supported in URDF files "
                               "(use revolute, continuous, prismatic or fixed; free and planar joints "
                               "of objects belong in the world file)");
      }
      if (!kSupported.count(type)) {
        fail(j, key + "@type", "unknown joint type '" + type + "' (expected revolute, continuous, prismatic or fixed)");
      }
      std::string ends[2];
      for (int i = 0; i < 2; ++i) {
        const char* end = i == 0 ? "parent" : "child";
        const TiXmlElement* e = j->FirstChildElement(end);
        if (!e) fail(j, key + "." + end, std::string("joint '") + name + "' has no <" + end + ">");
        const std::string link = required_attribute(e, "link", key + "." + end);
        if (!links.count(link)) {
          fail(e, key + "." + end + "@link", std::string(end) + " link '" + link + "' of joint '" + name + "' is not defined");
        }
        ends[i] = link;
      }
      const auto [other, inserted] = parent_of.insert({ends[1], ParentJoint{ends[0], name, j}});
      if (!inserted) {
        fail(j, key + ".child@link", "link '" + ends[1] + "' is already the child of joint '" + other->second.joint +
                                         "' (a link has at most one parent joint)");
      }
      origin(j, key);
      if (const TiXmlElement* a = j->FirstChildElement("axis")) {
        auto axis = numbers(a, "xyz", 3, key + ".axis", true);
        if (std::abs(axis[0]) + std::abs(axis[1]) + std::abs(axis[2]) == 0.0) {
          fail(a, key + ".axis@xyz", "joint axis must be non-zero");
        }
      }
      const TiXmlElement* limit = j->FirstChildElement("limit");
      if ((type == "revolute" || type == "prismatic") && !limit) {
        fail(j, key + ".limit", "a " + type + " joint needs <limit lower=.. upper=.. velocity=.. effort=..>");
      }
      if (limit) {
        std::vector<double> lower = numbers(limit, "lower", 1, key + ".limit", false);
        std::vector<double> upper = numbers(limit, "upper", 1, key + ".limit", false);
        numbers(limit, "velocity", 1, key + ".limit", type != "fixed" && type != "continuous");
        numbers(limit, "effort", 1, key + ".limit", false);
        if (!lower.empty() && !upper.empty() && lower[0] > upper[0]) {
          fail(limit, key + ".limit", "lower limit " + std::to_string(lower[0]) + " is above upper limit " +
                                          std::to_string(upper[0]));
        }
      }
      if (const TiXmlElement* m = j->FirstChildElement("mimic")) {
        required_attribute(m, "joint", key + ".mimic");
        numbers(m, "multiplier", 1, key + ".mimic", false);
        numbers(m, "offset", 1, key + ".mimic", false);
      }
      out.joint_order.push_back(name);
    }
    for (const auto& [child, first] : parent_of) {
      std::string link = first.parent_link;
      for (std::size_t steps = 0; steps <= parent_of.size(); ++steps) {
        if (link == child) {
          fail(first.element, "joint[" + first.joint + "]",
               "joints form a cycle through link '" + child + "' (expected a tree of links)");
        }
        const auto up = parent_of.find(link);
        if (up == parent_of.end()) break;
        link = up->second.parent_link;
      }
    }
    return out;
  }

 private:
  std::string source_;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() << pose.position.x, pose.position.y, pose.position.z;
  out.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                     .normalized()
                     .toRotationMatrix();
  return out;
}

// The offset of the first byte of `text` that does not begin or continue a well-formed UTF-8
// sequence (overlong forms, surrogates and code points above U+10FFFF included), or npos.
// TinyXML trusts a lead byte's length: one at the end of the text made it read past the
// terminator (a fuzz finding: heap-buffer-overflow in memcpy), so the text is checked first.
std::size_t first_invalid_utf8(const std::string& text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    int length = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) lo = 0xA0;  // no overlong forms
      if (c == 0xED) hi = 0x9F;  // no surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
    } else {
      return i;
    }
    if (i + static_cast<std::size_t>(length) > n || p[i + 1] < lo || p[i + 1] > hi) return i;
    for (int k = 2; k < length; ++k) {
      if (p[i + static_cast<std::size_t>(k)] < 0x80 || p[i + static_cast<std::size_t>(k)] > 0xBF) return i;
    }
    i += static_cast<std::size_t>(length);
  }
  return std::string::npos;
}

}  // namespace

UrdfRobot add_urdf_string(KinematicTree& tree, const std::string& xml, const std::string& source_name,
                          const UrdfOptions& options) {
  if (const std::size_t bad = first_invalid_utf8(xml); bad != std::string::npos) {
    const std::size_t newline = bad == 0 ? std::string::npos : xml.rfind('\n', bad - 1);
    const std::size_t line_start = newline == std::string::npos ? 0 : newline + 1;
    const int line = 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
    const int column = 1 + static_cast<int>(bad - line_start);
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(xml[bad])));
    throw core::InputError({source_name, line, column, ""},
                           std::string("malformed UTF-8: byte ") + byte + " does not start a valid sequence");
  }
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    throw core::InputError({source_name, doc.ErrorRow(), doc.ErrorCol(), ""},
                           std::string("XML syntax error: ") + doc.ErrorDesc());
  }
  TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") {
    throw core::InputError({source_name, robot ? robot->Row() : 0, 0, ""},
                           core::expected_got("root element <robot>",
                                              robot ? "<" + std::string(robot->Value()) + ">" : "nothing"));
  }
  const Validator validator(source_name);
  const Validated facts = validator.run(robot);
  TiXmlPrinter printer;
  doc.Accept(&printer);

  CapturingOutputHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(printer.CStr());
  } catch (const std::exception& e) {
    capture.messages.push_back(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string message = "urdfdom rejected the file";
    for (const auto& m : capture.messages) message += ": " + m;
    throw core::InputError({source_name, 0, 0, ""}, message);
  }

  UrdfRobot out;
  out.name = model->getName();
  out.source = source_name;
  out.prefix = options.prefix;
  const auto root = model->getRoot();
  const std::string& p = options.prefix;

  auto add_shapes = [&](int frame, const urdf::Link& link) {
    const auto capsules = facts.capsules.find(link.name);
    for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
      const urdf::Collision& c = *link.collision_array[i];
      AttachedShape shape;
      shape.name = p + (c.name.empty() ? link.name + "/collision" + std::to_string(i) : c.name);
      shape.pose = to_isometry(c.origin);
      const CapsuleSpec* capsule = nullptr;
      if (capsules != facts.capsules.end()) {
        auto it = capsules->second.find(static_cast<int>(i));
        if (it != capsules->second.end()) capsule = &it->second;
      }
      if (capsule) {
        shape.shape = make_capsule(capsule->radius, capsule->length);
      } else {
        const urdf::Geometry& g = *c.geometry;
        switch (g.type) {
          case urdf::Geometry::BOX: {
            const auto& d = static_cast<const urdf::Box&>(g).dim;
            shape.shape = make_box(Eigen::Vector3d(d.x, d.y, d.z));
            break;
          }
          case urdf::Geometry::CYLINDER: {
            const auto& cyl = static_cast<const urdf::Cylinder&>(g);
            shape.shape = make_cylinder(cyl.radius, cyl.length);
            break;
          }
          case urdf::Geometry::SPHERE:
            shape.shape = make_sphere(static_cast<const urdf::Sphere&>(g).radius);
            break;
          case urdf::Geometry::MESH:
            throw core::InputError({source_name, 0, 0, "link[" + link.name + "]"}, "mesh collision geometry is not supported");
        }
      }
      tree.add_shape(frame, std::move(shape));
    }
  };

  auto located = [&](const std::string& key, auto&& fn) {
    try {
      return fn();
    } catch (const core::InputError& e) {
      throw core::InputError({source_name, 0, 0, key}, e.message());
    }
  };

  const int root_frame = located("link[" + root->name + "]", [&] {
    JointSpec base;
    base.name = p + root->name + "_base";
    return tree.add_frame(p + root->name, options.parent, options.base, base);
  });
  out.root_frame = root_frame;
  out.frames.push_back(root_frame);
  add_shapes(root_frame, *root);

  // Add joints in file order whenever their parent link (and mimicked joint) is present, so that
  // coordinates follow the order in which the file lists the joints.
  std::set<std::string> added_links = {root->name};
  std::set<std::string> added_joints;
  std::vector<std::string> pending = facts.joint_order;
  while (!pending.empty()) {
    std::vector<std::string> later;
    for (const std::string& joint_name : pending) {
      const auto joint = model->getJoint(joint_name);
      DVR_DEMAND(joint != nullptr, "urdfdom lost joint " << joint_name);
      const bool ready = added_links.count(joint->parent_link_name) &&
                         (!joint->mimic || added_joints.count(joint->mimic->joint_name));
      if (!ready) {
        later.push_back(joint_name);
        continue;
      }
      const std::string key = "joint[" + joint_name + "]";
      JointSpec spec;
      spec.name = p + joint_name;
      spec.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
      switch (joint->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          spec.type = JointType::kRevolute;
          break;
        case urdf::Joint::PRISMATIC:
          spec.type = JointType::kPrismatic;
          break;
        case urdf::Joint::FIXED:
          spec.type = JointType::kFixed;
          break;
        default:
          throw core::InputError({source_name, 0, 0, key}, "unsupported joint type");
      }
      if (spec.type != JointType::kFixed && joint->limits) {
        if (joint->type != urdf::Joint::CONTINUOUS) {
          spec.lower = {joint->limits->lower};
          spec.upper = {joint->limits->upper};
        }
        if (joint->limits->velocity > 0.0) spec.max_velocity = {joint->limits->velocity};
      }
      if (joint->mimic && spec.type != JointType::kFixed) {
        spec.mimic_joint = p + joint->mimic->joint_name;
        spec.mimic_multiplier = joint->mimic->multiplier;
        spec.mimic_offset = joint->mimic->offset;
      }
      const auto child = model->getLink(joint->child_link_name);
      const int frame = located(key, [&] {
        return tree.add_frame(p + child->name, tree.frame_index(p + joint->parent_link_name),
                              to_isometry(joint->parent_to_joint_origin_transform), spec);
      });
      const Frame& f = tree.frame(frame);
      for (int k = 0; k < f.dof; ++k) out.coordinates.push_back(f.q_index + k);
      out.frames.push_back(frame);
      add_shapes(frame, *child);
      added_links.insert(child->name);
      added_joints.insert(joint_name);
    }
    if (later.size() == pending.size()) {
      throw core::InputError({source_name, 0, 0, "joint[" + later.front() + "]"},
                             "joint '" + later.front() + "' is not connected to the root link '" + root->name +
                                 "' or mimics a joint that is not");
    }
    pending = std::move(later);
  }
  return out;
}

UrdfRobot add_urdf_file(KinematicTree& tree, const std::string& path, const UrdfOptions& options) {
  return add_urdf_string(tree, core::read_file(path), path, options);
}

KinematicTree load_urdf_file(const std::string& path, UrdfRobot* robot) {
  KinematicTree tree("world");
  UrdfRobot loaded = add_urdf_file(tree, path, {});
  if (robot) *robot = std::move(loaded);
  return tree;
}

}  // namespace dvr::geometry
