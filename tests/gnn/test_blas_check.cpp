#include "gnn/blas_check.hpp"

#include <gtest/gtest.h>

namespace cubeswarm::gnn {
namespace {

// Only the Prescott fallback on a CPU that has more is worth a warning, and it names the fix.
TEST(BlasCheck, WarnsOnlyAboutThePrescottFallbackOnNewerCpus) {
  EXPECT_EQ(blas_warning("SkylakeX", true, true), "");
  EXPECT_EQ(blas_warning("Cooperlake", true, true), "");
  EXPECT_EQ(blas_warning("Haswell", true, false), "");
  EXPECT_EQ(blas_warning("Prescott", false, false), "") << "an old CPU: Prescott is its kernel";
  const std::string avx512 = blas_warning("Prescott", true, true), avx2 = blas_warning("Prescott", true, false);
  EXPECT_NE(avx512.find("OPENBLAS_CORETYPE=SkylakeX"), std::string::npos) << avx512;
  EXPECT_NE(avx2.find("OPENBLAS_CORETYPE=Haswell"), std::string::npos) << avx2;
}

}  // namespace
}  // namespace cubeswarm::gnn
