// The inverted/degenerate branch of the element forces, for every law (elem_kernels.hpp).
// One baseline-ISA instantiation per law, shared by the three kernel builds.
#include "kernels/elem_kernels.hpp"
#include "kernels/mooney_rivlin.hpp"
#include "kernels/neo_hookean.hpp"

namespace cf {

template <class Law>
void inverted_forces_for_elem(const Law& law, const ShearModulus& mu, const GrowthKinematics& growth, const Mat3& A,
                              const Mat3& Ai, const Vec3& n, real_t g, real_t gm, real_t v0, real_t Ja, real_t* out12) {
  const real_t gn = growth.normal_factor(g);
  const Mat3 Mm = Ai * growth.inverse(n, g);
  const Mat3 P = law_stress_inverted(law, A * Mm, mu(gm), Ja);
  const Mat3 Fo = -(GrowthKinematics::volume_ratio(g, gn) * v0) * P * Mm.transpose();  // columns: nodes 1..3
  for (int r = 0; r < 3; ++r) {
    out12[r] = -(Fo(r, 0) + Fo(r, 1) + Fo(r, 2));
    for (int j = 0; j < 3; ++j) out12[3 * (j + 1) + r] = Fo(r, j);
  }
}

template void inverted_forces_for_elem<NeoHookean>(const NeoHookean&, const ShearModulus&, const GrowthKinematics&,
                                                   const Mat3&, const Mat3&, const Vec3&, real_t, real_t, real_t,
                                                   real_t, real_t*);
template void inverted_forces_for_elem<MooneyRivlin>(const MooneyRivlin&, const ShearModulus&, const GrowthKinematics&,
                                                     const Mat3&, const Mat3&, const Vec3&, real_t, real_t, real_t,
                                                     real_t, real_t*);

}  // namespace cf
