// Forward kinematics and TCP Jacobian of the Panda: dvr (URDF-loaded KinematicTree) side by side
// with Orocos KDL (the same chain built from the published modified-DH table, KDL's fastest
// form: 7 RotZ segments), on the same random configurations in one run; then the dual-arm FK
// sweep of all frames of the default table world. Prints the dvr / KDL ratios at the end.
// Run from the repository root (assets are found relative to DVR_SOURCE_DIR or the cwd).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "core/rng.h"
#include "geometry/kinematics.h"
#include "geometry/urdf.h"
#include "geometry/world.h"

#ifdef DVR_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#endif

namespace {

using dvr::geometry::KinematicTree;

constexpr int kConfigurations = 1024;
constexpr double kPi = 3.14159265358979323846;

std::string asset(const std::string& name) {
  const char* root = std::getenv("DVR_SOURCE_DIR");
  return std::string(root ? root : ".") + "/domains/assets/" + name;
}

struct Fixture {
  KinematicTree panda;
  int tcp = -1;
  std::vector<Eigen::VectorXd> configurations;  // 8 values (7 arm + finger)
  Eigen::MatrixXd jacobian;
  dvr::geometry::World dual;
  std::vector<Eigen::VectorXd> dual_configurations;

  Fixture() : panda(dvr::geometry::load_urdf_file(asset("panda.urdf"))), dual(dvr::geometry::load_world(asset("dual_panda_world.yaml"))) {
    tcp = panda.frame_index("tcp");
    dvr::core::Rng rng(42);
    const Eigen::VectorXd lo = panda.lower_limits(), hi = panda.upper_limits();
    for (int k = 0; k < kConfigurations; ++k) {
      Eigen::VectorXd q(panda.num_coordinates());
      for (int i = 0; i < q.size(); ++i) q[i] = rng.uniform(lo[i], hi[i]);
      configurations.push_back(q);
    }
    jacobian.resize(6, panda.num_coordinates());
    const Eigen::VectorXd dlo = dual.tree.lower_limits(), dhi = dual.tree.upper_limits();
    for (int k = 0; k < kConfigurations; ++k) {
      Eigen::VectorXd q(dual.tree.num_coordinates());
      for (int i = 0; i < q.size(); ++i) q[i] = rng.uniform(dlo[i], dhi[i]);
      dual_configurations.push_back(q);
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_Dvr_Fk_AllFrames(benchmark::State& state) {
  Fixture& f = fixture();
  std::size_t k = 0;
  for (auto _ : state) {
    f.panda.forward(f.configurations[k++ % kConfigurations]);
    benchmark::DoNotOptimize(f.panda.pose(f.tcp));
  }
}
BENCHMARK(BM_Dvr_Fk_AllFrames);

void BM_Dvr_TcpJacobian(benchmark::State& state) {  // 6 x n, from the last FK
  Fixture& f = fixture();
  f.panda.forward(f.configurations[0]);
  for (auto _ : state) {
    f.panda.frame_jacobian(f.tcp, Eigen::Vector3d::Zero(), f.jacobian);
    benchmark::DoNotOptimize(f.jacobian.data());
  }
}
BENCHMARK(BM_Dvr_TcpJacobian);

void BM_Dvr_FkPlusTcpJacobian(benchmark::State& state) {
  Fixture& f = fixture();
  std::size_t k = 0;
  for (auto _ : state) {
    f.panda.forward(f.configurations[k++ % kConfigurations]);
    f.panda.frame_jacobian(f.tcp, Eigen::Vector3d::Zero(), f.jacobian);
    benchmark::DoNotOptimize(f.jacobian.data());
  }
}
BENCHMARK(BM_Dvr_FkPlusTcpJacobian);

void BM_Dvr_DualArmFk_AllFrames(benchmark::State& state) {
  Fixture& f = fixture();
  std::size_t k = 0;
  for (auto _ : state) {
    f.dual.tree.forward(f.dual_configurations[k++ % kConfigurations]);
    benchmark::DoNotOptimize(f.dual.tree.poses().data());
  }
  state.counters["frames"] = f.dual.tree.num_frames();
}
BENCHMARK(BM_Dvr_DualArmFk_AllFrames);

#ifdef DVR_HAVE_KDL
// The Panda in KDL from the modified-DH table: segment i = RotZ(q_i) then TransZ(d_i) and the
// next row's RotX(alpha) TransX(a); flange, hand (-pi/4 about z) and tcp fold into segment 7.
struct KdlPanda {
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive* fk = nullptr;
  KDL::ChainJntToJacSolver* jac = nullptr;
  std::vector<KDL::JntArray> configurations;
  KDL::Frame frame;
  KDL::Jacobian jacobian{7};
  std::vector<KDL::Frame> segment_frames = std::vector<KDL::Frame>(7);

  KdlPanda() {
    const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
    const double d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
    const double alpha[] = {0, -kPi / 2, kPi / 2, kPi / 2, -kPi / 2, kPi / 2, kPi / 2, 0};
    for (int i = 0; i < 7; ++i) {
      KDL::Frame tip = KDL::Frame(KDL::Vector(0, 0, d[i])) * KDL::Frame(KDL::Rotation::RotX(alpha[i + 1])) *
                       KDL::Frame(KDL::Vector(a[i + 1], 0, 0));
      if (i == 6) {
        tip = tip * KDL::Frame(KDL::Vector(0, 0, d[7])) * KDL::Frame(KDL::Rotation::RotZ(-kPi / 4)) *
              KDL::Frame(KDL::Vector(0, 0, 0.1034));
      }
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), tip));
    }
    fk = new KDL::ChainFkSolverPos_recursive(chain);
    jac = new KDL::ChainJntToJacSolver(chain);
    for (const Eigen::VectorXd& q : fixture().configurations) {
      KDL::JntArray j(7);
      for (int i = 0; i < 7; ++i) j(i) = q[i];
      configurations.push_back(j);
    }
  }
};

KdlPanda& kdl() {
  static KdlPanda k;
  return k;
}

void BM_Kdl_Fk_Tcp(benchmark::State& state) {
  KdlPanda& k = kdl();
  std::size_t i = 0;
  for (auto _ : state) {
    k.fk->JntToCart(k.configurations[i++ % kConfigurations], k.frame);
    benchmark::DoNotOptimize(k.frame);
  }
}
BENCHMARK(BM_Kdl_Fk_Tcp);

void BM_Kdl_Fk_AllSegments(benchmark::State& state) {
  KdlPanda& k = kdl();
  std::size_t i = 0;
  for (auto _ : state) {
    k.fk->JntToCart(k.configurations[i++ % kConfigurations], k.segment_frames);
    benchmark::DoNotOptimize(k.segment_frames.data());
  }
}
BENCHMARK(BM_Kdl_Fk_AllSegments);

void BM_Kdl_TcpJacobian(benchmark::State& state) {  // JntToJac runs its own FK pass
  KdlPanda& k = kdl();
  std::size_t i = 0;
  for (auto _ : state) {
    k.jac->JntToJac(k.configurations[i++ % kConfigurations], k.jacobian);
    benchmark::DoNotOptimize(k.jacobian.data.data());
  }
}
BENCHMARK(BM_Kdl_TcpJacobian);

void BM_Kdl_FkPlusTcpJacobian(benchmark::State& state) {
  KdlPanda& k = kdl();
  std::size_t i = 0;
  for (auto _ : state) {
    const KDL::JntArray& q = k.configurations[i++ % kConfigurations];
    k.fk->JntToCart(q, k.frame);
    k.jac->JntToJac(q, k.jacobian);
    benchmark::DoNotOptimize(k.jacobian.data.data());
  }
}
BENCHMARK(BM_Kdl_FkPlusTcpJacobian);

// Largest |dvr - KDL| over all configurations, pose and Jacobian entries.
void check_agreement() {
  Fixture& f = fixture();
  KdlPanda& k = kdl();
  double pose_error = 0.0, jac_error = 0.0;
  for (int c = 0; c < kConfigurations; ++c) {
    f.panda.forward(f.configurations[c]);
    f.panda.frame_jacobian(f.tcp, Eigen::Vector3d::Zero(), f.jacobian);
    k.fk->JntToCart(k.configurations[c], k.frame);
    k.jac->JntToJac(k.configurations[c], k.jacobian);
    const Eigen::Isometry3d& p = f.panda.pose(f.tcp);
    for (int r = 0; r < 3; ++r) {
      pose_error = std::max(pose_error, std::abs(p.translation()[r] - k.frame.p(r)));
      for (int col = 0; col < 3; ++col) pose_error = std::max(pose_error, std::abs(p.linear()(r, col) - k.frame.M(r, col)));
    }
    jac_error = std::max(jac_error, (f.jacobian.leftCols(7) - k.jacobian.data).cwiseAbs().maxCoeff());
  }
  std::printf("dvr vs KDL on %d configurations: max |pose difference| = %.2e, max |Jacobian difference| = %.2e\n",
              kConfigurations, pose_error, jac_error);
}
#endif

// Console output plus a record of the mean real time per iteration of every benchmark.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  RecordingReporter() : ConsoleReporter(OO_Tabular) {}  // no colour codes: the output goes to docs
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration) ns[run.benchmark_name()] = run.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> ns;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  fixture();
  std::printf("Panda: %d frames, %d coordinates; dual-arm world: %d frames, %d coordinates\n",
              fixture().panda.num_frames(), fixture().panda.num_coordinates(), fixture().dual.tree.num_frames(),
              fixture().dual.tree.num_coordinates());
#ifdef DVR_HAVE_KDL
  check_agreement();
#endif
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  auto get = [&](const char* name) {
    auto it = reporter.ns.find(name);
    return it == reporter.ns.end() ? std::nan("") : it->second;
  };
  // CPU time: on a shared, loaded machine it is closer to the cost of a call than wall time.
  std::printf("\nsummary (ns per call, CPU time)\n");
  std::printf("%-36s %10s %10s %12s\n", "", "dvr", "KDL", "dvr / KDL");
  const char* rows[][3] = {{"FK (dvr: all 14 frames, KDL: tcp)", "BM_Dvr_Fk_AllFrames", "BM_Kdl_Fk_Tcp"},
                           {"FK (dvr: all 14, KDL: all 7 segs)", "BM_Dvr_Fk_AllFrames", "BM_Kdl_Fk_AllSegments"},
                           {"TCP Jacobian (KDL incl. its FK)", "BM_Dvr_TcpJacobian", "BM_Kdl_TcpJacobian"},
                           {"FK + full TCP Jacobian", "BM_Dvr_FkPlusTcpJacobian", "BM_Kdl_FkPlusTcpJacobian"}};
  for (const auto& row : rows) {
    const double d = get(row[1]), k = get(row[2]);
    std::printf("%-36s %10.1f %10.1f %12.2f\n", row[0], d, k, d / k);
  }
  std::printf("%-36s %10.1f\n", "dual-arm FK sweep, all frames", get("BM_Dvr_DualArmFk_AllFrames"));
  benchmark::Shutdown();
  return 0;
}
