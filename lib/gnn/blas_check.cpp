#include "gnn/blas_check.hpp"

#include <dlfcn.h>

namespace cubeswarm::gnn {

std::string blas_warning(const std::string& core_name, bool has_avx2, bool has_avx512) {
  if (core_name != "Prescott" || !has_avx2) return "";
  return std::string("OpenBLAS runs its generic Prescott kernels on this ") + (has_avx512 ? "AVX-512" : "AVX2") +
         " CPU, and training runs about 4x slower; set OPENBLAS_CORETYPE=" + (has_avx512 ? "SkylakeX" : "Haswell") +
         " in the environment (README, \"Speed\")";
}

std::string slow_blas_warning() {
  using CoreName = const char* (*)();
  const auto core_name = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (!core_name) return "";
  __builtin_cpu_init();
  return blas_warning(core_name(), __builtin_cpu_supports("avx2"), __builtin_cpu_supports("avx512f"));
}

}  // namespace cubeswarm::gnn
