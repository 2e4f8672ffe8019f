// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiation declarations of the Eigen decompositions the library's headers use
// with fixed sizes (sub-map normals, the degeneracy check, CFEAR's covariances, the 12x12
// normal equations, the knot prior's square root). Force-included (-include) in the project's
// own heavy translation units only (cmake/radar_extract_compiled.cmake), so each of them skips
// instantiating and optimising these (~8 s of g++ per unit for the 2x2 solver alone); they are
// compiled once in eigen_solvers.cpp. The library's headers are unchanged and stay header-only.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

extern template Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>& Eigen::SelfAdjointEigenSolver<
    Eigen::Matrix2d>::compute<Eigen::Matrix2d>(const Eigen::EigenBase<Eigen::Matrix2d>&, int);
extern template Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>&
Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>::compute<
    Eigen::Matrix<double, 12, 12>>(const Eigen::EigenBase<Eigen::Matrix<double, 12, 12>>&, int);
extern template Eigen::LLT<Eigen::Matrix<double, 6, 6>>&
Eigen::LLT<Eigen::Matrix<double, 6, 6>>::compute<Eigen::Matrix<double, 6, 6>>(
    const Eigen::EigenBase<Eigen::Matrix<double, 6, 6>>&);
