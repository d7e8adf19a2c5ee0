// URDF → ChainDescription through urdfdom (see robotune/robot/urdf_loader.hpp).

#include "robotune/robot/urdf_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "robotune/error.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/model/rigid_body_inertia.hpp"

namespace robotune {
namespace {

//! Collects urdfdom's console_bridge messages (it reports parse errors there, not in its
//! return value) so that they reach the Error instead of stderr.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

//! 1-based line of the first `<tag ... name="name"` in the text, 0 when not found.
int element_line(const std::string& xml, const std::string& tag, const std::string& name) {
  std::string quoted;
  for (char c : name) {
    if (std::string("\\^$.|?*+()[]{}").find(c) != std::string::npos) quoted += '\\';
    quoted += c;
  }
  const std::regex re("<" + tag + "\\b[^>]*\\bname\\s*=\\s*[\"']" + quoted + "[\"']");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) return 0;
  return 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + m.position(0), '\n'));
}

class Context {
 public:
  Context(const std::string& xml, const std::string& source) : xml_(xml), source_(source) {}
  //! "file:line: joint 'j': " (the line when it can be found).
  std::string where(const std::string& tag, const std::string& name) const {
    const int line = name.empty() ? 0 : element_line(xml_, tag, name);
    std::string s = source_;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!name.empty()) s += tag + " '" + name + "': ";
    return s;
  }
  [[noreturn]] void fail(const std::string& tag, const std::string& name,
                         const std::string& what) const {
    throw Error(where(tag, name) + what);
  }
  const std::string& source() const { return source_; }

 private:
  const std::string& xml_;
  const std::string& source_;
};

Eigen::Quaterniond to_eigen(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized();
}
Eigen::Vector3d to_eigen(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }
Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = to_eigen(p.rotation).toRotationMatrix();
  t.translation() = to_eigen(p.position);
  return t;
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

//! The link's inertial in the link frame, validated: an Error for what no body can have
//! (negative or non-finite mass, an inertia tensor that is not symmetric positive
//! semi-definite), a warning for what is possible as numbers only.
RigidBodyInertia link_inertia(const urdf::Link& link, const Context& ctx,
                              std::vector<std::string>& warnings) {
  RigidBodyInertia body;
  if (!link.inertial) return body;
  const urdf::Inertial& in = *link.inertial;
  const double values[] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
  for (double v : values)
    if (!std::isfinite(v)) ctx.fail("link", link.name, "the inertial has a non-finite value");
  if (in.mass < 0.0)
    ctx.fail("link", link.name, "negative mass " + format_number(in.mass) + " kg (limit: >= 0)");
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double scale = std::max(1e-300, eig.cwiseAbs().maxCoeff());
  if (eig.minCoeff() < -1e-12 * scale)
    ctx.fail("link", link.name,
             "the inertia tensor is not positive semi-definite (smallest eigenvalue " +
                 format_number(eig.minCoeff()) + " kg m^2, limit: >= 0)");
  const Eigen::Isometry3d frame = to_eigen(in.origin);
  body.mass = in.mass;
  body.com = frame.translation();
  body.inertia = frame.linear() * I * frame.linear().transpose();
  // The same plausibility test as the DH loader's (model/rigid_body_inertia.hpp).
  const std::string why = inertia_warning(body);
  if (!why.empty()) warnings.push_back(ctx.where("link", link.name) + why + ": not a physical body");
  return body;
}

JointType joint_type(const urdf::Joint& joint, const Context& ctx) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE: return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS: return JointType::kContinuous;
    case urdf::Joint::PRISMATIC: return JointType::kPrismatic;
    case urdf::Joint::FLOATING:
      ctx.fail("joint", joint.name, "a floating joint is not supported (a serial chain has "
                                    "revolute, continuous, prismatic and fixed joints)");
    case urdf::Joint::PLANAR:
      ctx.fail("joint", joint.name, "a planar joint is not supported (a serial chain has "
                                    "revolute, continuous, prismatic and fixed joints)");
    default: ctx.fail("joint", joint.name, "unknown joint type");
  }
}

//! Fills a chain joint's kinematics, limits and friction from the URDF joint.
void read_moving_joint(const urdf::Joint& joint, JointDescription& out, const Context& ctx) {
  if (joint.mimic)
    ctx.fail("joint", joint.name, "a mimic joint (of '" + joint.mimic->joint_name +
                                      "') is not supported: every chain joint is independent");
  out.name = joint.name;
  out.type = joint_type(joint, ctx);
  const Eigen::Vector3d axis = to_eigen(joint.axis);
  if (!axis.allFinite() || axis.norm() < 1e-9)
    ctx.fail("joint", joint.name, "zero axis (the axis must be a non-zero vector)");
  out.axis = axis.normalized();
  if (joint.limits) {
    const urdf::JointLimits& l = *joint.limits;
    if (out.type != JointType::kContinuous) {
      if (!(l.lower <= l.upper))
        ctx.fail("joint", joint.name, "lower limit " + format_number(l.lower) +
                                          " is above the upper limit " + format_number(l.upper));
      out.lower = l.lower;
      out.upper = l.upper;
    }
    if (l.velocity < 0.0 || !std::isfinite(l.velocity))
      ctx.fail("joint", joint.name, "velocity limit " + format_number(l.velocity) + " (limit: >= 0)");
    if (l.effort < 0.0 || !std::isfinite(l.effort))
      ctx.fail("joint", joint.name, "effort limit " + format_number(l.effort) + " (limit: >= 0)");
    // URDF makes both attributes mandatory; 0 is what files write for "not given".
    if (l.velocity > 0.0) out.velocity_limit = l.velocity;
    if (l.effort > 0.0) out.effort_limit = l.effort;
  }
  if (joint.dynamics) {
    const double d = joint.dynamics->damping, f = joint.dynamics->friction;
    if (!(d >= 0.0) || !std::isfinite(d))
      ctx.fail("joint", joint.name, "dynamics damping " + format_number(d) + " (limit: >= 0)");
    if (!(f >= 0.0) || !std::isfinite(f))
      ctx.fail("joint", joint.name, "dynamics friction " + format_number(f) + " (limit: >= 0)");
    out.friction.viscous = d;
    out.friction.coulomb = f;
  }
}

//! Adds to `acc` (in the frame of the link it belongs to) every link of the fixed subtree
//! below `link`, whose frame is `T_acc_link` in acc's frame, except the child `skip` (the
//! chain's continuation). Moving side branches are reported in `warnings`.
void merge_fixed_subtree(const urdf::Link& link, const Eigen::Isometry3d& T_acc_link,
                         const urdf::Link* skip, RigidBodyInertia& acc, const Context& ctx,
                         std::vector<std::string>& warnings) {
  for (const auto& j : link.child_joints) {
    const urdf::LinkConstSharedPtr child = [&] {
      for (const auto& c : link.child_links)
        if (c->name == j->child_link_name) return urdf::LinkConstSharedPtr(c);
      return urdf::LinkConstSharedPtr();
    }();
    if (!child || child.get() == skip) continue;
    if (j->type != urdf::Joint::FIXED) {
      warnings.push_back(ctx.where("joint", j->name) +
                         "moving side branch off the chain, left out of the model (link '" +
                         child->name + "' and below)");
      continue;
    }
    const Eigen::Isometry3d T = T_acc_link * to_eigen(j->parent_to_joint_origin_transform);
    acc = merge_inertia(acc, link_inertia(*child, ctx, warnings), T);
    merge_fixed_subtree(*child, T, nullptr, acc, ctx, warnings);
  }
}

//! The leaves (links without child joints) below `under` (empty: the whole tree), sorted.
std::vector<std::string> leaves_below(const urdf::ModelInterface& model, const std::string& under) {
  std::vector<std::string> leaves;
  for (const auto& kv : model.links_) {
    if (!kv.second->child_joints.empty()) continue;
    bool below = under.empty();
    for (urdf::LinkConstSharedPtr l = kv.second; l && !below; l = l->getParent()) below = l->name == under;
    if (below) leaves.push_back(kv.first);
  }
  return leaves;  // links_ is a std::map: already sorted
}

std::string leaf_list(const urdf::ModelInterface& model, const std::string& under = "") {
  std::string s;
  for (const auto& l : leaves_below(model, under)) s += (s.empty() ? "" : ", ") + l;
  return s;
}

ChainDescription build_chain(const urdf::ModelInterface& model, const Context& ctx,
                             const UrdfChainSelection& sel) {
  ChainDescription chain;
  chain.source = ctx.source();
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) ctx.fail("", "", "the URDF has no root link");
  const std::string base = sel.base_link.empty() ? root->name : sel.base_link;
  std::string tip = sel.tip_link;
  if (!model.getLink(base))
    ctx.fail("", "", "no link named '" + base + "' (" + sel.base_option + "); the leaves are: " + leaf_list(model));
  if (tip.empty()) {
    const std::vector<std::string> leaves = leaves_below(model, base);
    if (leaves.size() != 1)
      ctx.fail("", "", "the URDF tree below '" + base + "' has " + std::to_string(leaves.size()) +
                           " leaves, so the tip link must be given (" + sel.tip_option + "): " + leaf_list(model, base));
    tip = leaves.front();
  }
  if (!model.getLink(tip))
    ctx.fail("", "", "no link named '" + tip + "' (" + sel.tip_option + "); the leaves are: " + leaf_list(model));
  chain.base_link = base;
  chain.tip_link = tip;

  // The path tip → base through the parent joints.
  std::vector<urdf::LinkConstSharedPtr> path;  // base ... tip
  for (urdf::LinkConstSharedPtr l = model.getLink(tip); l; l = l->getParent()) {
    path.push_back(l);
    if (l->name == base) break;
  }
  if (path.back()->name != base)
    ctx.fail("", "", "no path from base link '" + base + "' to tip link '" + tip +
                         "' (the tip is not below the base in the URDF tree)");
  std::reverse(path.begin(), path.end());

  // Walk base → tip. `pending` is the fixed transform accumulated since the last moving
  // joint's frame (or the base frame); `current` is the chain joint whose link absorbs
  // fixed children (none before the first moving joint: those links are part of the base).
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  JointDescription* current = nullptr;
  std::vector<std::string>& warnings = chain.warnings;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const urdf::Link& link = *path[k];
    const urdf::Joint& joint = *link.parent_joint;
    const Eigen::Isometry3d T_joint = to_eigen(joint.parent_to_joint_origin_transform);
    const urdf::Link* next = k + 1 < path.size() ? path[k + 1].get() : nullptr;
    if (joint.type == urdf::Joint::FIXED) {
      pending = pending * T_joint;
      const RigidBodyInertia body = link_inertia(link, ctx, warnings);
      if (current) {
        current->link = merge_inertia(current->link, body, pending);
        merge_fixed_subtree(link, pending, next, current->link, ctx, warnings);
      } else {
        RigidBodyInertia ignored;
        merge_fixed_subtree(link, pending, next, ignored, ctx, warnings);
      }
      continue;
    }
    chain.joints.emplace_back();
    JointDescription& j = chain.joints.back();
    read_moving_joint(joint, j, ctx);
    j.child_link = link.name;
    const Eigen::Isometry3d T = pending * T_joint;
    j.origin_xyz = T.translation();
    j.origin_rotation = Eigen::Quaterniond(T.linear()).normalized();
    j.link = link_inertia(link, ctx, warnings);
    current = &j;  // stable: no emplace_back before the next use of `current`
    pending = Eigen::Isometry3d::Identity();
    merge_fixed_subtree(link, pending, next, j.link, ctx, warnings);
  }
  if (chain.joints.empty())
    ctx.fail("", "", "no moving joint between base link '" + base + "' and tip link '" + tip + "'");
  chain.tool = pending;
  // Side branches of links before the first moving joint belong to the base: no warning
  // is needed for them, but a moving one is still reported above.
  return chain;
}

//! urdfdom replaces an unreadable number in some attributes (an inertial's mass or
//! tensor) by zero without a word, which would load another robot. Every number the
//! chain is built from is therefore checked in the text first: each attribute below must be
//! whitespace-separated finite numbers, as many as URDF defines. Comments are skipped.
void check_numeric_attributes(const std::string& xml, const std::string& source) {
  struct Spec {
    const char* tag;
    const char* attribute;
    int count;
  };
  static const Spec specs[] = {
      {"mass", "value", 1},  {"inertia", "ixx", 1},   {"inertia", "ixy", 1},  {"inertia", "ixz", 1},
      {"inertia", "iyy", 1}, {"inertia", "iyz", 1},   {"inertia", "izz", 1},  {"origin", "xyz", 3},
      {"origin", "rpy", 3},  {"axis", "xyz", 3},      {"limit", "lower", 1},  {"limit", "upper", 1},
      {"limit", "effort", 1}, {"limit", "velocity", 1}, {"dynamics", "damping", 1},
      {"dynamics", "friction", 1}};
  std::string text = xml;  // comments blanked, newlines kept for the line numbers
  for (std::size_t a = text.find("<!--"); a != std::string::npos; a = text.find("<!--", a)) {
    const std::size_t b = text.find("-->", a + 4);
    const std::size_t end = b == std::string::npos ? text.size() : b + 3;
    for (std::size_t k = a; k < end; ++k)
      if (text[k] != '\n') text[k] = ' ';
    a = end;
  }
  auto is_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.'; };
  for (std::size_t pos = text.find('<'); pos != std::string::npos; pos = text.find('<', pos + 1)) {
    std::size_t k = pos + 1;
    while (k < text.size() && is_name(text[k])) ++k;
    const std::string tag = text.substr(pos + 1, k - pos - 1);
    const std::size_t close = text.find('>', k);
    if (close == std::string::npos) return;  // urdfdom reports the unterminated element
    bool wanted = false;
    for (const Spec& sp : specs) wanted |= tag == sp.tag;
    if (!wanted) continue;
    while (k < close) {
      while (k < close && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      const std::size_t name_start = k;
      while (k < close && is_name(text[k])) ++k;
      const std::string name = text.substr(name_start, k - name_start);
      while (k < close && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (name.empty() || k >= close || text[k] != '=') break;  // not an attribute: urdfdom's to judge
      ++k;
      while (k < close && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k >= close || (text[k] != '"' && text[k] != '\'')) break;
      const char quote = text[k++];
      const std::size_t value_end = text.find(quote, k);
      if (value_end == std::string::npos || value_end > close) break;
      const std::string value = text.substr(k, value_end - k);
      k = value_end + 1;
      const Spec* spec = nullptr;
      for (const Spec& sp : specs)
        if (tag == sp.tag && name == sp.attribute) spec = &sp;
      if (!spec) continue;
      std::istringstream tokens(value);
      std::string token;
      int n = 0;
      bool ok = true;
      while (tokens >> token) {
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        ok &= end == token.c_str() + token.size() && std::isfinite(v);
        ++n;
      }
      if (!ok || n != spec->count) {
        const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
        throw Error(source + ":" + std::to_string(line) + ": <" + tag + " " + name + "=\"" + value + "\">: " +
                    (spec->count == 1 ? std::string("must be one finite number")
                                      : "must be " + std::to_string(spec->count) + " finite numbers"));
      }
    }
  }
}

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

ChainDescription parse_urdf(const std::string& xml, const std::string& source,
                            const UrdfChainSelection& selection) {
  const Context ctx(xml, source);
  check_numeric_attributes(xml, source);
  urdf::ModelInterfaceSharedPtr model;
  CollectingHandler handler;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.errors.push_back(e.what());
    }
    console_bridge::restorePreviousOutputHandler();
  }
  if (!model) {
    std::string what = "not a valid URDF";
    // urdfdom names the element in its message ("Joint [j] ..."); find its line.
    for (const auto& e : handler.errors) what += "; " + e;
    std::smatch m;
    int line = 0;
    for (const auto& e : handler.errors) {
      static const std::regex named(R"((Joint|Link|joint|link)\s*\[([^\]]*)\])");
      if (std::regex_search(e, m, named)) {
        std::string tag = m[1].str();
        std::transform(tag.begin(), tag.end(), tag.begin(), ::tolower);
        line = element_line(xml, tag, m[2].str());
        if (line > 0) break;
      }
    }
    throw Error(source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
  }
  // urdfdom accepts a joint whose parent is its own child (or a longer loop); every walk up
  // the tree would then never end. A tree reaches its root from any link in fewer steps
  // than it has links.
  for (const auto& kv : model->links_) {
    std::size_t steps = 0;
    for (urdf::LinkConstSharedPtr l = kv.second; l; l = l->getParent())
      if (++steps > model->links_.size()) {
        const urdf::JointConstSharedPtr j = kv.second->parent_joint;
        const std::string through = j ? "; through joint '" + j->name + "'" : std::string();
        // The loop's shared pointers would keep each other alive: break them first.
        for (auto& link : model->links_) {
          link.second->child_links.clear();
          link.second->child_joints.clear();
        }
        ctx.fail("link", kv.first, "the links form a loop (the URDF must be a tree)" + through);
      }
  }
  return build_chain(*model, ctx, selection);
}

ChainDescription load_urdf(const std::string& path, const UrdfChainSelection& selection) {
  return parse_urdf(read_input_file(path, "URDF file"), path, selection);
}

bool is_urdf_path(const std::string& path) {
  auto ends_with = [&](const std::string& s) {
    return path.size() >= s.size() && std::equal(s.rbegin(), s.rend(), path.rbegin(),
                                                 [](char a, char b) { return a == std::tolower(b); });
  };
  if (ends_with(".urdf")) return true;
  if (ends_with(".yaml") || ends_with(".yml")) return false;
  check_input_file(path, "robot file", kMaxYamlFileBytes);  // not a FIFO, folder or device
  std::ifstream in(path);
  std::string head(512, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("<robot") != std::string::npos;
}

}  // namespace robotune
