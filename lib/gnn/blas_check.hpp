#pragma once
// LibTorch's matrix products run on the system BLAS, Debian's OpenBLAS 0.3.21. It does not recognise
// every newer CPU: on this project's Sapphire Rapids machines it falls back to its generic Prescott (SSE3)
// kernels, and training ran 4.3× slower there (48 against 205 steps/s, line:16, one thread, with
// OPENBLAS_CORETYPE unset and =SkylakeX). OpenBLAS reads the variable when it is loaded, before main(),
// so a program can only tell its user.
#include <string>

namespace cubeswarm::gnn {

/// The warning for OpenBLAS core `core_name` on a CPU with or without AVX2 / AVX-512F: non-empty exactly
/// when the core is Prescott while the CPU has AVX2 (then it names the variable to set); empty otherwise.
std::string blas_warning(const std::string& core_name, bool has_avx2, bool has_avx512);

/// blas_warning() for the OpenBLAS loaded in this process and this CPU; empty when the BLAS is not
/// OpenBLAS (no openblas_get_corename symbol).
std::string slow_blas_warning();

}  // namespace cubeswarm::gnn
