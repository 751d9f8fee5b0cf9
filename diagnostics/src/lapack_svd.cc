#include "lapack_svd.h"

#include <algorithm>
#include <cstddef>
#include <vector>

// LAPACK's Fortran interface (column-major, arguments by pointer, the hidden
// lengths of the character arguments last).
extern "C" {
void dgesdd_(const char* jobz, const int* m, const int* n, double* a, const int* lda, double* s, double* u,
             const int* ldu, double* vt, const int* ldvt, double* work, const int* lwork, int* iwork, int* info,
             std::size_t jobz_length);
void dgesvd_(const char* jobu, const char* jobvt, const int* m, const int* n, double* a, const int* lda, double* s,
             double* u, const int* ldu, double* vt, const int* ldvt, double* work, const int* lwork, int* info,
             std::size_t jobu_length, std::size_t jobvt_length);
}

namespace obslam::internal {

namespace {

bool Dgesdd(Eigen::MatrixXd a, Eigen::VectorXd* sigma, Eigen::MatrixXd* V) {
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(a.cols());
  Eigen::MatrixXd U(m, m), Vt(n, n);
  std::vector<int> iwork(static_cast<std::size_t>(8 * std::min(m, n)));
  int info = 0, query = -1;
  double size = 0.0;
  dgesdd_("A", &m, &n, a.data(), &m, sigma->data(), U.data(), &m, Vt.data(), &n, &size, &query, iwork.data(),
          &info, 1);
  if (info != 0) return false;
  int lwork = static_cast<int>(size);
  std::vector<double> work(static_cast<std::size_t>(std::max(1, lwork)));
  dgesdd_("A", &m, &n, a.data(), &m, sigma->data(), U.data(), &m, Vt.data(), &n, work.data(), &lwork, iwork.data(),
          &info, 1);
  if (info != 0) return false;
  *V = Vt.transpose();
  return true;
}

bool Dgesvd(Eigen::MatrixXd a, Eigen::VectorXd* sigma, Eigen::MatrixXd* V) {
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(a.cols());
  Eigen::MatrixXd Vt(n, n);
  double no_u = 0.0;
  const int one = 1;
  int info = 0, query = -1;
  double size = 0.0;
  dgesvd_("N", "A", &m, &n, a.data(), &m, sigma->data(), &no_u, &one, Vt.data(), &n, &size, &query, &info, 1, 1);
  if (info != 0) return false;
  int lwork = static_cast<int>(size);
  std::vector<double> work(static_cast<std::size_t>(std::max(1, lwork)));
  dgesvd_("N", "A", &m, &n, a.data(), &m, sigma->data(), &no_u, &one, Vt.data(), &n, work.data(), &lwork, &info, 1,
          1);
  if (info != 0) return false;
  *V = Vt.transpose();
  return true;
}

}  // namespace

bool LapackSvd(const Eigen::MatrixXd& A, Eigen::VectorXd* sigma, Eigen::MatrixXd* V) {
  if (A.size() == 0 || !A.allFinite()) return false;
  sigma->resize(std::min(A.rows(), A.cols()));
  return Dgesdd(A, sigma, V) || Dgesvd(A, sigma, V);
}

}  // namespace obslam::internal
