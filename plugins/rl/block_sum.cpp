#include "block_sum.hpp"

#include <cstring>

namespace mdp::rl::detail {

// Run-time dispatch (ifunc) is left out of sanitizer builds, whose runtimes start after resolvers run.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define MDP_RL_NO_CLONES 1
#endif
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(MDP_RL_NO_CLONES)
#define MDP_RL_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define MDP_RL_CLONES
#endif

// Eight doubles as one value (GCC/Clang vector extension): one zmm, two ymm or four xmm registers
// depending on the clone. Element-wise adds only: no reassociation, no fused multiply-add.
typedef double v8d __attribute__((vector_size(64)));

MDP_RL_CLONES
void block_sums(const double* cu, const double* cb, std::size_t tilings, std::size_t stride, double* qa,
                double* qb) noexcept {
  for (std::size_t a0 = 0; a0 < stride; a0 += 8) {
    v8d su = {0, 0, 0, 0, 0, 0, 0, 0}, sb = {0, 0, 0, 0, 0, 0, 0, 0};
    const double* u = cu + a0;
    const double* b = cb + a0;
    for (std::size_t t = 0; t < tilings; ++t, u += stride, b += stride) {
      v8d x, y;
      std::memcpy(&x, u, sizeof x);
      std::memcpy(&y, b, sizeof y);
      su += x;
      sb += y;
    }
    std::memcpy(qa + a0, &su, sizeof su);
    std::memcpy(qb + a0, &sb, sizeof sb);
  }
}

MDP_RL_CLONES
void block_sums(const double* cu, std::size_t tilings, std::size_t stride, double* qa) noexcept {
  for (std::size_t a0 = 0; a0 < stride; a0 += 8) {
    v8d su = {0, 0, 0, 0, 0, 0, 0, 0};
    const double* u = cu + a0;
    for (std::size_t t = 0; t < tilings; ++t, u += stride) {
      v8d x;
      std::memcpy(&x, u, sizeof x);
      su += x;
    }
    std::memcpy(qa + a0, &su, sizeof su);
  }
}

}  // namespace mdp::rl::detail
