// The elastic energy of one tet stretched by F = diag(s, 1, 1) through the installed kernels
// API (GrowthSolver::elastic_energy), against the closed form of the neo-Hookean law
// (kernels/neo_hookean.hpp): V0 [mu/2 (J^(-2/3) tr(F^T F) - 3) + K/2 (J - 1)^2], J = s,
// V0 = 1/6, K = 5, mu = mu_white + (mu_gray - mu_white) gm with the cortex indicator of depth 0,
// gm = 1 / (1 + exp(-10)) (the sigmoid of model.md §3 at the surface). Exit 0 and prints the
// energy on success.
#include <cmath>
#include <cstdio>
#include <vector>

#include "kernels/solver.hpp"

int main() {
  cf::SolverMesh m;
  m.x0 = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.tets = {0, 1, 2, 3};
  m.depth.assign(4, 0.0);
  m.gr.assign(4, 1.0);
  m.surf_to_node = {0, 1, 2, 3};
  m.surf_faces = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};  // outward
  m.node_normal = {-1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 4; ++i) {  // unit normals
    const double n =
        std::sqrt(m.node_normal[3 * i] * m.node_normal[3 * i] + m.node_normal[3 * i + 1] * m.node_normal[3 * i + 1] +
                  m.node_normal[3 * i + 2] * m.node_normal[3 * i + 2]);
    for (int c = 0; c < 3; ++c) m.node_normal[3 * i + c] /= n;
  }
  cf::SolverParams p;
  p.a = 1.0;
  p.growth.enabled = false;
  p.contact.enabled = false;
  cf::GrowthSolver solver(m, p);
  const double s = 1.1;
  std::vector<double> x = m.x0;
  for (int i = 0; i < 4; ++i) x[3 * i] *= s;
  solver.set_state(x, std::vector<double>(12, 0.0), 0.0, 0);
  const double E = solver.elastic_energy();
  const double gm = 1.0 / (1.0 + std::exp(-10.0));
  const double J = s, K = p.law.K, mu = p.mu_white + (p.mu_gray - p.mu_white) * gm;
  const double expected = (mu / 2 * (std::pow(J, -2.0 / 3.0) * (s * s + 2) - 3) + K / 2 * (J - 1) * (J - 1)) / 6.0;
  std::printf("elastic energy %.17g expected %.17g\n", E, expected);
  if (!(std::abs(E - expected) <= 1e-14 * std::abs(expected)) || !(E > 0)) {
    std::fprintf(stderr, "one_tet_energy: energy %.17g differs from the closed form %.17g\n", E, expected);
    return 1;
  }
  return 0;
}
