#include "motion/quasi_static.h"

#include <cmath>

#include "core/error.h"
#include "geometry/kinematics.h"

namespace dvr::motion {
namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

void require_positive(double value, const std::string& key) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw core::InputError({"", 0, 0, "quasi_static." + key},
                           core::expected_got("a positive finite number", std::to_string(value)));
  }
}

class QuasiStaticFeature final : public Feature {
 public:
  QuasiStaticFeature(std::string name, int frame, std::vector<int> contacts, const QuasiStaticBody& body,
                     const QuasiStaticConstants& constants, double tau)
      : name_(std::move(name)), frame_(frame), contacts_(std::move(contacts)), body_(body), c_(constants), tau_(tau) {
    DVR_DEMAND(tau > 0.0, name_ << ": tau " << tau);
    DVR_DEMAND(body.mass > 0.0 && (body.inertia.array() > 0.0).all(), name_ << ": mass and inertia must be positive");
    inv_inertia_ = body.inertia.cwiseInverse().asDiagonal();
  }
  std::string name() const override { return name_; }
  int dim() const override { return 6; }
  int num_states() const override { return 2; }
  std::string row_name(int row) const override {
    static const char* kRow[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    return name_ + "[" + kRow[row] + "]";
  }
  std::vector<int> frames(int, int) const override { return {frame_}; }
  void contact_dependencies(const SliceState&, int s, int row, std::vector<int>& vars) const override {
    if (s != 1) return;
    for (int c : contacts_) {
      // Linear rows read the forces; angular rows the PoAs too.
      for (int d = row < 3 ? 3 : 0; d < 6; ++d) vars.push_back(contact_index(c, d));
    }
  }
  void reserve(int n) override {
    for (Eigen::MatrixXd* m : {&jp_, &jw_}) {
      if (m->cols() < n) m->setZero(3, std::max(n, 1));
    }
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    evaluate_contacts(states, y, J, nullptr);
  }
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    SliceState& s0 = *states[0];
    SliceState& s1 = *states[1];
    s0.ensure_forward();
    s1.ensure_forward();
    const Eigen::Isometry3d& pose0 = s0.tree.pose(frame_);
    const Eigen::Isometry3d& pose1 = s1.tree.pose(frame_);
    const Eigen::Vector3d x0 = pose0 * body_.center, x1 = pose1 * body_.center;
    const Eigen::Matrix3d R = pose1.linear();
    const Eigen::Matrix3d Minv = R * inv_inertia_ * R.transpose();  // world inverse inertia
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), T = Eigen::Vector3d::Zero();
    for (int c : contacts_) {
      DVR_DEMAND(contact_index(c, 5) < s1.num_contact_variables(), name_ << ": contact " << c << " not declared");
      const Eigen::Vector3d p = s1.contact.segment<3>(contact_index(c, 0));
      const Eigen::Vector3d f = s1.contact.segment<3>(contact_index(c, 3));
      F += f;
      T += (p - x1).cross(f);
    }
    const Eigen::Vector3d v = (x1 - x0) / tau_;
    const Eigen::Vector3d w = geometry::so3_log(pose1.linear() * pose0.linear().transpose()) / tau_;
    const double k_m = c_.k / body_.mass;
    const Eigen::Vector3d MT = Minv * T;
    Eigen::Map<Eigen::Matrix<double, 6, 1>> out(y);
    out.head<3>() = c_.mu * v - k_m * F;
    out.tail<3>() = c_.mu * w - c_.k * MT;
    if (!J) return;
    // State 1: d v = J_pos dq / tau; d w = J_rot dq / tau; T changes with x1 by F x dx1; the
    // world inverse inertia turns with the body: d(Minv T) = [dw] Minv T - Minv [dw] T.
    for (int s = 0; s < 2; ++s) {
      SliceState& st = *states[s];
      const int n = st.num_coordinates();
      auto jp = jp_.leftCols(n);
      auto jw = jw_.leftCols(n);
      st.tree.position_jacobian(frame_, body_.center, jp);
      st.tree.rotation_jacobian(frame_, jw);
      const double sign = s == 1 ? 1.0 : -1.0;
      Eigen::MatrixXd& Js = *J[s];
      Js.topRows<3>().noalias() += (sign * c_.mu / tau_) * jp;
      Js.bottomRows<3>().noalias() += (sign * c_.mu / tau_) * jw;
      if (s == 1) {
        Js.bottomRows<3>().noalias() -= c_.k * (Minv * cross_matrix(F)) * jp;
        Js.bottomRows<3>().noalias() -= c_.k * (Minv * cross_matrix(T) - cross_matrix(MT)) * jw;
      }
    }
    if (!Jc) return;
    Eigen::MatrixXd& Jc1 = *Jc[1];
    for (int c : contacts_) {
      const Eigen::Vector3d p = s1.contact.segment<3>(contact_index(c, 0));
      const Eigen::Vector3d f = s1.contact.segment<3>(contact_index(c, 3));
      Jc1.block<3, 3>(0, contact_index(c, 3)) += -k_m * Eigen::Matrix3d::Identity();
      Jc1.block<3, 3>(3, contact_index(c, 3)) += -c_.k * Minv * cross_matrix(p - x1);
      Jc1.block<3, 3>(3, contact_index(c, 0)) += c_.k * Minv * cross_matrix(f);
    }
  }

 private:
  std::string name_;
  int frame_;
  std::vector<int> contacts_;
  QuasiStaticBody body_;
  QuasiStaticConstants c_;
  double tau_;
  Eigen::Matrix3d inv_inertia_;
  Eigen::MatrixXd jp_, jw_;
};

}  // namespace

void QuasiStaticConstants::validate() const {
  require_positive(mu, "mu");
  require_positive(k, "k");
  require_positive(density, "density");
}

QuasiStaticBody quasi_static_body(const geometry::Shape& shape, double density, const Eigen::Isometry3d& shape_pose) {
  const double h = shape.height();
  const double volume = shape.volume();
  if (!(volume > 0.0) || !(h > 0.0)) {
    throw core::InputError({"", 0, 0, "shape"}, "a " + shape.type() + " has no volume for a quasi-static body");
  }
  // The footprint (exact for polytopes, 64 sides for round shapes) gives the planar moments.
  const std::vector<Eigen::Vector2d> poly = shape.footprint(Eigen::Isometry3d::Identity());
  double area = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double ixx = 0.0, iyy = 0.0;  // about the origin: int y^2 dA, int x^2 dA
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const double cr = a.x() * b.y() - b.x() * a.y();
    area += 0.5 * cr;
    centroid += cr * (a + b) / 6.0;
    ixx += cr * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) / 12.0;
    iyy += cr * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) / 12.0;
  }
  if (!(area > 0.0)) throw core::InputError({"", 0, 0, "shape"}, "a " + shape.type() + " has an empty footprint");
  centroid /= area;
  // About the centroid.
  ixx -= area * centroid.y() * centroid.y();
  iyy -= area * centroid.x() * centroid.x();
  QuasiStaticBody body;
  body.mass = density * volume;
  const double rho_h = body.mass / area;  // mass per unit footprint area
  const double vertical = area * h * h / 12.0;
  body.inertia = Eigen::Vector3d(rho_h * (ixx + vertical), rho_h * (iyy + vertical), rho_h * (ixx + iyy));
  const geometry::Aabb box = shape.local_aabb();
  body.center = shape_pose * Eigen::Vector3d(centroid.x(), centroid.y(), 0.5 * (box.lo.z() + box.hi.z()));
  return body;
}

FeaturePtr quasi_static(std::string name, int frame, std::vector<int> contacts, const QuasiStaticBody& body,
                        const QuasiStaticConstants& constants, double tau) {
  return std::make_shared<QuasiStaticFeature>(std::move(name), frame, std::move(contacts), body, constants, tau);
}

FeaturePtr planar_twist(std::string name, int frame, const QuasiStaticBody& body, double tau) {
  QuasiStaticConstants unit;
  unit.mu = 1.0;
  return quasi_static(std::move(name), frame, {}, body, unit, tau);
}

}  // namespace dvr::motion
