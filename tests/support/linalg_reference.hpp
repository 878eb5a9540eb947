#pragma once
// Reference linear algebra for the tests (closed forms they compare against): Eigen's
// decompositions, instantiated once in linalg_reference.cpp instead of in every test file that
// needs one (each instantiation cost a test file 20 to 40 s of compile time under the
// sanitizers, CI's largest items).

#include <Eigen/Core>

namespace formsim::testing {

/// Eigenvalues of the symmetric matrix @p a, ascending.
Eigen::VectorXd SymmetricEigenvalues(const Eigen::MatrixXd& a);

/// Unit eigenvectors of the symmetric matrix @p a, as columns in the order of
/// SymmetricEigenvalues().
Eigen::MatrixXd SymmetricEigenvectors(const Eigen::MatrixXd& a);

/// The Moore-Penrose pseudo-inverse of @p a (complete orthogonal decomposition).
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& a);

}  // namespace formsim::testing
