// KOMO-style path optimization problem: a world (kinematic tree and start configuration), a
// timing, objectives (feature x slice interval x row type x scale x target) and kinematic
// switches, assembled into a solvers::Program.
//
// Variable layout (see docs/architecture.md): for every free slice t = F .. T-1 (F = number of
// slices fixed by a FixedPrefix, 0 for a full problem) one block of the `active` joint
// coordinates, slice-major ("q<t>/<joint>"); then one block per kinematic switch with the
// coordinates of its new joint ("sw<i>/<coordinate>"), held constant over the whole mode (it is
// one variable block, not a per-slice copy); then, for every declared contact c (PathSpec::
// contacts, motion/contact.h) and every slice t of its interval, 6 contact variables
// ("<contact>@<t>/px" .. "/fz": the PoA p in world coordinates and the force f of A on B; 4,
// "/px" .. "/pz" and "/lambda" >= 0, for a ContactSpec::force_along_normal contact),
// unbounded but for lambda. Contact slices of a FixedPrefix stay free (the prefix fixes joints only). Without
// contacts the layout is exactly the joint and switch blocks. The k prefix slices -k .. -1 hold the start.
// Coordinates that are neither active nor created by a switch (objects at rest, fingers) are
// constants at the start value.
//
// Modes: mode m is the tree after the first m switches (sorted by time); slice t is in mode
// (number of switches whose first slice is <= t). At a switch the re-attached frame's world pose
// is continuous: at the switch slice, its pose in the new mode equals its pose under the old
// mode's joint (6 equality rows "switch<i>(<frame>)"), which is what makes a grasp pose or a
// placement a function of the gripper configuration at the switch.
//
// Evaluation: one SliceState (tree copy + q) per (slice, mode) is shared by every evaluator that
// reads it; its FK runs once per change of its variables. Not thread-safe: one solve at a time
// per PathProblem. The Jacobian sparsity is exact: an entry exists only where a feature row's
// frames depend on a variable (tree ancestry), so it follows the k-order Markov structure.
// Throws core::InputError for unknown frame or coordinate names and invalid timings.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/kinematics.h"
#include "motion/contact.h"
#include "motion/feature.h"
#include "motion/features.h"
#include "motion/timing.h"
#include "solvers/solver.h"
#include "solvers/program.h"

namespace dvr::motion {

struct Objective {
  std::string name;             // evaluator / row label prefix; defaults to the feature's name
  FeaturePtr feature;
  double from = 0.0;            // phase time of the first slice
  double to = -1.0;             // phase time of the last slice (< 0: the end)
  solvers::RowType type = solvers::RowType::kSumOfSquares;
  double scale = 1.0;           // row = scale * (feature - target)
  Eigen::VectorXd target;       // empty: zero
  // Slices skipped after slice(from) (none left: no rows), e.g. for a k-order difference of
  // contact variables, which are constants outside their contact's interval.
  int skip_slices = 0;
  // Second derivatives of these rows for Newton-type backends when they are constraints and
  // PathSpec::constraint_curvature is on. Off for rows whose Jacobian is not smooth where they
  // are active (e.g. distances to a box at its edges), where finite differences of it give
  // curvature spikes instead of curvature.
  bool curvature = true;
  // Built by the path problem from its timing when `feature` is null (features whose rows
  // depend on tau, e.g. motion/quasi_static.h, in specs written before the timing is known).
  std::function<FeaturePtr(const Timing&)> timed_feature;
};

struct Switch {
  std::string name;             // defaults to "sw<i>"
  double time = 1.0;            // phase time; slice(time) is the first slice of the new mode
  std::string frame;            // the frame re-attached (with its subtree)
  std::string parent;           // its new parent
  geometry::JointType type = geometry::JointType::kFree;
  // Initial guess for the new joint: the child's pose relative to the new parent. Without it the
  // joint starts where the start configuration puts the frame (no jump).
  std::optional<Eigen::Isometry3d> initial;
  // Planar switches: the object's origin this high above the new parent's x-y plane, upright
  // (its z along the parent's z, the yaw of its pose at the reference configuration kept).
  // Without it the plane and rotation are those of the reference configuration (the height the
  // object started at relative to the new parent).
  std::optional<double> planar_height;
  // Moving switches: the new joint's coordinates are variables at every slice from the switch
  // slice up to and including the slice of the next switch of the same frame (its pose
  // continuity row reads them there), or the last slice: an object that moves within the mode,
  // e.g. pushed across the table under contact forces (motion/quasi_static.h). Otherwise the
  // joint is one variable block, constant over the mode. Bound levels never fix a moving
  // switch (FixedPrefix::switches entries for it are ignored).
  bool moving = false;
};

// Which shapes are checked against which (pair classes: motion/collisions.h; per-slice rules,
// contacts included: motion/collision_policy.h).
struct CollisionSpec {
  bool enabled = false;
  double margin = 0.01;   // m
  double cutoff = 0.15;   // m; selection distance: an allowed pair closer than this at the
                          // selection configuration gets a row (see add_collision_rows)
  std::vector<std::string> robot_roots;  // one frame per robot (its base link)
  std::vector<std::string> grippers;     // one frame per robot (the hand); its subtree is the gripper
  std::vector<std::string> objects;      // movable objects (frames with shapes)
  double from = 0.0, to = -1.0;          // phase interval
  // Pair classes that get rows (robot vs static shapes and held objects vs static shapes always
  // do): robot vs other robot, robot links (gripper included) vs objects, objects vs objects. The
  // key-configuration bounds choose a subset (motion/bounds.h).
  bool robot_robot = true;
  bool robot_object = true;
  bool object_object = true;
  // Finite-difference second derivatives of the collision rows too (see
  // PathSpec::constraint_curvature); costs one row evaluation per variable of a slice.
  bool curvature = true;
  // With curvature: a row whose distance at the Hessian's point exceeds margin + curvature_slack
  // (m) adds no second derivatives. Such a row is inactive; at a solution its multiplier is zero,
  // so its curvature term vanishes there and the Newton steps near the solution are unchanged.
  // +inf: every row always (BoundOptions::collision_curvature_slack).
  double curvature_slack = std::numeric_limits<double>::infinity();
  // Motion between the slices (BoundOptions::collision_between_substeps): 0 or 1 off; n >= 2
  // checks each interval at n - 1 interior points after a solve, where solve_path adds rows
  // for the pairs it finds within the margin (PathProblem::add_between_slice_rows) and declares
  // a path that still penetrates there infeasible.
  int between_substeps = 0;
  // Intervals that enter or leave a declared contact (ContactSpec::penetration) are checked at
  // this many substeps instead (BoundOptions::collision_contact_substeps); 0: between_substeps.
  // The part comes to the touch at the interval's end, so a coarse grid misses it sinking in
  // just before.
  int contact_substeps = 0;
  // Re-solves after adding rows for pairs found within the margin (BoundOptions::collision_rounds).
  int rounds = 3;
  // Each re-solve starts from the last solve's multipliers too, the added rows' at 0, with
  // backends that take them (BoundOptions::collision_round_duals).
  bool round_duals = false;
};

struct PathSpec {
  geometry::KinematicTree tree;
  Eigen::VectorXd start;                 // tree coordinates at the start
  std::vector<std::string> active;       // coordinate names optimized at every slice
  std::vector<Objective> objectives;
  std::vector<Switch> switches;
  double control_scale = 1.0;            // scale of the k-order control cost rows (0: none)
  bool stop_at_end = true;               // zero velocity at the last slice (equality)
  // Second derivatives (finite differences of the analytic Jacobians) of the equality and
  // inequality rows for Newton-type backends (Ipopt's default Hessian is Gauss-Newton on the cost
  // plus what evaluators supply). Off: Gauss-Newton only, for every row. On, the collision rows
  // also need CollisionSpec::curvature and an objective's rows its Objective::curvature.
  bool constraint_curvature = true;
  CollisionSpec collisions;
  // Contacts (motion/contact.h): per-slice PoA and force variables over each interval; inside it
  // the avoidance rows between the shapes of the two frames are dropped (motion/collision_policy.h).
  // The contact features are objectives like any other (they name the contact by its index here).
  std::vector<ContactSpec> contacts;

  // Convenience: adds an objective and returns it for further edits.
  Objective& add(std::string name, FeaturePtr feature, double from, double to, solvers::RowType type,
                 double scale = 1.0, Eigen::VectorXd target = {});
  int frame(const std::string& name) const { return tree.frame_index(name); }
};

// Slices and switch blocks held fixed (bound levels): active joints of slices 0 .. F-1 and the
// coordinates of some switches' joints, by switch index.
struct FixedPrefix {
  std::vector<Eigen::VectorXd> slices;
  std::map<int, Eigen::VectorXd> switches;
};

class PathProblem {
 public:
  PathProblem(const PathSpec& spec, const Timing& timing, const FixedPrefix& fixed = {});
  ~PathProblem();
  PathProblem(const PathProblem&) = delete;
  PathProblem& operator=(const PathProblem&) = delete;

  const solvers::Program& program() const { return program_; }
  const Timing& timing() const { return timing_; }
  const PathSpec& spec() const { return spec_; }
  int num_slices() const { return timing_.num_slices(); }
  int num_active() const { return static_cast<int>(spec_.active.size()); }
  int num_fixed_slices() const { return static_cast<int>(fixed_.slices.size()); }
  int num_switches() const { return static_cast<int>(switches_.size()); }
  int num_modes() const { return static_cast<int>(modes_.size()); }
  // First slice of switch i's mode (switches sorted by time), and its spec.
  int switch_slice(int i) const { return switches_[static_cast<std::size_t>(i)].slice; }
  const Switch& switch_spec(int i) const { return switches_[static_cast<std::size_t>(i)].spec; }
  int mode_of_slice(int t) const;
  const geometry::KinematicTree& mode_tree(int m) const;

  // Global variable of active joint j at slice t (-1 when fixed), and of coordinate d of switch i.
  int slice_variable(int t, int j) const;
  // For a moving switch: the variable at its switch slice (switch_variable_at for other slices).
  int switch_variable(int i, int d) const;
  // Variable of coordinate d of switch i at slice t (-1 when fixed or outside a moving switch's
  // slices); for a constant switch the same variable at every slice of its mode.
  int switch_variable_at(int i, int d, int t) const;
  // Last slice with variables of a moving switch (see Switch::moving); -1 for a constant one.
  int switch_last_slice(int i) const;
  int switch_dof(int i) const;

  // Contacts: number, slice interval of contact c, and the global variable of its value d (0-2:
  // PoA, 3-5: force; for a force along the normal 3 is lambda and 4-5 have none) at slice t (-1
  // outside the interval).
  int num_contacts() const { return static_cast<int>(contacts_.size()); }
  int contact_first_slice(int c) const { return contacts_[static_cast<std::size_t>(c)].t_first; }
  int contact_last_slice(int c) const { return contacts_[static_cast<std::size_t>(c)].t_last; }
  int contact_variable(int c, int t, int d) const;
  // PoA (rows 0-2) and force (rows 3-5, world; lambda n_in for a force along the normal) of
  // contact c at slice t under x (zero outside the interval).
  Eigen::Matrix<double, 6, 1> contact_values(const std::vector<double>& x, int c, int t) const;
  // Replaces the force of every ContactSpec::normal_force_only contact, at every slice of its
  // interval, by its component along the face normal at that slice (the face's normal turned by
  // B's pose under x): f <- (n . f) n. The tangential rows only hold to the feasibility
  // tolerance (1e-3 N against forces of about 0.1 N); afterwards they are zero up to rounding,
  // and the other rows move by at most the tangential part removed. Returns whether a contact
  // was projected. The caller checks the projected point again (motion/bounds.cc).
  bool project_normal_forces(std::vector<double>& x) const;

  // Initial guess: every free slice at the start configuration (or `keys` interpolated, see
  // below), switch blocks at their Switch::initial or no-jump values.
  std::vector<double> initial_guess() const;
  // Linear interpolation of key configurations: keys_per_phase keys per phase, key j (active
  // joints) reached at phase time (j + 1) / keys_per_phase (keys_per_phase 1: keys[p] at the end
  // of phase p), starting from the start; switch blocks from `switches` (by switch index) where
  // given (a moving switch: the same values at every slice of its range), or, for a moving
  // switch with `switch_keys` ((phase time, value) pairs), piecewise linear from its
  // Switch::initial (or no-jump) value at its first slice through the pairs whose slices lie
  // inside its range. Contact variables: the PoA midway between the closest points of the two
  // frames' shapes (between the frame origins when one has no shape) at the guessed slice, force 0.
  std::vector<double> interpolated_guess(
      const std::vector<Eigen::VectorXd>& keys, const std::map<int, Eigen::VectorXd>& switches,
      const std::map<int, std::vector<std::pair<double, Eigen::VectorXd>>>& switch_keys = {},
      int keys_per_phase = 1) const;

  // Active joints of slice t (t >= -order) under solution x, and switch i's coordinates.
  Eigen::VectorXd joints(const std::vector<double>& x, int t) const;
  // (A moving switch's at its switch slice; switch_values_at for slice t of its range.)
  Eigen::VectorXd switch_values(const std::vector<double>& x, int i) const;
  Eigen::VectorXd switch_values_at(const std::vector<double>& x, int i, int t) const;
  // Full tree configuration of slice t in its mode; `tree` receives a copy of the mode tree with
  // forward kinematics run.
  void slice_kinematics(const std::vector<double>& x, int t, geometry::KinematicTree& tree,
                        Eigen::VectorXd& q) const;
  // Collision rows: for every slice of the collision interval, each allowed pair (see
  // motion/collision_policy.h) that is not yet a row and whose signed distance at configuration x is
  // below `select` (found through the geometry::CollisionWorld broadphase of the mode, which
  // culls far pairs by their inflated bounding boxes before any exact distance) becomes one
  // inequality row margin - d <= 0 with the exact signed distance d
  // (no cut-off: the row set is fixed during a solve, which keeps the rows smooth). The
  // constructor calls it once at initial_guess() with CollisionSpec::cutoff when collisions are
  // enabled. Returns the number of rows added. Set-up cost (FK and AABBs of every slice).
  int add_collision_rows(const std::vector<double>& x, double select);
  struct CollisionViolation {
    int slice = 0;
    std::string pair;       // "frame/shape,frame/shape"
    double distance = 0.0;  // signed, m
    bool has_row = false;   // the pair is a row of the program
    double fraction = 0.0;  // between_slice_collisions: the point slice + fraction, in (0, 1)
    int substeps = 0;       // between_slice_collisions: fraction = step / substeps
  };
  // Every allowed pair closer than margin - tolerance at x (exact distances, through the same
  // broadphase; for the re-check after a solve and for reports).
  std::vector<CollisionViolation> collision_violations(const std::vector<double>& x, double tolerance) const;
  // The motion between the slices, which the rows do not see: each interval (t, t + 1) of the
  // collision interval at `substeps` - 1 evenly spaced interior points. At each point the tree of
  // slice t's mode takes the coordinates interpolated linearly between slice t's and slice t + 1's,
  // both read in that mode (an object picked up at t + 1 stays at rest until then, one placed at
  // t + 1 moves with its gripper until then); the pairs are those allowed at slice t and, when
  // t + 1 has the same mode, at t + 1 too (CollisionPolicy::between). Returns, per interval and
  // pair, the point of least signed distance when that distance is below `limit` (m), with
  // `slice` = t and `fraction` in (0, 1). An interval that enters or leaves a declared contact of
  // the pair is checked instead below min(limit, 0) - the contact's penetration
  // (ContactSpec::penetration): the part comes to the touch there, and no margin applies; one
  // inside a contact is not checked. Intervals entering or leaving a contact are checked for
  // those pairs at `contact_substeps` instead (0: `substeps`). With `every_point`, such a pair
  // gives every point below its limit instead of the closest (the rows of solve_path's collision
  // rounds: one row at the closest point moved the blade's dip to the next point, one per round).
  // Empty without collisions or for both substeps < 2.
  std::vector<CollisionViolation> between_slice_collisions(const std::vector<double>& x, int substeps,
                                                           double limit, int contact_substeps = 0,
                                                           bool every_point = false) const;
  // Rows between slices: each listed point of between_slice_collisions (slice t, pair, fraction
  // k / substeps, its own `substeps`) becomes the row margin - d <= 0 of that pair at the
  // configuration interpolated there, which reads the variables of slices t and t + 1 with the
  // weights 1 - k / substeps and k / substeps; in an interval that enters or leaves a contact of the pair, the row is
  // -penetration - d <= 0. A point that has its row already, or whose pair is not checked there,
  // is skipped. Returns the number added.
  int add_between_slice_rows(const std::vector<CollisionViolation>& points);
  int num_between_slice_rows() const { return static_cast<int>(between_rows_.size()); }
  // Adds rows for the listed pairs (by slice and name) that have none. Returns the number added.
  int add_collision_rows(const std::vector<CollisionViolation>& pairs);
  int num_collision_rows() const { return num_collision_rows_; }
  // Equality and inequality rows that no variable moves (constant features, e.g. a grasp wider
  // than the gripper opens) violated by more than `tolerance`: every point of the problem
  // violates them. `within_phases` (optional) receives the smallest n such that a violated row
  // lies in the first n phases (phase time <= n), 0 when none is violated: with phase i + 1 ending
  // action i, the rows of a prefix of n actions already refute it.
  std::vector<solvers::Violation> constant_violations(double tolerance, int* within_phases = nullptr) const;
  // Total FK sweeps over all cached slice states (for tests and benchmarks).
  long forward_count() const;
  int num_slice_states() const;

 private:
  struct Mode;
  struct SwitchInfo {
    Switch spec;
    int slice = 0;
    int frame = -1;
    std::string joint;      // joint name in the mode trees
    int dof = 0;
    int first_variable = -1;  // -1 when fixed
    int last_slice = -1;      // moving switches: last slice with variables
    Eigen::VectorXd initial;  // initial guess of the new joint's coordinates
  };
  struct ContactInfo {
    ContactSpec spec;
    int frame_a = -1, frame_b = -1;
    int t_first = 0, t_last = -1;
    int first_variable = -1;
    int stride = 6;  // variables per slice: 4 for ContactSpec::force_along_normal (p, lambda)
    std::optional<CollisionShape> shape_a, shape_b;  // for the initial guess
  };
  struct StateSources;
  class FeatureEvaluator;

  // The point step / substeps of an interval between two slices (add_instance's `between`).
  struct Between {
    int step = 0, substeps = 0;
  };
  void build_modes();
  void build_variables();
  void build_contacts();
  void add_objective(const Objective& objective, int t_first, int t_last);
  void add_instance(const std::string& name, const FeaturePtr& feature, const std::vector<std::pair<int, int>>& keys,
                    solvers::RowType type, double scale, const Eigen::VectorXd& target, int label_slice,
                    bool curvature = true,
                    double curvature_slack = std::numeric_limits<double>::infinity(),
                    const Between* between = nullptr);
  struct CollisionState;
  void build_collisions();
  // Coordinate c of mode `mode`'s tree over the interval (t, t + 1): its variable (or -1) and
  // constant at either end (between_slice_collisions).
  struct IntervalCoordinate {
    int v0 = -1, v1 = -1;
    double c0 = 0.0, c1 = 0.0;
  };
  IntervalCoordinate interval_coordinate(int t, int mode, int c) const;
  // A state at step / substeps of the interval (t, t + 1), in mode `mode` (that of slice t).
  SliceState& between_state(int t, int mode, int step, int substeps);

  void add_collision_instance(int slice, const std::vector<int>& pairs);
  // The row margin - d <= 0 of pair p of slice t's mode, at slice t or, with `between`, at that
  // point of the interval (t, t + 1) (add_collision_instance, add_between_slice_rows).
  void add_pair_row(int slice, int pair, const Between* between, double margin);
  SliceState& state(int slice, int mode);
  // Variable (or -1) feeding coordinate c of the tree of `mode` at `slice`; c >= the tree's
  // coordinates: contact variable c - nq of the slice (SliceState::contact).
  int variable_of(int slice, int mode, int c) const;
  double constant_of(int slice, int mode, int c) const;

  PathSpec spec_;
  Timing timing_;
  FixedPrefix fixed_;
  solvers::Program program_;
  std::vector<SwitchInfo> switches_;
  std::vector<ContactInfo> contacts_;
  std::vector<std::unique_ptr<Mode>> modes_;
  std::map<std::pair<int, int>, std::unique_ptr<SliceState>> states_;
  std::map<std::tuple<int, int, int>, std::unique_ptr<SliceState>> between_states_;  // (t, step, substeps)
  std::set<std::tuple<int, int, int, std::string>> between_rows_;  // (t, step, substeps, pair)
  int first_slice_variable_ = 0;
  int max_coordinates_ = 0;
  std::unique_ptr<CollisionState> collisions_;
  int num_collision_rows_ = 0;
  std::vector<std::pair<const solvers::Evaluator*, int>> constant_evaluators_;  // with their slice
};

}  // namespace dvr::motion
