#include "motion/path_problem.h"

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <cmath>
#include <set>

#include "core/error.h"
#include "geometry/collision_world.h"
#include "motion/collision_policy.h"
#include "motion/collisions.h"

namespace dvr::motion {

using geometry::JointType;
using geometry::KinematicTree;
using solvers::RowType;

namespace {

// A candidate pair's name in collision reports and row lookups: "frame/shape,frame/shape".
std::string pair_name(const CollisionCandidates& cand, int p) {
  const CollisionCandidates::Pair& pair = cand.pairs[static_cast<std::size_t>(p)];
  return cand.shapes[static_cast<std::size_t>(pair.a)].name + "," + cand.shapes[static_cast<std::size_t>(pair.b)].name;
}

// The index of the pair called `name` among the candidates, -1 when there is none.
int find_pair(const CollisionCandidates& cand, const std::string& name) {
  for (std::size_t p = 0; p < cand.pairs.size(); ++p) {
    if (pair_name(cand, static_cast<int>(p)) == name) return static_cast<int>(p);
  }
  return -1;
}

}  // namespace

Objective& PathSpec::add(std::string name, FeaturePtr feature, double from, double to, RowType type, double scale,
                         Eigen::VectorXd target) {
  Objective o;
  o.name = std::move(name);
  o.feature = std::move(feature);
  o.from = from;
  o.to = to;
  o.type = type;
  o.scale = scale;
  o.target = std::move(target);
  objectives.push_back(std::move(o));
  return objectives.back();
}

struct PathProblem::Mode {
  KinematicTree tree;
  Eigen::VectorXd q_ref;           // no-jump reference configuration of this mode
  std::vector<int> active;         // tree coordinate of active joint j
  std::vector<int> active_of;      // per coordinate: active index or -1
  std::vector<int> switch_of;      // per coordinate: switch index or -1
  std::vector<int> switch_offset;  // per coordinate: offset inside the switch block
};

// One feature bound to a list of (slice, mode) states and a row type.
class PathProblem::FeatureEvaluator final : public solvers::Evaluator {
 public:
  struct Source {
    int coordinate;
    int local;
    // A state between two slices (PathProblem::add_between_slice_rows): the coordinate is
    // offset + weight * x[local] + weight2 * x[local2] (local2 < 0: no second term).
    double weight = 1.0;
    int local2 = -1;
    double weight2 = 0.0;
    double offset = 0.0;
  };
  struct Contribution {
    int entry, state, row, coordinate;
    double weight = 1.0;  // d coordinate / d variable (between slices: the interpolation weight)
  };
  // A force along a normal (SliceState::NormalForce `force` of state `state`) that the feature reads.
  struct NormalRead {
    int state, force;
  };

  FeatureEvaluator(std::string name, RowType type, FeaturePtr feature, std::vector<SliceState*> states,
                   std::vector<std::vector<Source>> sources, std::vector<int> variables,
                   std::vector<solvers::SparsityEntry> sparsity, std::vector<Contribution> contributions, double scale,
                   Eigen::VectorXd target, int label_slice, bool curvature, double curvature_slack,
                   std::vector<NormalRead> normal_reads)
      : solvers::Evaluator(std::move(name), type, feature->dim(), std::move(variables)),
        feature_(std::move(feature)),
        states_(std::move(states)),
        sources_(std::move(sources)),
        sparsity_(std::move(sparsity)),
        contributions_(std::move(contributions)),
        scale_(scale),
        target_(std::move(target)),
        label_slice_(label_slice),
        curvature_slack_(curvature_slack),
        normal_reads_(std::move(normal_reads)) {
    y_.setZero(feature_->dim());
    int max_nq = 1;
    for (SliceState* s : states_) {
      jac_.emplace_back(Eigen::MatrixXd::Zero(feature_->dim(), s->num_coordinates()));
      jac_c_.emplace_back(Eigen::MatrixXd::Zero(feature_->dim(), s->num_contact_variables()));
      max_nq = std::max(max_nq, s->num_coordinates());
    }
    if (!normal_reads_.empty()) {
      jrot_.setZero(3, max_nq);
      force_rows_.setZero(feature_->dim(), 3);
      lambda_column_.setZero(feature_->dim());
    }
    for (Eigen::MatrixXd& m : jac_) jac_ptrs_.push_back(&m);
    for (Eigen::MatrixXd& m : jac_c_) jac_c_ptrs_.push_back(&m);
    if (curvature) {
      // Second derivatives among the variables that enter the Jacobian (dense lower triangle).
      std::vector<char> used(static_cast<std::size_t>(num_local_variables()), 0);
      for (const solvers::SparsityEntry& e : sparsity_) used[static_cast<std::size_t>(e.second)] = 1;
      for (int v = 0; v < num_local_variables(); ++v) {
        if (used[static_cast<std::size_t>(v)]) hess_vars_.push_back(v);
      }
      for (std::size_t i = 0; i < hess_vars_.size(); ++i) {
        for (std::size_t j = 0; j <= i; ++j) hess_sparsity_.emplace_back(hess_vars_[i], hess_vars_[j]);
      }
      x_fd_.resize(static_cast<std::size_t>(num_local_variables()));
      rows_fd_.resize(static_cast<std::size_t>(feature_->dim()));
      jac_fd_.resize(sparsity_.size());
      grad0_.resize(static_cast<std::size_t>(num_local_variables()));
      x_cache_.resize(static_cast<std::size_t>(num_local_variables()));
      rows_cache_.resize(static_cast<std::size_t>(feature_->dim()));
      jac_cache_.resize(sparsity_.size());
      grad_.resize(static_cast<std::size_t>(num_local_variables()));
      columns_.resize(hess_vars_.size() * hess_vars_.size());
    }
  }

  // Constraint rows (equalities, inequalities) are curved (rotations, lever arms) and their
  // multipliers are of the size of the cost gradients, so a Gauss-Newton Hessian without their
  // curvature makes Newton-type solvers crawl (the handover ran into the iteration limit).
  // Exact second derivatives of forward kinematics are not available from the tree, so the
  // weighted Hessian is a forward difference of the analytic gradient sum_i w_i grad row_i:
  // one extra Jacobian evaluation of this evaluator per variable, skipped when all weights are
  // negligible. Accuracy ~1e-7 relative, ample for a Newton step.
  bool has_hessian() const override { return !hess_sparsity_.empty(); }
  std::vector<solvers::SparsityEntry> hessian_sparsity() const override { return hess_sparsity_; }
  void hessian(const double* x, const double* weights, double* values) const override {
    const std::size_t nh = hess_vars_.size();
    std::fill(values, values + hess_sparsity_.size(), 0.0);
    const int d = feature_->dim();
    double wmax = 0.0;
    for (int r = 0; r < d; ++r) wmax = std::max(wmax, std::abs(weights[r]));
    if (wmax < kNegligibleWeight) return;
    auto weighted_gradient = [&](const double* at, std::vector<double>& grad) {
      evaluate(at, rows_fd_.data(), jac_fd_.data());
      std::fill(grad.begin(), grad.end(), 0.0);
      for (std::size_t k = 0; k < sparsity_.size(); ++k) {
        grad[static_cast<std::size_t>(sparsity_[k].second)] += weights[sparsity_[k].first] * jac_fd_[k];
      }
    };
    // Solvers ask for the Hessian at the point whose Jacobian they have just evaluated: reuse it.
    const std::size_t nx = static_cast<std::size_t>(num_local_variables());
    if (!cache_valid_ || !std::equal(x, x + nx, x_cache_.begin())) {
      evaluate(x, rows_cache_.data(), jac_cache_.data());
      std::copy(x, x + nx, x_cache_.begin());
      cache_valid_ = true;
    }
    if (row_type() == RowType::kInequality &&
        std::all_of(rows_cache_.begin(), rows_cache_.end(), [&](double r) { return r < -curvature_slack_; })) {
      return;  // inactive by more than the slack (CollisionSpec::curvature_slack)
    }
    std::fill(grad0_.begin(), grad0_.end(), 0.0);
    for (std::size_t k = 0; k < sparsity_.size(); ++k) {
      grad0_[static_cast<std::size_t>(sparsity_[k].second)] += weights[sparsity_[k].first] * jac_cache_[k];
    }
    std::copy(x, x + num_local_variables(), x_fd_.begin());
    for (std::size_t j = 0; j < nh; ++j) {
      const std::size_t v = static_cast<std::size_t>(hess_vars_[j]);
      const double h = kHessianStep * std::max(1.0, std::abs(x[v]));
      x_fd_[v] = x[v] + h;
      weighted_gradient(x_fd_.data(), grad_);
      x_fd_[v] = x[v];
      for (std::size_t i = 0; i < nh; ++i) {
        const std::size_t u = static_cast<std::size_t>(hess_vars_[i]);
        columns_[j * nh + i] = (grad_[u] - grad0_[u]) / h;
      }
    }
    std::size_t k = 0;
    for (std::size_t i = 0; i < nh; ++i) {
      for (std::size_t j = 0; j <= i; ++j) values[k++] = 0.5 * (columns_[j * nh + i] + columns_[i * nh + j]);
    }
    // Leave the shared slice states at x; their forward kinematics runs when next read.
    for (std::size_t i = 0; i < states_.size(); ++i) {
      load(*states_[i], sources_[i], x);
      states_[i]->forward_valid = false;
    }
  }

  std::vector<solvers::SparsityEntry> jacobian_sparsity() const override { return sparsity_; }

  // Writes x into a state: tree coordinates (sources below num_coordinates()) and contact
  // variables (the rest). Returns whether a tree coordinate changed (FK must run again).
  static bool load(SliceState& s, const std::vector<Source>& sources, const double* x) {
    const int nq = s.num_coordinates();
    bool changed = false;
    for (const Source& src : sources) {
      if (src.weight != 1.0 || src.local2 >= 0) {  // between two slices: tree coordinates only
        const double v = src.offset + (src.local >= 0 ? src.weight * x[src.local] : 0.0) +
                         (src.local2 >= 0 ? src.weight2 * x[src.local2] : 0.0);
        if (s.q[src.coordinate] != v) {
          s.q[src.coordinate] = v;
          changed = true;
        }
        continue;
      }
      const double v = x[src.local];
      if (src.coordinate >= nq) {
        const int k = src.coordinate - nq;
        const int n = k % 6 == 3 && !s.normal_forces.empty() ? s.normal_force_of[static_cast<std::size_t>(k / 6)] : -1;
        if (n < 0) {
          s.contact[k] = v;
        } else if (s.normal_forces[static_cast<std::size_t>(n)].lambda != v) {
          s.normal_forces[static_cast<std::size_t>(n)].lambda = v;  // the force follows in ensure_forward()
          s.forces_valid = false;
        }
      } else if (s.q[src.coordinate] != v) {
        s.q[src.coordinate] = v;
        changed = true;
      }
    }
    return changed;
  }

  void evaluate(const double* x, double* rows, double* jacobian) const override {
    for (std::size_t i = 0; i < states_.size(); ++i) {
      SliceState& s = *states_[i];
      if (load(s, sources_[i], x)) s.forward_valid = false;
      if (jacobian) {
        jac_[i].setZero();
        jac_c_[i].setZero();
      }
    }
    feature_->evaluate_contacts(states_.data(), y_.data(), jacobian ? jac_ptrs_.data() : nullptr,
                                jacobian ? jac_c_ptrs_.data() : nullptr);
    const int d = feature_->dim();
    for (int r = 0; r < d; ++r) rows[r] = scale_ * (y_[r] - (target_.size() ? target_[r] : 0.0));
    if (!jacobian) return;
    for (const NormalRead& nr : normal_reads_) chain_normal_force(nr);
    std::fill(jacobian, jacobian + sparsity_.size(), 0.0);
    for (const Contribution& c : contributions_) {
      const std::size_t i = static_cast<std::size_t>(c.state);
      const int nq = states_[i]->num_coordinates();
      jacobian[c.entry] += scale_ * c.weight * (c.coordinate < nq ? jac_[i](c.row, c.coordinate) : jac_c_[i](c.row, c.coordinate - nq));
    }
    if (!hess_sparsity_.empty() && jacobian != jac_cache_.data() && jacobian != jac_fd_.data()) {
      const std::size_t nx = static_cast<std::size_t>(num_local_variables());
      std::copy(x, x + nx, x_cache_.begin());
      std::copy(rows, rows + d, rows_cache_.begin());
      std::copy(jacobian, jacobian + sparsity_.size(), jac_cache_.begin());
      cache_valid_ = true;
    }
  }

  std::string row_label(int row) const override {
    return feature_->row_name(row) + "@" + std::to_string(label_slice_);
  }

 private:
  // The feature's force columns G (d rows x 3) of a force f = lambda R n (R: the frame's rotation,
  // n fixed in it, n_w = R n) become the lambda column G n_w and tree columns through the
  // rotation: df = n_w dlambda + lambda (w x n_w) = n_w dlambda - lambda [n_w]x J_rot dq.
  void chain_normal_force(const NormalRead& nr) const {
    SliceState& s = *states_[static_cast<std::size_t>(nr.state)];
    const SliceState::NormalForce& n = s.normal_forces[static_cast<std::size_t>(nr.force)];
    s.ensure_forward();
    Eigen::MatrixXd& jc = jac_c_[static_cast<std::size_t>(nr.state)];
    const int col = contact_index(n.contact, 3);
    const Eigen::Vector3d nw = s.tree.pose(n.frame).linear() * n.direction;
    if (n.lambda != 0.0) {
      Eigen::Matrix3d cross;
      cross << 0.0, -nw.z(), nw.y(), nw.z(), 0.0, -nw.x(), -nw.y(), nw.x(), 0.0;
      auto jr = jrot_.leftCols(s.num_coordinates());
      s.tree.rotation_jacobian(n.frame, jr);
      force_rows_.noalias() = jc.middleCols<3>(col) * (-n.lambda * cross);
      jac_[static_cast<std::size_t>(nr.state)].noalias() += force_rows_ * jr;
    }
    lambda_column_.noalias() = jc.middleCols<3>(col) * nw;
    jc.col(col) = lambda_column_;
    jc.middleCols<2>(col + 1).setZero();
  }

  FeaturePtr feature_;
  std::vector<SliceState*> states_;
  std::vector<std::vector<Source>> sources_;
  std::vector<solvers::SparsityEntry> sparsity_;
  std::vector<Contribution> contributions_;
  double scale_;
  Eigen::VectorXd target_;
  int label_slice_;
  double curvature_slack_;  // inequality rows below -slack at the Hessian's point: no curvature
  std::vector<NormalRead> normal_reads_;
  mutable Eigen::MatrixXd jrot_;
  mutable Eigen::Matrix<double, Eigen::Dynamic, 3> force_rows_;
  mutable Eigen::VectorXd lambda_column_;
  mutable Eigen::VectorXd y_;
  mutable std::vector<Eigen::MatrixXd> jac_, jac_c_;  // tree and contact columns per state
  mutable std::vector<Eigen::MatrixXd*> jac_ptrs_, jac_c_ptrs_;
  static constexpr double kHessianStep = 1e-7;
  static constexpr double kNegligibleWeight = 1e-12;
  std::vector<int> hess_vars_;
  std::vector<solvers::SparsityEntry> hess_sparsity_;
  mutable std::vector<double> x_fd_, rows_fd_, jac_fd_, grad0_, grad_, columns_;
  // The last point evaluated with a Jacobian, its rows and that Jacobian (the Hessian's base point).
  mutable std::vector<double> x_cache_, rows_cache_, jac_cache_;
  mutable bool cache_valid_ = false;
};

PathProblem::PathProblem(const PathSpec& spec, const Timing& timing, const FixedPrefix& fixed)
    : spec_(spec), timing_(timing), fixed_(fixed), program_("path") {
  timing_.validate();
  DVR_DEMAND(spec_.start.size() == spec_.tree.num_coordinates(),
             "start has " << spec_.start.size() << " values, tree " << spec_.tree.num_coordinates());
  DVR_DEMAND(num_fixed_slices() < num_slices(),
             "fixed prefix of " << num_fixed_slices() << " slices leaves nothing of " << num_slices());
  for (const Eigen::VectorXd& k : fixed_.slices) {
    DVR_DEMAND(k.size() == num_active(), "fixed slice has " << k.size() << " joints, expected " << num_active());
  }
  build_modes();
  build_contacts();
  build_variables();
  for (Objective& o : spec_.objectives) {
    if (!o.feature && o.timed_feature) o.feature = o.timed_feature(timing_);
    DVR_DEMAND(o.feature != nullptr, "objective " << o.name << " without feature");
    const int first = (o.from < 0.0 ? num_slices() - 1 : timing_.slice(o.from)) + std::max(0, o.skip_slices);
    const int last = timing_.slice(o.to);
    if (first <= last) add_objective(o, first, last);
  }
  const int n = num_active();
  if (spec_.control_scale > 0.0 && n > 0) {
    Objective o;
    o.name = timing_.order == 1 ? "control_vel" : "control_acc";
    o.feature = difference(joint_state(n), timing_.order, timing_.tau());
    o.type = RowType::kSumOfSquares;
    o.scale = spec_.control_scale;
    add_objective(o, 0, num_slices() - 1);
  }
  if (spec_.stop_at_end && n > 0) {
    Objective o;
    o.name = "stop_at_end";
    o.feature = difference(joint_state(n), 1, timing_.tau());
    o.type = RowType::kEquality;
    add_objective(o, num_slices() - 1, num_slices() - 1);
  }
  // Pose continuity of every re-attached frame at its switch.
  for (int i = 0; i < num_switches(); ++i) {
    const SwitchInfo& sw = switches_[static_cast<std::size_t>(i)];
    const std::string name = "switch" + std::to_string(i) + "(" + sw.spec.frame + ")";
    add_instance(name, pose_equality(name, sw.frame, sw.frame, 0, 1), {{sw.slice, i}, {sw.slice, i + 1}},
                 RowType::kEquality, 1.0, {}, sw.slice);
  }
  if (spec_.collisions.enabled) {
    build_collisions();
    add_collision_rows(initial_guess(), spec_.collisions.cutoff);
  }
}

void PathProblem::build_modes() {
  const int T = num_slices();
  std::vector<Switch> sorted = spec_.switches;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Switch& a, const Switch& b) { return a.time < b.time; });
  auto mode0 = std::make_unique<Mode>();
  mode0->tree = spec_.tree;
  mode0->q_ref = spec_.start;
  modes_.push_back(std::move(mode0));
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    SwitchInfo info;
    info.spec = sorted[i];
    if (info.spec.name.empty()) info.spec.name = "sw" + std::to_string(i);
    info.slice = std::clamp(timing_.slice(info.spec.time), 0, T - 1);
    const Mode& prev = *modes_.back();
    info.frame = prev.tree.frame_index(info.spec.frame);
    const int parent = prev.tree.frame_index(info.spec.parent);
    auto next = std::make_unique<Mode>();
    next->tree = prev.tree;
    next->q_ref = prev.q_ref;
    info.joint = info.spec.name + ":" + info.spec.frame;
    const geometry::SwitchResult r = next->tree.switch_frame(info.frame, parent, info.spec.type, next->q_ref, info.joint);
    info.dof = r.dof;
    if (info.spec.type == JointType::kPlanar && info.spec.planar_height) {
      const Eigen::Matrix3d& rel = next->tree.frame(info.frame).reference_rotation;
      const double yaw = std::atan2(rel(1, 0), rel(0, 0));
      next->tree.set_planar_support(info.frame, *info.spec.planar_height,
                                    Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    }
    // Initial values of the new joint: no jump from the start, or Switch::initial. The mode's
    // q_ref keeps the no-jump values: it is the reference of later switches (a planar joint
    // takes its height and reference rotation from it).
    info.initial = r.dof > 0 ? Eigen::VectorXd(next->q_ref.segment(r.first_coordinate, r.dof)) : Eigen::VectorXd();
    if (info.spec.initial && r.dof > 0) {
      const Eigen::Isometry3d& rel = *info.spec.initial;
      const geometry::Frame& f = next->tree.frame(info.frame);
      if (info.spec.type == JointType::kFree) {
        // The rotation coordinates are an exponential map around the joint's reference
        // rotation; centring it on the initial guess keeps the optimizer near w = 0, far from
        // the map's singular shell |w| = 2 pi (the no-jump reference can be any rotation away).
        // q_ref keeps describing the no-jump configuration in the recentred joint.
        const Eigen::Matrix3d no_jump = f.reference_rotation;
        Eigen::VectorXd q_init = next->q_ref;
        q_init.segment<3>(r.first_coordinate + 3) = geometry::so3_log(no_jump.transpose() * rel.linear());
        next->tree.recentre_free_joint(info.frame, q_init);
        next->q_ref.segment<3>(r.first_coordinate + 3) =
            geometry::so3_log(next->tree.frame(info.frame).reference_rotation.transpose() * no_jump);
        info.initial.head<3>() = rel.translation();
        info.initial.segment<3>(3).setZero();
      } else if (info.spec.type == JointType::kPlanar) {
        const Eigen::Matrix3d m = rel.linear() * f.reference_rotation.transpose();
        info.initial[0] = rel.translation().x();
        info.initial[1] = rel.translation().y();
        info.initial[2] = std::atan2(m(1, 0), m(0, 0));
      }
    }
    switches_.push_back(info);
    modes_.push_back(std::move(next));
  }
  // Moving switches keep variables up to the next switch of their frame (inclusive) or the end.
  for (std::size_t i = 0; i < switches_.size(); ++i) {
    SwitchInfo& sw = switches_[i];
    if (!sw.spec.moving) continue;
    sw.last_slice = T - 1;
    for (std::size_t j = i + 1; j < switches_.size(); ++j) {
      if (switches_[j].frame == sw.frame) {
        sw.last_slice = switches_[j].slice;
        break;
      }
    }
  }
  for (std::size_t m = 0; m < modes_.size(); ++m) {
    Mode& mode = *modes_[m];
    const int nq = mode.tree.num_coordinates();
    max_coordinates_ = std::max(max_coordinates_, nq);
    mode.active_of.assign(static_cast<std::size_t>(nq), -1);
    mode.switch_of.assign(static_cast<std::size_t>(nq), -1);
    mode.switch_offset.assign(static_cast<std::size_t>(nq), -1);
    for (const std::string& name : spec_.active) {
      const auto c = mode.tree.find_coordinate(name);
      if (!c) {
        throw core::InputError({"", 0, 0, "active"},
                               "unknown joint coordinate '" + name + "'" + (m ? " (removed by a switch?)" : ""));
      }
      mode.active_of[static_cast<std::size_t>(*c)] = static_cast<int>(mode.active.size());
      mode.active.push_back(*c);
    }
    for (int c = 0; c < nq; ++c) {
      const geometry::Frame& f = mode.tree.frame(mode.tree.coordinate(c).frame);
      for (std::size_t i = 0; i < m; ++i) {
        if (f.joint_name == switches_[i].joint) {
          mode.switch_of[static_cast<std::size_t>(c)] = static_cast<int>(i);
          mode.switch_offset[static_cast<std::size_t>(c)] = c - f.q_index;
        }
      }
    }
  }
}

void PathProblem::build_variables() {
  const Mode& m0 = *modes_[0];
  first_slice_variable_ = program_.num_variables();
  for (int t = num_fixed_slices(); t < num_slices(); ++t) {
    for (int j = 0; j < num_active(); ++j) {
      const geometry::Coordinate& c = m0.tree.coordinate(m0.active[static_cast<std::size_t>(j)]);
      program_.add_variable("q" + std::to_string(t) + "/" + c.name, c.lower, c.upper);
    }
  }
  for (std::size_t i = 0; i < switches_.size(); ++i) {
    SwitchInfo& sw = switches_[i];
    if (sw.dof == 0) continue;
    auto it = fixed_.switches.find(static_cast<int>(i));
    if (it != fixed_.switches.end() && !sw.spec.moving) {
      DVR_DEMAND(it->second.size() == sw.dof, "fixed switch " << i << " has " << it->second.size() << " values");
      continue;
    }
    const Mode& m = *modes_[i + 1];
    const int first = m.tree.frame(sw.frame).q_index;
    sw.first_variable = program_.num_variables();
    if (sw.spec.moving) {
      for (int t = sw.slice; t <= sw.last_slice; ++t) {
        for (int d = 0; d < sw.dof; ++d) {
          const geometry::Coordinate& c = m.tree.coordinate(first + d);
          program_.add_variable(sw.spec.name + "@" + std::to_string(t) + "/" + c.name, c.lower, c.upper);
        }
      }
      continue;
    }
    for (int d = 0; d < sw.dof; ++d) {
      const geometry::Coordinate& c = m.tree.coordinate(first + d);
      program_.add_variable(sw.spec.name + "/" + c.name, c.lower, c.upper);
    }
  }
  static const char* kContactNames[6] = {"px", "py", "pz", "fx", "fy", "fz"};
  for (ContactInfo& c : contacts_) {
    c.first_variable = program_.num_variables();
    for (int t = c.t_first; t <= c.t_last; ++t) {
      const std::string prefix = c.spec.name + "@" + std::to_string(t) + "/";
      if (c.stride == 4) {
        for (int d = 0; d < 3; ++d) program_.add_variable(prefix + kContactNames[d]);
        program_.add_variable(prefix + "lambda", 0.0);  // the push: lambda >= 0
        continue;
      }
      for (int d = 0; d < 6; ++d) program_.add_variable(prefix + kContactNames[d]);
    }
  }
}

void PathProblem::build_contacts() {
  const KinematicTree& tree = modes_[0]->tree;
  for (std::size_t i = 0; i < spec_.contacts.size(); ++i) {
    ContactInfo c;
    c.spec = spec_.contacts[i];
    if (c.spec.name.empty()) c.spec.name = "contact" + std::to_string(i);
    c.frame_a = tree.frame_index(c.spec.a);
    c.frame_b = tree.frame_index(c.spec.b);
    if (c.frame_a == c.frame_b) {
      throw core::InputError({"", 0, 0, "contacts"}, c.spec.name + ": frames A and B are both '" + c.spec.a + "'");
    }
    if (c.spec.to >= 0.0 && c.spec.to < c.spec.from) {
      throw core::InputError({"", 0, 0, "contacts"}, c.spec.name + ": empty interval [" + std::to_string(c.spec.from) +
                                                         ", " + std::to_string(c.spec.to) + "]");
    }
    if (c.spec.force_along_normal) {
      if (!c.spec.face) {
        throw core::InputError({"", 0, 0, "contacts"}, c.spec.name + ": a force along the normal needs a face");
      }
      c.stride = 4;
    }
    if (!(c.spec.penetration >= 0.0)) {
      throw core::InputError({"", 0, 0, "contacts"}, c.spec.name + ": penetration must be >= 0 m, got " +
                                                         std::to_string(c.spec.penetration));
    }
    c.t_first = timing_.slice(c.spec.from);
    c.t_last = c.spec.to < 0.0 ? num_slices() - 1 : timing_.slice(c.spec.to);
    if (!tree.frame(c.frame_a).shapes.empty()) c.shape_a = frame_shape(tree, c.frame_a);
    if (!tree.frame(c.frame_b).shapes.empty()) c.shape_b = frame_shape(tree, c.frame_b);
    contacts_.push_back(std::move(c));
  }
}

int PathProblem::contact_variable(int c, int t, int d) const {
  const ContactInfo& info = contacts_[static_cast<std::size_t>(c)];
  if (t < info.t_first || t > info.t_last || d >= info.stride) return -1;
  return info.first_variable + info.stride * (t - info.t_first) + d;
}

Eigen::Matrix<double, 6, 1> PathProblem::contact_values(const std::vector<double>& x, int c, int t) const {
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
  for (int d = 0; d < 6; ++d) {
    const int var = contact_variable(c, t, d);
    if (var >= 0) v[d] = x[static_cast<std::size_t>(var)];
  }
  const ContactInfo& info = contacts_[static_cast<std::size_t>(c)];
  if (info.stride == 4 && v[3] != 0.0) {
    KinematicTree tree;
    Eigen::VectorXd q;
    slice_kinematics(x, t, tree, q);
    v.tail<3>() = v[3] * (tree.pose(info.frame_b).linear() * -info.spec.face->normal);
  }
  return v;
}

bool PathProblem::project_normal_forces(std::vector<double>& x) const {
  bool any = false;
  KinematicTree tree;
  Eigen::VectorXd q;
  for (int c = 0; c < num_contacts(); ++c) {
    const ContactSpec& spec = spec_.contacts[static_cast<std::size_t>(c)];
    if (!spec.normal_force_only || !spec.face || spec.force_along_normal) continue;  // exact already
    const int b = spec_.frame(spec.b);
    for (int t = contact_first_slice(c); t <= contact_last_slice(c); ++t) {
      slice_kinematics(x, t, tree, q);
      const Eigen::Vector3d n = tree.pose(b).linear() * spec.face->normal;
      Eigen::Vector3d f;
      for (int d = 0; d < 3; ++d) f[d] = x[static_cast<std::size_t>(contact_variable(c, t, 3 + d))];
      const Eigen::Vector3d projected = n.dot(f) * n;
      for (int d = 0; d < 3; ++d) x[static_cast<std::size_t>(contact_variable(c, t, 3 + d))] = projected[d];
      any = true;
    }
  }
  return any;
}

int PathProblem::mode_of_slice(int t) const {
  int m = 0;
  for (const SwitchInfo& sw : switches_) {
    if (sw.slice <= t) ++m;
  }
  return m;
}

const KinematicTree& PathProblem::mode_tree(int m) const { return modes_[static_cast<std::size_t>(m)]->tree; }

int PathProblem::slice_variable(int t, int j) const {
  if (t < num_fixed_slices()) return -1;
  return first_slice_variable_ + (t - num_fixed_slices()) * num_active() + j;
}

int PathProblem::switch_variable(int i, int d) const {
  const SwitchInfo& sw = switches_[static_cast<std::size_t>(i)];
  return sw.first_variable < 0 ? -1 : sw.first_variable + d;
}

int PathProblem::switch_variable_at(int i, int d, int t) const {
  const SwitchInfo& sw = switches_[static_cast<std::size_t>(i)];
  if (sw.first_variable < 0) return -1;
  if (!sw.spec.moving) return sw.first_variable + d;
  if (t < sw.slice || t > sw.last_slice) return -1;
  return sw.first_variable + (t - sw.slice) * sw.dof + d;
}

int PathProblem::switch_last_slice(int i) const { return switches_[static_cast<std::size_t>(i)].last_slice; }

int PathProblem::switch_dof(int i) const { return switches_[static_cast<std::size_t>(i)].dof; }

int PathProblem::variable_of(int slice, int mode, int c) const {
  const Mode& m = *modes_[static_cast<std::size_t>(mode)];
  const int nq = m.tree.num_coordinates();
  if (c >= nq) return slice < 0 ? -1 : contact_variable((c - nq) / 6, slice, (c - nq) % 6);
  const int j = m.active_of[static_cast<std::size_t>(c)];
  if (j >= 0) return slice >= 0 ? slice_variable(slice, j) : -1;
  const int i = m.switch_of[static_cast<std::size_t>(c)];
  if (i >= 0) return switch_variable_at(i, m.switch_offset[static_cast<std::size_t>(c)], slice);
  return -1;
}

double PathProblem::constant_of(int slice, int mode, int c) const {
  const Mode& m = *modes_[static_cast<std::size_t>(mode)];
  const int j = m.active_of[static_cast<std::size_t>(c)];
  if (j >= 0) {
    if (slice >= 0 && slice < num_fixed_slices()) return fixed_.slices[static_cast<std::size_t>(slice)][j];
    return spec_.start[modes_[0]->active[static_cast<std::size_t>(j)]];
  }
  const int i = m.switch_of[static_cast<std::size_t>(c)];
  if (i >= 0) {
    auto it = fixed_.switches.find(i);
    if (it != fixed_.switches.end() && !switches_[static_cast<std::size_t>(i)].spec.moving) {
      return it->second[m.switch_offset[static_cast<std::size_t>(c)]];
    }
    return switches_[static_cast<std::size_t>(i)].initial[m.switch_offset[static_cast<std::size_t>(c)]];
  }
  return m.q_ref[c];
}

SliceState& PathProblem::state(int slice, int mode) {
  auto key = std::make_pair(slice, mode);
  auto it = states_.find(key);
  if (it != states_.end()) return *it->second;
  auto s = std::make_unique<SliceState>();
  const Mode& m = *modes_[static_cast<std::size_t>(mode)];
  s->tree = m.tree;
  s->q.resize(m.tree.num_coordinates());
  for (int c = 0; c < s->q.size(); ++c) s->q[c] = constant_of(slice, mode, c);
  s->active = m.active;
  s->contact.setZero(6 * num_contacts());  // constants outside the contact intervals
  s->normal_force_of.assign(static_cast<std::size_t>(num_contacts()), -1);
  for (int c = 0; c < num_contacts(); ++c) {
    const ContactInfo& info = contacts_[static_cast<std::size_t>(c)];
    if (info.stride != 4) continue;
    s->normal_force_of[static_cast<std::size_t>(c)] = static_cast<int>(s->normal_forces.size());
    s->normal_forces.push_back({c, info.frame_b, -info.spec.face->normal, 0.0});
  }
  s->forces_valid = s->normal_forces.empty();
  s->slice = slice;
  s->mode = mode;
  SliceState& ref = *s;
  states_.emplace(key, std::move(s));
  return ref;
}

void PathProblem::add_objective(const Objective& o, int t_first, int t_last) {
  const int n = o.feature->num_states();
  o.feature->reserve(max_coordinates_);
  const std::string name = o.name.empty() ? o.feature->name() : o.name;
  for (int t = t_first; t <= t_last; ++t) {
    std::vector<std::pair<int, int>> keys;
    for (int i = 0; i < n; ++i) {
      const int s = t - n + 1 + i;
      keys.emplace_back(s, s < 0 ? 0 : mode_of_slice(s));
    }
    add_instance(name, o.feature, keys, o.type, o.scale, o.target, t, o.curvature);
  }
}

PathProblem::IntervalCoordinate PathProblem::interval_coordinate(int t, int mode, int c) const {
  IntervalCoordinate ic;
  ic.v0 = variable_of(t, mode, c);
  ic.v1 = variable_of(t + 1, mode, c);
  const Mode& m = *modes_[static_cast<std::size_t>(mode)];
  if (m.active_of[static_cast<std::size_t>(c)] < 0) {
    // A switch coordinate with a variable at one end only (a moving switch's range ends there):
    // it holds that value over the interval.
    if (ic.v0 < 0) ic.v0 = ic.v1;
    if (ic.v1 < 0) ic.v1 = ic.v0;
  }
  ic.c0 = ic.v0 >= 0 ? 0.0 : constant_of(t, mode, c);
  ic.c1 = ic.v1 >= 0 ? 0.0 : constant_of(t + 1, mode, c);
  return ic;
}

SliceState& PathProblem::between_state(int t, int mode, int step, int substeps) {
  const auto key = std::make_tuple(t, step, substeps);
  auto it = between_states_.find(key);
  if (it != between_states_.end()) return *it->second;
  auto s = std::make_unique<SliceState>();
  const Mode& m = *modes_[static_cast<std::size_t>(mode)];
  const double a = static_cast<double>(step) / substeps;
  s->tree = m.tree;
  s->q.resize(m.tree.num_coordinates());
  for (int c = 0; c < s->q.size(); ++c) {
    const IntervalCoordinate ic = interval_coordinate(t, mode, c);
    s->q[c] = (1.0 - a) * ic.c0 + a * ic.c1;  // the variable parts are loaded by the evaluators
  }
  s->active = m.active;
  s->contact.setZero(6 * num_contacts());
  s->normal_force_of.assign(static_cast<std::size_t>(num_contacts()), -1);
  s->slice = t;
  s->mode = mode;
  SliceState& ref = *s;
  between_states_.emplace(key, std::move(s));
  return ref;
}

void PathProblem::add_instance(const std::string& name, const FeaturePtr& feature,
                               const std::vector<std::pair<int, int>>& keys, RowType type, double scale,
                               const Eigen::VectorXd& target, int label_slice, bool curvature,
                               double curvature_slack, const Between* between) {
  feature->reserve(max_coordinates_);
  DVR_DEMAND(target.size() == 0 || target.size() == feature->dim(),
             name << ": target of size " << target.size() << " for a feature of dimension " << feature->dim());
  DVR_DEMAND(!between || keys.size() == 1, name << ": a state between slices is one key");
  const double a = between ? static_cast<double>(between->step) / between->substeps : 0.0;
  // The variables feeding coordinate c of key i with their weights (d coordinate / d variable):
  // one per variable coordinate of a slice; between slices t and t + 1 the two ends, (1 - a)
  // and a (tree coordinates only: collision features read no contact variables).
  struct Feed {
    int variable;
    double weight;
  };
  const int ncv = between ? 0 : 6 * num_contacts();
  auto feeds = [&](std::size_t i, int c, Feed out[2]) {
    const auto& [slice, mode] = keys[i];
    if (!between) {
      out[0] = {variable_of(slice, mode, c), 1.0};
      return out[0].variable >= 0 ? 1 : 0;
    }
    const IntervalCoordinate ic = interval_coordinate(slice, mode, c);
    int n = 0;
    if (ic.v0 >= 0 && ic.v0 == ic.v1) {
      out[n++] = {ic.v0, 1.0};
      return n;
    }
    if (ic.v0 >= 0) out[n++] = {ic.v0, 1.0 - a};
    if (ic.v1 >= 0) out[n++] = {ic.v1, a};
    return n;
  };
  // Local variables: sorted union of every variable feeding the states.
  std::set<int> vars;
  Feed f[2];
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const int nq = modes_[static_cast<std::size_t>(keys[i].second)]->tree.num_coordinates();
    for (int c = 0; c < nq + ncv; ++c) {
      for (int k = feeds(i, c, f) - 1; k >= 0; --k) vars.insert(f[k].variable);
    }
  }
  if (vars.empty()) return;  // nothing to optimize (fixed by a bound level's prefix)
  std::vector<int> variables(vars.begin(), vars.end());
  auto local_of = [&](int v) {
    return static_cast<int>(std::lower_bound(variables.begin(), variables.end(), v) - variables.begin());
  };
  std::vector<SliceState*> states;
  std::vector<std::vector<FeatureEvaluator::Source>> sources;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto& [slice, mode] = keys[i];
    SliceState& s = between ? between_state(slice, mode, between->step, between->substeps) : state(slice, mode);
    states.push_back(&s);
    std::vector<FeatureEvaluator::Source> src;
    for (int c = 0; c < s.num_coordinates() + ncv; ++c) {
      const int n = feeds(i, c, f);
      if (n == 0) continue;
      if (!between || (n == 1 && f[0].weight == 1.0)) {
        src.push_back({c, local_of(f[0].variable)});
        continue;
      }
      const IntervalCoordinate ic = interval_coordinate(slice, mode, c);
      FeatureEvaluator::Source b{c, local_of(f[0].variable)};
      b.weight = f[0].weight;
      if (n == 2) {
        b.local2 = local_of(f[1].variable);
        b.weight2 = f[1].weight;
      }
      b.offset = (ic.v0 < 0 ? (1.0 - a) * ic.c0 : 0.0) + (ic.v1 < 0 ? a * ic.c1 : 0.0);
      src.push_back(b);
    }
    sources.push_back(std::move(src));
  }
  std::vector<solvers::SparsityEntry> sparsity;
  std::vector<FeatureEvaluator::Contribution> contributions;
  std::map<std::pair<int, int>, int> entry_of;
  std::vector<int> deps, contact_deps;
  std::set<std::pair<int, int>> normal_reads;  // (state, SliceState::normal_forces index)
  for (int r = 0; r < feature->dim(); ++r) {
    for (std::size_t i = 0; i < keys.size(); ++i) {
      deps.clear();
      feature->dependencies(*states[i], static_cast<int>(i), r, deps);
      contact_deps.clear();
      feature->contact_dependencies(*states[i], static_cast<int>(i), r, contact_deps);
      const SliceState& st = *states[i];
      for (int k : contact_deps) {
        DVR_DEMAND(k >= 0 && k < ncv, name << " reads contact " << k / 6 << ", declared: " << num_contacts());
        const int n = k % 6 >= 3 ? st.normal_force_of[static_cast<std::size_t>(k / 6)] : -1;
        if (n < 0) {
          deps.push_back(st.num_coordinates() + k);
          continue;
        }
        // A force along a normal: its lambda and the coordinates that turn B.
        const int lambda = st.num_coordinates() + contact_index(k / 6, 3);
        if (variable_of(keys[i].first, keys[i].second, lambda) < 0) continue;  // zero outside the interval
        deps.push_back(lambda);
        frame_dependencies(st.tree, contacts_[static_cast<std::size_t>(k / 6)].frame_b, deps);
        normal_reads.emplace(static_cast<int>(i), n);
      }
      std::sort(deps.begin(), deps.end());
      deps.erase(std::unique(deps.begin(), deps.end()), deps.end());
      for (int c : deps) {
        for (int k = 0, n = feeds(i, c, f); k < n; ++k) {
          const auto key = std::make_pair(r, local_of(f[k].variable));
          auto [it, inserted] = entry_of.emplace(key, static_cast<int>(sparsity.size()));
          if (inserted) sparsity.push_back(key);
          contributions.push_back({it->second, static_cast<int>(i), r, c, f[k].weight});
        }
      }
    }
  }
  const bool constraint = type == RowType::kEquality || type == RowType::kInequality;
  const bool constant_rows = constraint && sparsity.empty();
  std::vector<FeatureEvaluator::NormalRead> reads;
  for (const auto& [state_index, force] : normal_reads) reads.push_back({state_index, force});
  solvers::Evaluator& e = program_.add(std::make_unique<FeatureEvaluator>(
      name + "@" + std::to_string(label_slice), type, feature, std::move(states), std::move(sources),
      std::move(variables), std::move(sparsity), std::move(contributions), scale, target, label_slice,
      curvature && spec_.constraint_curvature && constraint, curvature_slack, std::move(reads)));
  if (constant_rows) constant_evaluators_.emplace_back(&e, label_slice);
}

std::vector<solvers::Violation> PathProblem::constant_violations(double tolerance, int* within_phases) const {
  std::vector<solvers::Violation> out;
  std::vector<double> rows, x;
  if (within_phases) *within_phases = 0;
  for (const auto& [e, slice] : constant_evaluators_) {
    rows.assign(static_cast<std::size_t>(e->num_rows()), 0.0);
    x.assign(static_cast<std::size_t>(std::max(1, e->num_local_variables())), 0.0);  // read by no row
    e->evaluate(x.data(), rows.data(), nullptr);
    for (int r = 0; r < e->num_rows(); ++r) {
      const double v = rows[static_cast<std::size_t>(r)];
      if (e->row_type() == RowType::kEquality ? std::abs(v) > tolerance : v > tolerance) {
        out.push_back({e->row_label(r), e->row_type(), v});
        if (within_phases) {
          const int n = timing_.action_of_slice(slice);
          *within_phases = *within_phases == 0 ? n : std::min(*within_phases, n);
        }
      }
    }
  }
  return out;
}

struct PathProblem::CollisionState {
  std::vector<CollisionCandidates> modes;   // candidate shapes and pairs per mode
  CollisionPolicy policy;                   // which candidate pairs get rows at which slice
  int t_first = 0, t_last = -1;
  std::vector<std::vector<char>> has_row;  // [slice][pair of the slice's mode]
  // Per mode: the candidate shapes in a geometry::CollisionWorld (object id = shape index) with
  // every pair but the candidate pairs excluded, for the broadphase queries of the selection
  // and the re-check, and the candidate pair index of each (shape a, shape b).
  std::vector<std::unique_ptr<geometry::CollisionWorld>> worlds;
  std::vector<std::map<std::pair<int, int>, int>> pair_of_shapes;

  // Poses mode `mode`'s collision world for slice kinematics `tree`.
  geometry::CollisionWorld& posed(int mode, const KinematicTree& tree) const {
    const CollisionCandidates& cand = modes[static_cast<std::size_t>(mode)];
    geometry::CollisionWorld& world = *worlds[static_cast<std::size_t>(mode)];
    for (std::size_t i = 0; i < cand.shapes.size(); ++i) {
      const CollisionShape& shape = cand.shapes[i];
      world.set_pose(static_cast<int>(i), tree.pose(shape.frame) * shape.pose);
    }
    return world;
  }
  // Candidate pairs (indices) of the mode whose world AABBs are closer than `select` at `tree`:
  // the broadphase culls, the AABB distance decides (a conservative selection).
  void near_by_bounds(int mode, const KinematicTree& tree, double select, std::vector<int>& out) const {
    out.clear();
    geometry::CollisionWorld& world = posed(mode, tree);
    std::vector<std::pair<int, int>> found;
    world.candidates(select, &found);
    const auto& index = pair_of_shapes[static_cast<std::size_t>(mode)];
    for (const auto& [a, b] : found) {
      const double d = aabb_distance(world.shape(a).shape().aabb(world.pose(a)), world.shape(b).shape().aabb(world.pose(b)));
      if (d < select) out.push_back(index.at({a, b}));
    }
    std::sort(out.begin(), out.end());
  }
  // Candidate pairs of the mode closer than `limit` (exact signed distance), with the distance.
  void closer_than(int mode, const KinematicTree& tree, double limit, std::vector<std::pair<int, double>>& out) const {
    out.clear();
    std::vector<geometry::CollisionWorld::PairDistance> found;
    posed(mode, tree).query(limit, &found);
    const auto& index = pair_of_shapes[static_cast<std::size_t>(mode)];
    for (const auto& f : found) out.emplace_back(index.at({f.a, f.b}), f.result.distance);
  }
};

PathProblem::~PathProblem() = default;

void PathProblem::build_collisions() {
  const CollisionSpec& cs = spec_.collisions;
  collisions_ = std::make_unique<CollisionState>();
  CollisionState& c = *collisions_;
  CollisionShapeCache cache;
  for (const auto& m : modes_) {
    c.modes.push_back(collision_candidates(m->tree, cs, cache));
    const CollisionCandidates& cand = c.modes.back();
    auto world = std::make_unique<geometry::CollisionWorld>();
    const int n = static_cast<int>(cand.shapes.size());
    for (int i = 0; i < n; ++i) {
      world->add(cand.shapes[static_cast<std::size_t>(i)].name + "#" + std::to_string(i),
                 cand.shapes[static_cast<std::size_t>(i)].shape, Eigen::Isometry3d::Identity());
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) world->exclude_pair(i, j);
    }
    std::map<std::pair<int, int>, int> index;
    for (std::size_t p = 0; p < cand.pairs.size(); ++p) {
      const int a = std::min(cand.pairs[p].a, cand.pairs[p].b), b = std::max(cand.pairs[p].a, cand.pairs[p].b);
      world->include_pair(a, b);
      index[{a, b}] = static_cast<int>(p);
    }
    c.worlds.push_back(std::move(world));
    c.pair_of_shapes.push_back(std::move(index));
  }
  std::vector<const KinematicTree*> trees;
  for (const auto& m : modes_) trees.push_back(&m->tree);
  std::vector<CollisionPolicy::SwitchEvent> events;
  for (const SwitchInfo& sw : switches_) events.push_back({sw.frame, sw.slice});
  std::vector<CollisionPolicy::ContactWindow> windows;
  for (const ContactInfo& ci : contacts_) windows.push_back({ci.frame_a, ci.frame_b, ci.t_first, ci.t_last, ci.spec.penetration});
  c.policy = CollisionPolicy(cs, trees, events, timing_, std::move(windows));
  c.t_first = cs.from < 0.0 ? num_slices() - 1 : timing_.slice(cs.from);
  c.t_last = timing_.slice(cs.to);
  c.has_row.resize(static_cast<std::size_t>(num_slices()));
  for (int t = c.t_first; t <= c.t_last; ++t) {
    c.has_row[static_cast<std::size_t>(t)].assign(c.modes[static_cast<std::size_t>(mode_of_slice(t))].pairs.size(), 0);
  }
}

void PathProblem::add_collision_instance(int t, const std::vector<int>& pairs) {
  // One evaluator per pair: its finite-difference curvature then perturbs only the coordinates of
  // the pair's two chains and re-evaluates only its own distance, and its Hessian block couples
  // only those coordinates (one evaluator for all pairs of a slice perturbed the union of every
  // pair's coordinates and recomputed every distance for each: docs/benchmarks.md).
  for (int p : pairs) {
    collisions_->has_row[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)] = 1;
    add_pair_row(t, p, nullptr, spec_.collisions.margin);
  }
  num_collision_rows_ += static_cast<int>(pairs.size());
}

void PathProblem::add_pair_row(int t, int p, const Between* between, double margin) {
  const int m = mode_of_slice(t);
  const CollisionCandidates& cand = collisions_->modes[static_cast<std::size_t>(m)];
  const CollisionCandidates::Pair& pair = cand.pairs[static_cast<std::size_t>(p)];
  const std::string name = between ? "collision_between" : "collision";
  std::vector<CollisionShape> shapes{cand.shapes[static_cast<std::size_t>(pair.a)],
                                     cand.shapes[static_cast<std::size_t>(pair.b)]};
  auto f = std::make_shared<CollisionFeature>(name, std::move(shapes), std::vector<std::pair<int, int>>{{0, 1}},
                                              margin, std::numeric_limits<double>::infinity());
  add_instance(name, f, {{t, m}}, RowType::kInequality, 1.0, {}, t, spec_.collisions.curvature,
               spec_.collisions.curvature_slack, between);
}

int PathProblem::add_collision_rows(const std::vector<double>& x, double select) {
  if (!collisions_) return 0;
  const CollisionState& c = *collisions_;
  KinematicTree tree;
  Eigen::VectorXd q;
  int added = 0;
  std::vector<int> pairs;
  std::vector<int> near;
  for (int t = c.t_first; t <= c.t_last; ++t) {
    slice_kinematics(x, t, tree, q);
    c.near_by_bounds(mode_of_slice(t), tree, select, near);
    pairs.clear();
    for (int p : near) {
      if (!c.has_row[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)] &&
          c.policy.allowed(t, mode_of_slice(t), c.modes[static_cast<std::size_t>(mode_of_slice(t))], p)) {
        pairs.push_back(p);
      }
    }
    added += static_cast<int>(pairs.size());
    add_collision_instance(t, pairs);
  }
  return added;
}

std::vector<PathProblem::CollisionViolation> PathProblem::collision_violations(const std::vector<double>& x,
                                                                               double tolerance) const {
  std::vector<CollisionViolation> out;
  if (!collisions_) return out;
  const CollisionState& c = *collisions_;
  const double limit = spec_.collisions.margin - tolerance;
  KinematicTree tree;
  Eigen::VectorXd q;
  std::vector<std::pair<int, double>> near;
  for (int t = c.t_first; t <= c.t_last; ++t) {
    slice_kinematics(x, t, tree, q);
    const CollisionCandidates& cand = c.modes[static_cast<std::size_t>(mode_of_slice(t))];
    c.closer_than(mode_of_slice(t), tree, limit, near);
    for (const auto& [p, d] : near) {
      if (!c.policy.allowed(t, mode_of_slice(t), cand, p)) continue;
      out.push_back({t, pair_name(cand, p), d, c.has_row[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)] != 0});
    }
  }
  return out;
}

std::vector<PathProblem::CollisionViolation> PathProblem::between_slice_collisions(const std::vector<double>& x,
                                                                                   int substeps, double limit,
                                                                                   int contact_substeps,
                                                                                   bool every_point) const {
  std::vector<CollisionViolation> out;
  if (contact_substeps == 0) contact_substeps = substeps;
  if (!collisions_ || (substeps < 2 && contact_substeps < 2)) return out;
  const CollisionState& c = *collisions_;
  KinematicTree tree;
  Eigen::VectorXd q0, q1, q;
  std::vector<std::pair<int, double>> near;
  struct Worst {
    double distance;
    int step, substeps;
  };
  std::map<int, Worst> worst;  // pair -> its closest point in this interval
  std::vector<std::pair<int, Worst>> points;  // every_point: (pair, point) entering or leaving a contact
  std::vector<std::optional<CollisionPolicy::BetweenRule>> rules;  // per pair of the interval's mode
  for (int t = std::max(c.t_first, 0); t < c.t_last; ++t) {
    const int mode = mode_of_slice(t);
    const bool same_mode = mode_of_slice(t + 1) == mode;
    const Mode& m = *modes_[static_cast<std::size_t>(mode)];
    const int nq = m.tree.num_coordinates();
    q0.resize(nq);
    q1.resize(nq);
    for (int k = 0; k < nq; ++k) {
      const IntervalCoordinate ic = interval_coordinate(t, mode, k);
      q0[k] = ic.v0 >= 0 ? x[static_cast<std::size_t>(ic.v0)] : ic.c0;
      q1[k] = ic.v1 >= 0 ? x[static_cast<std::size_t>(ic.v1)] : ic.c1;
    }
    const CollisionCandidates& cand = c.modes[static_cast<std::size_t>(mode)];
    tree = m.tree;
    worst.clear();
    points.clear();
    rules.assign(cand.pairs.size(), std::nullopt);
    // The points of one grid of the interval, for the pairs entering or leaving a contact here
    // (contact_ends) or the others.
    auto scan = [&](int n, bool contact_ends, bool others) {
      for (int i = 1; i < n; ++i) {
        const double a = static_cast<double>(i) / n;
        q = (1.0 - a) * q0 + a * q1;
        tree.forward(q);
        c.closer_than(mode, tree, limit, near);
        for (const auto& [p, d] : near) {
          auto& rule = rules[static_cast<std::size_t>(p)];
          if (!rule) rule = c.policy.between(t, same_mode, mode, cand, p);
          if (!rule->checked || !(rule->contact_end ? contact_ends : others)) continue;
          // Coming to or leaving a contact of the pair: the limit without the margin, down to the
          // contact's penetration (CollisionPolicy::between).
          if (rule->contact_end && d >= std::min(limit, 0.0) - rule->penetration) continue;
          if (every_point && rule->contact_end) {
            points.push_back({p, {d, i, n}});
            continue;
          }
          auto it = worst.find(p);
          if (it == worst.end() || d < it->second.distance) worst[p] = {d, i, n};
        }
      }
    };
    bool contact_end = false;
    for (const ContactInfo& ci : contacts_) contact_end = contact_end || t + 1 == ci.t_first || t == ci.t_last;
    if (!contact_end || contact_substeps == substeps) {
      scan(substeps, contact_end, true);
    } else {
      scan(substeps, false, true);
      scan(contact_substeps, true, false);
    }
    points.insert(points.end(), worst.begin(), worst.end());
    for (const auto& [p, w] : points) {
      CollisionViolation v;
      v.slice = t;
      v.pair = pair_name(cand, p);
      v.distance = w.distance;
      v.has_row = between_rows_.count({t, w.step, w.substeps, v.pair}) != 0;
      v.fraction = static_cast<double>(w.step) / w.substeps;
      v.substeps = w.substeps;
      out.push_back(std::move(v));
    }
  }
  return out;
}

int PathProblem::add_between_slice_rows(const std::vector<CollisionViolation>& points) {
  if (!collisions_) return 0;
  const CollisionState& c = *collisions_;
  int added = 0;
  for (const CollisionViolation& v : points) {
    if (v.slice < std::max(c.t_first, 0) || v.slice >= c.t_last || v.substeps < 2) continue;
    const int step = static_cast<int>(std::lround(v.fraction * v.substeps));
    if (step < 1 || step >= v.substeps) continue;
    const int mode = mode_of_slice(v.slice);
    const CollisionCandidates& cand = c.modes[static_cast<std::size_t>(mode)];
    const int p = find_pair(cand, v.pair);
    if (p < 0) continue;
    const CollisionPolicy::BetweenRule rule = c.policy.between(v.slice, mode_of_slice(v.slice + 1) == mode, mode, cand, p);
    if (!rule.checked || !between_rows_.insert({v.slice, step, v.substeps, v.pair}).second) continue;
    const Between between{step, v.substeps};
    add_pair_row(v.slice, p, &between, rule.contact_end ? -rule.penetration : spec_.collisions.margin);
    ++added;
  }
  num_collision_rows_ += added;
  return added;
}

int PathProblem::add_collision_rows(const std::vector<CollisionViolation>& list) {
  if (!collisions_) return 0;
  const CollisionState& c = *collisions_;
  std::map<int, std::vector<int>> by_slice;
  for (const CollisionViolation& v : list) {
    if (v.slice < c.t_first || v.slice > c.t_last) continue;
    const CollisionCandidates& cand = c.modes[static_cast<std::size_t>(mode_of_slice(v.slice))];
    const int p = find_pair(cand, v.pair);
    if (p < 0 || c.has_row[static_cast<std::size_t>(v.slice)][static_cast<std::size_t>(p)]) continue;
    auto& list_t = by_slice[v.slice];
    if (std::find(list_t.begin(), list_t.end(), p) == list_t.end()) list_t.push_back(p);
  }
  int added = 0;
  for (const auto& [t, pairs] : by_slice) {
    added += static_cast<int>(pairs.size());
    add_collision_instance(t, pairs);
  }
  return added;
}

std::vector<double> PathProblem::initial_guess() const { return interpolated_guess({}, {}); }

std::vector<double> PathProblem::interpolated_guess(
    const std::vector<Eigen::VectorXd>& keys, const std::map<int, Eigen::VectorXd>& switches,
    const std::map<int, std::vector<std::pair<double, Eigen::VectorXd>>>& switch_keys, int keys_per_phase) const {
  DVR_DEMAND(keys_per_phase >= 1, "keys_per_phase " << keys_per_phase);
  std::vector<double> x(static_cast<std::size_t>(program_.num_variables()), 0.0);
  const Mode& m0 = *modes_[0];
  Eigen::VectorXd start(num_active());
  for (int j = 0; j < num_active(); ++j) start[j] = spec_.start[m0.active[static_cast<std::size_t>(j)]];
  const int S = timing_.steps_per_phase;
  for (int t = num_fixed_slices(); t < num_slices(); ++t) {
    Eigen::VectorXd q = start;
    if (!keys.empty()) {
      // Slice t ends at phase time u = (t + 1) / S; key j is reached at (j + 1) / K: the
      // segment with j / K < u <= (j + 1) / K, in integers j = ceil((t + 1) K / S) - 1.
      const int K = keys_per_phase;
      const int j = std::min(((t + 1) * K + S - 1) / S - 1, static_cast<int>(keys.size()) - 1);
      const Eigen::VectorXd& from = j == 0 ? start : keys[static_cast<std::size_t>(j - 1)];
      const Eigen::VectorXd& to = keys[static_cast<std::size_t>(j)];
      const double a = std::clamp((double(t + 1) * K / S - j), 0.0, 1.0);
      q = (1.0 - a) * from + a * to;
    }
    for (int j = 0; j < num_active(); ++j) x[static_cast<std::size_t>(slice_variable(t, j))] = q[j];
  }
  for (int i = 0; i < num_switches(); ++i) {
    if (switch_variable(i, 0) < 0) continue;
    auto it = switches.find(i);
    const SwitchInfo& sw = switches_[static_cast<std::size_t>(i)];
    const Eigen::VectorXd& init = sw.initial;
    const int t_last = sw.spec.moving ? sw.last_slice : sw.slice;
    // Control points (slice, value) of a moving switch with phase-end keys; else one constant.
    std::vector<std::pair<int, Eigen::VectorXd>> points{{sw.slice, it != switches.end() ? it->second : init}};
    const auto k = switch_keys.find(i);
    if (sw.spec.moving && k != switch_keys.end()) {
      points.front().second = init;
      for (const auto& [time, value] : k->second) {
        const int at = timing_.slice(time);
        if (at > points.back().first && at <= t_last) points.emplace_back(at, value);
      }
    }
    std::size_t seg = 0;
    for (int t = sw.slice; t <= t_last; ++t) {
      while (seg + 1 < points.size() && points[seg + 1].first <= t) ++seg;
      Eigen::VectorXd v = points[seg].second;
      if (seg + 1 < points.size()) {
        const double a = double(t - points[seg].first) / (points[seg + 1].first - points[seg].first);
        v = (1.0 - a) * points[seg].second + a * points[seg + 1].second;
      }
      for (int d = 0; d < switch_dof(i); ++d) x[static_cast<std::size_t>(switch_variable_at(i, d, t))] = v[d];
    }
  }
  KinematicTree tree;
  Eigen::VectorXd q;
  for (int c = 0; c < num_contacts(); ++c) {
    const ContactInfo& info = contacts_[static_cast<std::size_t>(c)];
    for (int t = info.t_first; t <= info.t_last; ++t) {
      slice_kinematics(x, t, tree, q);
      Eigen::Vector3d pa = tree.pose(info.frame_a).translation(), pb = tree.pose(info.frame_b).translation();
      if (info.shape_a && info.shape_b) {
        const geometry::DistanceResult r =
            geometry::signed_distance(info.shape_a->shape, tree.pose(info.frame_a) * info.shape_a->pose,
                                      info.shape_b->shape, tree.pose(info.frame_b) * info.shape_b->pose);
        pa = r.point_a;
        pb = r.point_b;
      }
      const Eigen::Vector3d p = 0.5 * (pa + pb);
      for (int d = 0; d < 3; ++d) x[static_cast<std::size_t>(contact_variable(c, t, d))] = p[d];
    }
  }
  return x;
}

Eigen::VectorXd PathProblem::joints(const std::vector<double>& x, int t) const {
  Eigen::VectorXd q(num_active());
  for (int j = 0; j < num_active(); ++j) {
    const int v = t >= 0 ? slice_variable(t, j) : -1;
    q[j] = v >= 0 ? x[static_cast<std::size_t>(v)] : constant_of(t, 0, modes_[0]->active[static_cast<std::size_t>(j)]);
  }
  return q;
}

Eigen::VectorXd PathProblem::switch_values(const std::vector<double>& x, int i) const {
  return switch_values_at(x, i, switch_slice(i));
}

Eigen::VectorXd PathProblem::switch_values_at(const std::vector<double>& x, int i, int t) const {
  Eigen::VectorXd v(switch_dof(i));
  const Mode& own = *modes_[static_cast<std::size_t>(i) + 1];
  const int first = own.tree.frame(switches_[static_cast<std::size_t>(i)].frame).q_index;
  for (int d = 0; d < switch_dof(i); ++d) {
    const int var = switch_variable_at(i, d, t);
    v[d] = var >= 0 ? x[static_cast<std::size_t>(var)] : constant_of(0, i + 1, first + d);
  }
  return v;
}

void PathProblem::slice_kinematics(const std::vector<double>& x, int t, KinematicTree& tree, Eigen::VectorXd& q) const {
  const int mode = t < 0 ? 0 : mode_of_slice(t);
  const Mode& m = *modes_[static_cast<std::size_t>(mode)];
  tree = m.tree;
  q.resize(m.tree.num_coordinates());
  for (int c = 0; c < q.size(); ++c) {
    const int v = variable_of(t, mode, c);
    q[c] = v >= 0 ? x[static_cast<std::size_t>(v)] : constant_of(t, mode, c);
  }
  tree.forward(q);
}

long PathProblem::forward_count() const {
  long n = 0;
  for (const auto& [key, s] : states_) n += s->forward_count;
  for (const auto& [key, s] : between_states_) n += s->forward_count;
  return n;
}

int PathProblem::num_slice_states() const { return static_cast<int>(states_.size()); }

}  // namespace dvr::motion
