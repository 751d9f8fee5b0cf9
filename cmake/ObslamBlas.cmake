# The BLAS that CHOLMOD's dense kernels (dgemm_, dsyrk_, dtrsm_) run on.
#
# They bind to the first library in an executable's list that defines them.
# Debian's Ceres brings ATLAS's libf77blas into that list ahead of
# CHOLMOD's own libblas.so.3, so CHOLMOD ran on ATLAS whatever BLAS the
# system selects. Every executable and module of this build therefore lists
# the system BLAS (libblas.so.3, as update-alternatives selects it) first,
# needed even though nothing of ours calls it. With OpenBLAS' serial build
# (scripts/install-deps) the EuRoC example refines 14% faster to the same
# optimum (1e-14); tests/solver/sparse_normal_cholesky_test.cc checks the
# binding. Build only: the installed package leaves its users' link order
# to them.
find_library(OBSLAM_BLAS_LIBRARY NAMES libblas.so.3 blas REQUIRED)
add_link_options("SHELL:-Wl,--push-state,--no-as-needed ${OBSLAM_BLAS_LIBRARY} -Wl,--pop-state")
