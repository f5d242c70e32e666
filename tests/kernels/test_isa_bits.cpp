// Same bits on every instruction set: every kernel build (baseline, AVX2, AVX-512 on x86-64;
// the baseline build on aarch64, scripts/test-aarch64.sh) must give bitwise the same solver
// state for every scatter variant, law and growth mode, so that runs landing on mixed nodes
// (a Slurm array over AVX2, AVX-512 and ARM machines) give one answer. The fixed hashes below
// were computed by the x86-64 baseline kernels; the test compares every build available on
// the running CPU against them.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "kernels/fast_math.hpp"
#include "kernels/solver.hpp"

namespace cf {
namespace {

/// FNV-1a over the bytes of the doubles (little-endian on both x86-64 and aarch64).
std::uint64_t fnv1a(const std::vector<real_t>& v, std::uint64_t h = 1469598103934665603ULL) {
  for (const real_t d : v) {
    unsigned char b[sizeof d];
    std::memcpy(b, &d, sizeof d);
    for (const unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
  }
  return h;
}

TEST(IsaBits, InvCbrtWithoutConversionsEqualsInvCbrtOnEveryExponent) {
  // every normal exponent with random mantissas, the mantissas' ends, and values near 1
  // (where the solver's J lives): inv_cbrt_vec_avx2 must return inv_cbrt_vec's bits
  std::mt19937_64 rng(11);
  long compared = 0, differ = 0;
  auto check = [&](std::uint64_t bits) {
    real_t x;
    std::memcpy(&x, &bits, sizeof x);
    const real_t a = inv_cbrt_vec(x), b = inv_cbrt_vec_avx2(x);
    ++compared;
    if (std::memcmp(&a, &b, sizeof a) != 0) {
      if (differ < 5) ADD_FAILURE() << "x = " << x << ": " << a << " vs " << b;
      ++differ;
    }
  };
  for (std::uint64_t e = 1; e < 2047; ++e) {
    check(e << 52);
    check((e << 52) | 0xFFFFFFFFFFFFFULL);
    check((e << 52) | 1);
    for (int k = 0; k < 64; ++k) check((e << 52) | (rng() & 0xFFFFFFFFFFFFFULL));
  }
  std::uniform_real_distribution<real_t> near1(0.2, 5.0);
  for (int k = 0; k < 200000; ++k) {
    const real_t x = near1(rng);
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    check(bits);
  }
  EXPECT_EQ(differ, 0) << "of " << compared;
  EXPECT_GT(compared, 300000);
}

struct Case {
  MaterialLaw law;
  GrowthMode mode;
  ScatterVariant scatter;
  std::uint64_t hash;  ///< x86-64 baseline kernels
};

/// A graded box with growth, contact and a few inverted tets at a corner, 25 steps: the hash
/// of x, v, f and the elastic energy.
std::uint64_t run_hash(const Case& c, bool avx512, bool avx2, std::string* isa) {
  auto m = test::make_box(6, 5, 4, 1.2, 1.0, 0.8);
  for (size_t i = 0; i < m.depth.size(); ++i) m.depth[i] = 0.8 - m.x0[3 * i + 2];
  auto p = test::test_params(0.2);
  p.growth.enabled = true;
  p.growth.alpha1 = 1.829;
  p.growth.H0 = 0.15;
  p.gamma = 0.5;
  p.scatter = c.scatter;
  p.block_size = 16;
  p.min_tets_per_thread = 0;
  p.contact.enabled = true;
  p.law.kind = c.law;
  p.law.mr_beta = c.law == MaterialLaw::MooneyRivlin ? 0.3 : 0.0;
  p.growth_mode = c.mode;
  p.allow_avx512 = avx512;
  p.allow_avx2 = avx2;
  GrowthSolver s(m, p);
  *isa = s.kernel_isa();
  auto x = test::perturbed(m.x0, 0.03, 21);
  for (int d = 0; d < 3; ++d) x[static_cast<size_t>(d)] += 0.2;  // inverted tets at the corner
  s.set_state(x, std::vector<real_t>(x.size(), 0.0), 0.3, 0);
  EXPECT_GT(s.stats().inverted, 0) << "the case must exercise the inverted branch";
  s.step(25);
  const std::uint64_t h = fnv1a(s.f(), fnv1a(s.v(), fnv1a(s.x())));
  // and the elastic energy (the scalar Eigen paths of both branches: SVD, products, norms)
  return fnv1a({s.elastic_energy()}, h);
}

std::string name(const Case& c) {
  return std::string(c.law == MaterialLaw::NeoHookean ? "neo-hookean" : "mooney-rivlin") + "/" +
         (c.mode == GrowthMode::Tangential ? "tangential" : "isotropic") + "/" + scatter_variant_name(c.scatter);
}

TEST(IsaBits, EveryKernelVariantGivesTheX86BaselineBitsOnEveryIsa) {
  // thread-buffers: bits fixed for a fixed thread count (2 here); atomic: 1 thread (its order
  // is the thread timing otherwise); the rest at 2 threads (bitwise independent of it)
  const std::vector<Case> cases = {
      {MaterialLaw::NeoHookean, GrowthMode::Tangential, ScatterVariant::BlockColoured, 0xb0da6bb8a251bca7ULL},
      {MaterialLaw::NeoHookean, GrowthMode::Tangential, ScatterVariant::ElementColoured, 0xdd2e19b435a1cf2dULL},
      {MaterialLaw::NeoHookean, GrowthMode::Tangential, ScatterVariant::ThreadBuffers, 0x6e24deb60095e960ULL},
      {MaterialLaw::NeoHookean, GrowthMode::Tangential, ScatterVariant::Atomic, 0x1d736484bbcc73e1ULL},
      {MaterialLaw::NeoHookean, GrowthMode::Tangential, ScatterVariant::Serial, 0x1d736484bbcc73e1ULL},
      {MaterialLaw::NeoHookean, GrowthMode::Isotropic, ScatterVariant::BlockColoured, 0xdfe04baa09c9b955ULL},
      {MaterialLaw::MooneyRivlin, GrowthMode::Tangential, ScatterVariant::BlockColoured, 0x36774139894753d2ULL},
      {MaterialLaw::MooneyRivlin, GrowthMode::Tangential, ScatterVariant::ElementColoured, 0xa230b29f7a708cccULL},
      {MaterialLaw::MooneyRivlin, GrowthMode::Tangential, ScatterVariant::ThreadBuffers, 0x5a05003ea7325afbULL},
      {MaterialLaw::MooneyRivlin, GrowthMode::Tangential, ScatterVariant::Atomic, 0x7c2b50f7ad0d210cULL},
      {MaterialLaw::MooneyRivlin, GrowthMode::Tangential, ScatterVariant::Serial, 0x7c2b50f7ad0d210cULL},
      {MaterialLaw::MooneyRivlin, GrowthMode::Isotropic, ScatterVariant::BlockColoured, 0xe6eff492b08ca837ULL},
  };
  const int threads0 = omp_get_max_threads();
  for (const auto& c : cases) {
    omp_set_num_threads(c.scatter == ScatterVariant::Atomic ? 1 : 2);
    std::string isa;
    const std::uint64_t base = run_hash(c, false, false, &isa);
    EXPECT_EQ(isa, "baseline");
    std::printf("ISA_BITS %s baseline 0x%016llx\n", name(c).c_str(), static_cast<unsigned long long>(base));
    for (const auto& [avx512, avx2] : {std::pair{false, true}, std::pair{true, true}}) {
      const std::uint64_t h = run_hash(c, avx512, avx2, &isa);
      if (isa == "baseline" || (avx512 && isa != "avx512")) continue;  // the CPU lacks it
      std::printf("ISA_BITS %s %s 0x%016llx\n", name(c).c_str(), isa.c_str(), static_cast<unsigned long long>(h));
      EXPECT_EQ(h, base) << name(c) << ": " << isa << " kernels differ from the baseline ones";
    }
    EXPECT_EQ(base, c.hash) << name(c) << ": not the bits the x86-64 baseline kernels gave (0x" << std::hex << base
                            << ")";
  }
  omp_set_num_threads(threads0);
}

}  // namespace
}  // namespace cf
