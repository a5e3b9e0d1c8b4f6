#include <iostream>
#include <Eigen/Dense>
#include <gtest/gtest.h>
#include "motion/scene.h"
#include "solvers/assembly.h"
#include "tests/testing/test_paths.h"
namespace dvr::motion {
TEST(Debug, DISABLED_Rank) {
  const Scene scene = load_scene(dvr::testing::source_dir() + "/motion/scenes/handover.yaml");
  BoundOptions o;
  const int n = std::getenv("NACT") ? std::atoi(std::getenv("NACT")) : 2;
  BoundResult r = solve_sequence_bound(scene.builder(), n, o);
  std::cout << r.summary() << "\n";
  const auto& prog = r.problem->program();
  solvers::ProgramAssembly a(prog);
  const std::vector<double>& x = r.solver.x;
  a.evaluate(x.data(), true);
  std::vector<double> g(a.num_constraints()), jv(a.constraint_jacobian_rows().size());
  a.constraints(g.data());
  a.constraint_jacobian(jv.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(a.num_constraints(), a.num_variables());
  for (size_t k = 0; k < jv.size(); ++k) J(a.constraint_jacobian_rows()[k], a.constraint_jacobian_cols()[k]) += jv[k];
  // labels
  std::vector<std::string> labels;
  for (const auto& e : prog.evaluators()) if (e->row_type() == solvers::RowType::kEquality) for (int i = 0; i < e->num_rows(); ++i) labels.push_back(e->row_label(i));
  for (const auto& e : prog.evaluators()) if (e->row_type() == solvers::RowType::kInequality) for (int i = 0; i < e->num_rows(); ++i) labels.push_back(e->row_label(i));
  std::vector<int> active;
  for (int i = 0; i < a.num_constraints(); ++i) if (i < a.num_equalities() || g[i] > -1e-5) active.push_back(i);
  std::vector<Eigen::VectorXd> rows;
  std::vector<std::string> names;
  for (int i : active) { rows.push_back(J.row(i)); names.push_back(labels[i] + " g=" + std::to_string(g[i])); }
  for (int v = 0; v < a.num_variables(); ++v) {
    if (x[v] < a.lower_bounds()[v] + 1e-5 || x[v] > a.upper_bounds()[v] - 1e-5) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(a.num_variables()); e[v] = 1; rows.push_back(e); names.push_back("bound " + prog.variable(v).name);
    }
  }
  Eigen::MatrixXd A(rows.size(), a.num_variables());
  for (size_t i = 0; i < rows.size(); ++i) A.row(i) = rows[i];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU);
  std::cout << "active " << rows.size() << " vars " << a.num_variables() << "\nsv: " << svd.singularValues().transpose() << "\n";
  const int k = svd.singularValues().size() - 1;
  Eigen::VectorXd u = svd.matrixU().col(k);
  for (int i = 0; i < u.size(); ++i) if (std::abs(u[i]) > 0.05) std::cout << "  " << u[i] << " " << names[i] << "\n";
  for (size_t i = 0; i < names.size(); ++i) if (names[i].find("switch1") != std::string::npos) {
    std::cout << names[i] << ":";
    for (int v = 0; v < a.num_variables(); ++v) if (std::abs(A(i, v)) > 1e-9) std::cout << " " << prog.variable(v).name << "=" << A(i, v);
    std::cout << "\n";
  }
  u = svd.matrixU().col(k - 1);
  for (int i = 0; i < u.size(); ++i) if (std::abs(u[i]) > 0.05) std::cout << "  u2 " << u[i] << " " << names[i] << "\n";
  for (int v = 0; v < a.num_variables(); ++v) std::cout << prog.variable(v).name << "=" << x[v] << " ";
  std::cout << "\n";
}
}
