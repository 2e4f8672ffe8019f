// SPDX-License-Identifier: BSD-3-Clause
// The one definition of the instantiations declared in eigen_solvers.hpp (force-included here
// too, as in every unit that links radar_extract_eigen_solvers).
#include "eigen_solvers.hpp"

template Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>& Eigen::SelfAdjointEigenSolver<
    Eigen::Matrix2d>::compute<Eigen::Matrix2d>(const Eigen::EigenBase<Eigen::Matrix2d>&, int);
template Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>&
Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>::compute<
    Eigen::Matrix<double, 12, 12>>(const Eigen::EigenBase<Eigen::Matrix<double, 12, 12>>&, int);
template Eigen::LLT<Eigen::Matrix<double, 6, 6>>& Eigen::LLT<Eigen::Matrix<double, 6, 6>>::compute<
    Eigen::Matrix<double, 6, 6>>(const Eigen::EigenBase<Eigen::Matrix<double, 6, 6>>&);
