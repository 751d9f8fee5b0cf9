#ifndef OBSLAM_SOLVER_SRC_CHOLMOD_FACTOR_H_
#define OBSLAM_SOLVER_SRC_CHOLMOD_FACTOR_H_

// The CHOLMOD state behind SparseNormalCholesky, for the code that walks the
// supernodal factor itself (selected_inverse.h).

#include <suitesparse/cholmod.h>

namespace obslam::internal {

struct CholmodFactor {
  cholmod_common common;
  cholmod_factor* L = nullptr;
  CholmodFactor() { cholmod_start(&common); }
  ~CholmodFactor() {
    if (L != nullptr) cholmod_free_factor(&L, &common);
    cholmod_finish(&common);
  }
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;
  const int* super() const { return static_cast<const int*>(L->super); }
  const int* pi() const { return static_cast<const int*>(L->pi); }
  const int* px() const { return static_cast<const int*>(L->px); }
  const int* s() const { return static_cast<const int*>(L->s); }
  const double* x() const { return static_cast<const double*>(L->x); }
  const int* perm() const { return static_cast<const int*>(L->Perm); }
};

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_CHOLMOD_FACTOR_H_
