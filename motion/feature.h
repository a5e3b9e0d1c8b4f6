// The feature interface of the path optimizer: a differentiable map from the kinematic states of
// one or more time slices to a vector, with its Jacobian with respect to each state's tree
// coordinates. Objectives (motion/path_problem.h) bind a feature to slices and a row type.
// Units follow the features (meters, radians, dimensionless scalar products).
//
// Evaluation protocol (allocation-free after set-up): the caller fills each SliceState's q,
// invalidates its forward kinematics when q changed, zeroes the Jacobian blocks and calls
// evaluate(). A feature calls state.ensure_forward() before reading poses, so that FK runs once
// per slice per solver evaluation no matter how many features read the slice. Features keep
// scratch buffers sized by reserve(); one feature object is not safe for concurrent evaluation.
//
// Contact variables (motion/contact.h): a state also carries the per-slice variables of every
// declared contact (SliceState::contact, 6 per contact: PoA then force). Features that read them
// override contact_dependencies() and evaluate_contacts(); the path problem always calls
// evaluate_contacts(), whose default forwards to evaluate() (no contact columns).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/kinematics.h"

namespace dvr::motion {

// The kinematics of one slice in one kinematic mode.
struct SliceState {
  geometry::KinematicTree tree;
  Eigen::VectorXd q;             // tree coordinates
  std::vector<int> active;       // tree coordinates of the per-slice robot joints (problem order)
  // Contact variables of the slice, 6 per declared contact c at 6 c .. 6 c + 5: the point of
  // application p (world, m) then the force f (N) that shape A exerts on shape B. Empty when the
  // problem declares no contacts; constants (the initial guess) outside a contact's interval.
  Eigen::VectorXd contact;
  int slice = 0;                 // may be negative (prefix)
  int mode = 0;
  bool forward_valid = false;
  long forward_count = 0;        // number of FK sweeps run (for tests and benchmarks)

  // Contacts whose force is one magnitude along a direction fixed in a frame (ContactSpec::
  // force_along_normal): f = lambda R_frame direction. The path problem loads lambda here and
  // ensure_forward() writes f into `contact` after the FK it needs, so every feature reads a
  // plain world force; the path problem applies the chain rule to lambda and to the frame's
  // rotation (motion/path_problem.cc). normal_force_of: per contact, the index here or -1.
  struct NormalForce {
    int contact = 0;
    int frame = -1;
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, in the frame's coordinates
    double lambda = 0.0;                                    // N, >= 0 by the variable's bound
  };
  std::vector<NormalForce> normal_forces;
  std::vector<int> normal_force_of;
  bool forces_valid = true;      // the forces in `contact` match lambda and the current FK

  void ensure_forward() {
    if (!forward_valid) {
      tree.forward(q);
      forward_valid = true;
      ++forward_count;
      forces_valid = normal_forces.empty();
    }
    if (!forces_valid) {
      for (const NormalForce& n : normal_forces) {
        contact.segment<3>(6 * n.contact + 3).noalias() = n.lambda * (tree.pose(n.frame).linear() * n.direction);
      }
      forces_valid = true;
    }
  }
  int num_coordinates() const { return static_cast<int>(q.size()); }
  int num_contact_variables() const { return static_cast<int>(contact.size()); }
};

// Index of variable d (0-2: PoA, 3-5: force) of contact c in SliceState::contact.
inline int contact_index(int contact, int d) { return 6 * contact + d; }

class Feature {
 public:
  virtual ~Feature() = default;
  virtual std::string name() const = 0;
  virtual int dim() const = 0;
  // Number of states the feature reads (1 for a single slice; k + 1 for a k-order difference).
  virtual int num_states() const { return 1; }
  // Name of one row (defaults to name() for 1-row features, name()[row] otherwise).
  virtual std::string row_name(int row) const;
  // Tree coordinates of states[s] on which row `row` may depend: the structural sparsity.
  // Default: the joints on the root paths of frames(s, row) (mimic sources included).
  virtual void dependencies(const SliceState& state, int s, int row, std::vector<int>& coords) const;
  // Frames whose poses row `row` reads in state s (used by the default dependencies()).
  virtual std::vector<int> frames(int s, int row) const { return {}; }
  // Sizes scratch buffers for trees with up to `max_coordinates` coordinates.
  virtual void reserve(int max_coordinates) {}
  // y: dim() values. J: num_states() pointers to dim() x state.num_coordinates() matrices, zeroed
  // by the caller, or null when no Jacobian is wanted. Only declared entries may be written.
  virtual void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) = 0;
  // Indices into states[s]->contact on which row `row` may depend (default: none).
  virtual void contact_dependencies(const SliceState& state, int s, int row, std::vector<int>& vars) const {}
  // evaluate() plus the Jacobian with respect to the contact variables: Jc holds num_states()
  // pointers to dim() x state.num_contact_variables() matrices, zeroed by the caller (or Jc is
  // null). Default: evaluate(), leaving Jc zero.
  virtual void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                                 Eigen::MatrixXd* const* Jc) {
    evaluate(states, y, J);
  }
};

using FeaturePtr = std::shared_ptr<Feature>;

// Appends to `coords` the coordinates that move `frame` (its own joint and every ancestor's,
// plus the coordinates mimic joints follow). Unsorted, without duplicates within one call.
void frame_dependencies(const geometry::KinematicTree& tree, int frame, std::vector<int>& coords);

}  // namespace dvr::motion
